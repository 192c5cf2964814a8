// Reset and vector table of the STM32F405 (Cortex-M4F): copy .data, zero
// .bss, enable the FPU, run the static constructors, call main.
#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void Reset_Handler();
void Default_Handler();
}

namespace {
volatile std::uint32_t& reg(std::uint32_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }
constexpr std::uint32_t kScbCpacr = 0xE000ED88u;  // coprocessor access (ARMv7-M ARM B3.2.20)
}  // namespace

extern "C" void Reset_Handler() {
    // CP10 and CP11 full access: the float build uses the FPU from main() on.
    reg(kScbCpacr) = reg(kScbCpacr) | (0xFu << 20);
    __asm volatile("dsb\n isb" ::: "memory");
    const std::uint32_t* src = &_sidata;
    for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
    main();
    for (;;) {
    }
}

// Any fault or unexpected interrupt stops the core where a debugger (or
// QEMU's monitor) can see it; the bench sees a silent controller.
extern "C" void Default_Handler() {
    for (;;) {
    }
}

using Handler = void (*)();
// Initial stack pointer, reset, then NMI..SysTick (14 system entries); the
// firmware uses no peripheral interrupts, so the table ends there.
__attribute__((section(".isr_vector"), used)) const Handler g_vectors[16] = {
    reinterpret_cast<Handler>(&_estack), Reset_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, nullptr, nullptr, nullptr, nullptr, Default_Handler, Default_Handler, nullptr,
    Default_Handler, Default_Handler};
