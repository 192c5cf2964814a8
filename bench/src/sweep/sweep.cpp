// Sweeps as campaigns (docs/campaigns.md). Every engine writes one layout:
// the plan streams the manifest (campaign.json, plan.csv) without copying
// any run's inputs; a chunk rebuilds its runs' inputs from the campaign's
// files and each run's values and seed, flies them on the local pool and
// writes each finished run's result; the aggregate reads the results into
// results.db one at a time and takes sweep.csv, sweep_summary.json and the
// report from queries over it. The local engine (run_sweep) is the three in
// one process, with one pool of workers across the chunks.
#include "hilbench/bench/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "hilbench/config/config_error.hpp"
#include "report/html_report.hpp"
#include "report/summary.hpp"
#include "sweep/pool.hpp"
#include "sweep/results_db.hpp"
#include "sweep/sweep_plan.hpp"

namespace hilbench::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pool::RunSpec;

constexpr int kCampaignFormat = 2;
// Passing runs the aggregate keeps in full (every output), the largest
// attitude MSE first; the others keep only their result.
constexpr long kKeepWorst = 10;

std::string run_name(long i) {
    char b[32];
    std::snprintf(b, sizeof b, "%04ld", i);
    return b;
}

std::string result_path(const std::string& dir, long i) { return dir + "/results/" + run_name(i) + ".json"; }

std::size_t text_hash(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    return std::hash<std::string>{}(ss.str());
}

// Removes what it names when it goes out of scope, unless kept.
struct RemoveOnExit {
    explicit RemoveOnExit(std::vector<std::string> p) : paths(std::move(p)) {}
    std::vector<std::string> paths;
    bool keep = false;
    ~RemoveOnExit() {
        if (keep) return;
        for (const auto& p : paths) {
            std::error_code ec;
            fs::remove_all(p, ec);
        }
    }
    RemoveOnExit(const RemoveOnExit&) = delete;
    RemoveOnExit& operator=(const RemoveOnExit&) = delete;
};

// ---- the plan ---------------------------------------------------------------

// Every grid point's first and last Monte Carlo run, written into scratch
// and loaded by the scenario loader: a parameter value decides whether a run
// is valid, and a seed only by its size, which the last run's bounds. Throws
// ConfigError located in the sweep file (pool::check_run).
void check_grid(const Sweep& sw, const std::string& scratch) {
    const Scenario base = load_scenario(sw.scenario_path);
    const YAML::Node sc = config::load_yaml_file(sw.scenario_path), gains = config::load_yaml_file(base.gains_path);
    const long long n = planned_runs(sw), mc = std::max(sw.mc_runs, 1);
    for (long long first = 0; first < n; first += mc) {
        for (const long long i : {first, first + mc - 1}) {
            if (i != first && mc == 1) continue;
            const PlannedRun p = plan_run(sw, sc, gains, i);
            if (!pool::write_run_inputs(sw, base, p, scratch, nullptr)) {
                throw config::ConfigError(sw.path, 0, 0, "", "cannot write scratch inputs in " + scratch);
            }
            pool::check_run(sw, p, scratch);
        }
    }
}

// plan.csv: the run's index, each parameter's value (17 digits: exact) and
// its seed; a line per run, streamed. offsets: where each chunk's first line
// starts, for the chunk to seek to.
bool write_plan_csv(const Sweep& sw, const std::string& path, long chunk_size, std::vector<long long>& offsets) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) return false;
    long long at = std::fprintf(f, "run");
    for (const auto& p : sw.parameters) at += std::fprintf(f, ",%s", p.name.c_str());
    at += std::fprintf(f, ",seed\n");
    std::vector<double> values;
    long long seed = -1;
    const long long n = planned_runs(sw);
    for (long long i = 0; i < n; ++i) {
        if (i % chunk_size == 0) offsets.push_back(at);
        plan_point(sw, i, values, seed);
        at += std::fprintf(f, "%lld", i);
        for (double v : values) at += std::fprintf(f, ",%.17g", v);
        at += seed >= 0 ? std::fprintf(f, ",%lld\n", seed) : std::fprintf(f, ",\n");
    }
    return std::fclose(f) == 0;
}

// ---- the manifest -----------------------------------------------------------

struct Manifest {
    json j;
    Sweep sw;
    long runs = 0, chunk_size = 1, chunks = 0;
    bool keep_all = false;
    std::vector<long long> offsets;
};

// The manifest, read back with the sweep it names (which must not have
// changed since the campaign was planned). "" when usable.
std::string read_manifest(const std::string& dir, Manifest& m) {
    std::ifstream f(dir + "/campaign.json");
    if (!f) return dir + " holds no campaign (no campaign.json)";
    try {
        m.j = json::parse(f);
        if (m.j.value("format", 0) != kCampaignFormat) return dir + "/campaign.json: not a campaign manifest this version reads";
        m.runs = m.j.at("runs").get<long>();
        m.chunk_size = m.j.at("chunk_size").get<long>();
        m.chunks = m.j.at("chunks").get<long>();
        m.keep_all = m.j.value("keep_all", false);
        m.offsets = m.j.at("plan_offsets").get<std::vector<long long>>();
        const std::string file = m.j.at("sweep_file").get<std::string>();
        if (text_hash(file) != m.j.at("sweep_file_hash").get<std::size_t>()) {
            return file + " has changed since the campaign in " + dir + " was planned";
        }
        m.sw = load_sweep(file);
        if (planned_runs(m.sw) != m.runs || static_cast<long>(m.offsets.size()) != m.chunks) {
            return dir + "/campaign.json: its runs and chunks do not match " + file;
        }
    } catch (const config::ConfigError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return dir + "/campaign.json: " + e.what();
    }
    return "";
}

