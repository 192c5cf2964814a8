#pragma once
// How a run is made (interface, controller process, integrator, realtime
// options), apart from what is run (Scenario): the loop and the link report
// read it without depending on the runner.
#include <string>

#include "hilbench/common/enum_table.hpp"

namespace hilbench::bench {

// spawn: start hilbench_controller_node; firmware: start the firmware on the
// emulated board (controller_under_test/firmware/emulated-board), whose SLCAN
// link becomes the interface; external: a board already on the bus.
enum class ControllerProcess { kSpawn, kFirmware, kExternal };
inline constexpr EnumName<ControllerProcess> kControllerProcessNames[] = {{ControllerProcess::kSpawn, "spawn"},
                                                                          {ControllerProcess::kFirmware, "firmware"},
                                                                          {ControllerProcess::kExternal, "external"}};

// The plant's integrator (plant.hpp): continuous (closed-form held inputs,
// CVODE across periods), continuous-rate (the same without the Euler angles'
// split) or restart (CVODE re-initialised every period, kept to compare
// against).
enum class PlantIntegration { kContinuous, kContinuousRate, kRestart };
inline constexpr EnumName<PlantIntegration> kPlantIntegrationNames[] = {
    {PlantIntegration::kContinuous, "continuous"},
    {PlantIntegration::kContinuousRate, "continuous-rate"},
    {PlantIntegration::kRestart, "restart"}};

// CVODE's vector operations: at the state's fixed length
// (plant_model/src/fixed_nvector.hpp) or SUNDIALS' serial ones.
enum class VectorOps { kFixed, kSerial };
inline constexpr EnumName<VectorOps> kVectorOpsNames[] = {{VectorOps::kFixed, "fixed"}, {VectorOps::kSerial, "serial"}};

// The per-period signals: signals.csv, signals.mcap (report/telemetry.hpp:
// the same values as JSON messages on the live stream's channels) or both.
enum class LogFormat { kBoth, kCsv, kMcap };
inline constexpr EnumName<LogFormat> kLogFormatNames[] = {
    {LogFormat::kBoth, "both"}, {LogFormat::kCsv, "csv"}, {LogFormat::kMcap, "mcap"}};

// hilbench run --live without an address: loopback only (docs/live.md).
inline constexpr const char* kDefaultLiveAddress = "127.0.0.1:8765";

// The interface name of the in-process bus.
inline constexpr const char* kVirtualIface = "virtual";

struct RunOptions {
    std::string out_dir;               // must not exist, or be empty
    std::string iface = "vcan0";       // a CAN interface, or kVirtualIface (in-process bus)
    ControllerProcess controller = ControllerProcess::kSpawn;
    std::string node_exe;              // the node executable (spawn; firmware: writes the parameter image)
    std::string firmware_elf;          // firmware: the image to run
    std::string board_launcher;        // firmware: the emulated-board script
    int firmware_icount_shift = 3;     // firmware: QEMU -icount shift (2^shift ns of virtual time per instruction)
    std::string node_iface;            // spawn: the node's interface when not iface (two adapters on one bus)
    bool inproc_threaded = false;      // virtual: the node on its own thread (the older path), not inline
    // The plant's integrator, at this relative tolerance (absolute:
    // rtol * 1e-3, rad and rad/s).
    PlantIntegration plant_integration = PlantIntegration::kContinuous;
    double plant_rtol = 1e-6;
    VectorOps plant_vector_ops = VectorOps::kFixed;
    double ready_timeout_s = 20;       // how long to wait for the controller's first answer
    // firmware: how long the emulated board may take to bring its SLCAN link
    // up (QEMU starting, the image loading, slcand attaching). In the CI VM
    // that is an emulator inside an emulator on a shared machine, where 20 s
    // has not always been enough, so the bound is generous; a board that
    // never comes up still fails, with the launcher's log.
    double board_timeout_s = 180;
    bool progress = true;
    int jobs = 0;                      // statistical runs on the virtual bus: threads (0: every usable CPU)
    bool plots = true;                 // gnuplot PNGs (when gnuplot is installed)
    LogFormat log_format = LogFormat::kBoth;
    std::string live;                  // --live ADDR:PORT (report/live.hpp), "" = none
    double pace = 0;                   // lockstep: fly at this many times real time (0 = as fast as it goes)
    double live_wait_s = 0;            // --live: wait up to this long for a subscribed client before flying
    // Realtime only; each is reported in summary.json as used or not.
    int rt_priority = 0;               // > 0: SCHED_FIFO at this priority
    bool mlock = false;                // mlockall(MCL_CURRENT | MCL_FUTURE)
    int cpu = -1;                      // >= 0: pin the bench to this CPU

    [[nodiscard]] bool in_process() const { return iface == kVirtualIface; }
    [[nodiscard]] bool firmware() const { return controller == ControllerProcess::kFirmware; }
};

}  // namespace hilbench::bench
