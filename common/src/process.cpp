#include "hilbench/common/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/syscall.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <thread>

extern char** environ;

namespace hilbench::process {
namespace {

// posix_spawn wants char*, not const char*: a copy of the arguments and the
// null-terminated array that points into it (not copyable: the pointers
// are into this object's strings).
struct Argv {
    explicit Argv(const std::vector<std::string>& args) : copy(args) {
        ptrs.reserve(copy.size() + 1);
        for (auto& a : copy) ptrs.push_back(a.data());
        ptrs.push_back(nullptr);
    }
    Argv(const Argv&) = delete;
    Argv& operator=(const Argv&) = delete;
    std::vector<std::string> copy;
    std::vector<char*> ptrs;
};

}  // namespace

SpawnResult spawn(const std::vector<std::string>& args, const std::string& stdout_file) {
    SpawnResult r;
    if (args.empty()) {
        r.error = EINVAL;
        return r;
    }
    Argv argv(args);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_t* fap = nullptr;
    if (!stdout_file.empty()) {
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        fap = &fa;
    }
    const int rc = posix_spawn(&r.pid, argv.ptrs[0], fap, nullptr, argv.ptrs.data(), environ);
    if (fap != nullptr) posix_spawn_file_actions_destroy(fap);
    if (rc != 0) {
        r.pid = -1;
        r.error = rc;
    }
    return r;
}

PipedChild spawn_piped(const std::vector<std::string>& args) {
    PipedChild c;
    if (args.empty()) {
        c.error = EINVAL;
        return c;
    }
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0) {
        c.error = errno;
        return c;
    }
    if (::pipe2(out, O_CLOEXEC) != 0) {
        c.error = errno;
        ::close(in[0]);
        ::close(in[1]);
        return c;
    }
    Argv argv(args);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    // dup2 clears close-on-exec on the copy; the originals close at exec.
    posix_spawn_file_actions_adddup2(&fa, in[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    // The parent ignores SIGPIPE while it writes to workers that may have
    // died; the child starts with the default, as any `hilbench run` does.
    posix_spawnattr_t at;
    posix_spawnattr_init(&at);
    sigset_t def;
    sigemptyset(&def);
    sigaddset(&def, SIGPIPE);
    posix_spawnattr_setsigdefault(&at, &def);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGDEF);
    const int rc = posix_spawn(&c.pid, argv.ptrs[0], &fa, &at, argv.ptrs.data(), environ);
    posix_spawnattr_destroy(&at);
    posix_spawn_file_actions_destroy(&fa);
    ::close(in[0]);
    ::close(out[1]);
    if (rc != 0) {
        ::close(in[1]);
        ::close(out[0]);
        c.pid = -1;
        c.error = rc;
        return c;
    }
    c.to_child = in[1];
    c.from_child = out[0];
    return c;
}

bool exited(pid_t pid, int& status) {
    if (pid <= 0) return false;
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) {
        status = st;
        return true;
    }
    return false;
}

void wait_any_exit(const std::vector<pid_t>& pids, double timeout_s) {
    std::vector<pollfd> fds;
    fds.reserve(pids.size());
    bool fallback = false;
    for (pid_t p : pids) {
        if (p <= 0) continue;
        const long fd = ::syscall(SYS_pidfd_open, p, 0);
        if (fd < 0) {
            fallback = true;
            break;
        }
        fds.push_back({static_cast<int>(fd), POLLIN, 0});
    }
    if (!fallback && !fds.empty()) {
        // EINTR (a signal, e.g. the sweep's SIGINT) ends the wait early: the
        // caller looks at its stop flag.
        ::poll(fds.data(), fds.size(), static_cast<int>(timeout_s * 1000));
    } else if (!pids.empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (const auto& f : fds) ::close(f.fd);
}

int usable_cpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

int wait_for(pid_t pid) {
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    return st;
}

void stop(pid_t pid, double grace_s) {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    int st = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (std::chrono::steady_clock::now() < until) {
        if (::waitpid(pid, &st, WNOHANG) == pid) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (::waitpid(pid, &st, WNOHANG) == 0) {
        ::kill(pid, SIGKILL);
        wait_for(pid);
    }
}

}  // namespace hilbench::process