// Chunk k's runs as plan.csv lists them, each checked against the sweep's
// own expansion (a manifest edited or cut short is refused). "" when read.
std::string chunk_plan(const Manifest& m, const std::string& dir, long k, std::vector<RunSpec>& out) {
    std::FILE* f = std::fopen((dir + "/plan.csv").c_str(), "r");
    if (f == nullptr) return dir + "/plan.csv: " + std::strerror(errno);
    const long first = k * m.chunk_size, last = std::min(m.runs, first + m.chunk_size);
    std::string error;
    if (std::fseek(f, static_cast<long>(m.offsets[static_cast<std::size_t>(k)]), SEEK_SET) != 0) error = "cannot seek";
    char line[4096];
    std::vector<double> values;
    long long seed = -1;
    for (long i = first; i < last && error.empty(); ++i) {
        if (std::fgets(line, sizeof line, f) == nullptr) {
            error = "ends before run " + std::to_string(i);
            break;
        }
        RunSpec r;
        char* p = line;
        r.index = std::strtol(p, &p, 10);
        for (std::size_t q = 0; q < m.sw.parameters.size(); ++q) r.values.push_back(std::strtod(p + 1, &p));
        r.seed = *(p + 1) == '\n' ? -1 : std::strtoll(p + 1, &p, 10);
        plan_point(m.sw, i, values, seed);
        if (r.index != i || r.values != values || r.seed != seed) error = "run " + std::to_string(i) + " is not the sweep's";
        r.dir = dir + "/runs/" + run_name(i);
        out.push_back(std::move(r));
    }
    std::fclose(f);
    return error.empty() ? "" : dir + "/plan.csv: " + error;
}

// ---- results ----------------------------------------------------------------

// A run's result file: what sweep.csv and results.db hold of it.
json result_of(const RunSpec& r) {
    json checks = json::array();
    json metrics = json::object();
    if (r.summary) {
        for (const auto& c : r.summary->checks) {
            checks.push_back({{"name", c.name}, {"passed", c.passed}, {"as_expected", c.as_expected}, {"value", c.value},
                              {"limit", c.limit}, {"unit", c.unit}});
        }
        if (r.summary->metrics) for_each_column(*r.summary->metrics, [&](std::string_view k, double v) { metrics[std::string(k)] = v; });
    }
    return {{"run", r.index}, {"values", r.values}, {"seed", r.seed}, {"iface", r.iface}, {"exit_code", r.exit_code},
            {"verdict", r.verdict}, {"cause", r.summary ? r.summary->cause : ""}, {"metrics", metrics}, {"checks", checks},
            {"flight_s", r.flight_s}};
}

// A run's result, as results.db holds it; false when the file is not a
// result (missing: a result is renamed into place whole).
bool read_result(const std::string& path, CampaignRow& c, double* flight_s = nullptr) {
    std::ifstream f(path);
    if (!f) return false;
    try {
        const json j = json::parse(f);
        c = CampaignRow{};
        c.run = j.at("run").get<long>();
        c.values = j.at("values").get<std::vector<double>>();
        c.seed = j.at("seed").get<long long>();
        c.iface = j.at("iface").get<std::string>();
        c.exit_code = j.at("exit_code").get<int>();
        c.verdict = j.at("verdict").get<std::string>();
        c.cause = j.at("cause").get<std::string>();
        const json& m = j.at("metrics");
        if (!m.empty()) {
            for (const auto& name : metric_columns()) {
                const auto it = m.find(name);
                c.metrics.push_back(it != m.end() && it->is_number() ? std::optional<double>(it->get<double>()) : std::nullopt);
            }
        }
        for (const auto& k : j.at("checks")) {
            CheckOutcome o;
            o.name = k.at("name").get<std::string>();
            o.passed = k.at("passed").get<bool>();
            o.as_expected = k.at("as_expected").get<bool>();
            o.value = k.at("value").is_number() ? k.at("value").get<double>() : std::nan("");
            o.limit = k.at("limit").is_number() ? k.at("limit").get<double>() : std::nan("");
            o.unit = k.at("unit").get<std::string>();
            c.checks.push_back(std::move(o));
        }
        if (flight_s != nullptr) *flight_s = j.value("flight_s", 0.0);
    } catch (const std::exception&) {
        return false;
    }
    return true;
}

// A finished run has a result: it passed or failed (exit 0 or 1 with a
// verdict), or broke (exit 2 or 3: flown again by the next attempt). A run
// cut short (a stop, a cancelled or killed chunk) has none.
bool has_outcome(const RunSpec& r, bool stopping) {
    if (r.exit_code == 0 || r.exit_code == 1) return r.verdict != "incomplete";
    return r.exit_code >= 2 && !stopping;
}

// ---- the chunk's record of each attempt ---------------------------------------

// attempts/chunk-K.NODE.PID.json: written when the attempt starts (no end)
// and again when it ends; one without an end was cut short (its node lost,
// its task cancelled or killed).
struct Attempt {
    json j;
    std::string path;
};

std::string env_or(const char* name, const std::string& fallback) {
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0' ? v : fallback;
}

// When this process started (s since the epoch), from /proc/self/stat's
// starttime: a Slurm task's node time begins there, with the exec and the
// dynamic linking, not when the chunk's code starts. Now, if unreadable.
double process_start_unix_s() {
    std::ifstream st("/proc/self/stat"), up("/proc/uptime");
    std::string text;
    std::getline(st, text);
    double uptime_s = 0;
    up >> uptime_s;
    const auto paren = text.rfind(')');
    std::istringstream rest(paren == std::string::npos ? "" : text.substr(paren + 2));
    std::string field;
    // Field 22 (starttime, clock ticks after boot) is the 20th after ')'.
    for (int i = 0; i < 20 && rest >> field; ++i) {
    }
    const double ticks = std::strtod(field.c_str(), nullptr);
    const long hz = ::sysconf(_SC_CLK_TCK);
    if (!rest || ticks <= 0 || hz <= 0 || uptime_s <= 0) return clock::realtime_s();
    return clock::realtime_s() - (uptime_s - ticks / static_cast<double>(hz));
}

