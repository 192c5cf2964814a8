#include "link_info.hpp"

#include "hilbench/can_protocol/interface_info.hpp"
#include "hilbench/can_protocol/socketcan.hpp"

namespace hilbench::bench {
namespace {

using nlohmann::json;

template <class T>
void put(json& j, const char* key, const std::optional<T>& v) {
    if (v) j[key] = *v;
}

// The kernel's view now; {"error": ...} when it cannot be read.
json snapshot(const std::string& iface) {
    std::string err;
    const auto info = can::query_interface(iface, err);
    if (!info) return {{"error", err}};
    json j = {{"up", info->up}, {"mtu", info->mtu}, {"tx_queue_len", info->tx_queue_len}};
    put(j, "state", info->state);
    put(j, "bitrate_bps", info->bitrate_bps);
    put(j, "restart_ms", info->restart_ms);
    put(j, "tx_error_counter", info->tx_error_counter);
    put(j, "rx_error_counter", info->rx_error_counter);
    put(j, "bus_errors", info->bus_errors);
    put(j, "error_warning", info->error_warning);
    put(j, "error_passive", info->error_passive);
    put(j, "bus_off", info->bus_off);
    put(j, "arbitration_lost", info->arbitration_lost);
    put(j, "restarts", info->restarts);
    put(j, "tx_packets", info->tx_packets);
    put(j, "rx_packets", info->rx_packets);
    put(j, "tx_errors", info->tx_errors);
    put(j, "rx_errors", info->rx_errors);
    put(j, "tx_dropped", info->tx_dropped);
    put(j, "rx_dropped", info->rx_dropped);
    put(j, "rx_over_errors", info->rx_over_errors);
    return j;
}

}  // namespace

json link_start(ControllerHost& host, const RunOptions& o) {
    if (o.iface == "virtual") {
        return {{"interface", host.bus_name()}, {"kind", "virtual"},
                {"driver", o.inproc_threaded ? "in-process, node thread" : "in-process, inline"}};
    }
    json j = {{"interface", o.iface}};
    std::string err;
    if (const auto info = can::query_interface(o.iface, err)) {
        j["kind"] = info->kind;
        j["arphrd"] = info->arphrd;
        // Without a driver name of its own, ethtool answers with the link kind
        // ("can"); slcan, a tty line discipline, is such a case.
        const bool named = !info->driver.empty() && info->driver != info->kind;
        j["driver"] = named ? info->driver : o.controller == "firmware" ? "slcan" : info->kind;
        if (!info->bus.empty()) j["bus_info"] = info->bus;
    }
    j["start"] = snapshot(o.iface);
    if (o.controller == "firmware") {
        j["emulated_board"] = {{"machine", "QEMU netduinoplus2: STM32F405 (Cortex-M4F), float build"},
                               {"link", "SLCAN over USART1, kernel slcan driver via slcand"},
                               {"icount_shift", o.firmware_icount_shift},
                               {"virtual_ns_per_instruction", emulated_ns_per_instruction(o.firmware_icount_shift)}};
    }
    return j;
}

void link_finish(json& link, ControllerHost& host, const RunOptions& o, const RunRecord& rec) {
    if (o.iface == "virtual") return;
    link["end"] = snapshot(o.iface);
    if (const auto* s = dynamic_cast<const can::SocketCan*>(&host.bus())) {
        const can::TxStats& t = s->tx_stats();
        // Counted from the socket's opening: the readiness probes are included.
        link["bench_tx"] = {{"frames_sent", t.frames_sent}, {"frames_delayed_by_full_queue", t.frames_delayed},
                            {"full_queue_waits", t.full_waits}, {"frames_refused", t.frames_refused},
                            {"max_wait_us", t.max_wait_us}};
    }
    if (o.controller == "firmware" && rec.compute_reports > 0) {
        // STATUS carries whole microseconds of the board's cycle counter; under
        // -icount every instruction is 2^shift ns, so the count follows, to
        // within half a microsecond's worth of instructions.
        const double ns = emulated_ns_per_instruction(o.firmware_icount_shift);
        const double mean_us = rec.compute_us_mean();
        link["emulated_board"]["compute_us_mean"] = mean_us;
        link["emulated_board"]["compute_us_max"] = rec.max_compute_us;
        link["emulated_board"]["instructions_per_update_mean"] = mean_us * 1000.0 / ns;
        link["emulated_board"]["instructions_per_update_max"] = static_cast<double>(rec.max_compute_us) * 1000.0 / ns;
        link["emulated_board"]["instructions_resolution"] = 500.0 / ns;
        link["emulated_board"]["label"] =
            "emulated: QEMU instruction counting, not a real MCU's timing (no caches, flash wait states or pipeline)";
    }
}

}  // namespace hilbench::bench
