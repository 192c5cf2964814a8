#include "run/link_info.hpp"

#include "hilbench/can_protocol/interface_info.hpp"
#include "hilbench/can_protocol/socketcan.hpp"

namespace hilbench::bench {
namespace {

// The kernel's view now; only `error` when it cannot be read.
LinkSnapshot snapshot(const std::string& iface) {
    std::string err;
    const auto info = can::query_interface(iface, err);
    LinkSnapshot j;
    if (!info) {
        j.error = err;
        return j;
    }
    j.up = info->up;
    j.mtu = info->mtu;
    j.tx_queue_len = info->tx_queue_len;
    j.state = info->state;
    j.bitrate_bps = info->bitrate_bps;
    j.restart_ms = info->restart_ms;
    j.tx_error_counter = info->tx_error_counter;
    j.rx_error_counter = info->rx_error_counter;
    j.bus_errors = info->bus_errors;
    j.error_warning = info->error_warning;
    j.error_passive = info->error_passive;
    j.bus_off = info->bus_off;
    j.arbitration_lost = info->arbitration_lost;
    j.restarts = info->restarts;
    j.tx_packets = info->tx_packets;
    j.rx_packets = info->rx_packets;
    j.tx_errors = info->tx_errors;
    j.rx_errors = info->rx_errors;
    j.tx_dropped = info->tx_dropped;
    j.rx_dropped = info->rx_dropped;
    j.rx_over_errors = info->rx_over_errors;
    return j;
}

}  // namespace

LinkSummary link_start(ControllerHost& host, const RunOptions& o) {
    LinkSummary j;
    if (o.in_process()) {
        j.interface = host.bus_name();
        j.kind = "virtual";
        j.driver = o.inproc_threaded ? "in-process, node thread" : "in-process, inline";
        return j;
    }
    j.interface = o.iface;
    std::string err;
    if (const auto info = can::query_interface(o.iface, err)) {
        j.kind = info->kind;
        j.arphrd = info->arphrd;
        // Without a driver name of its own, ethtool answers with the link kind
        // ("can"); slcan, a tty line discipline, is such a case.
        const bool named = !info->driver.empty() && info->driver != info->kind;
        j.driver = named ? info->driver : o.firmware() ? "slcan" : info->kind;
        if (!info->bus.empty()) j.bus_info = info->bus;
    }
    j.start = snapshot(o.iface);
    if (o.firmware()) {
        EmulatedBoardSummary b;
        b.machine = "QEMU netduinoplus2: STM32F405 (Cortex-M4F), float build";
        b.link = "SLCAN over USART1, kernel slcan driver via slcand";
        b.icount_shift = o.firmware_icount_shift;
        b.virtual_ns_per_instruction = emulated_ns_per_instruction(o.firmware_icount_shift);
        j.emulated_board = b;
    }
    return j;
}

void link_finish(ControllerHost& host, const RunOptions& o, RunRecord& rec) {
    if (o.in_process() || !rec.link) return;
    LinkSummary& link = *rec.link;
    link.end = snapshot(o.iface);
    if (const auto* s = dynamic_cast<const can::SocketCan*>(&host.bus())) {
        const can::TxStats& t = s->tx_stats();
        // Counted from the socket's opening: the readiness probes are included.
        link.bench_tx = BenchTxSummary{t.frames_sent, t.frames_delayed, t.full_waits, t.frames_refused, t.max_wait_us};
    }
    if (o.firmware() && rec.compute_reports > 0 && link.emulated_board) {
        // STATUS carries whole microseconds of the board's cycle counter; under
        // -icount every instruction is 2^shift ns, so the count follows, to
        // within half a microsecond's worth of instructions.
        const double ns = emulated_ns_per_instruction(o.firmware_icount_shift);
        const double mean_us = rec.compute_us_mean();
        EmulatedBoardSummary& b = *link.emulated_board;
        b.compute_us_mean = mean_us;
        b.compute_us_max = rec.max_compute_us;
        b.instructions_per_update_mean = mean_us * 1000.0 / ns;
        b.instructions_per_update_max = static_cast<double>(rec.max_compute_us) * 1000.0 / ns;
        b.instructions_resolution = 500.0 / ns;
        b.label = "emulated: QEMU instruction counting, not a real MCU's timing (no caches, flash wait states or pipeline)";
    }
}

}  // namespace hilbench::bench
