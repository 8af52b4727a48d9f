# A downstream project that vendors lgsst with add_subdirectory (fmt's test/add-subdirectory-test habit).
# Configure with -DLGSST_SOURCE_DIR=/path/to/lgsst; run by tests/packaging/run_consumer.cmake.
cmake_minimum_required(VERSION 3.23)
project(lgsst_add_subdirectory_consumer LANGUAGES CXX)

if(NOT LGSST_SOURCE_DIR)
  message(FATAL_ERROR "Configure with -DLGSST_SOURCE_DIR=<path to the lgsst source tree>")
endif()
add_subdirectory("${LGSST_SOURCE_DIR}" lgsst-build)

# lgsst is not the top-level project here: its tests, examples, install rules and -Werror must stay off.
foreach(opt IN ITEMS LGSST_BUILD_TESTS LGSST_BUILD_EXAMPLES LGSST_INSTALL LGSST_WERROR)
  if(${opt})
    message(FATAL_ERROR "${opt} is ON in a consumer's add_subdirectory; it must default to OFF")
  endif()
endforeach()
foreach(tgt IN ITEMS lgsst_tests lgsst_header_check lgsst-plan)
  if(TARGET ${tgt})
    message(FATAL_ERROR "target ${tgt} exists in a consumer's add_subdirectory build")
  endif()
endforeach()
if(NOT TARGET lgsst::lgsst)
  message(FATAL_ERROR "add_subdirectory(lgsst) did not define lgsst::lgsst")
endif()

add_executable(consumer "${CMAKE_CURRENT_SOURCE_DIR}/../find-package/main.cpp")
target_link_libraries(consumer PRIVATE lgsst::lgsst)
