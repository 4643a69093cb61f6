# libdfmdem: every subsystem in one library. Files are picked up per folder so
# that a new source file needs no edit here.
file(GLOB DFMDEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fluid/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/specimen/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
# CGAL stays inside its adapters (*_cgal.cpp): they alone get CGAL's flags
# (-frounding-math would otherwise slow down every translation unit).
file(GLOB DFMDEM_CGAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_cgal.cpp)
list(REMOVE_ITEM DFMDEM_SOURCES ${DFMDEM_CGAL_SOURCES})

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dfmdem/version.hpp @ONLY)

set(DFMDEM_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)

if(DFMDEM_CGAL_SOURCES)
  add_library(dfmdem_cgal OBJECT ${DFMDEM_CGAL_SOURCES})
  target_include_directories(dfmdem_cgal PRIVATE ${DFMDEM_INCLUDES} ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(dfmdem_cgal PRIVATE CGAL::CGAL Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)
  set_target_properties(dfmdem_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_library(dfmdem STATIC ${DFMDEM_SOURCES} $<$<BOOL:${DFMDEM_CGAL_SOURCES}>:$<TARGET_OBJECTS:dfmdem_cgal>>)
target_include_directories(dfmdem PUBLIC ${DFMDEM_INCLUDES})
target_include_directories(dfmdem PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(dfmdem
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus Eigen3::Eigen ${CHOLMOD_LIBRARY})
if(DFMDEM_CGAL_SOURCES)
  # CGAL's libraries (GMP, MPFR) for the adapter objects, without its compile flags.
  find_library(GMP_LIBRARY gmp REQUIRED)
  find_library(MPFR_LIBRARY mpfr REQUIRED)
  target_link_libraries(dfmdem PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
endif()
set_target_properties(dfmdem PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(dfmdem PRIVATE DFMDEM_PYTHON_EXE="${DFMDEM_PYTHON}")
# The per-step drag kernel: SIMD transcendental functions (glibc's libmvec)
# need -ffast-math; the kernel avoids divisions by zero and NaNs by itself
# (tests/coupling/test_drag.cpp compares it with the scalar law).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/coupling/drag_kernel.cpp
  PROPERTIES COMPILE_OPTIONS "-O3;-ffast-math;-fopenmp-simd")
