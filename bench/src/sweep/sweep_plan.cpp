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

std::vector<PlannedRun> plan_runs(const Sweep& sw, const YAML::Node& base_sc, const YAML::Node& base_gains) {
    std::vector<PlannedRun> runs;
    std::size_t grid = 1;
    for (const auto& p : sw.parameters) grid *= p.values.size();
    const int mc = std::max(sw.mc_runs, 1);
    for (std::size_t g = 0; g < grid; ++g) {
        for (int m = 0; m < mc; ++m) {
            PlannedRun r;
            r.index = static_cast<int>(runs.size());
            r.scenario = YAML::Clone(base_sc);
            r.gains = YAML::Clone(base_gains);
            std::size_t rest = g;
            for (const auto& p : sw.parameters) {
                const double v = p.values[rest % p.values.size()];
                rest /= p.values.size();
                r.values.push_back(v);
                for (const auto& t : p.set) {
                    YAML::Node n;
                    walk(t.in_gains ? r.gains : r.scenario, t.path, n);
                    n = sweep_number(v);  // as written, not at 17 digits
                }
            }
            if (sw.mc_runs > 0) {
                r.seed = sw.mc_first_seed + m;
                for (std::size_t j = 0; j < sw.mc_seeds.size(); ++j) {
                    YAML::Node n;
                    walk(sw.mc_seeds[j].in_gains ? r.gains : r.scenario, sw.mc_seeds[j].path, n);
                    n = r.seed + static_cast<long long>(kSeedKeyStride) * static_cast<long long>(j);
                }
            }
            runs.push_back(std::move(r));
        }
    }
    return runs;
}

}  // namespace hilbench::bench
