# A downstream project that uses an installed lgsst (fmt's test/find-package-test habit).
# Built and run by tests/packaging/run_consumer.cmake against a fresh install prefix.
cmake_minimum_required(VERSION 3.23)
project(lgsst_find_package_consumer LANGUAGES CXX)

# The version file says SameMinorVersion while below 1.0: 1.0 must be refused, 0.1 accepted.
find_package(lgsst 1.0 QUIET)
if(lgsst_FOUND)
  message(FATAL_ERROR "find_package(lgsst 1.0) accepted version ${lgsst_VERSION}; expected SameMinorVersion to refuse it")
endif()
find_package(lgsst 0.1 REQUIRED)
message(STATUS "lgsst ${lgsst_VERSION} from ${lgsst_DIR}")

# Make sure we test the fresh install and not some other copy found on the system.
if(DEFINED LGSST_EXPECTED_PREFIX)
  file(REAL_PATH "${LGSST_EXPECTED_PREFIX}" expected)
  file(REAL_PATH "${lgsst_DIR}" found)
  string(FIND "${found}/" "${expected}/" pos)
  if(NOT pos EQUAL 0)
    message(FATAL_ERROR "lgsst found in ${found}, expected under ${expected}")
  endif()
endif()
if(NOT TARGET lgsst::lgsst)
  message(FATAL_ERROR "lgsstConfig.cmake did not define lgsst::lgsst")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lgsst::lgsst)
