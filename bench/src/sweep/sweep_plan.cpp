#include "sweep/sweep_plan.hpp"

#include "hilbench/bench/scenario.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace hilbench::bench {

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

std::string sweep_number(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

long long planned_runs(const Sweep& sw) {
    long long n = 1;
    for (const auto& p : sw.parameters) n *= static_cast<long long>(p.values.size());
    return n * std::max(sw.mc_runs, 1);
}

void plan_point(const Sweep& sw, long long index, std::vector<double>& values, long long& seed) {
    const long long mc = std::max(sw.mc_runs, 1);
    auto rest = static_cast<std::size_t>(index / mc);
    values.clear();
    for (const auto& p : sw.parameters) {
        values.push_back(p.values[rest % p.values.size()]);
        rest /= p.values.size();
    }
    seed = sw.mc_runs > 0 ? sw.mc_first_seed + index % mc : -1;
}

PlannedRun plan_run(const Sweep& sw, const YAML::Node& base_sc, const YAML::Node& base_gains, long long index) {
    PlannedRun r;
    r.index = static_cast<int>(index);
    plan_point(sw, index, r.values, r.seed);
    r.scenario = YAML::Clone(base_sc);
    r.gains = YAML::Clone(base_gains);
    for (std::size_t i = 0; i < sw.parameters.size(); ++i) {
        for (const auto& t : sw.parameters[i].set) {
            YAML::Node n;
            walk(t.in_gains ? r.gains : r.scenario, t.path, n);
            n = sweep_number(r.values[i]);  // as written, not at 17 digits
        }
    }
    if (r.seed >= 0) {
        for (std::size_t j = 0; j < sw.mc_seeds.size(); ++j) {
            YAML::Node n;
            walk(sw.mc_seeds[j].in_gains ? r.gains : r.scenario, sw.mc_seeds[j].path, n);
            n = r.seed + static_cast<long long>(kSeedKeyStride) * static_cast<long long>(j);
        }
    }
    return r;
}


}  // namespace hilbench::bench
