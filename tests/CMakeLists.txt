# One GoogleTest executable per folder. Tests in tests/long are labelled "long"
# and left out of the default run (ctest -LE long); run them with ctest -L long.
find_package(GTest REQUIRED)
include(GoogleTest)

function(dfmdem_test_folder folder label)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${srcs})
  target_link_libraries(${target} PRIVATE dfmdem GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    DFMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DFMDEM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    DFMDEM_CLI="$<TARGET_FILE:dfmdem_cli>"
    DFMDEM_PYTHON="${DFMDEM_PYTHON}")
  gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

dfmdem_test_folder(dem unit)
dfmdem_test_folder(io unit)
dfmdem_test_folder(fluid unit)
dfmdem_test_folder(specimen unit)
dfmdem_test_folder(coupling unit)
dfmdem_test_folder(cli unit)
dfmdem_test_folder(long long)
