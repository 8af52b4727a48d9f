# libFuzzer targets (clang only; tests/extra.cmake adds this folder when LGSST_BUILD_FUZZERS=ON).
#
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DLGSST_BUILD_FUZZERS=ON \
#         -DLGSST_TEST_FILTER=NONE -DLGSST_EXAMPLE_FILTER=NONE
#   cmake --build build-fuzz -j2 --target fuzz_spec_parser
#   mkdir -p build-fuzz/corpus-spec && cd build-fuzz
#   ./tests/fuzz/fuzz_spec_parser -max_total_time=300 -dict=../tests/fuzz/spec.dict -artifact_prefix=crash- \
#       corpus-spec ../tests/fuzz/corpus/spec
#
# (the first corpus folder receives the new inputs; keep the checked-in seeds read-only).
# LGSST_FUZZ_TOLERATE_DEPTH=1 lets fuzz_spec_parser go on past one known finding (see its header comment).
# Each fuzzer also becomes a ctest test `fuzz:<name>` that replays its seed corpus once.

set(LGSST_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# name | header it needs | seed corpus folder | extra libraries
set(LGSST_FUZZERS
    "fuzz_spec_parser|lgsst/stl/parser.hpp|spec|"
    "fuzz_problem_loader|lgsst/io/problem.hpp|problem|nlohmann_json::nlohmann_json")

foreach(entry IN LISTS LGSST_FUZZERS)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 name)
  list(GET fields 1 header)
  list(GET fields 2 corpus)
  list(SUBLIST fields 3 -1 libs)
  # The headers under test may still be in the works: skip a fuzzer whose header is missing.
  if(NOT EXISTS "${PROJECT_SOURCE_DIR}/include/${header}")
    message(STATUS "lgsst fuzz: ${name} skipped (include/${header} not there yet)")
    continue()
  endif()
  add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
  target_compile_options(${name} PRIVATE ${LGSST_FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(${name} PRIVATE ${LGSST_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE lgsst::lgsst ${libs})

  # Replaying the seeds (file arguments: each input runs once, nothing is written) keeps them meaningful.
  file(GLOB seeds CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}/*")
  add_test(NAME "fuzz:${name}" COMMAND ${name} ${seeds})
  set_tests_properties("fuzz:${name}" PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
