#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "hilbench/bench/sweep.hpp"
#include "hilbench/common/stop_signal.hpp"

namespace hilbench::bench {

int run_sweep_worker(const std::function<int(const std::vector<std::string>&)>& job) {
    const int jobs = ::fcntl(0, F_DUPFD_CLOEXEC, 3);
    const int answers = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
    const int diag = ::fcntl(2, F_DUPFD_CLOEXEC, 3);
    const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (jobs < 0 || answers < 0 || diag < 0 || null < 0) return 3;
    ::dup2(null, 0);  // a run's children (the node) do not hold the job pipe
    const auto& stop = stop_signal::install();
    const char* crash_on = std::getenv("HILBENCH_TEST_SWEEP_WORKER_CRASH");  // the sweep's crash test
    std::string buf;
    char chunk[4096];
    while (!stop.load()) {
        const std::size_t nl = buf.find('\n');
        if (nl == std::string::npos) {
            const ssize_t n = ::read(jobs, chunk, sizeof chunk);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            buf.append(chunk, static_cast<std::size_t>(n));
            continue;
        }
        const std::vector<std::string> fields = [&] {
            std::vector<std::string> f;
            for (std::size_t a = 0; a <= nl;) {
                const std::size_t t = std::min(buf.find('\t', a), nl);
                f.push_back(buf.substr(a, t - a));
                a = t + 1;
            }
            return f;
        }();
        buf.erase(0, nl + 1);
        if (fields.size() < 2) return 3;
        if (crash_on != nullptr && fields[0].find(crash_on) != std::string::npos) ::raise(SIGKILL);
        int code = 3;
        bool fatal = false;
        try {
            code = job(fields);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "hilbench run: %s\n", e.what());
            std::fflush(stderr);
            fatal = true;
        }
        ::dup2(null, 1);
        ::dup2(diag, 2);
        const std::string line = std::to_string(code) + "\n";
        if (::write(answers, line.data(), line.size()) != static_cast<ssize_t>(line.size())) return 3;
        if (fatal) return 3;
    }
    return 0;
}


}  // namespace hilbench::bench
