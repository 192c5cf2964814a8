#pragma once
// The closed-loop HIL runner: plant_model on this side, the controller on
// the other side of a CAN transport, in lockstep.
#include <atomic>
#include <string>

#include "hilbench/bench/scenario.hpp"

namespace hilbench::bench {

struct RunOptions {
    std::string out_dir;               // must not exist, or be empty
    std::string iface = "vcan0";       // a CAN interface, or "virtual" (in-process bus, controller in a thread)
    // spawn: start hilbench_controller_node; firmware: start the firmware on
    // the emulated board (controller_under_test/firmware/emulated-board),
    // whose SLCAN link becomes the interface `iface`; external: a board
    // already on the bus.
    std::string controller = "spawn";
    std::string node_exe;              // the node executable (spawn; firmware: writes the parameter image)
    std::string firmware_elf;          // firmware: the image to run
    std::string board_launcher;        // firmware: the emulated-board script
    int firmware_icount_shift = 3;     // firmware: QEMU -icount shift (2^shift ns of virtual time per instruction)
    std::string node_iface;            // spawn: the node's interface when not iface (two adapters on one bus)
    bool inproc_threaded = false;      // virtual: the node on its own thread (the older path), not inline
    // The plant's integrator (plant.hpp): "continuous" (closed-form held
    // inputs, CVODE across periods), "continuous-rate" (the same without the
    // Euler angles' split) or "restart" (the path before issue #16,
    // CVODE re-initialised every period), at this relative tolerance
    // (absolute: rtol * 1e-3, rad and rad/s).
    std::string plant_integration = "continuous";
    double plant_rtol = 1e-6;
    std::string plant_vector_ops = "fixed";  // fixed (src/fixed_nvector.hpp) or serial (SUNDIALS' own)
    double ready_timeout_s = 20;       // how long to wait for the controller's first answer
    // firmware: how long the emulated board may take to bring its SLCAN link
    // up (QEMU starting, the image loading, slcand attaching). In the CI VM
    // that is an emulator inside an emulator on a shared machine: 20 s was
    // once not enough (ci16), so the bound is generous; a board that never
    // comes up still fails, with the launcher's log.
    double board_timeout_s = 180;
    bool progress = true;
    bool plots = true;                 // gnuplot PNGs (when gnuplot is installed)
    // Realtime only; each is reported in summary.json as used or not.
    int rt_priority = 0;               // > 0: SCHED_FIFO at this priority
    bool mlock = false;                // mlockall(MCL_CURRENT | MCL_FUTURE)
    int cpu = -1;                      // >= 0: pin the bench to this CPU
};

// Exit codes: 0 all checks as expected, 1 a check failed (or the run ended
// early: controller silent, interrupted), 2 bad input, 3 infrastructure.
struct RunResult {
    int exit_code = 3;
    std::string verdict = "incomplete";  // pass | fail | incomplete
    std::string cause;                   // why it failed or stopped, with the time
    bool wrote_outputs = false;          // false: refused before anything was written
};

RunResult run_scenario(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop);

// Prints the verdict table (from the run's summary.json) and where the outputs are.
void print_verdict(const Scenario& s, const RunOptions& o, const RunResult& r);

}  // namespace hilbench::bench
