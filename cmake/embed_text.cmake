# Writes a C++ source defining `const char* NAME()` that returns the text of
# the file IN (a raw string literal), e.g. the embedded default scenario from
# examples/03_short_suffusion/scenario.toml. Run at build time:
#   cmake -DIN=<file> -DOUT=<file.cpp> -DNAME=<function> -P embed_text.cmake
# The output is rewritten only when it changes.
file(READ "${IN}" text)
set(delim "dfmdem_embedded")
string(FIND "${text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains )${delim}\", the raw string delimiter of ${OUT}")
endif()
set(code "// Generated from ${IN} by cmake/embed_text.cmake: edit that file, not this one.
namespace dfmdem {
const char* ${NAME}() {
  return R\"${delim}(${text})${delim}\";
}
}  // namespace dfmdem
")
include(${CMAKE_CURRENT_LIST_DIR}/write_if_changed.cmake)
write_if_changed("${OUT}" "${code}")
