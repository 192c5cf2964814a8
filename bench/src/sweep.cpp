#include "hilbench/bench/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/plant_model/config_error.hpp"

extern char** environ;

namespace hilbench::bench {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::error_at;

double mono_s() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

SweepTarget parse_target(const YAML::Node& n, const std::string& file) {
    if (!n.IsScalar()) throw error_at(n, file, "set", "expected a string like gains:smc.roll.K1 or scenario:sensors.seed");
    const auto text = n.as<std::string>();
    SweepTarget t;
    std::string rest;
    if (text.rfind("gains:", 0) == 0) {
        t.in_gains = true;
        rest = text.substr(6);
    } else if (text.rfind("scenario:", 0) == 0) {
        rest = text.substr(9);
    } else {
        throw error_at(n, file, "set", "expected a target starting with gains: or scenario:, got '" + text + "'");
    }
    std::size_t start = 0;
    while (start <= rest.size()) {
        const std::size_t dot = rest.find('.', start);
        const std::string part = rest.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty()) throw error_at(n, file, "set", "empty part in key path '" + text + "'");
        t.path.push_back(part);
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    // The file names, and the run's identity, are the sweep's to set.
    if (!t.in_gains && (t.path[0] == "vehicle" || t.path[0] == "controller" || t.path[0] == "name")) {
        throw error_at(n, file, "set", "'" + t.path[0] + "' cannot be swept");
    }
    return t;
}

// Walks a key path; numeric parts index sequences. Returns an invalid node
// when the path does not exist.
bool walk(YAML::Node root, const std::vector<std::string>& path, YAML::Node& out) {
    YAML::Node cur = root;
    for (const auto& part : path) {
        YAML::Node next;
        if (cur.IsSequence()) {
            char* end = nullptr;
            const unsigned long idx = std::strtoul(part.c_str(), &end, 10);
            if (end == part.c_str() || *end != '\0' || idx >= cur.size()) return false;
            next.reset(cur[idx]);
        } else if (cur.IsMap()) {
            if (!cur[part]) return false;
            next.reset(cur[part]);
        } else {
            return false;
        }
        cur.reset(next);
    }
    if (!cur.IsScalar()) return false;
    out.reset(cur);
    return true;
}

std::string target_text(const SweepTarget& t) {
    std::string s = t.in_gains ? "gains:" : "scenario:";
    for (std::size_t i = 0; i < t.path.size(); ++i) s += (i ? "." : "") + t.path[i];
    return s;
}

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

struct RunSpec {
    int index = 0;
    std::string dir;
    std::vector<double> values;  // one per parameter
    long long seed = -1;         // Monte Carlo base seed, -1 without
    pid_t pid = -1;
    std::string iface;
    int exit_code = -1;
    nlohmann::json summary;
};

}  // namespace

