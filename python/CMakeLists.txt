# The optional Python module `lgsst` (pybind11; README "Python", docs/formats.md "Python module").
# Included when LGSST_BUILD_PYTHON is AUTO (built when Python 3 with its headers and pybind11 are found)
# or ON (required). The interpreter is FindPython3's: pass -DPython3_EXECUTABLE=... to choose one (the
# default preset sets /usr/bin/python3, Debian's, whose dist-packages hold python3-numpy and
# python3-pytest; a pyenv or virtualenv python3 first on PATH would otherwise be picked).
# The header-only library gains no dependency: only this target links Python.

if(LGSST_BUILD_PYTHON STREQUAL "AUTO")
  set(lgsst_python_find QUIET)
else()
  set(lgsst_python_find REQUIRED)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module ${lgsst_python_find})
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG ${lgsst_python_find})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "lgsst: Python module not built (needs Python 3 headers and pybind11: python3-dev pybind11-dev)")
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# NO_EXTRAS: no link-time optimisation (slow links on small machines) and no stripping.
pybind11_add_module(lgsst_python MODULE NO_EXTRAS lgsst_module.cpp)
set_target_properties(lgsst_python PROPERTIES
    OUTPUT_NAME lgsst
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(lgsst_python PRIVATE lgsst::lgsst nlohmann_json::nlohmann_json Threads::Threads
                                           lgsst_project_options)
target_compile_definitions(lgsst_python PRIVATE LGSST_VERSION="${PROJECT_VERSION}")
# The stubs next to the module, so that PYTHONPATH=<build>/python gives both.
configure_file(lgsst.pyi "${CMAKE_CURRENT_BINARY_DIR}/lgsst.pyi" COPYONLY)
message(STATUS "lgsst: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

if(LGSST_INSTALL)
  # Default: the interpreter's platlib when it lies under CMAKE_INSTALL_PREFIX (Debian's /usr/bin/python3
  # with the default prefix /usr/local: lib/python3.X/dist-packages, on sys.path), else
  # lib/python3.X/site-packages under the prefix (then add it to PYTHONPATH). Relative, so that
  # `cmake --install --prefix` relocates it.
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE lgsst_platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE lgsst_rc)
  set(lgsst_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  if(lgsst_rc EQUAL 0)
    file(RELATIVE_PATH lgsst_rel "${CMAKE_INSTALL_PREFIX}" "${lgsst_platlib}")
    if(NOT lgsst_rel MATCHES "^\\.\\." AND NOT IS_ABSOLUTE "${lgsst_rel}" AND NOT lgsst_rel STREQUAL "")
      set(lgsst_python_dir "${lgsst_rel}")
    endif()
  endif()
  set(LGSST_PYTHON_INSTALL_DIR "${lgsst_python_dir}" CACHE STRING
      "Where cmake --install puts the Python module lgsst (relative to CMAKE_INSTALL_PREFIX, or absolute)")
  install(TARGETS lgsst_python LIBRARY DESTINATION "${LGSST_PYTHON_INSTALL_DIR}" COMPONENT python)
  install(FILES lgsst.pyi DESTINATION "${LGSST_PYTHON_INSTALL_DIR}" COMPONENT python)
  message(STATUS "lgsst: the Python module installs to ${LGSST_PYTHON_INSTALL_DIR} (under ${CMAKE_INSTALL_PREFIX})")
endif()

# pytest suites, one ctest each (tests/python/test_*.py); they need numpy and pytest in that interpreter.
if(LGSST_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy, pytest"
                  RESULT_VARIABLE lgsst_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT lgsst_rc EQUAL 0)
    message(STATUS "lgsst: Python tests not registered (${Python3_EXECUTABLE} lacks numpy or pytest: "
                   "python3-numpy python3-pytest)")
    return()
  endif()
  set(lgsst_py_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "LGSST_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "PYTHONDONTWRITEBYTECODE=1")
  # The equality tests compare with the programs built in the same tree (skipped when they are not).
  foreach(program IN ITEMS lgsst-plan lgsst-stl-eval)
    string(TOUPPER "${program}" var)
    string(REPLACE "-" "_" var "${var}")
    if(TARGET ${program})
      list(APPEND lgsst_py_env "${var}=$<TARGET_FILE:${program}>")
    endif()
  endforeach()
  file(GLOB lgsst_py_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
  foreach(test_file IN LISTS lgsst_py_tests)
    get_filename_component(name "${test_file}" NAME_WE)
    string(REGEX REPLACE "^test_" "" name "${name}")
    add_test(NAME "python:${name}"
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties("python:${name}" PROPERTIES ENVIRONMENT "${lgsst_py_env}" TIMEOUT 300 LABELS python)
  endforeach()
  # The example (examples/python/plan_experiment3.py) when matplotlib is there: plans experiment 3
  # until the first solution and writes a PNG with the Agg backend (no display).
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import matplotlib"
                  RESULT_VARIABLE lgsst_rc OUTPUT_QUIET ERROR_QUIET)
  if(lgsst_rc EQUAL 0)
    add_test(NAME "python:example"
             COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/plan_experiment3.py"
                     --stop-at-first --out "${CMAKE_CURRENT_BINARY_DIR}/paper-exp3.png")
    set_tests_properties("python:example" PROPERTIES ENVIRONMENT "${lgsst_py_env}" TIMEOUT 120 LABELS python)
  endif()
  # Packaging: `cmake --install --component python` into a scratch prefix, then import from there.
  add_test(NAME "python:install"
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/tests/python/check_install.py"
                   --cmake "${CMAKE_COMMAND}" --build-dir "${PROJECT_BINARY_DIR}"
                   --prefix "${CMAKE_CURRENT_BINARY_DIR}/install-check" --dir "${LGSST_PYTHON_INSTALL_DIR}")
  set_tests_properties("python:install" PROPERTIES TIMEOUT 120 LABELS python SKIP_RETURN_CODE 77)
endif()
