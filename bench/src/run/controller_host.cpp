#include "run/controller_host.hpp"

#include <cstdio>
#include <cstring>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/dronecan.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "hilbench/controller_node/inline_node.hpp"

namespace hilbench::bench {

using namespace std::chrono_literals;

namespace {

// The bench's side: the controller's ID group, and with protocol dronecan
// every 29-bit frame from the controller's node id.
std::vector<can::IdFilter> bench_filters(const HostConfig& c) {
    std::vector<can::IdFilter> f = {{can::kControllerIdBase, can::kIdGroupMask}};
    if (c.dronecan) f.push_back({static_cast<std::uint32_t>(c.dronecan_controller_node), 0x7Fu, true});
    return f;
}

binding::DroneCanNodeConfig node_config(const HostConfig& c) {
    binding::DroneCanNodeConfig d;
    d.node_id = static_cast<std::uint8_t>(c.dronecan_controller_node);
    d.imu_node = static_cast<std::uint8_t>(c.dronecan_imu_node);
    return d;
}

}  // namespace

std::unique_ptr<ControllerHost> ControllerHost::open(const HostConfig& c, std::string& error) {
    std::unique_ptr<ControllerHost> h(new ControllerHost());
    h->dronecan_ = c.dronecan;
    h->imu_node_ = c.dronecan_imu_node;
    if (c.iface == kVirtualIface && !c.inproc_threaded) {
        h->bus_name_ = "vbus0";  // the virtual bus, whichever path carries it: bus.log names it so
        auto node = std::make_unique<node::InlineNode>(*c.gains, h->bus_name_);
        if (c.dronecan) node->use_dronecan(node_config(c));
        h->bus_ = std::move(node);
        h->inline_ = true;
        return h;
    }
    if (c.iface == kVirtualIface) {
        h->bus_name_ = "vbus0";
        h->vbus_ = can::VirtualBus::create("vbus0");
        h->bus_ = h->vbus_->attach(bench_filters(c));
        std::vector<can::IdFilter> node_filters = {{can::kBenchIdBase, can::kIdGroupMask}};
        if (c.dronecan) node_filters.push_back({0, 0, true});  // every 29-bit frame: the binding sorts them
        h->node_port_ = h->vbus_->attach(node_filters);
        h->inproc_ = std::make_unique<node::ControllerNode>(*c.gains);
        if (c.dronecan) h->inproc_->use_dronecan(node_config(c));
        ControllerHost* self = h.get();
        h->node_thread_ = std::thread([self] { self->inproc_->run_lockstep(*self->node_port_, self->node_stop_); });
        return h;
    }
    h->bus_name_ = c.iface;
    auto start_child = [&]() {
        if (c.spawn_args.empty()) return true;
        const auto r = process::spawn(c.spawn_args);
        if (r.pid <= 0) {
            error = "cannot start " + c.spawn_args[0] + ": " + std::strerror(r.error);
            return false;
        }
        h->child_ = r.pid;
        return true;
    };
    if (c.iface_from_child) {
        if (!start_child() || !h->await_child_iface(c.iface, c.iface_timeout_s, error)) return nullptr;
    }
    can::SocketCanOptions so;
    so.interface_name = c.iface;
    so.filters = bench_filters(c);  // the controller's frames only; the kernel drops the rest
    so.enable_fd = c.enable_fd;
    can::TransportStatus st{};
    auto sock = can::SocketCan::open(so, st, error);
    if (!sock) return nullptr;
    h->bus_ = std::move(sock);
    if (!c.iface_from_child && !start_child()) return nullptr;
    return h;
}

bool ControllerHost::await_child_iface(const std::string& iface, double timeout_s, std::string& error) {
    const double until = clock::monotonic_s() + timeout_s;
    const std::string flags_path = "/sys/class/net/" + iface + "/flags";
    for (;;) {
        // IFF_UP (bit 0) in the interface's flags: the child has finished.
        if (std::FILE* f = std::fopen(flags_path.c_str(), "r")) {
            unsigned flags = 0;
            const bool read = std::fscanf(f, "%x", &flags) == 1;
            std::fclose(f);
            if (read && (flags & 1u) != 0) return true;
        }
        int st = 0;
        if (process::exited(child_, st)) {
            child_ = -1;
            error = "the emulated board exited before " + iface + " came up (status " + std::to_string(st) + ")";
            return false;
        }
        if (clock::monotonic_s() > until) {
            error = iface + " did not come up within " + std::to_string(timeout_s) + " s of starting the board";
            return false;
        }
        std::this_thread::sleep_for(50ms);
    }
}

ControllerHost::~ControllerHost() { stop(); }

void ControllerHost::stop() {
    node_stop_ = true;
    if (node_thread_.joinable()) node_thread_.join();
    if (child_ > 0) process::stop(child_, 2.0);
    child_ = -1;
}

void ControllerHost::send_probe(std::uint32_t probe) {
    can::Frame f;
    can::encode(can::BenchSync{probe, can::Mode::kIdle, 0.0}, f);
    bus_->send(f);
    if (!dronecan_) return;
    namespace dc = can::dronecan;
    dc::RawImu imu;
    imu.accelerometer_latest_mps2 = {0.0F, 0.0F, -9.80665F};
    can::Frame frames[dc::kMaxFrames];
    std::size_t n = 0;
    const dc::MessageId id{dc::kPriorityRawImu, dc::kRawImu.id, static_cast<std::uint8_t>(imu_node_)};
    if (dc::encode_message(id, dc::kRawImu, static_cast<std::uint8_t>(probe & 0x1FU), imu, frames, dc::kMaxFrames, n) !=
        dc::Status::kOk) {
        return;
    }
    for (std::size_t i = 0; i < n; ++i) bus_->send(frames[i]);
}

std::string ControllerHost::wait_ready(double timeout_s, double drain_s, const std::atomic<bool>& stop_flag) {
    const double until = clock::monotonic_s() + timeout_s;
    bool up = false;
    can::Frame f;
    can::RxMeta m;
    if (inline_) {
        // The inline node answers inside send(): one probe, nothing to wait for.
        send_probe(0);
        while (bus_->receive(f, m, std::chrono::microseconds(0)) == can::TransportStatus::kOk) up = true;
        return up ? "" : "the in-process node did not answer its readiness probe";
    }
    for (std::uint32_t probe = 0; !up && clock::monotonic_s() < until && !stop_flag.load(); ++probe) {
        send_probe(probe);
        const double wait_until = clock::monotonic_s() + 0.1;
        while (clock::monotonic_s() < wait_until) {
            if (bus_->receive(f, m, 20ms) == can::TransportStatus::kOk) up = true;
        }
        int st = 0;
        if (process::exited(child_, st)) {
            child_ = -1;
            return "the controller node exited during start-up (status " + std::to_string(st) + ")";
        }
    }
    if (!up) {
        return stop_flag.load() ? "interrupted before the controller came up"
                                : "the controller did not answer within " + std::to_string(timeout_s) + " s on " + bus_name_;
    }
    // The answers to the last probes arrive before the log opens: a run's
    // bus.log must start at step 0 to be reproducible.
    const auto drain = std::chrono::microseconds(static_cast<long>(drain_s * 1e6));
    while (bus_->receive(f, m, drain) == can::TransportStatus::kOk) {
    }
    return "";
}

}  // namespace hilbench::bench
