# libdfmdem: one static library per folder, linked only in the allowed
# direction (docs/architecture.md):
#
#   core  <-  dem, fluid, specimen, analysis, io      (vocabulary; writers)
#   dem + fluid  <-  coupling                          (the DEM-DFM step)
#   core, dem, fluid, specimen, io  <-  scenario       (readers, specs)
#   everything  <-  sim                                (run drivers)
#   sim  <-  dfmdem (the umbrella: apps, tests, Python)
#
# Each library compiles against an include root that holds only the folders
# it may use (symbolic links under build/layers/<layer>), so an include that
# runs the wrong way fails to build: "fluid/dfm.hpp: No such file or
# directory" in dem. tests/layers checks that it does. Files are picked up
# per folder, so a new source file needs no edit here.

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dfmdem/version.hpp @ONLY)

set(DFMDEM_LAYER_ROOT ${CMAKE_BINARY_DIR}/layers)

# dfmdem_layer(<name> FOLDERS <folders it may include> LINKS <lower layers>)
function(dfmdem_layer name)
  cmake_parse_arguments(L "" "" "FOLDERS;LINKS" ${ARGN})
  set(root ${DFMDEM_LAYER_ROOT}/${name})
  file(MAKE_DIRECTORY ${root})
  foreach(folder ${name} ${L_FOLDERS})
    if(NOT EXISTS ${root}/${folder})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    endif()
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  # CGAL stays inside its adapters (*_cgal.cpp): they alone get CGAL's flags
  # (-frounding-math would otherwise slow down every translation unit).
  file(GLOB cgal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_cgal.cpp)
  if(cgal_sources)
    list(REMOVE_ITEM sources ${cgal_sources})
    add_library(dfmdem_${name}_cgal OBJECT ${cgal_sources})
    target_include_directories(dfmdem_${name}_cgal PRIVATE ${root} ${CMAKE_CURRENT_BINARY_DIR}/generated
                                                           ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(dfmdem_${name}_cgal PRIVATE CGAL::CGAL Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)
    set_target_properties(dfmdem_${name}_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
    list(APPEND sources $<TARGET_OBJECTS:dfmdem_${name}_cgal>)
  endif()
  add_library(dfmdem_${name} STATIC ${sources})
  target_include_directories(dfmdem_${name} PUBLIC $<BUILD_INTERFACE:${root}>
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include/dfmdem>)
  target_link_libraries(dfmdem_${name} PUBLIC ${L_LINKS} OpenMP::OpenMP_CXX fmt::fmt)
  set_target_properties(dfmdem_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

dfmdem_layer(core)
# The commit built (dfmdem::git_commit(), version.hpp), stamped at every
# build, not at the last configure: a binary rebuilt from edited sources
# names them ("-dirty-<hash>"), and the specimen cache keys on it.
find_program(GIT_EXECUTABLE git)
set(DFMDEM_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(dfmdem_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${DFMDEM_GIT_COMMIT_CPP} -DGIT=${GIT_EXECUTABLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${DFMDEM_GIT_COMMIT_CPP} VERBATIM)
target_sources(dfmdem_core PRIVATE ${DFMDEM_GIT_COMMIT_CPP})
add_dependencies(dfmdem_core dfmdem_git_commit)
dfmdem_layer(dem FOLDERS core LINKS dfmdem_core)
dfmdem_layer(fluid FOLDERS core LINKS dfmdem_core)
dfmdem_layer(specimen FOLDERS core LINKS dfmdem_core)
dfmdem_layer(analysis FOLDERS core LINKS dfmdem_core)
dfmdem_layer(io FOLDERS core LINKS dfmdem_core)
dfmdem_layer(coupling FOLDERS core dem fluid LINKS dfmdem_dem dfmdem_fluid)
dfmdem_layer(scenario FOLDERS core dem fluid specimen io
              LINKS dfmdem_dem dfmdem_fluid dfmdem_specimen dfmdem_io)
dfmdem_layer(sim FOLDERS core dem fluid specimen analysis io coupling scenario
              LINKS dfmdem_coupling dfmdem_scenario dfmdem_analysis)

target_include_directories(dfmdem_fluid PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(dfmdem_fluid PRIVATE Eigen3::Eigen ${CHOLMOD_LIBRARY})
if(TARGET dfmdem_fluid_cgal)
  # CGAL's libraries (GMP, MPFR) for the adapter objects, without its compile flags.
  find_library(GMP_LIBRARY gmp REQUIRED)
  find_library(MPFR_LIBRARY mpfr REQUIRED)
  target_link_libraries(dfmdem_fluid PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
endif()
target_link_libraries(dfmdem_scenario PRIVATE tomlplusplus::tomlplusplus)
target_link_libraries(dfmdem_io PRIVATE ZLIB::ZLIB)  # the compressed .vtu snapshots
target_link_libraries(dfmdem_analysis PRIVATE Eigen3::Eigen)  # least squares of the response surfaces
# The embedded default scenario is the file of example 03, compiled in.
set(DFMDEM_DEFAULT_SCENARIO ${PROJECT_SOURCE_DIR}/examples/03_short_suffusion/scenario.toml)
set(DFMDEM_DEFAULT_SCENARIO_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scenario.cpp)
add_custom_command(OUTPUT ${DFMDEM_DEFAULT_SCENARIO_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${DFMDEM_DEFAULT_SCENARIO} -DOUT=${DFMDEM_DEFAULT_SCENARIO_CPP}
          -DNAME=default_scenario_toml -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${DFMDEM_DEFAULT_SCENARIO} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
          ${PROJECT_SOURCE_DIR}/cmake/write_if_changed.cmake
  COMMENT "Embedding examples/03_short_suffusion/scenario.toml" VERBATIM)
target_sources(dfmdem_scenario PRIVATE ${DFMDEM_DEFAULT_SCENARIO_CPP})
target_compile_definitions(dfmdem_sim PRIVATE DFMDEM_PYTHON_EXE="${DFMDEM_PYTHON}")
# The per-step drag kernel: SIMD transcendental functions (glibc's libmvec)
# need -ffast-math; the kernel avoids divisions by zero and NaNs by itself
# (tests/coupling/test_drag.cpp compares it with the scalar law).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/coupling/drag_kernel.cpp
  PROPERTIES COMPILE_OPTIONS "-O3;-ffast-math;-fopenmp-simd")

# The umbrella for the front ends and the tests: every layer, every header.
add_library(dfmdem INTERFACE)
target_include_directories(dfmdem INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include/dfmdem>)
target_link_libraries(dfmdem INTERFACE dfmdem_sim)

# cmake --install: the static libraries (lib/libdfmdem_<layer>.a), their
# headers in the folder layout of src/ (include/dfmdem/core/vec3.hpp, ...,
# include/dfmdem/dfmdem/version.hpp), and a CMake package: a project that
# calls find_package(dfmdem) links dfmdem::dfmdem and includes
# "dem/engine.hpp" as the front ends here do.
include(GNUInstallDirs)
set(DFMDEM_LAYERS core dem fluid specimen analysis io coupling scenario sim)
list(TRANSFORM DFMDEM_LAYERS PREPEND dfmdem_ OUTPUT_VARIABLE DFMDEM_LAYER_TARGETS)
install(TARGETS ${DFMDEM_LAYER_TARGETS} dfmdem EXPORT dfmdemTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer ${DFMDEM_LAYERS})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/ DESTINATION include/dfmdem/${layer}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/dfmdem/version.hpp DESTINATION include/dfmdem/dfmdem)
set(DFMDEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dfmdem)
install(EXPORT dfmdemTargets NAMESPACE dfmdem:: DESTINATION ${DFMDEM_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dfmdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dfmdemConfig.cmake INSTALL_DESTINATION ${DFMDEM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dfmdemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dfmdemConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/dfmdemConfigVersion.cmake
  DESTINATION ${DFMDEM_CMAKE_DIR})
