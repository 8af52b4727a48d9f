cmake_minimum_required(VERSION 3.23)
project(lgsst VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Layer-guided SST with STL cost: kinodynamic planning for timed tasks")

# Tests, examples, install and warnings-as-errors are on by default only when lgsst is the
# top-level project (fmt's FMT_MASTER_PROJECT habit): a consumer's add_subdirectory stays quiet.
option(LGSST_BUILD_TESTS "Build the lgsst tests" ${PROJECT_IS_TOP_LEVEL})
option(LGSST_BUILD_EXAMPLES "Build the lgsst programs (lgsst-plan, lgsst-stl-eval, lgsst-bench)" ${PROJECT_IS_TOP_LEVEL})
option(LGSST_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(LGSST_WERROR "Treat warnings as errors for lgsst's own targets" ${PROJECT_IS_TOP_LEVEL})
option(LGSST_SANITIZE "Build lgsst's own targets with ASan + UBSan" OFF)
option(LGSST_BUILD_OMPL_BENCH "Build the optional OMPL side-by-side benchmark when libompl-dev is found" ON)
option(LGSST_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# AUTO: the Python module is built when Python 3 (with headers) and pybind11 are found; ON: required.
if(PROJECT_IS_TOP_LEVEL)
  set(lgsst_python_default AUTO)
else()
  set(lgsst_python_default OFF)
endif()
set(LGSST_BUILD_PYTHON "${lgsst_python_default}" CACHE STRING "Build the Python module lgsst (pybind11): AUTO, ON or OFF")
set_property(CACHE LGSST_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)

add_library(lgsst INTERFACE)
add_library(lgsst::lgsst ALIAS lgsst)
target_compile_features(lgsst INTERFACE cxx_std_20)
file(GLOB_RECURSE LGSST_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/lgsst/*.hpp")
target_sources(lgsst INTERFACE FILE_SET HEADERS BASE_DIRS "${PROJECT_SOURCE_DIR}/include" FILES ${LGSST_HEADERS})
target_link_libraries(lgsst INTERFACE Eigen3::Eigen nanoflann::nanoflann)

# Flags for lgsst's own targets only; never on the INTERFACE target.
add_library(lgsst_project_options INTERFACE)
target_compile_options(lgsst_project_options INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<BOOL:${LGSST_WERROR}>:-Werror>
    # GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O2 (GCC bug 105651).
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(LGSST_SANITIZE)
  target_compile_options(lgsst_project_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(lgsst_project_options INTERFACE -fsanitize=address,undefined)
  # Bounds checks of std::array / std::vector operator[]: ASan cannot see an overflow that stays
  # inside one object (an std::array member written past its end lands in the next member).
  target_compile_definitions(lgsst_project_options INTERFACE _GLIBCXX_ASSERTIONS)
endif()

if(LGSST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LGSST_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# After examples/: the Python tests compare with lgsst-plan and lgsst-stl-eval when they are built.
if(LGSST_BUILD_PYTHON STREQUAL "AUTO" OR (NOT LGSST_BUILD_PYTHON STREQUAL "AUTO" AND LGSST_BUILD_PYTHON))
  if(LGSST_SANITIZE AND LGSST_BUILD_PYTHON STREQUAL "AUTO")
    message(STATUS "lgsst: Python module not built with LGSST_SANITIZE (an ASan extension needs LD_PRELOAD)")
  else()
    add_subdirectory(python)
  endif()
endif()

if(LGSST_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS lgsst EXPORT lgsstTargets FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT lgsstTargets NAMESPACE lgsst:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lgsst)
  # The package config template is written here rather than kept in a cmake/ folder: the top level
  # holds only CMakeLists.txt, include, examples, tests, docs and LICENSE (plus README and presets).
  file(WRITE "${PROJECT_BINARY_DIR}/lgsstConfig.cmake.in" [=[
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(nanoflann)
include("${CMAKE_CURRENT_LIST_DIR}/lgsstTargets.cmake")
check_required_components(lgsst)
]=])
  configure_package_config_file("${PROJECT_BINARY_DIR}/lgsstConfig.cmake.in"
      "${PROJECT_BINARY_DIR}/lgsstConfig.cmake" INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lgsst)
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/lgsstConfigVersion.cmake"
      COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/lgsstConfig.cmake" "${PROJECT_BINARY_DIR}/lgsstConfigVersion.cmake"
      DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lgsst)
endif()
