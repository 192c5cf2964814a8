#include "sweep/results_db.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

// An identifier as SQL quotes it: "name" with " doubled.
std::string ident(const std::string& s) {
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

std::string text_of(sqlite3_stmt* s, int col) {
    const unsigned char* t = sqlite3_column_text(s, col);
    return t != nullptr ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

const std::vector<std::string>& metric_columns() {
    static const std::vector<std::string> c = [] {
        std::vector<std::string> v;
        for_each_column(Metrics{}, [&v](std::string_view k, double) { v.emplace_back(k); });
        return v;
    }();
    return c;
}

std::size_t metric_index(const char* name) {
    const auto& c = metric_columns();
    return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

ResultsDb::~ResultsDb() {
    if (insert_run_ != nullptr) sqlite3_finalize(insert_run_);
    if (insert_check_ != nullptr) sqlite3_finalize(insert_check_);
    if (db_ != nullptr) {
        sqlite3_close(db_);
        std::remove((path_ + ".part").c_str());  // not finished: no half database left
    }
}

bool ResultsDb::exec(const std::string& sql, std::string& error) const {
    char* msg = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &msg) == SQLITE_OK) return true;
    error = std::string("results.db: ") + (msg != nullptr ? msg : "error") + " in: " + sql.substr(0, 80);
    sqlite3_free(msg);
    return false;
}

bool ResultsDb::create(const std::string& path, const Sweep& sw, std::string& error) {
    path_ = path;
    parameters_ = sw.parameters.size();
    const std::string tmp = path + ".part";
    std::remove(tmp.c_str());
    if (sqlite3_open(tmp.c_str(), &db_) != SQLITE_OK) {
        error = "cannot create " + tmp;
        return false;
    }
    std::string cols = "run", marks = "?", table = "CREATE TABLE runs(run INTEGER PRIMARY KEY";
    for (const auto& p : sw.parameters) cols += "," + ident(p.name), marks += ",?", table += "," + ident(p.name) + " REAL";
    cols += ",seed,iface,exit_code,verdict,cause", marks += ",?,?,?,?,?";
    table += ",seed INTEGER,iface TEXT,exit_code INTEGER,verdict TEXT,cause TEXT";
    for (const auto& m : metric_columns()) cols += "," + ident(m), marks += ",?", table += "," + ident(m) + " REAL";
    select_ = cols;
    // The database is rebuilt whole by every aggregate: no journal to keep.
    if (!exec("PRAGMA journal_mode=OFF", error) || !exec("PRAGMA synchronous=OFF", error) || !exec(table + ")", error) ||
        !exec("CREATE TABLE checks(run INTEGER REFERENCES runs(run), name TEXT, passed INTEGER, as_expected INTEGER, "
              "value REAL, \"limit\" REAL, unit TEXT)", error) ||
        !exec("BEGIN", error)) {
        return false;
    }
    const std::string ins = "INSERT INTO runs(" + cols + ") VALUES(" + marks + ")";
    const char* chk = "INSERT INTO checks(run,name,passed,as_expected,value,\"limit\",unit) VALUES(?,?,?,?,?,?,?)";
    if (sqlite3_prepare_v2(db_, ins.c_str(), -1, &insert_run_, nullptr) != SQLITE_OK ||
        sqlite3_prepare_v2(db_, chk, -1, &insert_check_, nullptr) != SQLITE_OK) {
        error = std::string("results.db: ") + sqlite3_errmsg(db_);
        return false;
    }
    return true;
}

bool ResultsDb::add(const CampaignRow& r, std::string& error) {
    sqlite3_stmt* st = insert_run_;
    int k = 1;
    sqlite3_bind_int64(st, k++, r.run);
    for (std::size_t i = 0; i < parameters_; ++i) sqlite3_bind_double(st, k++, i < r.values.size() ? r.values[i] : std::nan(""));
    if (r.seed >= 0) sqlite3_bind_int64(st, k++, r.seed);
    else sqlite3_bind_null(st, k++);
    sqlite3_bind_text(st, k++, r.iface.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(st, k++, r.exit_code);
    sqlite3_bind_text(st, k++, r.verdict.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, k++, r.cause.c_str(), -1, SQLITE_TRANSIENT);
    for (std::size_t i = 0; i < metric_columns().size(); ++i) {
        if (i < r.metrics.size() && r.metrics[i]) sqlite3_bind_double(st, k++, *r.metrics[i]);
        else sqlite3_bind_null(st, k++);
    }
    const bool ok = sqlite3_step(st) == SQLITE_DONE;
    sqlite3_reset(st);
    if (!ok) {
        error = "results.db: run " + std::to_string(r.run) + ": " + sqlite3_errmsg(db_);
        return false;
    }
    for (const auto& c : r.checks) {
        sqlite3_stmt* s = insert_check_;
        sqlite3_bind_int64(s, 1, r.run);
        sqlite3_bind_text(s, 2, c.name.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_int(s, 3, c.passed ? 1 : 0);
        sqlite3_bind_int(s, 4, c.as_expected ? 1 : 0);
        sqlite3_bind_double(s, 5, c.value);
        sqlite3_bind_double(s, 6, c.limit);
        sqlite3_bind_text(s, 7, c.unit.c_str(), -1, SQLITE_TRANSIENT);
        const bool done = sqlite3_step(s) == SQLITE_DONE;
        sqlite3_reset(s);
        if (!done) {
            error = "results.db: run " + std::to_string(r.run) + ": " + sqlite3_errmsg(db_);
            return false;
        }
    }
    return true;
}

bool ResultsDb::commit(std::string& error) {
    return exec("COMMIT", error) && exec("CREATE INDEX checks_by_run ON checks(run)", error);
}

bool ResultsDb::rows(const std::string& tail, const std::function<void(const CampaignRow&)>& f, std::string& error) const {
    sqlite3_stmt* s = nullptr;
    const std::string sql = "SELECT " + select_ + " FROM runs " + tail;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
        error = std::string("results.db: ") + sqlite3_errmsg(db_) + " in: " + sql.substr(0, 80);
        return false;
    }
    CampaignRow r;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        int k = 0;
        r.run = static_cast<long>(sqlite3_column_int64(s, k++));
        r.values.assign(parameters_, 0.0);
        for (auto& v : r.values) v = sqlite3_column_double(s, k++);
        r.seed = sqlite3_column_type(s, k) == SQLITE_NULL ? -1 : sqlite3_column_int64(s, k);
        ++k;
        r.iface = text_of(s, k++);
        r.exit_code = sqlite3_column_int(s, k++);
        r.verdict = text_of(s, k++);
        r.cause = text_of(s, k++);
        r.metrics.assign(metric_columns().size(), std::nullopt);
        for (auto& m : r.metrics) {
            if (sqlite3_column_type(s, k) != SQLITE_NULL) m = sqlite3_column_double(s, k);
            ++k;
        }
        f(r);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        error = std::string("results.db: ") + sqlite3_errmsg(db_);
        return false;
    }
    return true;
}

std::optional<double> ResultsDb::scalar(const std::string& sql, std::string& error) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
        error = std::string("results.db: ") + sqlite3_errmsg(db_) + " in: " + sql.substr(0, 80);
        return std::nullopt;
    }
    std::optional<double> v;
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_type(s, 0) != SQLITE_NULL) v = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    return v;
}

bool ResultsDb::finish(std::string& error) {
    sqlite3_finalize(insert_run_);
    sqlite3_finalize(insert_check_);
    insert_run_ = insert_check_ = nullptr;
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string tmp = path_ + ".part";
    if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
        error = "cannot rename " + tmp + " to " + path_ + ": " + std::strerror(errno);
        return false;
    }
    return true;
}

}  // namespace hilbench::bench
