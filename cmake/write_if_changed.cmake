# write_if_changed(<file> <text>): writes text to file unless it already
# holds exactly that text, so that a generated source keeps its timestamp
# (and its dependents stay built) when it would not change. Included by the
# build-time scripts embed_text.cmake and git_commit.cmake.
function(write_if_changed file text)
  if(EXISTS "${file}")
    file(READ "${file}" old)
    if(old STREQUAL text)
      return()
    endif()
  endif()
  file(WRITE "${file}" "${text}")
endfunction()
