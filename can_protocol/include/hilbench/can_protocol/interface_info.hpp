#pragma once
// What a CAN interface is and how its controller is doing, read from the
// kernel: link kind and driver, bit timing, controller state, error
// counters and the device's error statistics. Reported in summary.json at
// the start and at the end of a run, so a run on a real adapter says which
// driver carried it and whether the bus went error-passive or bus-off.
// Linux only (rtnetlink RTM_GETLINK, ethtool ETHTOOL_GDRVINFO).
#include <cstdint>
#include <optional>
#include <string>

namespace hilbench::can {

struct InterfaceInfo {
    std::string name;
    std::string kind;    // rtnetlink link kind: "vcan", "can" (a real CAN controller driver), ...
    std::string driver;  // ethtool driver name ("kvaser_pci", "gs_usb", "vcan"); "" when the kernel gives none
    std::string bus;     // ethtool bus info ("0000:00:04.0"), "" when none
    unsigned arphrd = 0;            // link type: 280 (ARPHRD_CAN) for every CAN netdev
    std::uint32_t mtu = 0;          // 16 classic, 72 CAN FD
    std::uint32_t tx_queue_len = 0;
    bool up = false;
    // Real CAN controllers only (kind "can"):
    std::optional<std::string> state;  // error-active, error-warning, error-passive, bus-off, stopped, sleeping
    std::optional<std::uint32_t> bitrate_bps;
    std::optional<std::uint32_t> restart_ms;
    std::optional<std::uint16_t> tx_error_counter, rx_error_counter;
    // struct can_device_stats, since the interface was created.
    std::optional<std::uint32_t> bus_errors, error_warning, error_passive, bus_off, arbitration_lost, restarts;
    // The netdev's traffic counters (IFLA_STATS64), every interface kind:
    // frames the driver completed and received, and what it lost (an RX
    // overrun of the controller's FIFO is rx_over_errors).
    std::optional<std::uint64_t> tx_packets, rx_packets, tx_errors, rx_errors, tx_dropped, rx_dropped,
        rx_over_errors;
};

// Reads the interface's description. Returns nullopt and sets `error` (the
// failing call) when it cannot.
std::optional<InterfaceInfo> query_interface(const std::string& name, std::string& error);

}  // namespace hilbench::can
