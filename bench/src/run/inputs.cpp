// The files a run reads besides its scenario, and the controller host it
// asks for.
#include "run/inputs.hpp"

#include <unistd.h>

#include <cmath>

#include "hilbench/config/config_error.hpp"

namespace hilbench::bench {

// The files the scenario names, re-read and cross-checked; "" when usable.
std::string load_inputs(const Scenario& s, Inputs& in) {
    try {
        in.vehicle = plant::load_vehicle(s.vehicle_path);
        in.gains = node::load_gains(s.gains_path);
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    if (s.controller_kind != node::kind_name(in.gains.kind)) {
        return s.path + ": controller kind '" + s.controller_kind + "' does not match the gains file (" +
               node::kind_name(in.gains.kind) + ")";
    }
    if (std::abs(in.gains.common().dt_s - s.dt_s) > 1e-12) return s.path + ": control_period_s differs from the gains file's dt_s";
    if (!s.vehicle_sigma_disturbances.empty() && !(in.vehicle.turbulence_sigma_Nm > 0.0)) {
        return s.path + ": a dryden disturbance has sigma_Nm: vehicle, but " + s.vehicle_path +
               " states no turbulence_sigma_Nm";
    }
    if (!(in.vehicle.esc_delay_s < s.dt_s)) {
        return s.vehicle_path + ": esc_delay_s (" + std::to_string(in.vehicle.esc_delay_s) +
               " s) must be shorter than the scenario's control period (" + std::to_string(s.dt_s) + " s)";
    }
    return "";
}

HostConfig host_config(const Scenario& s, const RunOptions& o, const Inputs& in) {
    HostConfig c;
    c.iface = o.iface;
    c.gains = &in.gains;
    c.inproc_threaded = o.inproc_threaded;
    c.enable_fd = s.protocol == Scenario::Protocol::kFd;
    c.dronecan = s.protocol == Scenario::Protocol::kDroneCan;
    c.dronecan_controller_node = s.dronecan.controller_node;
    c.dronecan_imu_node = s.dronecan.imu_node;
    if (!o.in_process() && o.controller == ControllerProcess::kSpawn) {
        c.spawn_args = {o.node_exe, "--iface", o.node_iface.empty() ? o.iface : o.node_iface, "--gains", s.gains_path,
                        "--mode", "lockstep", "--protocol", to_string(s.protocol), "--exit-with-parent",
                        std::to_string(::getpid())};
        if (c.dronecan) {
            for (const std::string& a : {std::string("--node-id"), std::to_string(s.dronecan.controller_node),
                                         std::string("--imu-node"), std::to_string(s.dronecan.imu_node)}) {
                c.spawn_args.push_back(a);
            }
        }
    }
    if (o.firmware()) {
        c.spawn_args = {o.board_launcher, "--elf", o.firmware_elf, "--gains", s.gains_path, "--iface", o.iface,
                        "--node-exe", o.node_exe, "--icount-shift", std::to_string(o.firmware_icount_shift),
                        "--exit-with-parent", std::to_string(::getpid())};
        c.iface_from_child = true;
        c.iface_timeout_s = o.board_timeout_s;
    }
    return c;
}

}  // namespace hilbench::bench