// started_unix_s: when the attempt began (the process's start for a
// process's first chunk).
Attempt start_attempt(const std::string& dir, long chunk, long first, long last, std::size_t todo, int workers,
                      double started_unix_s) {
    char host[256] = "";
    ::gethostname(host, sizeof host - 1);
    const std::string node = env_or("SLURMD_NODENAME", host);
    Attempt a;
    a.path = dir + "/attempts/chunk-" + std::to_string(chunk) + "." + node + "." + std::to_string(::getpid()) + ".json";
    a.j = {{"chunk", chunk}, {"node", node}, {"host", host}, {"pid", ::getpid()},
           {"slurm_job", env_or("SLURM_JOB_ID", "")}, {"array_job", env_or("SLURM_ARRAY_JOB_ID", "")},
           {"array_task", env_or("SLURM_ARRAY_TASK_ID", "")}, {"restart", std::atoi(env_or("SLURM_RESTART_COUNT", "0").c_str())},
           {"runs", {first, last - 1}}, {"to_fly", todo}, {"workers", workers}, {"start_unix_s", started_unix_s},
           {"end_unix_s", nullptr}};
    write_file_atomic(a.path, a.j.dump() + "\n");
    return a;
}

void end_attempt(Attempt& a, std::size_t flown, double flight_s, bool complete) {
    a.j["end_unix_s"] = clock::realtime_s();
    a.j["flown"] = flown;
    a.j["flight_s"] = flight_s;
    a.j["complete"] = complete;
    write_file_atomic(a.path, a.j.dump() + "\n");
}

// ---- flying a chunk -----------------------------------------------------------

struct ChunkEnd {
    bool complete = true;  // no stop, nothing left unwritten
    std::size_t finished = 0, failed = 0, runs = 0;
    double t_first_s = 0;
    std::string write_error;
};

// As an attempt's runs end: a passing run keeps only its result, but the
// attempt's worst so far (by attitude MSE), which keeps everything until a
// worse one comes or the aggregate prunes to the campaign's worst; failing
// and broken runs keep everything. Removing as the runs end spreads the
// unlinking over the flight (all at a chunk's end, it took a tenth of a
// 1000-run chunk's time).
class Pruner {
public:
    explicit Pruner(bool keep_all) : keep_all_(keep_all) {}
    void ended(const RunSpec& r) {
        if (keep_all_ || r.exit_code != 0 || r.verdict != "pass") return;
        std::error_code ec;
        if (std::isfinite(r.mse_attitude_deg2) && (worst_dir_.empty() || r.mse_attitude_deg2 > worst_mse_)) {
            if (!worst_dir_.empty()) fs::remove_all(worst_dir_, ec);
            worst_dir_ = r.dir;
            worst_mse_ = r.mse_attitude_deg2;
            return;
        }
        fs::remove_all(r.dir, ec);
    }

private:
    bool keep_all_;
    std::string worst_dir_;
    double worst_mse_ = 0;
};

// Flies chunk k's runs that have no result yet on ws (the pool), or a
// process per run; writes each finished run's result as it ends, and the
// attempt's record.
ChunkEnd fly_chunk(const Manifest& m, const std::string& dir, long k, const SweepOptions& o, const std::atomic<bool>& stop,
                   std::vector<pool::Worker>& ws, pool::RunSource& src, bool keep_workers, double t0, std::size_t& done_so_far,
                   bool first_in_process) {
    ChunkEnd end;
    std::vector<RunSpec> planned;
    if (const std::string err = chunk_plan(m, dir, k, planned); !err.empty()) {
        end.write_error = err;
        end.complete = false;
        return end;
    }
    end.runs = planned.size();
    std::vector<RunSpec> todo;
    for (auto& r : planned) {
        CampaignRow c;
        if (read_result(result_path(dir, r.index), c) && (c.exit_code == 0 || c.exit_code == 1)) {
            ++end.finished;  // finished in an earlier attempt
            end.failed += c.exit_code != 0;
            continue;
        }
        std::error_code ec;
        fs::remove(result_path(dir, r.index) + ".tmp", ec);  // a result an attempt was killed writing
        todo.push_back(std::move(r));
    }
    if (todo.empty()) return end;
    const std::size_t to_fly = todo.size();
    Attempt att = start_attempt(dir, k, planned.front().index, planned.back().index + 1, to_fly, std::max(1, o.workers),
                                first_in_process ? process_start_unix_s() : clock::realtime_s());
    src.set(std::move(todo));
    src.shown_done = done_so_far;
    src.shown_total = static_cast<std::size_t>(m.runs);
    std::vector<RunSpec> runs;
    runs.reserve(src.total());
    std::size_t flown = 0;
    double flight_s = 0;
    Pruner pruner(o.keep_all || m.keep_all);
    const pool::RunSink sink = [&](RunSpec& r) {
        if (!has_outcome(r, stop.load())) return;
        write_file_atomic(result_path(dir, r.index), result_of(r).dump() + "\n");
        pruner.ended(r);
        ++flown;
        flight_s += r.flight_s;
        if (r.exit_code == 0 || r.exit_code == 1) ++end.finished;
        end.failed += r.exit_code != 0;
    };
    const pool::PoolEnd pe = o.pool ? pool::dispatch_pool(ws, src, runs, o, sink, stop, t0, dir, keep_workers)
                                    : pool::dispatch_spawn(src, runs, o, sink, stop, t0);
    done_so_far += runs.size();
    end.complete = pe.complete && pe.write_error.empty();
    end.write_error = pe.write_error;
    end.t_first_s = pe.t_first_s;
    end_attempt(att, flown, flight_s, end.complete);
    return end;
}

