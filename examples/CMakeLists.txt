# Every examples/*.cpp is one program named after its file (lgsst-plan.cpp -> lgsst-plan).
find_package(nlohmann_json 3 REQUIRED)
file(GLOB LGSST_EXAMPLE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
set(LGSST_EXAMPLE_FILTER "" CACHE STRING "Regex: build only the programs whose file name matches (empty = all)")
if(LGSST_EXAMPLE_FILTER)
  list(FILTER LGSST_EXAMPLE_SOURCES INCLUDE REGEX "${LGSST_EXAMPLE_FILTER}")
endif()
foreach(src IN LISTS LGSST_EXAMPLE_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE lgsst::lgsst nlohmann_json::nlohmann_json lgsst_project_options)
  if(LGSST_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION bin)
  endif()
endforeach()
find_package(Threads REQUIRED)
foreach(name IN ITEMS lgsst-plan lgsst-bench)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE Threads::Threads)
  endif()
endforeach()
if(LGSST_BUILD_OMPL_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/ompl/CMakeLists.txt")
  add_subdirectory(ompl)
endif()

# The README's demo: `cmake --workflow --preset demo` builds lgsst-plan and runs this test, which
# plans the paper's experiment 2 and writes build/default/demo/paper-exp2.json and .svg.
if(TARGET lgsst-plan AND LGSST_BUILD_TESTS)
  set(LGSST_DEMO_DIR "${PROJECT_BINARY_DIR}/demo")
  file(MAKE_DIRECTORY "${LGSST_DEMO_DIR}")
  add_test(NAME demo
           COMMAND lgsst-plan "${PROJECT_SOURCE_DIR}/examples/problems/paper-exp2.json"
                   --out "${LGSST_DEMO_DIR}/paper-exp2.json" --svg "${LGSST_DEMO_DIR}/paper-exp2.svg"
           WORKING_DIRECTORY "${LGSST_DEMO_DIR}")
  set_tests_properties(demo PROPERTIES TIMEOUT 120
      PASS_REGULAR_EXPRESSION "satisfied"
      FAIL_REGULAR_EXPRESSION "NOT satisfied")
  add_test(NAME demo-files COMMAND ${CMAKE_COMMAND} -E cat "${LGSST_DEMO_DIR}/paper-exp2.svg")
  set_tests_properties(demo-files PROPERTIES DEPENDS demo PASS_REGULAR_EXPRESSION "</svg>")
endif()
