#include "sweep/pool.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hilbench/common/clock.hpp"
#include "hilbench/config/config_error.hpp"

namespace hilbench::bench::pool {
namespace {

namespace fs = std::filesystem;

// The arguments of run r's `hilbench run` (after the program's name).
std::vector<std::string> run_args(const RunSpec& r) {
    return {"run", r.dir + "/scenario.yaml", "--iface", r.iface, "--out", r.dir, "--quiet", "--no-plots"};
}

// A run has ended with wait status `status`: its summary is read, the sink
// has it, and it is dropped (what the sweep keeps of it is small).
void finish(RunSpec& r, int status, const RunSink& sink, std::size_t& done) {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 3;
    r.summary = read_summary(r.dir + "/summary.json");
    if (r.summary) {
        r.verdict = r.summary->verdict;
        if (r.summary->metrics) r.mse_attitude_deg2 = r.summary->metrics->mse_attitude_deg2;
    }
    sink(r);
    r.summary.reset();
    ++done;
}

// "[sweep] 4 / 20 runs done, 2 running, 3 s elapsed, about 12 s left", every 2 s.
void progress_line(const SweepOptions& o, std::size_t done, std::size_t total, long running, double t0, double& next) {
    if (!o.progress || clock::monotonic_s() <= next) return;
    next = clock::monotonic_s() + 2;
    const double el = clock::monotonic_s() - t0;
    const std::string left =
        done > 0 ? ", about " + sweep_number(std::round(el / static_cast<double>(done) * static_cast<double>(total - done))) + " s left"
                 : "";
    std::fprintf(stderr, "[sweep] %zu / %zu runs done, %ld running, %.0f s elapsed%s\n", done, total, running, el, left.c_str());
}

// Hands run r to w, starting a worker process when w has none (or its
// last one has died).
bool give(Worker& w, const RunSpec& r, int index, const SweepOptions& o, const std::string& out_abs) {
    std::string line = r.dir + "/console.txt";
    for (const auto& a : run_args(r)) line += "\t" + a;
    line += "\n";
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (w.c.pid <= 0) w.c = start_worker(o, out_abs);
        if (w.c.pid <= 0) return false;
        std::size_t off = 0;
        while (off < line.size()) {
            const ssize_t n = ::write(w.c.to_child, line.data() + off, line.size() - off);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            off += static_cast<std::size_t>(n);
        }
        if (off == line.size()) {
            w.run = index;
            w.given_at = clock::monotonic_s();
            return true;
        }
        (void)w.reap();  // it died while idle (EPIPE): a new one takes the run
    }
    return false;
}

// A run a worker has ended, and its wait status; finished (its summary read,
// its result written) after the worker has its next job.
struct Ended {
    int run;
    int status;
    double flight_s;
};

// Reads what w has answered: each line ends its run. At EOF the worker has
// ended: a run it held without answering crashed with it (exit 3), unless it
// ended cleanly on a stop before starting the run (back to the queue).
void read_answers(Worker& w, const std::vector<RunSpec>& runs, std::deque<int>& queue, std::vector<Ended>& ended) {
    char buf[256];
    const ssize_t n = ::read(w.c.from_child, buf, sizeof buf);
    if (n < 0 && errno == EINTR) return;
    if (n > 0) {
        w.answer.append(buf, static_cast<std::size_t>(n));
        for (std::size_t nl; (nl = w.answer.find('\n')) != std::string::npos; w.answer.erase(0, nl + 1)) {
            if (w.run < 0) continue;  // an answer without a job: cannot happen, but is not a run
            const int code = std::clamp(std::atoi(w.answer.substr(0, nl).c_str()), 0, 255);
            ended.push_back({w.run, code << 8, clock::monotonic_s() - w.given_at});
            w.run = -1;
        }
        return;
    }
    const int st = w.reap();
    if (w.run < 0) return;
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) {
        queue.push_front(w.run);
    } else {
        std::fprintf(stderr, "hilbench sweep: the worker running %s ended without an answer (%s %d)\n",
                     runs[static_cast<std::size_t>(w.run)].dir.c_str(), WIFSIGNALED(st) ? "signal" : "exit",
                     WIFSIGNALED(st) ? WTERMSIG(st) : WEXITSTATUS(st));
        ended.push_back({w.run, WIFSIGNALED(st) ? st : 3 << 8, clock::monotonic_s() - w.given_at});
    }
    w.run = -1;
}

}  // namespace

