# libFuzzer harnesses (preset asan: clang-14, ASan + UBSan). Each is also a
# ctest that replays its seed corpus and every saved regression input once;
# tests/fuzz/run-fuzzers.sh does the bounded fuzzing runs (./hil test).
function(hilbench_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} hilbench_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFS})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regress ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  file(MAKE_DIRECTORY ${regress})
  add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name} -runs=0 ${corpus} ${regress})
  set_tests_properties(fuzz_${name}_replay PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

hilbench_fuzzer(frame_decoder SOURCES fuzz_frame_decoder.cpp LIBS hilbench::can_protocol)
hilbench_fuzzer(dronecan SOURCES fuzz_dronecan.cpp LIBS hilbench::can_protocol)
hilbench_fuzzer(board_input SOURCES fuzz_board_input.cpp LIBS hilbench::controller_binding)
hilbench_fuzzer(candump_reader SOURCES fuzz_candump_reader.cpp LIBS hilbench::can_transport)
hilbench_fuzzer(vehicle_loader SOURCES fuzz_yaml_loaders.cpp LIBS hilbench::plant_model DEFS HILBENCH_FUZZ_TARGET=1)
hilbench_fuzzer(gains_loader SOURCES fuzz_yaml_loaders.cpp LIBS hilbench::controller_node DEFS HILBENCH_FUZZ_TARGET=2)
hilbench_fuzzer(scenario_loader SOURCES fuzz_yaml_loaders.cpp LIBS hilbench::bench
  DEFS HILBENCH_FUZZ_TARGET=3 HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
