// Board layer of the emulated reference board (QEMU netduinoplus2,
// STM32F405): USART1 carries SLCAN to the host, SysTick counts core cycles,
// semihosting carries diagnostics. Register addresses and bits are from
// ST RM0090 (USART: section 30.6, RCC: 7.3, GPIO: 8.4) and the ARMv7-M ARM
// (SysTick: B3.3). QEMU ignores the RCC and GPIO writes; a real F405 needs
// them, so they stay, as a port would keep them.
#include "../board.hpp"

#include "hilbench/can_protocol/slcan.hpp"

extern "C" {
extern const std::uint8_t __params_start[];
extern const std::uint8_t __params_size[];
}

namespace hilbench::board {
namespace {

volatile std::uint32_t& reg(std::uint32_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }

constexpr std::uint32_t kRcc = 0x40023800u;
constexpr std::uint32_t kRccAhb1Enr = kRcc + 0x30u, kRccApb2Enr = kRcc + 0x44u;
constexpr std::uint32_t kGpioA = 0x40020000u;
constexpr std::uint32_t kGpioModer = 0x00u, kGpioAfrh = 0x24u;
constexpr std::uint32_t kUsart1 = 0x40011000u;
constexpr std::uint32_t kUsartSr = kUsart1 + 0x00u, kUsartDr = kUsart1 + 0x04u, kUsartBrr = kUsart1 + 0x08u,
                        kUsartCr1 = kUsart1 + 0x0Cu;
constexpr std::uint32_t kSrRxne = 1u << 5, kSrTxe = 1u << 7;
constexpr std::uint32_t kCr1Ue = 1u << 13, kCr1Te = 1u << 3, kCr1Re = 1u << 2, kCr1Rxneie = 1u << 5;
constexpr std::uint32_t kSysTickCsr = 0xE000E010u, kSysTickRvr = 0xE000E014u, kSysTickCvr = 0xE000E018u;
constexpr std::uint32_t kCsrEnable = 1u << 0, kCsrTickint = 1u << 1, kCsrClksource = 1u << 2;
// NVIC (ARMv7-M ARM B3.4) and SCB ICSR (B3.2.4): USART1 is IRQ 37 (RM0090
// table 61), bit 5 of the second enable and clear-pending words.
constexpr std::uint32_t kNvicIser1 = 0xE000E104u, kNvicIcpr1 = 0xE000E284u, kUsart1IrqBit = 1u << 5;
constexpr std::uint32_t kScbIcsr = 0xE000ED04u, kIcsrPendstclr = 1u << 25;
constexpr std::uint32_t kCpuHz = 168000000u;  // the F405's full speed; QEMU's netduinoplus2 SYSCLK
constexpr std::uint32_t kBaud = 115200u;

can::slcan::LineReader g_reader;
bool g_open = false;
std::uint64_t g_cycles = 0;
std::uint32_t g_last_cvr = 0;

void uart_put(const char* s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        while ((reg(kUsartSr) & kSrTxe) == 0) {
        }
        reg(kUsartDr) = static_cast<std::uint8_t>(s[i]);
    }
}

// Adapter commands get the Lawicel answers: '\r' for done, BEL for refused.
void answer_command(const can::slcan::Line& l) {
    switch (l.command) {
        case 'O': g_open = true; uart_put("\r", 1); break;
        case 'C': g_open = false; uart_put("\r", 1); break;
        case 'S':  // bitrate S0..S8: the UART link has none to set
            if (l.arg[0] >= '0' && l.arg[0] <= '8' && l.arg[1] == 0) {
                uart_put("\r", 1);
            } else {
                uart_put("\a", 1);
            }
            break;
        case 'V': uart_put("V1013\r", 6); break;
        case 'N': uart_put("NHB01\r", 6); break;
        case 'F': uart_put("F00\r", 4); break;  // status flags: no errors
        default: uart_put("\a", 1); break;
    }
}

}  // namespace

