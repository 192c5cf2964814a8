// hilbench_controller_node: the controller under test as a Linux process on a
// CAN interface. Exit codes: 0 clean stop (SIGINT/SIGTERM or --max-steps),
// 2 bad arguments or gains file, 3 interface or transport failure.
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/controller_binding/params.hpp"
#include "hilbench/controller_node/node.hpp"
#include "hilbench/config/config_error.hpp"

namespace {
namespace can = hilbench::can;
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Args {
    std::string iface = "vcan0";
    std::string gains_path;
    std::string mode = "lockstep";
    long max_steps = -1;
    std::string protocol = "classic";
    std::string params_out;
    long raise_after = 0;
    std::string raise_signal = "STOP";
    pid_t parent = 0;
    int node_id = hilbench::can::dronecan::kDefaultControllerNode;
    int imu_node = hilbench::can::dronecan::kDefaultImuNode;
};

void add_options(CLI::App& app, Args& a) {
    app.add_option("--iface", a.iface, "CAN interface")->capture_default_str();
    app.add_option("--gains", a.gains_path, "gains file (controller_under_test/gains/*.yaml)")->required();
    app.add_option("--mode", a.mode, "lockstep: answer each sensor set; free: own timer at dt_s")
        ->check(CLI::IsMember({"lockstep", "free"}))
        ->capture_default_str();
    app.add_option("--max-steps", a.max_steps, "stop after this many replies (default: run until signalled)");
    app.add_option("--protocol", a.protocol,
                   "classic, or fd: CAN FD frames enabled on the socket (the interface needs MTU 72); the node then "
                   "answers CAN FD containers with containers; or dronecan: the node is a DroneCAN flight controller "
                   "that answers each ahrs.RawIMU with esc.RawCommand (docs/dronecan.md), whatever --mode says")
        ->check(CLI::IsMember({"classic", "fd", "dronecan"}))
        ->capture_default_str();
    app.add_option("--node-id", a.node_id, "protocol dronecan: this node's id")->check(CLI::Range(1, 127))->capture_default_str();
    app.add_option("--imu-node", a.imu_node, "protocol dronecan: the node whose ahrs.RawIMU is read")
        ->check(CLI::Range(1, 127))
        ->capture_default_str();
    app.add_option("--write-params", a.params_out,
                   "write the gains as a firmware parameter image (controller_binding/params.hpp) to FILE and exit");
    app.add_option("--raise-after", a.raise_after,
                   "fault injection: right after this many replies, raise --raise-signal on this process (0: never)")
        ->check(CLI::Range(0L, 1L << 40));
    app.add_option("--raise-signal", a.raise_signal, "STOP (stopped until SIGCONT) or KILL")
        ->check(CLI::IsMember({"STOP", "KILL"}))
        ->capture_default_str();
    app.add_option("--exit-with-parent", a.parent,
                   "stop when process PID (the bench that spawned this node) dies, even by SIGKILL");
}

// --write-params: the gains as a firmware parameter image. Exit code.
int write_params_image(const hilbench::node::GainsFile& gains, const std::string& path) {
    std::uint8_t image[hilbench::binding::kParamsMaxBytes];
    const std::size_t n = hilbench::binding::write_params(gains, image, sizeof image);
    std::FILE* f = n > 0 ? std::fopen(path.c_str(), "wb") : nullptr;
    const bool ok = f != nullptr && std::fwrite(image, 1, n, f) == n;
    if (f == nullptr || std::fclose(f) != 0 || !ok) {
        std::fprintf(stderr, "hilbench_controller_node: cannot write %s: %s\n", path.c_str(),
                     n == 0 ? "image too large" : std::strerror(errno));
        return 3;
    }
    return 0;
}

// SIGINT and SIGTERM stop the loop; with a parent, its death sends SIGTERM.
// False when the parent is already gone or the kernel refused.
bool install_signals(pid_t parent) {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    if (parent > 0) {
        // A bench killed with SIGKILL cannot stop its node; an orphaned node
        // would keep answering on the bus and corrupt the next run there.
        // The kernel sends us SIGTERM when the parent dies; the getppid()
        // check closes the race where it died before the prctl.
        if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) {
            std::perror("hilbench_controller_node: prctl(PR_SET_PDEATHSIG)");
            return false;
        }
        if (getppid() != parent) {
            std::fprintf(stderr, "hilbench_controller_node: parent %d is gone; not starting\n", static_cast<int>(parent));
            return false;
        }
    }
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and the loop sees the flag
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
}

