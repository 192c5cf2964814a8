#pragma once
// The two clocks the bench, the node and the transports read, in one place.
//
// CLOCK_MONOTONIC measures intervals: periods, timeouts, wall time of a run.
// CLOCK_REALTIME is needed only where a time is compared with a kernel
// receive timestamp: SocketCAN stamps frames (SO_TIMESTAMPNS) on
// CLOCK_REALTIME, and candump -L logs use it too, so latency and bus.log
// stamps must come from the same clock. Lockstep results never depend on
// either: time only decides when to give up waiting.
// A campaign's attempt records (when a chunk ran, on which node) use
// CLOCK_REALTIME too: they are compared between machines.
#include <time.h>

#include <cstdint>

namespace hilbench::clock {

inline std::int64_t monotonic_ns() noexcept {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec;
}

inline double monotonic_s() noexcept { return static_cast<double>(monotonic_ns()) * 1e-9; }

// Kernel receive-timestamp clock (see above).
inline std::int64_t realtime_ns() noexcept {
    timespec t{};
    clock_gettime(CLOCK_REALTIME, &t);
    return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec;
}

// Seconds since the epoch: when a campaign's chunk started and ended on a
// node, comparable between the nodes of a cluster.
inline double realtime_s() noexcept { return static_cast<double>(realtime_ns()) * 1e-9; }

}  // namespace hilbench::clock