Sweep load_sweep(const std::string& path) {
    const YAML::Node root = config::load_yaml_file(path);
    if (!root.IsMap()) throw error_at(root, path, "(top level)", "expected a mapping with sweep:, scenario: ...");
    static const char* const keys[] = {"sweep", "description", "scenario", "parameters", "monte_carlo", nullptr};
    config::reject_unknown_keys(root, keys, path, "a sweep file");
    Sweep sw;
    sw.path = path;
    sw.name = config::read_string(root, "sweep", "", true, path);
    if (!is_safe_run_name(sw.name)) {
        throw error_at(root["sweep"], path, "sweep", "expected 1-64 characters from A-Z a-z 0-9 _ - . , not starting with '.'");
    }
    sw.description = config::read_string(root, "description", "", false, path);
    const std::string base = config::read_string(root, "scenario", "", true, path);
    const fs::path resolved = fs::path(base).is_absolute() ? fs::path(base) : fs::path(path).parent_path() / base;
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
        throw error_at(root["scenario"], path, "scenario", "expected an existing scenario file; " + resolved.string() + " is not one");
    }
    sw.scenario_path = resolved.lexically_normal().string();
    // The base must be a valid scenario in its own right.
    const Scenario s = load_scenario(sw.scenario_path);
    const YAML::Node base_sc = config::load_yaml_file(sw.scenario_path);
    const YAML::Node base_gains = config::load_yaml_file(s.gains_path);
    auto check_target = [&](const YAML::Node& where, const SweepTarget& t) {
        YAML::Node n;
        if (!walk(t.in_gains ? base_gains : base_sc, t.path, n)) {
            throw error_at(where, path, "set", "'" + target_text(t) + "' is not a scalar key of " +
                                                   (t.in_gains ? s.gains_path : sw.scenario_path));
        }
    };
    long long total = 1;
    if (const YAML::Node ps = root["parameters"]) {
        if (!ps.IsSequence()) throw error_at(ps, path, "parameters", "expected a list of {name, set, values}");
        for (const auto& p : ps) {
            static const char* const pkeys[] = {"name", "set", "values", nullptr};
            config::reject_unknown_keys(p, pkeys, path, "a sweep parameter");
            SweepParameter sp;
            sp.name = config::read_string(p, "name", "", true, path);
            const YAML::Node set = p["set"];
            if (!set || !set.IsSequence() || set.size() == 0) throw error_at(set ? set : p, path, "set", "expected a non-empty list of targets");
            for (const auto& t : set) {
                sp.set.push_back(parse_target(t, path));
                check_target(t, sp.set.back());
            }
            const YAML::Node vals = p["values"];
            if (!vals || !vals.IsSequence() || vals.size() == 0) throw error_at(vals ? vals : p, path, "values", "expected a non-empty list of numbers");
            for (const auto& v : vals) {
                double x = 0;
                try {
                    x = v.as<double>();
                } catch (const YAML::Exception&) {
                    throw error_at(v, path, "values", "expected a number");
                }
                if (!std::isfinite(x)) throw error_at(v, path, "values", "expected a finite number");
                sp.values.push_back(x);
            }
            total *= static_cast<long long>(sp.values.size());
            sw.parameters.push_back(std::move(sp));
        }
    }
    if (const YAML::Node mc = root["monte_carlo"]) {
        static const char* const mkeys[] = {"runs", "first_seed", "seeds", nullptr};
        config::reject_unknown_keys(mc, mkeys, path, "monte_carlo");
        sw.mc_runs = static_cast<int>(config::read_number(mc, {"runs", "runs", 1, 10000, true, 0}, path));
        sw.mc_first_seed = static_cast<long long>(config::read_number(mc, {"first_seed", "", 0, 1e9, false, 1}, path));
        const YAML::Node seeds = mc["seeds"];
        if (!seeds || !seeds.IsSequence() || seeds.size() == 0) throw error_at(seeds ? seeds : mc, path, "seeds", "expected a non-empty list of seed targets");
        for (const auto& t : seeds) {
            sw.mc_seeds.push_back(parse_target(t, path));
            check_target(t, sw.mc_seeds.back());
        }
        total *= sw.mc_runs;
    }
    if (sw.parameters.empty() && sw.mc_runs == 0) throw error_at(root, path, "parameters", "a sweep needs parameters, monte_carlo or both");
    if (total > 10000) throw error_at(root, path, "parameters", "the grid has " + std::to_string(total) + " runs; at most 10000");
    return sw;
}