bool sweeps_gains(const Sweep& sw) {
    for (const auto& p : sw.parameters) {
        for (const auto& t : p.set) {
            if (t.in_gains) return true;
        }
    }
    return std::any_of(sw.mc_seeds.begin(), sw.mc_seeds.end(), [](const SweepTarget& t) { return t.in_gains; });
}

bool write_run_inputs(const Sweep& sw, const Scenario& base, const PlannedRun& p, const std::string& dir,
                      std::string* gains_text) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    char num[32];
    std::snprintf(num, sizeof num, "%04d", p.index);
    YAML::Node sc = p.scenario;
    sc["name"] = base.name + "_" + num;
    sc["vehicle"] = fs::absolute(base.vehicle_path).lexically_normal().string();
    sc["controller"]["gains"] = dir + "/gains.yaml";
    std::string emitted;
    std::string& text = gains_text != nullptr ? *gains_text : emitted;
    if (text.empty()) {
        std::ostringstream g;
        g << "# generated by hilbench sweep " << sw.name << " from " << base.gains_path << "\n" << p.gains << "\n";
        text = g.str();
    }
    std::ofstream f(dir + "/gains.yaml");
    f << text;
    std::ofstream s(dir + "/scenario.yaml");
    s << "# generated by hilbench sweep " << sw.name << " from " << sw.scenario_path << "\n" << sc << "\n";
    return static_cast<bool>(f) && static_cast<bool>(s);
}

std::string run_label(const Sweep& sw, const PlannedRun& p) {
    std::string l;
    for (std::size_t i = 0; i < sw.parameters.size(); ++i) {
        l += (l.empty() ? "" : ", ") + sw.parameters[i].name + " = " + sweep_number(p.values[i]);
    }
    if (p.seed >= 0) l += (l.empty() ? "" : ", ") + std::string("seed ") + std::to_string(p.seed);
    return l;
}

void check_run(const Sweep& sw, const PlannedRun& p, const std::string& dir) {
    try {
        (void)load_scenario(dir + "/scenario.yaml");
    } catch (const config::ConfigError& e) {
        FileMark at = sw.mc_mark;
        std::string key = "monte_carlo";
        if (!sw.parameters.empty()) {
            const auto& p0 = sw.parameters[0];
            const auto k = static_cast<std::size_t>(std::find(p0.values.begin(), p0.values.end(), p.values[0]) -
                                                    p0.values.begin());
            at = p0.value_marks.at(k);
            key = "values";
        }
        std::string inner = e.what();
        if (const auto slash = inner.find(dir); slash != std::string::npos) inner.replace(slash, dir.size(), "run");
        throw config::ConfigError(sw.path, at.line, at.column, key,
                                  "run " + std::to_string(p.index) + " (" + run_label(sw, p) + ") is not a valid scenario: " + inner);
    }
}

RunSource::RunSource(const Sweep& sw) : sw_(sw) {
    try {
        base_ = load_scenario(sw.scenario_path);
        base_scenario_ = config::load_yaml_file(sw.scenario_path);
        base_gains_ = config::load_yaml_file(base_.gains_path);
    } catch (const config::ConfigError& e) {
        error_ = e.what();
    }
    gains_vary_ = sweeps_gains(sw);
}