// ---- the aggregate ------------------------------------------------------------

std::string csv_header(const Sweep& sw) {
    std::string h = "run";
    for (const auto& p : sw.parameters) h += "," + p.name;
    h += ",seed,iface,exit_code,verdict";
    for (const auto& c : metric_columns()) h += "," + c;
    return h + ",cause\n";
}

void csv_row(std::FILE* f, const CampaignRow& r) {
    std::string cause = r.cause;
    std::replace(cause.begin(), cause.end(), ',', ';');
    std::replace(cause.begin(), cause.end(), '\n', ' ');
    std::fprintf(f, "%ld", r.run);
    for (double v : r.values) std::fprintf(f, ",%s", sweep_number(v).c_str());
    std::fprintf(f, ",%s,%s,%d,%s", r.seed >= 0 ? std::to_string(r.seed).c_str() : "", r.iface.c_str(), r.exit_code,
                 r.verdict.c_str());
    for (const auto& m : r.metrics) std::fprintf(f, ",%s", m ? sweep_number(*m).c_str() : "");
    if (r.metrics.empty()) {
        for (std::size_t i = 0; i < metric_columns().size(); ++i) std::fputc(',', f);
    }
    std::fprintf(f, ",%s\n", cause.c_str());
}

std::optional<double> metric(const CampaignRow& r, std::size_t i) { return i < r.metrics.size() ? r.metrics[i] : std::nullopt; }

// Per parameter value: runs, passes, and the attitude MSE's mean, sigma, min
// and max, from one pass over results.db in run order.
json per_parameter(const Sweep& sw, const ResultsDb& db, std::string& error) {
    struct Acc {
        double sum = 0, sum2 = 0, ripple = 0, edge = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
        int n = 0, np = 0;
    };
    std::vector<std::map<double, Acc>> acc(sw.parameters.size());
    const std::size_t mse_i = metric_index("mse_attitude_deg2"), rip_i = metric_index("motor_ripple_rms"),
                      edge_i = metric_index("motor_band_edge_fraction");
    db.rows("ORDER BY run", [&](const CampaignRow& r) {
        for (std::size_t pi = 0; pi < acc.size() && pi < r.values.size(); ++pi) {
            Acc& a = acc[pi][r.values[pi]];
            if (r.exit_code == 0) ++a.np;
            const auto x = metric(r, mse_i);
            if (!x || !std::isfinite(*x)) continue;
            a.sum += *x;
            a.sum2 += *x * *x;
            a.ripple += metric(r, rip_i).value_or(0);
            a.edge += metric(r, edge_i).value_or(0);
            a.lo = std::min(a.lo, *x);
            a.hi = std::max(a.hi, *x);
            ++a.n;
        }
    }, error);
    json per = json::object();
    for (std::size_t pi = 0; pi < sw.parameters.size(); ++pi) {
        json rows = json::array();
        for (double v : sw.parameters[pi].values) {
            const Acc a = acc[pi].count(v) ? acc[pi][v] : Acc{};
            const int n = a.n;
            // Sample standard deviation over the runs (seeds) of this value.
            const double sd = n > 1 ? std::sqrt(std::max(0.0, (a.sum2 - a.sum * a.sum / n) / (n - 1))) : 0.0;
            rows.push_back({{"value", v}, {"runs", n}, {"passed", a.np},
                            {"mse_attitude_deg2_mean", n ? json(a.sum / n) : json()},
                            {"mse_attitude_deg2_sd", n > 1 ? json(sd) : json()},
                            {"motor_ripple_rms_mean", n ? json(a.ripple / n) : json()},
                            {"motor_band_edge_fraction_mean", n ? json(a.edge / n) : json()},
                            {"mse_attitude_deg2_min", n ? json(a.lo) : json()},
                            {"mse_attitude_deg2_max", n ? json(a.hi) : json()}});
        }
        per[sw.parameters[pi].name] = rows;
    }
    return per;
}

SweepRunRow report_row(const CampaignRow& r) {
    SweepRunRow s;
    s.index = r.run;
    s.values = r.values;
    s.seed = r.seed;
    s.iface = r.iface;
    s.dir = "runs/" + run_name(r.run);
    s.verdict = r.verdict;
    s.cause = r.cause;
    if (const auto x = metric(r, metric_index("mse_attitude_deg2"))) {
        s.has_metrics = true;
        s.mse_attitude_deg2 = *x;
        s.max_motor_cmd = metric(r, metric_index("max_motor_cmd")).value_or(0);
        s.lost_frames = metric(r, metric_index("lost_frames")).value_or(0);
    }
    return s;
}

// The report's rows: every run of a campaign of up to a thousand runs (a
// run without a result as "not run"); past that, those that did not pass
// and the 100 passing ones with the largest attitude MSE.
std::vector<SweepRunRow> report_rows(const Manifest& m, const ResultsDb& db, const std::vector<long>& missing,
                                     std::string& error) {
    constexpr long kAllRuns = 1000, kWorst = 100, kShownNotRun = 1000;
    std::vector<SweepRunRow> rows;
    const auto add = [&rows](const CampaignRow& r) { rows.push_back(report_row(r)); };
    if (m.runs <= kAllRuns) {
        db.rows("ORDER BY run", add, error);
    } else {
        db.rows("WHERE verdict != 'pass' ORDER BY run LIMIT " + std::to_string(kAllRuns), add, error);
        db.rows("WHERE verdict = 'pass' AND mse_attitude_deg2 IS NOT NULL ORDER BY mse_attitude_deg2 DESC, run LIMIT " +
                    std::to_string(kWorst), add, error);
    }
    for (std::size_t i = 0; i < missing.size() && static_cast<long>(i) < kShownNotRun; ++i) {
        SweepRunRow s;
        s.index = missing[i];
        plan_point(m.sw, missing[i], s.values, s.seed);
        s.dir = "runs/" + run_name(missing[i]);
        rows.push_back(std::move(s));
    }
    std::sort(rows.begin(), rows.end(), [](const SweepRunRow& a, const SweepRunRow& b) { return a.index < b.index; });
    return rows;
}