// The closing line: steps, frames, every codec error by name, the TX queue.
void print_stats(const hilbench::node::ControllerNode& node, const can::SocketCan& sock, int rc) {
    const auto s = node.stats();
    const auto n = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    std::fprintf(stderr, "hilbench_controller_node: stopped after %llu steps (%llu stale), rx %llu, tx %llu, foreign %llu",
                 n(s.steps), n(s.stale_steps), n(s.frames_rx), n(s.frames_tx), n(s.foreign));
    // Every codec error seen, by its name (CodecStatus codes 2 and up).
    for (int code = 2; code < hilbench::binding::kCodecStatusCount; ++code) {
        if (s.errors[code] > 0) {
            std::fprintf(stderr, ", %s %llu", can::to_string(static_cast<can::CodecStatus>(code)), n(s.errors[code]));
        }
    }
    if (s.imu_transfers > 0 || s.imu_refused > 0) {
        std::fprintf(stderr, ", RawIMU transfers %llu (refused %llu), GetNodeInfo answered %llu of %llu", n(s.imu_transfers),
                     n(s.imu_refused), n(s.node_info_responses), n(s.node_info_requests));
    }
    if (s.fd_containers_rx > 0) std::fprintf(stderr, ", CAN FD containers %llu", n(s.fd_containers_rx));
    for (int code = 2; code < hilbench::binding::kCodecStatusCount; ++code) {
        if (s.container_errors[code] > 0) {
            std::fprintf(stderr, ", containers refused (%s) %llu", can::to_string(static_cast<can::CodecStatus>(code)),
                         n(s.container_errors[code]));
        }
    }
    const auto& t = sock.tx_stats();
    std::fprintf(stderr, "; TX queue full %llu times (%llu frames delayed, longest %lld us)%s%s\n", n(t.full_waits),
                 n(t.frames_delayed), static_cast<long long>(t.max_wait_us), rc != 0 ? ": " : "",
                 rc != 0 ? node.last_error() : "");
    if (rc != 0) {
        std::fprintf(stderr, "hilbench_controller_node: transport error: %s\n", sock.last_error().c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"hilbench controller node: runs the controller under test on a CAN interface"};
    Args a;
    add_options(app, a);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    hilbench::node::GainsFile gains;
    try {
        gains = hilbench::node::load_gains(a.gains_path);
    } catch (const hilbench::config::ConfigError& e) {
        std::fprintf(stderr, "hilbench_controller_node: bad gains file: %s\n", e.what());
        return 2;
    }
    if (!a.params_out.empty()) return write_params_image(gains, a.params_out);

    hilbench::can::SocketCanOptions o;
    o.interface_name = a.iface;
    o.filters = {{can::kBenchIdBase, can::kIdGroupMask}};  // 0x100-0x107: the bench's frames only
    if (a.protocol == "dronecan") {
        namespace dc = can::dronecan;
        // The IMU node's RawIMU (message frames, service bit 0, of type 1003
        // from --imu-node), every node's NodeStatus, and service frames to
        // this node (GetNodeInfo's responses).
        o.filters.push_back({(std::uint32_t{dc::kRawImu.id} << 8) | static_cast<std::uint32_t>(a.imu_node), 0x00FFFFFFu, true});
        o.filters.push_back({std::uint32_t{dc::kNodeStatus.id} << 8, 0x00FFFF80u, true});
        o.filters.push_back({(static_cast<std::uint32_t>(a.node_id) << 8) | 0x80u, 0x00007F80u, true});
    }
    o.enable_fd = a.protocol == "fd";
    hilbench::can::TransportStatus st{};
    std::string err;
    auto sock = hilbench::can::SocketCan::open(o, st, err);
    if (!sock) {
        std::fprintf(stderr, "hilbench_controller_node: %s\n", err.c_str());
        return 3;
    }
    if (!install_signals(a.parent)) return 3;

    std::fprintf(stderr, "hilbench_controller_node: %s on %s, %s mode, dt %.4f s\n",
                 hilbench::node::kind_name(gains.kind), a.iface.c_str(), a.mode.c_str(), gains.common().dt_s);
    hilbench::node::ControllerNode node(gains);
    if (a.protocol == "dronecan") {
        hilbench::binding::DroneCanNodeConfig d;
        d.node_id = static_cast<std::uint8_t>(a.node_id);
        d.imu_node = static_cast<std::uint8_t>(a.imu_node);
        node.use_dronecan(d);
    }
    if (a.raise_after > 0) {
        node.raise_after(static_cast<std::uint64_t>(a.raise_after), a.raise_signal == "KILL" ? SIGKILL : SIGSTOP);
    }
    const int rc = a.mode == "lockstep" ? node.run_lockstep(*sock, g_stop, a.max_steps)
                                        : node.run_free(*sock, g_stop, a.max_steps);
    print_stats(node, *sock, rc);
    return rc;
}
