# libdfmdem: every subsystem in one library. Files are picked up per folder so
# that a new source file needs no edit here.
file(GLOB DFMDEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fluid/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/specimen/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dfmdem/version.hpp @ONLY)

add_library(dfmdem STATIC ${DFMDEM_SOURCES})
target_include_directories(dfmdem PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(dfmdem PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(dfmdem
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus CGAL::CGAL Eigen3::Eigen ${CHOLMOD_LIBRARY})
set_target_properties(dfmdem PROPERTIES POSITION_INDEPENDENT_CODE ON)
