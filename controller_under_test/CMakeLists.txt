# controller_under_test: the portable controller core (firmware-grade) and
# the SocketCAN controller node that binds it to the bus.
add_library(hilbench_controller_core
  core/src/scalar.cpp core/src/smc_dob.cpp core/src/pid.cpp core/src/mixer.cpp core/src/cascade.cpp
  core/src/autotune.cpp core/src/failsafe.cpp)
add_library(hilbench::controller_under_test ALIAS hilbench_controller_core)
target_include_directories(hilbench_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(hilbench_controller_core PRIVATE hilbench_warnings)
hilbench_portable_core(hilbench_controller_core)

# The protocol binding (frame handling, E2E, modes, failsafe, replies) and the
# parameter image: portable, used unchanged by the Linux node and the firmware.
add_library(hilbench_controller_binding binding/src/binding.cpp binding/src/params.cpp)
add_library(hilbench::controller_binding ALIAS hilbench_controller_binding)
target_include_directories(hilbench_controller_binding PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/binding/include)
target_link_libraries(hilbench_controller_binding PUBLIC hilbench::controller_under_test hilbench::can_protocol
  PRIVATE hilbench_warnings)
hilbench_portable_core(hilbench_controller_binding)

# The node: gains loader and protocol binding (Linux side), and its executable.
add_library(hilbench_controller_node_lib node/src/gains.cpp node/src/node.cpp)
add_library(hilbench::controller_node ALIAS hilbench_controller_node_lib)
target_include_directories(hilbench_controller_node_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node/include)
target_link_libraries(hilbench_controller_node_lib PUBLIC hilbench::controller_binding hilbench::can_protocol
  hilbench::config PRIVATE hilbench::common hilbench_warnings)
target_compile_definitions(hilbench_controller_node_lib PUBLIC
  HILBENCH_GAINS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gains")

add_executable(hilbench_controller_node node/src/main.cpp)
target_link_libraries(hilbench_controller_node PRIVATE hilbench::controller_node hilbench::can_transport
  CLI11::CLI11 hilbench_warnings)

add_executable(controller_update_loop tools/update_loop.cpp)
target_link_libraries(controller_update_loop PRIVATE hilbench::controller_under_test hilbench_warnings)
