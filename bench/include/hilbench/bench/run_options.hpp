#pragma once
// How a run is made (interface, controller process, integrator, realtime
// options), apart from what is run (Scenario): the loop and the link report
// read it without depending on the runner.
#include <string>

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
    // Euler angles' split) or "restart" (CVODE re-initialised every period,
    // kept to compare against), at this relative tolerance (absolute:
    // rtol * 1e-3, rad and rad/s).
    std::string plant_integration = "continuous";
    double plant_rtol = 1e-6;
    std::string plant_vector_ops = "fixed";  // fixed (src/fixed_nvector.hpp) or serial (SUNDIALS' own)
    double ready_timeout_s = 20;       // how long to wait for the controller's first answer
    // firmware: how long the emulated board may take to bring its SLCAN link
    // up (QEMU starting, the image loading, slcand attaching). In the CI VM
    // that is an emulator inside an emulator on a shared machine, where 20 s
    // has not always been enough, so the bound is generous; a board that
    // never comes up still fails, with the launcher's log.
    double board_timeout_s = 180;
    bool progress = true;
    bool plots = true;                 // gnuplot PNGs (when gnuplot is installed)
    // Realtime only; each is reported in summary.json as used or not.
    int rt_priority = 0;               // > 0: SCHED_FIFO at this priority
    bool mlock = false;                // mlockall(MCL_CURRENT | MCL_FUTURE)
    int cpu = -1;                      // >= 0: pin the bench to this CPU
};

}  // namespace hilbench::bench
