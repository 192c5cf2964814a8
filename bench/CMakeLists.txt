# bench: the closed-loop runner and the hilbench CLI.
# One control period flows runner.cpp -> run_loop.cpp (faults.cpp,
# exchange.cpp, controller_host.cpp) -> report.cpp (checks.cpp and the
# writers: signals_csv.cpp, summary.cpp, junit.cpp, plots.cpp); docs/bench.md.
hilbench_library(bench SOURCES src/smoke.cpp src/scenario.cpp
  src/runner.cpp src/run_loop.cpp src/controller_host.cpp src/exchange.cpp src/replay.cpp src/faults.cpp
  src/checks.cpp src/report.cpp src/signals_csv.cpp src/exact_format.cpp src/summary.cpp src/junit.cpp src/plots.cpp
  src/verdict_table.cpp src/link_info.cpp src/sweep_file.cpp src/sweep_plan.cpp src/sweep.cpp src/perf.cpp src/calibrate.cpp
  src/html_report.cpp src/schemas.cpp)
target_link_libraries(hilbench_bench PUBLIC hilbench::can_transport hilbench::plant_model hilbench::controller_node
  hilbench::common PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(hilbench_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_executable(hilbench src/main.cpp)
hilbench_not_fuzzed(hilbench)
target_link_libraries(hilbench PRIVATE hilbench::bench hilbench::plant_model hilbench::controller_under_test
  CLI11::CLI11 nlohmann_json::nlohmann_json hilbench::common hilbench_warnings)
target_compile_definitions(hilbench PRIVATE HILBENCH_VERSION="${PROJECT_VERSION}"
  HILBENCH_NODE_EXE_DEFAULT="$<TARGET_FILE:hilbench_controller_node>" HILBENCH_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
  HILBENCH_FIRMWARE_ELF_DEFAULT="${HILBENCH_FIRMWARE_ELF}"
  HILBENCH_BOARD_LAUNCHER_DEFAULT="${PROJECT_SOURCE_DIR}/controller_under_test/firmware/emulated-board")
add_dependencies(hilbench hilbench_controller_node)

if(HILBENCH_BUILD_BENCHMARKS)
  add_executable(hilbench_plant_benchmark benchmarks/plant_benchmark.cpp)
  target_link_libraries(hilbench_plant_benchmark PRIVATE hilbench::plant_model benchmark::benchmark hilbench_warnings)
  add_executable(hilbench_loop_parts_benchmark benchmarks/loop_parts_benchmark.cpp)
  target_link_libraries(hilbench_loop_parts_benchmark PRIVATE hilbench::bench hilbench::controller_node
    benchmark::benchmark hilbench_warnings)
  target_compile_definitions(hilbench_loop_parts_benchmark PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
