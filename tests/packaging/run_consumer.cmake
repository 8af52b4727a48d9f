# Builds and runs one packaging consumer; one ctest test = one `cmake -P` of this script.
#
#   cmake -DMODE=find-package|add-subdirectory -DLGSST_SOURCE_DIR=<lgsst source> -DWORK_DIR=<scratch dir>
#         [-DCXX_COMPILER=...] [-DGENERATOR=...] [-DMAKE_PROGRAM=...] [-DBUILD_TYPE=Release]
#         -P run_consumer.cmake
#
# find-package:     configure lgsst alone (no tests, no examples), `cmake --install` it into WORK_DIR/prefix,
#                   check that only headers and CMake package files were installed, then build the
#                   consumer with CMAKE_PREFIX_PATH=WORK_DIR/prefix and run it.
# add-subdirectory: build the consumer with -DLGSST_SOURCE_DIR and run it.
# Everything is local (Debian packages only), so the tests work offline.
cmake_minimum_required(VERSION 3.23)

foreach(var IN ITEMS MODE LGSST_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT MODE MATCHES "^(find-package|add-subdirectory)$")
  message(FATAL_ERROR "run_consumer.cmake: MODE must be find-package or add-subdirectory, not '${MODE}'")
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

# The same toolchain as the build that runs the test, so a clang or ninja build tests itself.
set(toolchain_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
if(CXX_COMPILER)
  list(APPEND toolchain_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(GENERATOR)
  list(APPEND toolchain_args -G "${GENERATOR}")
endif()
if(MAKE_PROGRAM)
  list(APPEND toolchain_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()

# Start from scratch: a stale prefix could hide a header that is no longer installed.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run)
  execute_process(COMMAND ${ARGN} COMMAND_ECHO STDOUT RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " cmd)
    message(FATAL_ERROR "packaging ${MODE}: command failed (${rc}): ${cmd}")
  endif()
endfunction()

get_filename_component(here "${CMAKE_CURRENT_LIST_FILE}" DIRECTORY)
set(consumer_args)
if(MODE STREQUAL "find-package")
  set(prefix "${WORK_DIR}/prefix")
  run("${CMAKE_COMMAND}" -S "${LGSST_SOURCE_DIR}" -B "${WORK_DIR}/lgsst-build" ${toolchain_args}
      -DLGSST_BUILD_TESTS=OFF -DLGSST_BUILD_EXAMPLES=OFF -DLGSST_BUILD_FUZZERS=OFF -DLGSST_INSTALL=ON
      -DLGSST_BUILD_PYTHON=OFF "-DCMAKE_INSTALL_PREFIX=${prefix}")  # the Python module: ctest python:install
  run("${CMAKE_COMMAND}" --build "${WORK_DIR}/lgsst-build")
  run("${CMAKE_COMMAND}" --install "${WORK_DIR}/lgsst-build")

  # Header-only: the install holds headers under include/lgsst/ and the CMake package files, nothing else.
  file(STRINGS "${WORK_DIR}/lgsst-build/install_manifest.txt" installed)
  set(n_headers 0)
  foreach(f IN LISTS installed)
    file(RELATIVE_PATH rel "${prefix}" "${f}")
    if(rel MATCHES "^include/lgsst/.*\\.hpp$")
      math(EXPR n_headers "${n_headers} + 1")
    elseif(NOT rel MATCHES "^lib[^/]*/cmake/lgsst/lgsst(Config|ConfigVersion|Targets[^/]*)\\.cmake$")
      message(FATAL_ERROR "packaging: unexpected installed file ${rel} (the library is header-only)")
    endif()
  endforeach()
  if(NOT EXISTS "${prefix}/include/lgsst/lgsst.hpp")
    message(FATAL_ERROR "packaging: include/lgsst/lgsst.hpp was not installed")
  endif()
  message(STATUS "packaging: installed ${n_headers} headers into ${prefix}")

  list(APPEND consumer_args "-DCMAKE_PREFIX_PATH=${prefix}" "-DLGSST_EXPECTED_PREFIX=${prefix}"
       -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
else()
  list(APPEND consumer_args "-DLGSST_SOURCE_DIR=${LGSST_SOURCE_DIR}")
endif()

run("${CMAKE_COMMAND}" -S "${here}/${MODE}" -B "${WORK_DIR}/consumer-build" ${toolchain_args} ${consumer_args})
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/consumer-build")
# Single-config generators put it at the top; multi-config ones under the configuration name.
find_program(consumer_exe consumer PATHS "${WORK_DIR}/consumer-build" "${WORK_DIR}/consumer-build/${BUILD_TYPE}"
             NO_DEFAULT_PATH REQUIRED)
run("${consumer_exe}")
message(STATUS "packaging ${MODE}: ok")