void init() {
    reg(kRccAhb1Enr) = reg(kRccAhb1Enr) | 1u;         // GPIOA clock
    reg(kRccApb2Enr) = reg(kRccApb2Enr) | (1u << 4);  // USART1 clock
    // PA9 (TX) and PA10 (RX): alternate function 7 (USART1).
    reg(kGpioA + kGpioModer) = (reg(kGpioA + kGpioModer) & ~(0xFu << 18)) | (0xAu << 18);
    reg(kGpioA + kGpioAfrh) = (reg(kGpioA + kGpioAfrh) & ~(0xFFu << 4)) | (0x77u << 4);
    reg(kUsartBrr) = (kCpuHz / 2u + kBaud / 2u) / kBaud;  // APB2 at SYSCLK/2
    // RXNEIE and the SysTick interrupt only wake idle()'s WFI: with PRIMASK
    // set, no handler ever runs (WFI wakes on a pending interrupt even when
    // it is masked, ARMv7-M ARM B1.5.19), so the firmware needs no vectors.
    __asm volatile("cpsid i" ::: "memory");
    reg(kUsartCr1) = kCr1Ue | kCr1Te | kCr1Re | kCr1Rxneie;
    reg(kNvicIser1) = kUsart1IrqBit;
    // SysTick free-running on the core clock; its wrap (every 2^24 cycles)
    // pends an interrupt that wakes idle() in time for cycles() to see it.
    reg(kSysTickRvr) = 0x00FFFFFFu;
    reg(kSysTickCvr) = 0;
    reg(kSysTickCsr) = kCsrClksource | kCsrTickint | kCsrEnable;
    g_last_cvr = reg(kSysTickCvr);
}

void idle() {
    // Clear what woke us last, then look again before sleeping: a character
    // that arrives after the look pends the interrupt, and WFI returns at
    // once. The cycle count is taken after the clear, so the next SysTick
    // wrap wakes us within 2^24 cycles of it.
    reg(kNvicIcpr1) = kUsart1IrqBit;
    reg(kScbIcsr) = kIcsrPendstclr;
    __asm volatile("dsb" ::: "memory");
    (void)cycles();
    if ((reg(kUsartSr) & kSrRxne) == 0) {
        __asm volatile("wfi" ::: "memory");
    }
}

std::uint64_t cycles() {
    const std::uint32_t now = reg(kSysTickCvr);
    g_cycles += (g_last_cvr - now) & 0x00FFFFFFu;  // SysTick counts down
    g_last_cvr = now;
    return g_cycles;
}

std::uint32_t cpu_hz() { return kCpuHz; }

bool can_open() { return g_open; }

bool can_read(can::Frame& f) {
    while ((reg(kUsartSr) & kSrRxne) != 0) {
        const char c = static_cast<char>(reg(kUsartDr) & 0xFFu);
        if (!g_reader.feed(c)) {
            continue;
        }
        const can::slcan::Line l = g_reader.line();
        switch (l.status) {
            case can::slcan::LineStatus::kFrame:
                if (g_open) {
                    f = l.frame;
                    return true;
                }
                uart_put("\a", 1);  // a frame while closed is refused, as adapters do
                break;
            case can::slcan::LineStatus::kCommand: answer_command(l); break;
            case can::slcan::LineStatus::kEmpty:
            case can::slcan::LineStatus::kRemote: break;
            default: uart_put("\a", 1); break;  // malformed: refused, never half-used
        }
    }
    return false;
}

bool can_write(const can::Frame& f) {
    char line[can::slcan::kMaxLine + 1];
    const std::size_t n = can::slcan::encode(f, line, sizeof line);
    if (n == 0) {
        return false;
    }
    uart_put(line, n);
    return true;
}

const std::uint8_t* params(std::size_t& size) {
    size = reinterpret_cast<std::uintptr_t>(__params_size);
    return __params_start;
}

void diag(const char* s) {
    // ARM semihosting SYS_WRITE0 (0x04): r0 = operation, r1 = string.
    register std::uint32_t r0 __asm("r0") = 0x04u;
    register const char* r1 __asm("r1") = s;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

void halt() {
    for (;;) {
    }
}

}  // namespace hilbench::board