std::string RunSource::next(std::vector<RunSpec>& runs) {
    RunSpec r = todo_[next_];
    const PlannedRun p = plan_run(sw_, base_scenario_, base_gains_, r.index);
    std::error_code ec;
    fs::remove_all(r.dir, ec);  // what an attempt cut short left
    if (!write_run_inputs(sw_, base_, p, r.dir, gains_vary_ ? nullptr : &same_gains_)) return "cannot write the inputs in " + r.dir;
    runs.push_back(std::move(r));
    ++next_;
    return "";
}

void Worker::close_jobs() {
    if (c.to_child >= 0) ::close(c.to_child);
    c.to_child = -1;
}

int Worker::reap() {
    close_jobs();
    if (c.from_child >= 0) ::close(c.from_child);
    const int st = process::wait_for(c.pid);
    c = {};
    return st;
}

// Workers that take every CPU run their log keepers frugally (mapped_log's
// Pace::kFrugal): there a keeper's wake preempts another worker's run, and
// with prompt keepers two workers on two CPUs were 8 % slower
// (docs/performance.md). Fewer workers than CPUs leave the keepers a CPU.
bool frugal_keepers(const SweepOptions& o) { return std::max(1, o.workers) >= process::usable_cpus(); }

process::PipedChild start_worker(const SweepOptions& o, const std::string& out_abs) {
    std::vector<std::string> args{o.hilbench_exe, "sweep-worker", "--for", out_abs};
    if (frugal_keepers(o)) args.emplace_back("--frugal-logs");
    return process::spawn_piped(args);
}

// The runs are written one between two looks at the workers, so that the
// workers start on the first runs while the later ones are written.
PoolEnd dispatch_pool(std::vector<Worker>& ws, RunSource& src, std::vector<RunSpec>& runs, const SweepOptions& o,
                      const RunSink& sink, const std::atomic<bool>& stop, double t0, const std::string& out_abs,
                      bool keep_workers) {
    // A write to a worker that has just died must fail (EPIPE), not kill the sweep.
    struct sigaction ign {}, old {};
    ign.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ign, &old);
    PoolEnd end;
    std::deque<int> queue;
    std::size_t done = 0;
    const std::size_t total = src.total();
    double next_progress = clock::monotonic_s() + 2;
    bool interrupted = false;
    std::vector<Ended> ended;
    const auto stop_workers = [&] {
        interrupted = true;
        for (auto& w : ws) {
            if (w.c.pid > 0) ::kill(w.c.pid, SIGTERM);
            w.close_jobs();
        }
    };
    for (;;) {
        if (stop.load() && !interrupted) stop_workers();
        if (!interrupted && !src.done()) {
            end.write_error = src.next(runs);
            if (end.write_error.empty()) queue.push_back(static_cast<int>(runs.size()) - 1);
            else stop_workers();
        }
        for (std::size_t slot = 0; slot < ws.size() && !interrupted; ++slot) {
            Worker& w = ws[slot];
            if (w.run >= 0 || queue.empty()) continue;
            const int i = queue.front();
            queue.pop_front();
            RunSpec& r = runs[static_cast<std::size_t>(i)];
            r.iface = o.ifaces[slot % o.ifaces.size()];
            if (end.t_first_s == 0) end.t_first_s = clock::monotonic_s();
            if (!give(w, r, i, o, out_abs)) {
                std::fprintf(stderr, "hilbench sweep: cannot start %s sweep-worker\n", o.hilbench_exe.c_str());
                finish(r, 3 << 8, sink, done);
            }
        }
        for (const Ended& e : ended) {
            runs[static_cast<std::size_t>(e.run)].flight_s = e.flight_s;
            finish(runs[static_cast<std::size_t>(e.run)], e.status, sink, done);
        }
        ended.clear();
        std::vector<pollfd> fds;
        std::vector<Worker*> of;
        long running = 0;
        for (auto& w : ws) {
            // Nothing left for it: it exits (unless the next chunk follows).
            if (!keep_workers && w.run < 0 && queue.empty() && src.done()) w.close_jobs();
            if (w.c.pid <= 0) continue;
            running += w.run >= 0;
            fds.push_back({w.c.from_child, POLLIN, 0});
            of.push_back(&w);
        }
        // Once every run has answered, the workers' exits are not waited for
        // here (the caller reaps them after the summary is written).
        if (interrupted ? fds.empty() : done == total) break;
        progress_line(o, src.shown_done + done, src.shown_total > 0 ? src.shown_total : total, running, t0, next_progress);
        // Until a worker answers or ends (or 0.5 s, for the progress line and
        // a stop); only a look while runs are still to be written.
        const int wait_ms = !interrupted && !src.done() ? 0 : 500;
        if (::poll(fds.data(), fds.size(), wait_ms) <= 0) continue;
        for (std::size_t k = 0; k < fds.size(); ++k) {
            if (fds[k].revents != 0) read_answers(*of[k], runs, queue, ended);
        }
    }
    ::sigaction(SIGPIPE, &old, nullptr);
    end.complete = !interrupted;
    if (end.t_first_s == 0) end.t_first_s = clock::monotonic_s();
    return end;
}

