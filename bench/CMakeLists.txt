# bench: the closed-loop runner and the hilbench CLI.
# One control period flows run/runner.cpp -> run/run_loop.cpp (faults,
# exchange, controller_host) -> report/report.cpp (checks and the writers:
# signals_csv, summary, junit, plots); docs/bench.md.
# Rooms: run/ (one run: the runner, the loop and what it drives), report/
# (the checks and every output file), sweep/ (many runs), tools/ (perf,
# calibrate, smoke); the scenario, the run record and the CLI at the top. A
# room includes only the top and the rooms before it (tests/style checks).
hilbench_library(bench SOURCES src/scenario.cpp
  src/run/runner.cpp src/run/run_loop.cpp src/run/controller_host.cpp src/run/exchange.cpp src/run/dronecan_vehicle.cpp src/run/replay.cpp
  src/run/faults.cpp src/run/link_info.cpp src/run/inputs.cpp src/run/statistical.cpp src/run/plain_run.cpp
  src/report/statistics.cpp
  src/report/checks.cpp src/report/report.cpp src/report/signals_csv.cpp src/report/exact_format.cpp
  src/report/summary.cpp src/report/junit.cpp src/report/plots.cpp src/report/verdict_table.cpp
  src/report/html_report.cpp src/report/schemas.cpp src/report/channels.cpp src/report/telemetry.cpp src/report/live.cpp src/report/ws_transport.cpp
  src/sweep/sweep_file.cpp src/sweep/sweep_plan.cpp src/sweep/sweep.cpp src/sweep/pool.cpp src/sweep/worker.cpp src/sweep/slurm.cpp src/sweep/results_db.cpp
  src/tools/smoke.cpp src/tools/perf.cpp src/tools/calibrate.cpp)
# results.db of a campaign (sweep/results_db.cpp): Debian's libsqlite3-dev.
find_package(SQLite3 REQUIRED)
# hilbench run --live (report/live.cpp): Debian's websocketpp on standalone asio.
# (websocketpp's package config gives an include path, no target.)
find_package(websocketpp REQUIRED)
find_path(HILBENCH_ASIO_INCLUDE_DIR asio.hpp REQUIRED)
target_link_libraries(hilbench_bench PUBLIC hilbench::can_transport hilbench::plant_model hilbench::controller_node
  hilbench::common PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3)
target_include_directories(hilbench_bench SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${HILBENCH_ASIO_INCLUDE_DIR})
# websocketpp 0.8.2's headers are C++17 (C++20 refuses their constructors'
# template-ids), so its one adapter is compiled as C++17, outside unity batches;
# at -O1: it waits on sockets, and its headers are the costliest file of the
# build to optimise (each sanitizer tree compiles it again).
set_source_files_properties(src/report/ws_transport.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17;-O1"
  SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(hilbench_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

hilbench_fuzz_coverage(src/scenario.cpp)
add_executable(hilbench src/main.cpp)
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
  # It times the loop's parts, private headers of bench/src included.
  target_include_directories(hilbench_loop_parts_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