// What the attempts' records say: tasks.csv, the campaign's log (a line per
// attempt at a chunk: its node, start, end and runs); the attempts cut
// short (and where the chunk then flew); and the fraction of the finished
// attempts' worker time spent flying runs.
json attempts_summary(const std::string& dir) {
    std::map<long, std::vector<json>> by_chunk;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + "/attempts", ec)) {
        std::ifstream f(e.path());
        try {
            const json a = json::parse(f);
            by_chunk[a.at("chunk").get<long>()].push_back(a);
        } catch (const std::exception&) {
            continue;  // written whole (renamed into place): not a record
        }
    }
    std::FILE* log = std::fopen((dir + "/tasks.csv.part").c_str(), "w");
    if (log != nullptr) {
        std::fputs("chunk,attempt,node,array_job,array_task,restart,start_unix_s,end_unix_s,first_run,last_run,to_fly,flown,"
                   "workers,flight_s\n", log);
    }
    double node_s = 0, flight_s = 0;
    long attempts = 0;
    json cut = json::array();
    for (auto& [chunk, as] : by_chunk) {
        std::sort(as.begin(), as.end(), [](const json& a, const json& b) { return a.at("start_unix_s") < b.at("start_unix_s"); });
        for (std::size_t i = 0; i < as.size(); ++i) {
            const json& a = as[i];
            ++attempts;
            const bool ended = !a.at("end_unix_s").is_null();
            char end_s[32] = "";
            if (ended) std::snprintf(end_s, sizeof end_s, "%.3f", a.at("end_unix_s").get<double>());
            if (log != nullptr) {
                std::fprintf(log, "%ld,%zu,%s,%s,%s,%d,%.3f,%s,%ld,%ld,%ld,%ld,%d,%.3f\n", chunk, i, a.value("node", "").c_str(),
                             a.value("array_job", "").c_str(), a.value("array_task", "").c_str(), a.value("restart", 0),
                             a.at("start_unix_s").get<double>(),
                             end_s,
                             a.at("runs").at(0).get<long>(), a.at("runs").at(1).get<long>(), a.value("to_fly", 0L),
                             a.value("flown", 0L), a.value("workers", 1), a.value("flight_s", 0.0));
            }
            if (!ended) {
                json c = {{"chunk", chunk}, {"node", a.at("node")}, {"start_unix_s", a.at("start_unix_s")}};
                if (i + 1 < as.size()) {
                    c["then_on"] = as[i + 1].at("node");
                    c["restart"] = as[i + 1].at("restart");
                }
                cut.push_back(c);
                continue;
            }
            node_s += (a.at("end_unix_s").get<double>() - a.at("start_unix_s").get<double>()) * a.value("workers", 1);
            flight_s += a.value("flight_s", 0.0);
        }
    }
    if (log != nullptr) {
        std::fclose(log);
        fs::rename(dir + "/tasks.csv.part", dir + "/tasks.csv", ec);
    }
    return {{"attempts", attempts}, {"cut_short", cut}, {"node_time_s", node_s}, {"flight_s", flight_s},
            {"node_time_fraction", node_s > 0 ? json(flight_s / node_s) : json()}, {"log", "tasks.csv"}};
}

// Keeps the kKeepWorst passing runs with the largest attitude MSE in full
// (a chunk kept its own worst); the other passing runs keep their result
// only. A run in the campaign's final worst is in the worst of every part
// of it, so pruning a partial campaign never removes one.
void prune_campaign(const std::string& dir, const ResultsDb& db, std::string& error) {
    std::set<long> keep;
    db.rows("WHERE verdict = 'pass' AND exit_code = 0 AND mse_attitude_deg2 IS NOT NULL ORDER BY mse_attitude_deg2 DESC, run LIMIT " +
                std::to_string(kKeepWorst), [&keep](const CampaignRow& r) { keep.insert(r.run); }, error);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + "/runs", ec)) {
        const std::string n = e.path().filename().string();
        char* end = nullptr;
        const long i = std::strtol(n.c_str(), &end, 10);
        if (end == n.c_str() || *end != '\0' || keep.count(i)) continue;
        CampaignRow c;
        if (read_result(result_path(dir, i), c) && c.exit_code == 0 && c.verdict == "pass") fs::remove_all(e.path(), ec);
    }
}

void print_table(const Sweep& sw, const json& j, const std::string& out_abs) {
    std::printf("\nsweep %s: %d runs, %d workers (%s), %.1f s\n", sw.name.c_str(), j["runs"].get<int>(),
                j["workers"].get<int>(), j["interfaces"].size() == 1 ? j["interfaces"][0].get<std::string>().c_str() : "one interface each",
                j["wall_s"].get<double>());
    for (const auto& p : sw.parameters) {
        std::printf("  %-12s %8s %6s %8s %14s %14s\n", p.name.c_str(), "runs", "pass", "", "MSE mean deg^2", "MSE max deg^2");
        for (const auto& row : j["per_parameter"][p.name]) {
            const auto f = [&](const char* k) { return row[k].is_null() ? std::string("-") : sweep_number(std::round(row[k].get<double>() * 1e4) / 1e4); };
            std::printf("  %-12s %8d %6d %8s %14s %14s\n", sweep_number(row["value"].get<double>()).c_str(),
                        row["runs"].get<int>(), row["passed"].get<int>(), "", f("mse_attitude_deg2_mean").c_str(),
                        f("mse_attitude_deg2_max").c_str());
        }
    }
    std::printf("  pass rate %d / %d%s\n", j["passed"].get<int>(), j["runs"].get<int>(), j.contains("cause") ? " (interrupted)" : "");
    if (j.contains("worst")) {
        std::printf("  worst: run %04d, attitude MSE %.4f deg^2\n", j["worst"]["run"].get<int>(), j["worst"]["mse_attitude_deg2"].get<double>());
    }
    for (const auto& c : j["attempts"]["cut_short"]) {
        std::printf("  chunk %ld: an attempt on %s was cut short%s\n", c["chunk"].get<long>(), c["node"].get<std::string>().c_str(),
                    c.contains("then_on") ? (", then flown on " + c["then_on"].get<std::string>()).c_str() : "");
    }
    std::printf("  verdict: %s (exit %d)\n  outputs: %s/{sweep_summary.json,sweep.csv,results.db,runs/}\n  report: %s/sweep_report.html\n",
                j["verdict"].get<std::string>().c_str(), j["exit_code"].get<int>(), out_abs.c_str(), out_abs.c_str());
}