PoolEnd dispatch_spawn(RunSource& src, std::vector<RunSpec>& runs, const SweepOptions& o, const RunSink& sink,
                       const std::atomic<bool>& stop, double t0) {
    PoolEnd end;
    while (!src.done()) {
        if (end.write_error = src.next(runs); !end.write_error.empty()) return end;
    }
    const int workers = std::max(1, o.workers);
    std::vector<int> slot_run(static_cast<std::size_t>(workers), -1);
    std::vector<double> started(static_cast<std::size_t>(workers), 0.0);
    std::size_t next = 0, done = 0;
    double next_progress = clock::monotonic_s() + 2;
    bool interrupted = false;
    end.t_first_s = clock::monotonic_s();
    while (done < runs.size()) {
        if (stop.load() && !interrupted) {
            interrupted = true;
            for (int s : slot_run) {
                if (s >= 0) ::kill(runs[static_cast<std::size_t>(s)].pid, SIGTERM);
            }
        }
        for (std::size_t slot = 0; slot < slot_run.size() && !interrupted; ++slot) {
            if (slot_run[slot] >= 0 || next >= runs.size()) continue;
            RunSpec& r = runs[next];
            r.iface = o.ifaces[slot % o.ifaces.size()];
            std::vector<std::string> args = run_args(r);
            args.insert(args.begin(), o.hilbench_exe);
            const auto child = process::spawn(args, r.dir + "/console.txt");
            r.pid = child.pid;
            if (child.pid <= 0) {
                std::fprintf(stderr, "hilbench sweep: cannot start %s\n", o.hilbench_exe.c_str());
                finish(r, 3 << 8, sink, done);
            } else {
                slot_run[slot] = static_cast<int>(next);
                started[slot] = clock::monotonic_s();
            }
            ++next;
        }
        bool any_running = false, reaped = false;
        for (std::size_t slot = 0; slot < slot_run.size(); ++slot) {
            int& s = slot_run[slot];
            if (s < 0) continue;
            any_running = true;
            RunSpec& r = runs[static_cast<std::size_t>(s)];
            int st = 0;
            if (process::exited(r.pid, st)) {
                r.flight_s = clock::monotonic_s() - started[slot];
                finish(r, st, sink, done);
                s = -1;
                reaped = true;
            }
        }
        if (interrupted && !any_running) break;
        progress_line(o, src.shown_done + done, src.shown_total > 0 ? src.shown_total : runs.size(), std::count_if(slot_run.begin(), slot_run.end(), [](int s) { return s >= 0; }),
                      t0, next_progress);
        if (any_running && !reaped) {
            std::vector<pid_t> running;
            for (int s : slot_run) {
                if (s >= 0) running.push_back(runs[static_cast<std::size_t>(s)].pid);
            }
            // Until a run ends (or 0.5 s, for the progress line and a stop).
            process::wait_any_exit(running, 0.5);
        }
    }
    end.complete = !interrupted;
    return end;
}

}  // namespace hilbench::bench::pool
