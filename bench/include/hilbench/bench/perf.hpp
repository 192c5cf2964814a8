#pragma once
// hilbench perf: the measured limits of the loop (issue: performance).
//  - the transport floor: a ping-pong of exactly the protocol's frame pattern
//    per period (4 bench frames, 4 controller frames) between this process
//    and a peer process, with no plant and no controller;
//  - the full lockstep loop over the same interface, in the same run, and
//    the ratio of its period cost to the floor, at 125 Hz and 1 kHz;
//  - lockstep throughput (realtime factor) over the interface and in process;
//  - realtime runs: latency histogram, deadline misses, period jitter;
//  - the protocol's bus load; sweep scaling with 1 and 2 workers.
// Writes perf.json and perf.md into the output directory.
#include <atomic>
#include <string>

namespace hilbench::bench {

struct PerfOptions {
    std::string iface = "vcan0";
    std::string out_dir;
    std::string self_exe;    // this program (for the peer and the sweeps)
    std::string node_exe;    // the controller node the lockstep and realtime runs spawn
    std::string source_dir;  // the checkout (scenarios/perf, scenarios/sweeps)
    double realtime_s = 60;  // length of each realtime run
    int floor_periods = 2000;
    // Periods of each lockstep run (its duration becomes periods x dt);
    // 0 keeps the scenario's own length (2000 periods at either rate).
    int lockstep_periods = 0;
    bool sweeps = true;
    // Interleaved rounds of the sweep measurement (each: pooled and a
    // process per run, 1 and 2 workers); the figures are their medians.
    int sweep_rounds = 3;
    // In process: pairs of the paper's Table 1 run with signals.csv only and
    // with signals.csv and signals.mcap, interleaved; the figures are the
    // medians (0: the section is left out).
    int telemetry_runs = 10;
    int rt_priority = 0;
    bool mlock = false;
    int cpu = -1;
};

int run_perf(const PerfOptions& o, const std::atomic<bool>& stop);

// The peer side of the floor measurement: answers every BENCH_SYNC on
// `iface` with the four controller frames of that step. Exits after
// idle_ms without a SYNC, or when its parent (pid) dies.
int perf_peer(const std::string& iface, int idle_ms, int parent_pid);

}  // namespace hilbench::bench
