// The controller firmware: the portable protocol binding (controller_binding)
// on a board-support layer (board/board.hpp). Float build, no heap,
// exceptions or RTTI. The same binding runs in the Linux node; only the
// transport, the clock and the start-up differ.
//
// Boot: read the parameter image from flash (a bad image stops here with a
// diagnostic: the board never flies on defaults), wait for the host to open
// the CAN link, announce the boot, then answer every SYNC in lockstep.
// STATUS carries each update's compute time, measured with the core's cycle
// counter; on the emulated board under QEMU's -icount that count is
// deterministic, so lockstep runs stay reproducible with it.
#include "hilbench/can_protocol/container.hpp"
#include "board/board.hpp"
#include "hilbench/controller_binding/binding.hpp"
#include "hilbench/controller_binding/params.hpp"

namespace {

hilbench::binding::Binding g_binding;
bool g_fd = false;  // a CAN FD container has arrived: answer in containers

void send(const hilbench::can::Frame* f, int n) {
    for (int i = 0; i < n; ++i) {
        hilbench::board::can_write(f[i]);
    }
}

// Decimal digits of v into buf (no printf on the board).
const char* to_decimal(std::uint64_t v, char (&buf)[21]) {
    char* p = buf + sizeof buf - 1;
    *p = 0;
    do {
        *--p = static_cast<char>('0' + v % 10u);
        v /= 10u;
    } while (v != 0);
    return p;
}

// The cycle counter against a loop of known length: 10000 iterations of
// two instructions (subs, bne). On the emulated board under -icount shift=s
// each instruction is 2^s ns of virtual time, so this prints
// 20000 * 2^s * 168e-3 cycles (26880 at s = 3): the check that STATUS's
// compute time converts to instructions as docs/controller.md says.
void report_cycle_counter() {
    namespace board = hilbench::board;
    std::uint32_t n = 10000;
    const std::uint64_t t0 = board::cycles();
    __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
    const std::uint64_t t1 = board::cycles();
    char buf[21];
    board::diag("hilbench firmware: cycle counter self-check: ");
    board::diag(to_decimal(t1 - t0, buf));
    board::diag(" cycles for 20000 loop instructions\n");
}

std::uint16_t to_us(std::uint64_t cycles) {
    const std::uint64_t us = (cycles * 1000000u + hilbench::board::cpu_hz() / 2u) / hilbench::board::cpu_hz();
    return static_cast<std::uint16_t>(us > 65535u ? 65535u : us);
}

}  // namespace

int main() {
    namespace board = hilbench::board;
    namespace binding = hilbench::binding;
    board::init();
    std::size_t size = 0;
    const std::uint8_t* image = board::params(size);
    binding::BindingConfig cfg;
    const binding::ParamsStatus ps = binding::read_params(image, size, cfg);
    if (ps != binding::ParamsStatus::kOk) {
        board::diag("hilbench firmware: not flying: ");
        board::diag(binding::params_status_name(ps));
        board::diag("\n");
        board::halt();
    }
    g_binding.configure(cfg);
    report_cycle_counter();
    board::diag("hilbench firmware: ");
    board::diag(binding::kind_name(cfg.kind));
    board::diag(" configured; waiting for the CAN link to open\n");

    bool announced = false;
    hilbench::can::Frame f;
    for (;;) {
        const std::uint64_t now = board::cycles();
        if (!board::can_read(f)) {
            if (board::can_open() && !announced) {
                hilbench::can::Frame boot;
                if (binding::Binding::encode_boot(boot)) {
                    send(&boot, 1);
                }
                announced = true;
            }
            board::idle();
            continue;
        }
        const auto now_ns = static_cast<std::int64_t>(now * 1000000000ull / board::cpu_hz());
        // protocol: fd: a CAN FD container is unpacked into its PDUs (SYNC
        // last) and the answer goes back as one container. The netduinoplus2
        // board's SLCAN link carries classic frames only, so there this path
        // waits for a board with an FDCAN peripheral; the code is the same.
        bool sync = false;
        const auto st = hilbench::can::for_each_pdu(
            f, [&](const hilbench::can::Frame& pdu) { sync = g_binding.on_frame(pdu, now_ns) || sync; });
        g_fd = g_fd || (st == hilbench::can::CodecStatus::kOk && hilbench::can::is_container(f));
        if (!sync) {
            continue;
        }
        const bool fresh = g_binding.set_complete();
        const std::uint64_t t0 = board::cycles();
        g_binding.step(fresh);
        const std::uint64_t t1 = board::cycles();
        binding::Reply r;
        if (g_binding.encode_reply(to_us(t1 - t0), r)) {
            hilbench::can::Frame c[hilbench::can::kMaxContainerPages];
            std::size_t pages = 0;
            if (g_fd && hilbench::can::pack_containers(hilbench::can::kControllerContainerId, r.frames,
                                                        static_cast<std::size_t>(r.count), c,
                                                        hilbench::can::kMaxContainerPages,
                                                        pages) == hilbench::can::CodecStatus::kOk) {
                send(c, static_cast<int>(pages));
            } else {
                send(r.frames, r.count);
            }
        }
    }
}
