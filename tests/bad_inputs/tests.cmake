# Included from tests/extra.cmake: one ctest test `bad-input:<name>` per row of cases.json, each a
# `cmake -P run_case.cmake` run (see there for the row format). Rows of programs that are not built
# (LGSST_BUILD_EXAMPLES=OFF, LGSST_EXAMPLE_FILTER) are skipped.
set(LGSST_BAD_INPUTS_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(LGSST_BAD_INPUTS "${LGSST_BAD_INPUTS_DIR}/cases.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LGSST_BAD_INPUTS}")
file(READ "${LGSST_BAD_INPUTS}" lgsst_bad_table)
string(JSON lgsst_bad_count LENGTH "${lgsst_bad_table}" cases)
math(EXPR lgsst_bad_last "${lgsst_bad_count} - 1")
set(lgsst_bad_names "")
foreach(index RANGE ${lgsst_bad_last})
  string(JSON name GET "${lgsst_bad_table}" cases ${index} name)
  string(JSON program GET "${lgsst_bad_table}" cases ${index} program)
  if(name IN_LIST lgsst_bad_names)
    message(FATAL_ERROR "tests/bad_inputs/cases.json: two rows are named ${name}")
  endif()
  list(APPEND lgsst_bad_names "${name}")
  # examples/ is added after tests/, so its targets do not exist yet: decide as examples/CMakeLists.txt will.
  set(src "${PROJECT_SOURCE_DIR}/examples/${program}.cpp")
  if(NOT LGSST_BUILD_EXAMPLES OR NOT EXISTS "${src}" OR (LGSST_EXAMPLE_FILTER AND NOT src MATCHES "${LGSST_EXAMPLE_FILTER}"))
    continue()
  endif()
  string(MAKE_C_IDENTIFIER "${name}" dir)
  add_test(NAME "bad-input:${name}"
           COMMAND "${CMAKE_COMMAND}" "-DCASES=${LGSST_BAD_INPUTS}" "-DINDEX=${index}"
                   "-DPROGRAM=$<TARGET_FILE:${program}>" "-DSOURCE_DIR=${LGSST_BAD_INPUTS_DIR}"
                   "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_inputs/${dir}"
                   -P "${LGSST_BAD_INPUTS_DIR}/run_case.cmake")
  set_tests_properties("bad-input:${name}" PROPERTIES TIMEOUT 120 LABELS bad-input)
endforeach()
