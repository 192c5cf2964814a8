# common: what every folder shares and none owns.
#   hilbench::config  the YAML error type (file:line:column, key, expectation)
#                     and the typed readers every loader uses (vehicle, gains,
#                     scenario, sweep files), the airframe's keys among them
#   hilbench::common  Linux plumbing: clocks, child processes, stop signals,
#                     output directories, percentiles, mapped logs, the
#                     MCAP writer
#                     (header-light, no YAML)
hilbench_library(config SOURCES src/config_error.cpp src/key_table.cpp src/airframe_keys.cpp)
hilbench_fuzz_coverage(src/config_error.cpp src/key_table.cpp src/airframe_keys.cpp src/airframe.cpp)
# The airframe's keys (airframe_keys.hpp) check what common/airframe.hpp describes.
target_link_libraries(hilbench_config PUBLIC yaml-cpp hilbench_common)

hilbench_library(common SOURCES src/airframe.cpp src/process.cpp src/stop_signal.cpp src/run_dir.cpp src/stats.cpp src/sequential.cpp src/quantiles.cpp
  src/mapped_log.cpp src/mcap_writer.cpp)
# MCAP's CRC-32 (mcap_writer.hpp) is zlib's.
find_package(ZLIB REQUIRED)
target_link_libraries(hilbench_common PRIVATE ZLIB::ZLIB)