// The runs without a result, where their chunk's log is, and how to run
// exactly those chunks again.
void report_missing(const std::string& dir, const Manifest& m, const std::vector<long>& missing, const std::vector<long>& chunks) {
    std::fprintf(stderr, "hilbench sweep-aggregate: %zu of %ld runs have no result:\n", missing.size(), m.runs);
    std::size_t shown = 0;
    for (long i : missing) {
        if (++shown > 50) {
            std::fprintf(stderr, "  ... and %zu more (sweep_summary.json: missing_runs)\n", missing.size() - 50);
            break;
        }
        const long k = i / m.chunk_size;
        const std::string log = dir + "/slurm/chunk-" + std::to_string(k) + ".out";
        std::error_code ec;
        std::fprintf(stderr, "  run %s: chunk %ld (array task %ld)%s%s\n", run_name(i).c_str(), k, k,
                     fs::exists(log, ec) ? ", log " : "", fs::exists(log, ec) ? log.c_str() : "");
    }
    std::string array;
    for (long k : chunks) array += (array.empty() ? "" : ",") + std::to_string(k);
    std::fprintf(stderr, "run exactly those chunks again (finished runs are skipped), then aggregate:\n");
    std::error_code ec;
    if (fs::exists(dir + "/slurm/chunk.sh", ec)) {
        std::fprintf(stderr, "  sbatch --array=%s %s/slurm/chunk.sh\n", array.c_str(), dir.c_str());
    }
    std::fprintf(stderr, "  or here, every chunk's missing runs: hilbench sweep-run-chunk %s\n", dir.c_str());
    for (std::size_t n = 0; n < chunks.size() && n < 10; ++n) {
        std::fprintf(stderr, "  or one chunk: hilbench sweep-run-chunk %s --chunk %ld\n", dir.c_str(), chunks[n]);
    }
    std::fprintf(stderr, "  hilbench sweep-aggregate %s\n", dir.c_str());
}

// How an engine ran the campaign, for sweep_summary.json.
struct EngineFacts {
    std::string engine = "campaign";
    bool interrupted = false;
    double t0 = 0, prepare_s = 0, runs_s = 0;
};

// The counts, the worst run and the verdict, from results.db.
json outcome(const Manifest& m, const ResultsDb& db, long missing, bool interrupted, std::string& error) {
    const auto count = [&](const char* where) {
        return static_cast<int>(db.scalar(std::string("SELECT count(*) FROM runs ") + where, error).value_or(0));
    };
    const int passed = count("WHERE exit_code = 0"), failed = count("WHERE exit_code = 1"), infra = count("WHERE exit_code >= 2");
    const int total = static_cast<int>(m.runs), incomplete = static_cast<int>(missing);
    const std::string verdict = interrupted || incomplete > 0 ? "incomplete" : (passed == total ? "pass" : "fail");
    const int exit_code = interrupted || incomplete > 0 ? 1 : infra > 0 ? 3 : failed > 0 ? 1 : 0;
    json j = {{"verdict", verdict}, {"exit_code", exit_code}, {"runs", total}, {"passed", passed}, {"failed", failed},
              {"infrastructure_errors", infra}, {"not_run", incomplete},
              {"pass_rate", total ? static_cast<double>(passed) / total : 0.0}};
    db.rows("WHERE mse_attitude_deg2 IS NOT NULL ORDER BY mse_attitude_deg2 DESC, run LIMIT 1", [&](const CampaignRow& r) {
        json params = json::object();
        for (std::size_t i = 0; i < m.sw.parameters.size(); ++i) params[m.sw.parameters[i].name] = r.values[i];
        j["worst"] = {{"run", r.run}, {"mse_attitude_deg2", *metric(r, metric_index("mse_attitude_deg2"))}, {"parameters", params},
                      {"seed", r.seed >= 0 ? json(r.seed) : json()}, {"verdict", r.verdict}};
    }, error);
    return j;
}

