#pragma once
// The far side of the bus, started, probed and stopped in one place: the
// in-process node on a virtual bus (its own thread), a spawned node or peer
// process on a CAN interface, or an external board already on the bus.
// Used by the scenario runner and by perf's floor measurement.
#include <sys/types.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/can_protocol/virtual_bus.hpp"
#include "hilbench/bench/run_options.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/controller_node/node.hpp"

namespace hilbench::bench {

struct HostConfig {
    std::string iface;                    // kVirtualIface, or a CAN interface
    const node::GainsFile* gains = nullptr;  // virtual: the in-process node's gains
    // virtual: the node on its own thread behind the virtual bus (the path
    // before the inline one, kept for comparison: --inproc threaded), or
    // called in the bench's thread (node::InlineNode, the default).
    bool inproc_threaded = false;
    bool enable_fd = false;  // CAN: CAN FD frames on the bench's socket (protocol: fd; the interface needs MTU 72)
    // protocol: dronecan: the controller's and the IMU's node ids. The
    // bench's filter passes the controller's 29-bit frames, and the
    // readiness probe is a RawIMU.
    bool dronecan = false;
    int dronecan_controller_node = 10, dronecan_imu_node = 46;
    std::vector<std::string> spawn_args;  // CAN: the program to start; empty = external (nothing started)
    // The started program creates `iface` (the emulated board's SLCAN link):
    // it is started first, and the interface is opened once it is up.
    bool iface_from_child = false;
    double iface_timeout_s = 30;
};

class ControllerHost {
public:
    // The bench's side of the bus: only the controller's ID group passes its
    // filter. nullptr with a message when the interface cannot be opened or
    // the program cannot be started.
    static std::unique_ptr<ControllerHost> open(const HostConfig& c, std::string& error);
    ~ControllerHost();  // stops the node thread or the child process
    ControllerHost(const ControllerHost&) = delete;
    ControllerHost& operator=(const ControllerHost&) = delete;

    [[nodiscard]] can::Transport& bus() { return *bus_; }
    [[nodiscard]] const std::string& bus_name() const { return bus_name_; }

    // Idle SYNCs (steps 0, 1, ...) until the far side answers, then the
    // answers to the last probes are drained for drain_s so that the run
    // proper starts on a quiet bus. "" when it is up, else why not.
    std::string wait_ready(double timeout_s, double drain_s, const std::atomic<bool>& stop);
    // Stops whatever was started (idempotent).
    void stop();

private:
    ControllerHost() = default;
    bool await_child_iface(const std::string& iface, double timeout_s, std::string& error);
    std::unique_ptr<can::Transport> bus_;
    std::string bus_name_;
    std::shared_ptr<can::VirtualBus> vbus_;
    std::unique_ptr<can::VirtualPort> node_port_;
    std::unique_ptr<node::ControllerNode> inproc_;
    std::thread node_thread_;
    std::atomic<bool> node_stop_{false};
    pid_t child_ = -1;
    bool inline_ = false;  // bus_ is a node::InlineNode
    bool dronecan_ = false;
    int imu_node_ = 46;
    // The readiness probe: an idle BENCH_SYNC, and with protocol dronecan a
    // level, still RawIMU (which a DroneCAN node answers).
    void send_probe(std::uint32_t probe);
};

}  // namespace hilbench::bench
