# controller_under_test: the portable controller core (firmware-grade) and
# the SocketCAN controller node that binds it to the bus.
add_library(hilbench_controller_core
  core/src/scalar.cpp core/src/smc_dob.cpp core/src/pid.cpp core/src/mixer.cpp core/src/cascade.cpp
  core/src/autotune.cpp core/src/failsafe.cpp core/src/attitude_estimator.cpp)
add_library(hilbench::controller_under_test ALIAS hilbench_controller_core)
target_include_directories(hilbench_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(hilbench_controller_core PRIVATE hilbench_warnings)
hilbench_portable_core(hilbench_controller_core)

# The protocol binding (frame handling, E2E, modes, failsafe, replies) and the
# parameter image: portable, used unchanged by the Linux node and the firmware.
add_library(hilbench_controller_binding binding/src/binding.cpp binding/src/dronecan_binding.cpp binding/src/params.cpp)
hilbench_fuzz_coverage(binding/src/binding.cpp binding/src/dronecan_binding.cpp binding/src/params.cpp node/src/gains.cpp)
add_library(hilbench::controller_binding ALIAS hilbench_controller_binding)
target_include_directories(hilbench_controller_binding PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/binding/include)
target_link_libraries(hilbench_controller_binding PUBLIC hilbench::controller_under_test hilbench::can_protocol
  PRIVATE hilbench_warnings)
hilbench_portable_core(hilbench_controller_binding)

# The node: gains loader and protocol binding (Linux side), and its executable.
add_library(hilbench_controller_node_lib node/src/gains.cpp node/src/node.cpp node/src/inline_node.cpp)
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

# The firmware for the emulated reference board (QEMU netduinoplus2), built
# with Debian's arm-none-eabi toolchain by firmware/build-cortex-m4f.sh.
# `hilbench run --controller firmware` flies it; its vcan tests need it, so a
# missing toolchain is a configure error unless HILBENCH_FIRMWARE is OFF.
option(HILBENCH_FIRMWARE "build the controller firmware (needs arm-none-eabi-g++)" ON)
set(HILBENCH_FIRMWARE_ELF "${CMAKE_CURRENT_BINARY_DIR}/firmware/controller_fw.elf" CACHE INTERNAL "")
if(HILBENCH_FIRMWARE)
  find_program(HILBENCH_ARM_GXX arm-none-eabi-g++)
  if(NOT HILBENCH_ARM_GXX)
    message(FATAL_ERROR "arm-none-eabi-g++ not found: install gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib "
                        "(./hil setup does), or configure with -DHILBENCH_FIRMWARE=OFF")
  endif()
  file(GLOB_RECURSE hilbench_fw_sources CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/core/*.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/binding/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/binding/*.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/firmware/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/firmware/*.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/firmware/*.ld
    ${PROJECT_SOURCE_DIR}/can_protocol/src/*.cpp ${PROJECT_SOURCE_DIR}/can_protocol/include/*.hpp)
  add_custom_command(OUTPUT ${HILBENCH_FIRMWARE_ELF}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/build-cortex-m4f.sh ${CMAKE_CURRENT_BINARY_DIR}/firmware
            > ${CMAKE_CURRENT_BINARY_DIR}/firmware-size.txt
    DEPENDS ${hilbench_fw_sources} ${CMAKE_CURRENT_SOURCE_DIR}/firmware/build-cortex-m4f.sh
    COMMENT "Building the controller firmware (arm-none-eabi-g++, Cortex-M4F, float)"
    VERBATIM)
  add_custom_target(controller_firmware ALL DEPENDS ${HILBENCH_FIRMWARE_ELF})
endif()