// Reads every result into results.db (one at a time), then writes sweep.csv,
// sweep_summary.json and sweep_report.html from it.
int aggregate_dir(const std::string& out, const Manifest& m, const SweepOptions& o, const EngineFacts& ef) {
    std::string error;
    ResultsDb db;
    if (!db.create(out + "/results.db", m.sw, error)) {
        std::fprintf(stderr, "hilbench sweep-aggregate: %s\n", error.c_str());
        return 3;
    }
    std::vector<long> missing, chunks;
    for (long i = 0; i < m.runs; ++i) {
        CampaignRow c;
        if (read_result(result_path(out, i), c) && c.run == i) {
            if (!db.add(c, error)) break;
            if (c.exit_code <= 1) continue;  // a broken run: counted, and its chunk is to be flown again
        } else {
            missing.push_back(i);
        }
        if (chunks.empty() || chunks.back() != i / m.chunk_size) chunks.push_back(i / m.chunk_size);
    }
    if (!error.empty() || !db.commit(error)) {
        std::fprintf(stderr, "hilbench sweep-aggregate: %s\n", error.c_str());
        return 3;
    }
    if (std::FILE* f = std::fopen((out + "/sweep.csv.part").c_str(), "w")) {
        std::fputs(csv_header(m.sw).c_str(), f);
        db.rows("ORDER BY run", [f](const CampaignRow& r) { csv_row(f, r); }, error);
        std::fclose(f);
        std::error_code ec;
        fs::rename(out + "/sweep.csv.part", out + "/sweep.csv", ec);
    }
    std::error_code ec;
    json j = {{"sweep", m.sw.name}, {"scenario", fs::absolute(m.sw.scenario_path).lexically_normal().string()}};
    j.update(outcome(m, db, static_cast<long>(missing.size()), ef.interrupted, error));
    j.update({{"workers", std::max(1, o.workers)}, {"interfaces", o.ifaces}, {"wall_s", clock::monotonic_s() - ef.t0},
              {"workers_kind", o.pool ? "pool" : "process per run"},
              {"keeper_pace", o.pool && pool::frugal_keepers(o) ? "frugal" : "prompt"}, {"cpus", process::usable_cpus()},
              {"phases", {{"prepare_s", ef.prepare_s}, {"runs_s", ef.runs_s}}},
              {"per_parameter", per_parameter(m.sw, db, error)},
              {"engine", fs::exists(out + "/slurm/jobs.json", ec) ? "slurm" : ef.engine}, {"chunk_size", m.chunk_size},
              {"chunks", m.chunks}, {"missing_runs", missing}, {"missing_chunks", chunks}, {"results_db", "results.db"},
              {"attempts", attempts_summary(out)}});
    if (ef.interrupted) j["cause"] = "interrupted";
    std::vector<std::string> names;
    for (const auto& p : m.sw.parameters) names.push_back(p.name);
    const std::vector<SweepRunRow> rows = report_rows(m, db, missing, error);
    if (!m.keep_all && !o.keep_all) prune_campaign(out, db, error);
    if (!db.finish(error) || !error.empty()) std::fprintf(stderr, "hilbench sweep-aggregate: %s\n", error.c_str());
    write_file_atomic(out + "/sweep_summary.json", j.dump(2) + "\n");
    fs::create_directories(out + "/plots", ec);
    std::string report_error;
    if (!write_sweep_report(out, j, names, rows, true, report_error)) std::fprintf(stderr, "hilbench sweep: %s\n", report_error.c_str());
    print_table(m.sw, j, out);
    int rc = j["exit_code"].get<int>();
    if (!missing.empty() || !chunks.empty()) {
        if (!missing.empty()) report_missing(out, m, missing, chunks);
        rc = std::max(rc, 1);
    }
    return rc;
}

// "" when dir may take a new sweep.
std::string refuse_existing(const std::string& dir) {
    std::error_code ec;
    if (fs::exists(dir + "/campaign.json", ec) || fs::exists(dir + "/sweep_summary.json", ec)) {
        return dir + " already holds a sweep; choose another --out";
    }
    if (!fs::is_empty(dir + "/runs", ec) && !ec) return dir + "/runs already holds runs; choose another --out";
    return "";
}

}  // namespace

long sweep_runs(const Sweep& sw) { return static_cast<long>(planned_runs(sw)); }

int plan_campaign(const Sweep& sw, const std::string& dir, long chunk_size, std::string& error, bool keep_all) {
    const std::string out = fs::absolute(dir).lexically_normal().string();
    if (error = refuse_existing(out); !error.empty()) return 2;
    std::error_code ec;
    RemoveOnExit undo({});
    if (!fs::exists(out, ec)) undo.paths.push_back(out);
    for (const char* sub : {"/results", "/attempts", "/runs"}) {
        if (!fs::is_directory(out + sub, ec)) undo.paths.push_back(out + sub);
        fs::create_directories(out + sub, ec);
        if (ec) {
            error = "cannot create " + out + sub + ": " + ec.message();
            return 3;
        }
    }
    undo.paths.insert(undo.paths.end(), {out + "/.plan-check", out + "/plan.csv"});
    try {
        check_grid(sw, out + "/.plan-check");
    } catch (const config::ConfigError& e) {
        error = e.what();
        return 2;
    }
    fs::remove_all(out + "/.plan-check", ec);
    const long n = sweep_runs(sw);
    chunk_size = std::clamp(chunk_size, 1L, std::max(1L, n));
    std::vector<long long> offsets;
    if (!write_plan_csv(sw, out + "/plan.csv", chunk_size, offsets)) {
        error = "cannot write " + out + "/plan.csv";
        return 3;
    }
    json names = json::array();
    for (const auto& p : sw.parameters) names.push_back(p.name);
    const json m = {{"format", kCampaignFormat}, {"sweep", sw.name}, {"sweep_file", fs::absolute(sw.path).lexically_normal().string()},
                    {"sweep_file_hash", text_hash(sw.path)}, {"scenario", sw.scenario_path}, {"runs", n},
                    {"chunk_size", chunk_size}, {"chunks", (n + chunk_size - 1) / chunk_size}, {"parameters", names},
                    {"keep_all", keep_all}, {"plan", "plan.csv"}, {"plan_offsets", offsets}};
    if (!write_file_atomic(out + "/campaign.json", m.dump() + "\n")) {
        error = "cannot write " + out + "/campaign.json";
        return 3;
    }
    undo.keep = true;
    return 0;
}

