#!/usr/bin/env bash
# Builds the controller firmware for the emulated reference board (QEMU
# netduinoplus2, STM32F405, Cortex-M4F) with Debian's arm-none-eabi
# toolchain (gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib): the
# portable core, codec and binding in float, -fno-exceptions -fno-rtti, on the
# board layer in board/netduinoplus2. -ffp-contract=off: no fused
# multiply-adds (GCC's default for C++ is to fuse), so that a port built with
# the same flags computes the same bits (docs/real_board.md, section 5).
# Checks that no heap allocator was
# linked, and prints the code size. A failure fails ./hil test.
#   build-cortex-m4f.sh OUTDIR        -> OUTDIR/controller_fw.elf
set -euo pipefail
out=${1:?usage: build-cortex-m4f.sh OUTDIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
fw=$root/controller_under_test/firmware
command -v arm-none-eabi-g++ >/dev/null \
    || { echo "arm-none-eabi-g++ not found: install gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib (./hil setup does)" >&2; exit 3; }
mkdir -p "$out"
flags=(-std=c++20 -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os -g
       -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections
       -ffp-contract=off
       -Wall -Wextra -Werror -Wno-double-promotion
       -DHILBENCH_CONTROLLER_FLOAT
       -I"$root/controller_under_test/core/include" -I"$root/can_protocol/include"
       -I"$root/controller_under_test/binding/include")
srcs=("$root"/controller_under_test/core/src/*.cpp "$root"/controller_under_test/binding/src/*.cpp
      "$root"/can_protocol/src/crc8.cpp "$root"/can_protocol/src/codec.cpp "$root"/can_protocol/src/messages.cpp
      "$root"/can_protocol/src/e2e.cpp "$root"/can_protocol/src/slcan.cpp "$root"/can_protocol/src/container.cpp
      "$fw"/board/netduinoplus2/startup.cpp "$fw"/board/netduinoplus2/board.cpp "$fw"/main.cpp)
objs=()
pids=()
for s in "${srcs[@]}"; do
    rel=${s#"$root"/}
    o=$out/obj/${rel//\//_}.o
    mkdir -p "$out/obj"
    arm-none-eabi-g++ "${flags[@]}" -c "$s" -o "$o" &
    pids+=($!)
    objs+=("$o")
    # Two compilers at a time: the machine has two cores.
    if ((${#pids[@]} >= 2)); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done
arm-none-eabi-g++ "${flags[@]}" -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
    -T "$fw/board/netduinoplus2/link.ld" -Wl,-Map="$out/controller_fw.map" \
    "${objs[@]}" -o "$out/controller_fw.elf" -lm
# The poison check of the portable cores, on the linked image: no allocator,
# no exception machinery may have been pulled in by anything.
if arm-none-eabi-nm "$out/controller_fw.elf" | grep -E ' (malloc|_malloc_r|free|_Znwj|_Znaj|__cxa_throw|__cxa_allocate_exception)$'; then
    echo "build-cortex-m4f.sh: the firmware links a heap allocator or exception support (above)" >&2
    exit 1
fi
echo "Cortex-M4F firmware (arm-none-eabi-g++ -Os, float), per object:"
arm-none-eabi-size "${objs[@]}" | sed "s#$out/obj/##"
echo "linked firmware image:"
arm-none-eabi-size "$out/controller_fw.elf" | sed "s#$out/##"
