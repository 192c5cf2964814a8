# can_protocol: the portable codec (firmware-grade, no heap/exceptions/RTTI)
# and the Linux transports, log and virtual bus.
hilbench_library(can_protocol SOURCES src/crc8.cpp src/codec.cpp src/messages.cpp src/e2e.cpp src/bus_load.cpp
  src/slcan.cpp src/container.cpp src/dronecan.cpp)
hilbench_fuzz_coverage(src/crc8.cpp src/codec.cpp src/messages.cpp src/e2e.cpp src/slcan.cpp src/container.cpp
  src/dronecan.cpp src/candump_log.cpp)
hilbench_portable_core(hilbench_can_protocol)
target_compile_definitions(hilbench_can_protocol PUBLIC HILBENCH_DBC_PATH="${CMAKE_CURRENT_SOURCE_DIR}/hilbench.dbc")

hilbench_library(can_transport SOURCES src/socketcan.cpp src/candump_log.cpp src/virtual_bus.cpp
  src/interface_info.cpp)
target_link_libraries(hilbench_can_transport PUBLIC hilbench::can_protocol hilbench::common Threads::Threads)

add_executable(hilbench_protocol_table tools/protocol_table.cpp)
target_link_libraries(hilbench_protocol_table PRIVATE hilbench::can_protocol hilbench_warnings)