int run_campaign_chunk(const std::string& dir, long chunk, const SweepOptions& o, const std::atomic<bool>& stop) {
    const std::string out = fs::absolute(dir).lexically_normal().string();
    Manifest m;
    if (const std::string err = read_manifest(out, m); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep-run-chunk: %s\n", err.c_str());
        return 2;
    }
    if (chunk >= m.chunks) {
        std::fprintf(stderr, "hilbench sweep-run-chunk: --chunk %ld: the campaign has chunks 0 to %ld\n", chunk, m.chunks - 1);
        return 2;
    }
    const long from = chunk < 0 ? 0 : chunk, to = chunk < 0 ? m.chunks : chunk + 1;
    std::vector<pool::Worker> ws(o.pool ? static_cast<std::size_t>(std::max(1, o.workers)) : 0);
    pool::RunSource src(m.sw);
    if (!src.error().empty()) {
        std::fprintf(stderr, "hilbench sweep-run-chunk: %s\n", src.error().c_str());
        return 2;
    }
    int rc = 0;
    std::size_t done = 0;
    for (long k = from; k < to && !stop.load(); ++k) {
        const double t0 = clock::monotonic_s();
        const ChunkEnd e = fly_chunk(m, out, k, o, stop, ws, src, k + 1 < to, t0, done, k == from);
        if (!e.write_error.empty()) {
            // A manifest that does not match its sweep, or inputs that cannot be written.
            std::fprintf(stderr, "hilbench sweep-run-chunk: chunk %ld: %s\n", k, e.write_error.c_str());
            rc = 2;
            continue;
        }
        const long first = k * m.chunk_size;
        std::printf("chunk %ld: runs %ld-%ld, %zu of %zu finished (%s), %.1f s\n", k, first, first + static_cast<long>(e.runs) - 1,
                    e.finished, e.runs, e.failed ? "some failed" : "all passed", clock::monotonic_s() - t0);
        if (!e.complete || e.finished < e.runs || e.failed) rc = std::max(rc, 1);
    }
    for (auto& w : ws) {
        if (w.c.pid > 0) (void)w.reap();
    }
    return stop.load() ? 1 : rc;
}

int aggregate_campaign(const std::string& dir, const SweepOptions& o) {
    const std::string out = fs::absolute(dir).lexically_normal().string();
    Manifest m;
    if (const std::string err = read_manifest(out, m); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep-aggregate: %s\n", err.c_str());
        return 2;
    }
    EngineFacts ef;
    ef.t0 = clock::monotonic_s();
    return aggregate_dir(out, m, o, ef);
}

void validate_sweep_runs(const Sweep& sw) {
    char tmpl[] = "/tmp/hilbench-sweep-check.XXXXXX";
    const char* scratch = ::mkdtemp(tmpl);
    if (scratch == nullptr) throw config::ConfigError(sw.path, 0, 0, "", "cannot create a scratch folder to validate the runs");
    const RemoveOnExit cleanup({scratch});
    check_grid(sw, scratch);
}

int run_sweep(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop) {
    EngineFacts ef;
    ef.engine = "local";
    ef.t0 = clock::monotonic_s();
    const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
    if (const std::string err = refuse_existing(out); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep: %s\n", err.c_str());
        return 2;
    }
    if (o.pool && out.find_first_of("\t\n") != std::string::npos) {
        // The pooled workers take their jobs as tab-separated lines.
        std::fprintf(stderr, "hilbench sweep: --out %s: a tab or a newline in the path is not supported\n", o.out_dir.c_str());
        return 2;
    }
    // The workers start (exec, dynamic linking: 10-20 ms each) while the
    // grid is checked and the manifest written; they wait for their first job.
    std::vector<pool::Worker> ws(o.pool ? static_cast<std::size_t>(std::max(1, o.workers)) : 0);
    for (auto& w : ws) w.c = pool::start_worker(o, out);
    struct ReapWorkers {
        std::vector<pool::Worker>& ws;
        ~ReapWorkers() {
            for (auto& w : ws) {
                if (w.c.pid > 0) (void)w.reap();  // EOF on its job pipe ends it
            }
        }
    } reap_workers{ws};
    const long n = sweep_runs(sw);
    const long chunk = o.slurm.chunk_size > 0 ? o.slurm.chunk_size : default_chunk_size(n, kSlurmDefaultMaxArraySize);
    std::string err;
    if (const int rc = plan_campaign(sw, out, chunk, err, o.keep_all); rc != 0) {
        std::fprintf(stderr, "hilbench sweep: %s\n", err.c_str());
        return rc;
    }
    Manifest m;
    if (err = read_manifest(out, m); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep: %s\n", err.c_str());
        return 3;
    }
    const json running = {{"sweep", sw.name}, {"verdict", "incomplete"}, {"cause", "running"}, {"runs", n}};
    write_file_atomic(out + "/sweep_summary.json", running.dump(2) + "\n");
    std::size_t done = 0;
    double t_first = 0;
    pool::RunSource src(m.sw);
    if (!src.error().empty()) {
        std::fprintf(stderr, "hilbench sweep: %s\n", src.error().c_str());
        return 2;
    }
    for (long k = 0; k < m.chunks && !stop.load(); ++k) {
        const ChunkEnd e = fly_chunk(m, out, k, o, stop, ws, src, k + 1 < m.chunks, ef.t0, done, k == 0);
        if (t_first == 0) t_first = e.t_first_s;
        if (!e.write_error.empty()) {
            std::fprintf(stderr, "hilbench sweep: %s\n", e.write_error.c_str());
            ef.interrupted = true;
            break;
        }
    }
    ef.interrupted = ef.interrupted || stop.load();
    if (t_first == 0) t_first = clock::monotonic_s();
    ef.prepare_s = t_first - ef.t0;
    ef.runs_s = clock::monotonic_s() - t_first;
    return aggregate_dir(out, m, o, ef);
}

}  // namespace hilbench::bench
