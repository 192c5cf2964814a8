#pragma once
// results.db: a campaign's runs as an SQLite database (Debian's
// libsqlite3), filled one result at a time by the aggregate, which then
// takes sweep.csv, sweep_summary.json and the report from queries over it:
//   runs(run, <each parameter>, seed, iface, exit_code, verdict, cause, <each metric column>)
//   checks(run, name, passed, as_expected, value, limit, unit)
// Written under a temporary name (PATH.part), renamed by finish().
#include <sqlite3.h>

#include <functional>
#include <optional>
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
    std::vector<std::optional<double>> metrics;  // sweep.csv's metric columns, in their order; empty without a summary
    std::vector<CheckOutcome> checks;
};

// sweep.csv's metric columns (the summary's field table), in order.
const std::vector<std::string>& metric_columns();
// The position of a metric column in CampaignRow::metrics.
std::size_t metric_index(const char* name);

class ResultsDb {
public:
    ResultsDb() = default;
    ~ResultsDb();
    ResultsDb(const ResultsDb&) = delete;
    ResultsDb& operator=(const ResultsDb&) = delete;
    // Creates PATH.part (replacing one a killed aggregate left) with the
    // tables for sw's parameters, and opens a transaction for add().
    bool create(const std::string& path, const Sweep& sw, std::string& error);
    bool add(const CampaignRow& r, std::string& error);
    // Ends the transaction and indexes the tables; queries follow.
    bool commit(std::string& error);
    // Calls f for each row of runs selected by `tail` (our own SQL after
    // FROM runs: WHERE, ORDER BY, LIMIT), without the checks.
    bool rows(const std::string& tail, const std::function<void(const CampaignRow&)>& f, std::string& error) const;
    // The first column of the first row of sql, NULL as nullopt.
    std::optional<double> scalar(const std::string& sql, std::string& error) const;
    // Closes the database and renames PATH.part to PATH.
    bool finish(std::string& error);

private:
    bool exec(const std::string& sql, std::string& error) const;
    sqlite3* db_ = nullptr;
    sqlite3_stmt* insert_run_ = nullptr;
    sqlite3_stmt* insert_check_ = nullptr;
    std::string path_;
    std::size_t parameters_ = 0;
    std::string select_;  // the columns rows() reads
};

}  // namespace hilbench::bench