int run_sweep(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop) {
    const double t0 = mono_s();
    std::error_code ec;
    if (fs::exists(fs::path(o.out_dir) / "sweep_summary.json", ec)) {
        std::fprintf(stderr, "hilbench sweep: %s already holds a sweep; choose another --out\n", o.out_dir.c_str());
        return 2;
    }
    fs::create_directories(fs::path(o.out_dir) / "runs", ec);
    if (ec) {
        std::fprintf(stderr, "hilbench sweep: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
        return 2;
    }
    const std::string out_abs = fs::absolute(o.out_dir).lexically_normal().string();
    const Scenario base = load_scenario(sw.scenario_path);
    const YAML::Node base_sc = config::load_yaml_file(sw.scenario_path);
    const YAML::Node base_gains = config::load_yaml_file(base.gains_path);

    // --- generate and validate every run before any starts ---------------
    std::vector<RunSpec> runs;
    std::size_t grid = 1;
    for (const auto& p : sw.parameters) grid *= p.values.size();
    const int mc = std::max(sw.mc_runs, 1);
    for (std::size_t g = 0; g < grid; ++g) {
        for (int m = 0; m < mc; ++m) {
            RunSpec r;
            r.index = static_cast<int>(runs.size());
            char dir[32];
            std::snprintf(dir, sizeof dir, "%04d", r.index);
            r.dir = out_abs + "/runs/" + dir;
            YAML::Node sc = YAML::Clone(base_sc);
            YAML::Node gn = YAML::Clone(base_gains);
            std::size_t rest = g;
            for (const auto& p : sw.parameters) {
                const double v = p.values[rest % p.values.size()];
                rest /= p.values.size();
                r.values.push_back(v);
                for (const auto& t : p.set) {
                    YAML::Node n;
                    walk(t.in_gains ? gn : sc, t.path, n);
                    n = num(v);  // as written, not at 17 digits
                }
            }
            if (sw.mc_runs > 0) {
                r.seed = sw.mc_first_seed + m;
                for (std::size_t j = 0; j < sw.mc_seeds.size(); ++j) {
                    YAML::Node n;
                    walk(sw.mc_seeds[j].in_gains ? gn : sc, sw.mc_seeds[j].path, n);
                    // Distinct streams per target: seeds far apart.
                    n = r.seed + 1'000'003LL * static_cast<long long>(j);
                }
            }
            fs::create_directories(r.dir, ec);
            sc["name"] = base.name + "_" + dir;
            sc["vehicle"] = fs::absolute(base.vehicle_path).lexically_normal().string();
            sc["controller"]["gains"] = r.dir + "/gains.yaml";
            {
                std::ofstream f(r.dir + "/gains.yaml");
                f << "# generated by hilbench sweep " << sw.name << " from " << base.gains_path << "\n" << gn << "\n";
                std::ofstream s(r.dir + "/scenario.yaml");
                s << "# generated by hilbench sweep " << sw.name << " from " << sw.scenario_path << "\n" << sc << "\n";
                if (!f || !s) {
                    std::fprintf(stderr, "hilbench sweep: cannot write the inputs in %s\n", r.dir.c_str());
                    return 2;
                }
            }
            try {
                (void)load_scenario(r.dir + "/scenario.yaml");
            } catch (const ConfigError& e) {
                std::fprintf(stderr, "hilbench sweep: run %d is not a valid scenario: %s\n", r.index, e.what());
                return 2;
            }
            runs.push_back(std::move(r));
        }
    }

    // --- the aggregate CSV, written as runs finish -------------------------
    std::FILE* csv = std::fopen((out_abs + "/sweep.csv").c_str(), "w");
    if (csv == nullptr) {
        std::fprintf(stderr, "hilbench sweep: cannot write %s/sweep.csv\n", out_abs.c_str());
        return 2;
    }
    std::fprintf(csv, "run");
    for (const auto& p : sw.parameters) std::fprintf(csv, ",%s", p.name.c_str());
    std::fprintf(csv, ",seed,iface,exit_code,verdict,mse_roll_deg2,mse_pitch_deg2,mse_attitude_deg2,max_motor_cmd,"
                      "deadline_misses,lost_frames,cycles,wall_s,cause\n");
    std::fflush(csv);
    auto write_incomplete = [&](const char* why) {
        const nlohmann::json j = {{"sweep", sw.name}, {"verdict", "incomplete"}, {"cause", why}, {"runs", runs.size()}};
        std::ofstream(out_abs + "/sweep_summary.json") << j.dump(2) << "\n";
    };
    write_incomplete("running");

    // --- dispatch -------------------------------------------------------
    const int workers = std::max(1, o.workers);
    std::vector<int> slot_run(static_cast<std::size_t>(workers), -1);
    std::size_t next = 0, done = 0;
    double next_progress = mono_s() + 2;
    bool interrupted = false;
    auto start = [&](std::size_t slot) {
        RunSpec& r = runs[next];
        r.iface = o.ifaces[slot % o.ifaces.size()];
        std::vector<std::string> args{o.hilbench_exe, "run", r.dir + "/scenario.yaml", "--iface", r.iface, "--out",
                                      r.dir, "--quiet", "--no-plots"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        const std::string console = r.dir + "/console.txt";
        posix_spawn_file_actions_addopen(&fa, 1, console.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        const int rc = posix_spawn(&r.pid, o.hilbench_exe.c_str(), &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) {
            r.pid = -1;
            r.exit_code = 3;
            return false;
        }
        slot_run[slot] = static_cast<int>(next);
        ++next;
        return true;
    };
    auto finish = [&](RunSpec& r, int status) {
        r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 3;
        std::ifstream f(r.dir + "/summary.json");
        try {
            f >> r.summary;
        } catch (const nlohmann::json::exception&) {
            r.summary = nlohmann::json::object();
        }
        auto metric = [&](const char* a, const char* b = nullptr) -> std::string {
            try {
                const auto& m = r.summary.at("metrics");
                const auto& v = b ? m.at(a).at(b) : m.at(a);
                return v.is_number() ? num(v.get<double>()) : "";
            } catch (const nlohmann::json::exception&) {
                return "";
            }
        };
        std::string cause = r.summary.value("cause", std::string());
        std::replace(cause.begin(), cause.end(), ',', ';');
        std::replace(cause.begin(), cause.end(), '\n', ' ');
        std::fprintf(csv, "%d", r.index);
        for (double v : r.values) std::fprintf(csv, ",%s", num(v).c_str());
        std::fprintf(csv, ",%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", r.seed >= 0 ? std::to_string(r.seed).c_str() : "",
                     r.iface.c_str(), r.exit_code, r.summary.value("verdict", std::string("incomplete")).c_str(),
                     metric("mse_deg2", "roll").c_str(), metric("mse_deg2", "pitch").c_str(),
                     metric("mse_deg2", "attitude").c_str(), metric("max_motor_cmd").c_str(),
                     metric("deadline_misses").c_str(), metric("lost_frames").c_str(), metric("cycles").c_str(),
                     metric("wall_s").c_str(), cause.c_str());
        std::fflush(csv);
        ++done;
    };
    while (done < runs.size()) {
        if (stop.load() && !interrupted) {
            interrupted = true;
            for (int s : slot_run) {
                if (s >= 0) ::kill(runs[static_cast<std::size_t>(s)].pid, SIGTERM);
            }
        }
        for (std::size_t slot = 0; slot < slot_run.size() && !interrupted; ++slot) {
            if (slot_run[slot] < 0 && next < runs.size()) {
                if (!start(slot)) {
                    std::fprintf(stderr, "hilbench sweep: cannot start %s\n", o.hilbench_exe.c_str());
                    finish(runs[next], 3 << 8);
                    ++next;
                }
            }
        }
        bool any_running = false;
        for (std::size_t slot = 0; slot < slot_run.size(); ++slot) {
            if (slot_run[slot] < 0) continue;
            any_running = true;
            RunSpec& r = runs[static_cast<std::size_t>(slot_run[slot])];
            int st = 0;
            if (::waitpid(r.pid, &st, WNOHANG) == r.pid) {
                finish(r, st);
                slot_run[slot] = -1;
            }
        }
        if (interrupted && !any_running) break;
        if (o.progress && mono_s() > next_progress) {
            next_progress = mono_s() + 2;
            const double el = mono_s() - t0;
            std::fprintf(stderr, "[sweep] %zu / %zu runs done, %d running, %.0f s elapsed%s\n", done, runs.size(),
                         static_cast<int>(std::count_if(slot_run.begin(), slot_run.end(), [](int s) { return s >= 0; })),
                         el, done > 0 ? (", about " + num(std::round(el / static_cast<double>(done) *
                                                               static_cast<double>(runs.size() - done))) + " s left").c_str()
                                      : "");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::fclose(csv);

    // --- aggregate ------------------------------------------------------
    int passed = 0, failed = 0, infra = 0, incomplete = 0;
    const RunSpec* worst = nullptr;
    auto mse_of = [](const RunSpec& r) {
        try {
            return r.summary.at("metrics").at("mse_deg2").at("attitude").get<double>();
        } catch (const nlohmann::json::exception&) {
            return std::nan("");
        }
    };
    for (const auto& r : runs) {
        if (r.exit_code == 0) ++passed;
        else if (r.exit_code == 1) ++failed;
        else if (r.exit_code < 0) ++incomplete;
        else ++infra;
        if (r.exit_code >= 0 && std::isfinite(mse_of(r)) && (worst == nullptr || mse_of(r) > mse_of(*worst))) worst = &r;
    }
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t pi = 0; pi < sw.parameters.size(); ++pi) {
        const auto& p = sw.parameters[pi];
        nlohmann::json rows = nlohmann::json::array();
        for (double v : p.values) {
            double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
            int n = 0, np = 0;
            for (const auto& r : runs) {
                if (r.values.size() <= pi || r.values[pi] != v || r.exit_code < 0) continue;
                const double x = mse_of(r);
                if (r.exit_code == 0) ++np;
                if (!std::isfinite(x)) continue;
                sum += x;
                lo = std::min(lo, x);
                hi = std::max(hi, x);
                ++n;
            }
            rows.push_back({{"value", v}, {"runs", n}, {"passed", np},
                            {"mse_attitude_deg2_mean", n ? nlohmann::json(sum / n) : nlohmann::json()},
                            {"mse_attitude_deg2_min", n ? nlohmann::json(lo) : nlohmann::json()},
                            {"mse_attitude_deg2_max", n ? nlohmann::json(hi) : nlohmann::json()}});
        }
        per[p.name] = rows;
    }
    const int total = static_cast<int>(runs.size());
    const std::string verdict = interrupted || incomplete > 0 ? "incomplete" : (passed == total ? "pass" : "fail");
    const int exit_code = interrupted ? 1 : infra > 0 ? 3 : failed > 0 ? 1 : 0;
    nlohmann::json j = {{"sweep", sw.name},
                        {"scenario", sw.scenario_path},
                        {"verdict", verdict},
                        {"exit_code", exit_code},
                        {"runs", total},
                        {"passed", passed},
                        {"failed", failed},
                        {"infrastructure_errors", infra},
                        {"not_run", incomplete},
                        {"pass_rate", total ? static_cast<double>(passed) / total : 0.0},
                        {"workers", workers},
                        {"interfaces", o.ifaces},
                        {"wall_s", mono_s() - t0},
                        {"per_parameter", per}};
    if (worst != nullptr) {
        nlohmann::json params = nlohmann::json::object();
        for (std::size_t i = 0; i < sw.parameters.size(); ++i) params[sw.parameters[i].name] = worst->values[i];
        j["worst"] = {{"run", worst->index}, {"mse_attitude_deg2", mse_of(*worst)}, {"parameters", params},
                      {"seed", worst->seed >= 0 ? nlohmann::json(worst->seed) : nlohmann::json()},
                      {"verdict", worst->summary.value("verdict", std::string("incomplete"))}};
    }
    if (interrupted) j["cause"] = "interrupted";
    std::ofstream(out_abs + "/sweep_summary.json") << j.dump(2) << "\n";

    std::printf("\nsweep %s: %d runs, %d workers (%s), %.1f s\n", sw.name.c_str(), total, workers,
                o.ifaces.size() == 1 ? o.ifaces[0].c_str() : "one interface each", mono_s() - t0);
    for (std::size_t pi = 0; pi < sw.parameters.size(); ++pi) {
        std::printf("  %-12s %8s %6s %8s %14s %14s\n", sw.parameters[pi].name.c_str(), "runs", "pass", "", "MSE mean deg^2",
                    "MSE max deg^2");
        for (const auto& row : per[sw.parameters[pi].name]) {
            const auto f = [&](const char* k) { return row[k].is_null() ? std::string("-") : num(std::round(row[k].get<double>() * 1e4) / 1e4); };
            std::printf("  %-12s %8d %6d %8s %14s %14s\n", num(row["value"].get<double>()).c_str(), row["runs"].get<int>(),
                        row["passed"].get<int>(), "", f("mse_attitude_deg2_mean").c_str(), f("mse_attitude_deg2_max").c_str());
        }
    }
    std::printf("  pass rate %d / %d%s\n", passed, total, interrupted ? " (interrupted)" : "");
    if (worst != nullptr) std::printf("  worst: run %04d, attitude MSE %.4f deg^2\n", worst->index, mse_of(*worst));
    std::printf("  verdict: %s (exit %d)\n  outputs: %s/{sweep_summary.json,sweep.csv,runs/}\n", verdict.c_str(), exit_code,
                out_abs.c_str());
    return exit_code;
}

}  // namespace hilbench::bench
