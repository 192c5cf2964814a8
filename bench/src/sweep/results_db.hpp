#pragma once
// results.db: a campaign's runs as an SQLite database (Debian's
// libsqlite3), for questions sweep.csv answers slowly at 10^6 rows:
//   runs(run, <each parameter>, seed, iface, exit_code, verdict, cause, <each metric column>)
//   checks(run, name, passed, as_expected, value, limit, unit)
// Written whole under a temporary name, then renamed.
#include <string>
#include <utility>
#include <vector>

#include "hilbench/bench/sweep_spec.hpp"
#include "report/checks.hpp"

namespace hilbench::bench {

struct CampaignRow {
    long run = 0;
    std::vector<double> values;  // one per parameter
    long long seed = -1;         // -1: no Monte Carlo
    std::string iface, verdict, cause;
    int exit_code = -1;
    std::vector<std::pair<std::string, double>> metrics;  // sweep.csv's metric columns; empty without a summary
    std::vector<CheckOutcome> checks;
};

bool write_results_db(const std::string& path, const Sweep& sw, const std::vector<CampaignRow>& rows, std::string& error);

}  // namespace hilbench::bench
