#include "hilbench/common/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

extern char** environ;

namespace hilbench::process {

SpawnResult spawn(const std::vector<std::string>& args, const std::string& stdout_file) {
    SpawnResult r;
    if (args.empty()) {
        r.error = EINVAL;
        return r;
    }
    std::vector<std::string> copy = args;  // posix_spawn wants char*, not const char*
    std::vector<char*> argv;
    argv.reserve(copy.size() + 1);
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_t* fap = nullptr;
    if (!stdout_file.empty()) {
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        fap = &fa;
    }
    const int rc = posix_spawn(&r.pid, copy[0].c_str(), fap, nullptr, argv.data(), environ);
    if (fap != nullptr) posix_spawn_file_actions_destroy(fap);
    if (rc != 0) {
        r.pid = -1;
        r.error = rc;
    }
    return r;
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
