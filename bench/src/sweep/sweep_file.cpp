// Sweep files: the grid and Monte Carlo parts, validated against the base
// scenario and its gains file (every target must name a scalar key there).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/sweep_file.hpp"
#include "run_name.hpp"
#include "hilbench/config/config_error.hpp"
#include "sweep/sweep_plan.hpp"

namespace hilbench::bench {
namespace {

namespace fs = std::filesystem;
using config::error_at;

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

struct Bases {
    const std::string& file;
    const std::string& scenario_path;
    const std::string& gains_path;
    YAML::Node scenario, gains;
    void check(const YAML::Node& where, const SweepTarget& t) const {
        YAML::Node n;
        if (!walk(t.in_gains ? gains : scenario, t.path, n)) {
            throw error_at(where, file, "set", "'" + target_text(t) + "' is not a scalar key of " +
                                                   (t.in_gains ? gains_path : scenario_path));
        }
    }
};

using config::Key;
using config::KeyTable;
using config::ValueKind;

// The keys of a sweep file: the loader reads through these tables and
// `hilbench schema sweep` publishes them.
constexpr Key kParameterKeys[] = {
    {"name", ValueKind::kString, "", 0, 0, true, 0, "the parameter's name (a column of sweep.csv)"},
    {"set", ValueKind::kStrings, "", 0, 0, true, 0,
     "the keys it sets: scenario:PATH or gains:PATH, dots between parts, numbers index lists"},
    {"values", ValueKind::kNumbers, "", 0, 0, true, 0, "its values (the grid is the product of every parameter's)"},
};
constexpr KeyTable kParameterTable = config::key_table("a sweep parameter", kParameterKeys);
constexpr Key kMonteCarloKeys[] = {
    {"runs", ValueKind::kInteger, "runs", 1, 1000000, true, 0, "runs per grid point"},
    {"first_seed", ValueKind::kInteger, "", 0, 1e9, false, 1, "the first run's seed; run k gets first_seed + k"},
    {"seeds", ValueKind::kStrings, "", 0, 0, true, 0,
     "the seed keys it sets (scenario:PATH); key j gets the run's seed + 1000003 j"},
};
constexpr KeyTable kMonteCarloTable = config::key_table("monte_carlo", kMonteCarloKeys);
constexpr Key kSlurmKeys[] = {
    {"partition", ValueKind::kString, "", 0, 0, false, 0, "sbatch --partition"},
    {"time", ValueKind::kString, "", 0, 0, false, 0, "sbatch --time, per chunk"},
    {"cpus_per_task", ValueKind::kInteger, "CPUs", 1, 256, false, 2, "sbatch --cpus-per-task, and each chunk's workers"},
    {"licenses", ValueKind::kString, "", 0, 0, false, 0, "sbatch --licenses, e.g. board:1"},
    {"chunk_size", ValueKind::kInteger, "runs", 1, 1e8, false, 0, "runs per array task (default: chosen)"},
    {"sbatch_args", ValueKind::kStrings, "", 0, 0, false, 0, "more sbatch options, as sbatch takes them"},
};
constexpr KeyTable kSlurmTable = config::key_table("slurm", kSlurmKeys);
constexpr Key kSweepKeys[] = {
    {"sweep", ValueKind::kString, "", 0, 0, true, 0, "the sweep's name (its output folder's)"},
    {"description", ValueKind::kString, "", 0, 0, false, 0, "what the sweep shows"},
    {"scenario", ValueKind::kFile, "", 0, 0, true, 0, "the base scenario"},
    {"parameters", ValueKind::kList, "", 0, 0, false, 0, "the grid", nullptr, &kParameterTable},
    {"monte_carlo", ValueKind::kMapping, "", 0, 0, false, 0, "seeds per grid point", nullptr, &kMonteCarloTable},
    {"slurm", ValueKind::kMapping, "", 0, 0, false, 0, "--engine slurm's defaults (an option on the command line wins)",
     nullptr, &kSlurmTable},
};
constexpr KeyTable kSweepTable = config::key_table("a sweep file", kSweepKeys);

SweepParameter read_parameter(const YAML::Node& p, const Bases& b) {
    const std::string& path = b.file;
    config::reject_unknown_keys(p, kParameterTable, path);
    SweepParameter sp;
    sp.name = config::read_string(p, "name", "", true, path);
    const YAML::Node set = p["set"];
    if (!set || !set.IsSequence() || set.size() == 0) throw error_at(set ? set : p, path, "set", "expected a non-empty list of targets");
    for (const auto& t : set) {
        sp.set.push_back(parse_target(t, path));
        b.check(t, sp.set.back());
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
        sp.value_marks.push_back({v.Mark().line + 1, v.Mark().column + 1});
    }
    return sp;
}

void read_monte_carlo(const YAML::Node& mc, const Bases& b, Sweep& sw) {
    const std::string& path = b.file;
    config::reject_unknown_keys(mc, kMonteCarloTable, path);
    sw.mc_runs = static_cast<int>(config::read_integer(mc, config::number_spec(kMonteCarloTable, "runs"), path));
    sw.mc_first_seed =
        static_cast<long long>(config::read_integer(mc, config::number_spec(kMonteCarloTable, "first_seed"), path));
    const YAML::Node seeds = mc["seeds"];
    if (!seeds || !seeds.IsSequence() || seeds.size() == 0) throw error_at(seeds ? seeds : mc, path, "seeds", "expected a non-empty list of seed targets");
    for (const auto& t : seeds) {
        sw.mc_seeds.push_back(parse_target(t, path));
        b.check(t, sw.mc_seeds.back());
    }
}

void read_slurm(const YAML::Node& sl, const std::string& path, Sweep& sw) {
    if (!sl.IsMap()) throw error_at(sl, path, "slurm", "expected a mapping {partition, time, cpus_per_task, ...}");
    config::reject_unknown_keys(sl, kSlurmTable, path);
    sw.slurm.partition = config::read_string(sl, "partition", "", false, path);
    sw.slurm.time_limit = config::read_string(sl, "time", "", false, path);
    sw.slurm.licenses = config::read_string(sl, "licenses", "", false, path);
    if (sl["cpus_per_task"]) {
        sw.slurm.cpus_per_task = static_cast<int>(config::read_integer(sl, config::number_spec(kSlurmTable, "cpus_per_task"), path));
    }
    if (sl["chunk_size"]) sw.slurm.chunk_size = static_cast<long>(config::read_integer(sl, config::number_spec(kSlurmTable, "chunk_size"), path));
    if (const YAML::Node a = sl["sbatch_args"]) {
        if (!a.IsSequence() || a.size() == 0) throw error_at(a, path, "sbatch_args", "expected a non-empty list of strings");
        for (const auto& x : a) {
            if (!x.IsScalar()) throw error_at(x, path, "sbatch_args", "expected a string");
            sw.slurm.sbatch_args.push_back(x.Scalar());
        }
    }
}

}  // namespace

const config::KeyTable& sweep_keys() { return kSweepTable; }

Sweep load_sweep(const std::string& path) {
    const YAML::Node root = config::load_yaml_file(path);
    if (!root.IsMap()) throw error_at(root, path, "(top level)", "expected a mapping with sweep:, scenario: ...");
    config::reject_unknown_keys(root, kSweepTable, path);
    Sweep sw;
    sw.path = path;
    sw.name = read_run_name(root, "sweep", path);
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
    const Bases bases{path, sw.scenario_path, s.gains_path, config::load_yaml_file(sw.scenario_path),
                      config::load_yaml_file(s.gains_path)};
    long long total = 1;
    if (const YAML::Node ps = root["parameters"]) {
        if (!ps.IsSequence()) throw error_at(ps, path, "parameters", "expected a list of {name, set, values}");
        for (const auto& p : ps) {
            sw.parameters.push_back(read_parameter(p, bases));
            total *= static_cast<long long>(sw.parameters.back().values.size());
        }
    }
    if (const YAML::Node mc = root["monte_carlo"]) {
        read_monte_carlo(mc, bases, sw);
        sw.mc_mark = {mc.Mark().line + 1, mc.Mark().column + 1};
        total *= sw.mc_runs;
    }
    if (sw.parameters.empty() && sw.mc_runs == 0) throw error_at(root, path, "parameters", "a sweep needs parameters, monte_carlo or both");
    if (const YAML::Node sl = root["slurm"]) read_slurm(sl, path, sw);
    if (total > 1000000) throw error_at(root, path, "parameters", "the grid has " + std::to_string(total) + " runs; at most 1000000");
    return sw;
}

}  // namespace hilbench::bench
