#pragma once
// Child processes: spawn with an argument list (no shell), and stop them.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hilbench::process {

struct SpawnResult {
    pid_t pid = -1;
    int error = 0;  // errno-style code from posix_spawn; 0 on success
};

// Starts args[0] with args (no PATH search, no shell). With stdout_file set,
// the child's stdout and stderr go to that file (created or truncated).
SpawnResult spawn(const std::vector<std::string>& args, const std::string& stdout_file = {});

// A child that talks over two pipes: `to_child` is its stdin, `from_child`
// its stdout (both close-on-exec on this side); its stderr is this
// process's. The sweep's pooled workers (bench/src/sweep.cpp).
struct PipedChild {
    pid_t pid = -1;
    int to_child = -1;
    int from_child = -1;
    int error = 0;  // errno-style; 0 on success
};
PipedChild spawn_piped(const std::vector<std::string>& args);

// Non-blocking: true and the wait status when the child has exited.
bool exited(pid_t pid, int& status);

// Blocks until one of pids (children) has exited or timeout_s has passed;
// does not reap (exited() does). A pidfd per child (Linux 5.3+) wakes it as
// soon as one exits; where pidfds are missing it polls every millisecond.
// Sweeps of runs lasting tens of milliseconds lost a fifth of their time to
// a 20 ms polling sleep (docs/performance.md).
void wait_any_exit(const std::vector<pid_t>& pids, double timeout_s);

// Waits for the child and returns its wait status.
int wait_for(pid_t pid);

// CPUs this process may run on: its affinity mask, or
// hardware_concurrency when that cannot be read; at least 1.
int usable_cpus();

// SIGTERM, up to grace_s for the child to exit, then SIGKILL; always reaps.
void stop(pid_t pid, double grace_s = 2.0);

}  // namespace hilbench::process
