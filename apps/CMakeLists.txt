file(GLOB DFMDEM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dfmdem/*.cpp)
add_executable(dfmdem_cli ${DFMDEM_APP_SOURCES})
set_target_properties(dfmdem_cli PROPERTIES OUTPUT_NAME dfmdem RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(dfmdem_cli PRIVATE dfmdem CLI11::CLI11)
target_compile_definitions(dfmdem_cli PRIVATE DFMDEM_PYTHON="${DFMDEM_PYTHON}"
  DFMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
