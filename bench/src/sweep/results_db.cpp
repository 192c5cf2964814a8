#include "sweep/results_db.hpp"

#include <sqlite3.h>

#include <cstdio>
#include <memory>

#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

// An identifier as SQL quotes it: "name" with " doubled.
std::string ident(const std::string& s) {
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

struct Db {
    sqlite3* db = nullptr;
    ~Db() {
        if (db != nullptr) sqlite3_close(db);
    }
    bool exec(const std::string& sql, std::string& error) const {
        char* msg = nullptr;
        if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) == SQLITE_OK) return true;
        error = std::string("results.db: ") + (msg != nullptr ? msg : "error") + " in: " + sql.substr(0, 80);
        sqlite3_free(msg);
        return false;
    }
};

struct Stmt {
    sqlite3_stmt* s = nullptr;
    ~Stmt() {
        if (s != nullptr) sqlite3_finalize(s);
    }
};

// The metric columns every row has (from the field table), in order.
std::vector<std::string> metric_columns() {
    std::vector<std::string> c;
    for_each_column(Metrics{}, [&c](std::string_view k, double) { c.emplace_back(k); });
    return c;
}

bool insert_runs(const Db& d, const Sweep& sw, const std::vector<CampaignRow>& rows, std::string& error) {
    const auto metrics = metric_columns();
    std::string cols = "run", marks = "?";
    for (const auto& p : sw.parameters) cols += "," + ident(p.name), marks += ",?";
    cols += ",seed,iface,exit_code,verdict,cause", marks += ",?,?,?,?,?";
    for (const auto& m : metrics) cols += "," + ident(m), marks += ",?";
    Stmt st;
    if (sqlite3_prepare_v2(d.db, ("INSERT INTO runs(" + cols + ") VALUES(" + marks + ")").c_str(), -1, &st.s, nullptr) != SQLITE_OK) {
        error = std::string("results.db: ") + sqlite3_errmsg(d.db);
        return false;
    }
    for (const auto& r : rows) {
        int k = 1;
        sqlite3_bind_int64(st.s, k++, r.run);
        for (double v : r.values) sqlite3_bind_double(st.s, k++, v);
        if (r.seed >= 0) sqlite3_bind_int64(st.s, k++, r.seed);
        else sqlite3_bind_null(st.s, k++);
        sqlite3_bind_text(st.s, k++, r.iface.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_int(st.s, k++, r.exit_code);
        sqlite3_bind_text(st.s, k++, r.verdict.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(st.s, k++, r.cause.c_str(), -1, SQLITE_TRANSIENT);
        for (std::size_t i = 0; i < metrics.size(); ++i) {
            if (i < r.metrics.size()) sqlite3_bind_double(st.s, k++, r.metrics[i].second);
            else sqlite3_bind_null(st.s, k++);
        }
        if (sqlite3_step(st.s) != SQLITE_DONE) {
            error = std::string("results.db: ") + sqlite3_errmsg(d.db);
            return false;
        }
        sqlite3_reset(st.s);
    }
    return true;
}

bool insert_checks(const Db& d, const std::vector<CampaignRow>& rows, std::string& error) {
    Stmt st;
    const char* sql = "INSERT INTO checks(run,name,passed,as_expected,value,\"limit\",unit) VALUES(?,?,?,?,?,?,?)";
    if (sqlite3_prepare_v2(d.db, sql, -1, &st.s, nullptr) != SQLITE_OK) {
        error = std::string("results.db: ") + sqlite3_errmsg(d.db);
        return false;
    }
    for (const auto& r : rows) {
        for (const auto& c : r.checks) {
            sqlite3_bind_int64(st.s, 1, r.run);
            sqlite3_bind_text(st.s, 2, c.name.c_str(), -1, SQLITE_TRANSIENT);
            sqlite3_bind_int(st.s, 3, c.passed ? 1 : 0);
            sqlite3_bind_int(st.s, 4, c.as_expected ? 1 : 0);
            sqlite3_bind_double(st.s, 5, c.value);
            sqlite3_bind_double(st.s, 6, c.limit);
            sqlite3_bind_text(st.s, 7, c.unit.c_str(), -1, SQLITE_TRANSIENT);
            if (sqlite3_step(st.s) != SQLITE_DONE) {
                error = std::string("results.db: ") + sqlite3_errmsg(d.db);
                return false;
            }
            sqlite3_reset(st.s);
        }
    }
    return true;
}

}  // namespace

bool write_results_db(const std::string& path, const Sweep& sw, const std::vector<CampaignRow>& rows, std::string& error) {
    const std::string tmp = path + ".part";
    std::remove(tmp.c_str());
    Db d;
    if (sqlite3_open(tmp.c_str(), &d.db) != SQLITE_OK) {
        error = "cannot create " + tmp;
        return false;
    }
    std::string runs = "CREATE TABLE runs(run INTEGER PRIMARY KEY";
    for (const auto& p : sw.parameters) runs += "," + ident(p.name) + " REAL";
    runs += ",seed INTEGER,iface TEXT,exit_code INTEGER,verdict TEXT,cause TEXT";
    for (const auto& m : metric_columns()) runs += "," + ident(m) + " REAL";
    runs += ")";
    const bool ok = d.exec(runs, error) &&
                    d.exec("CREATE TABLE checks(run INTEGER REFERENCES runs(run), name TEXT, passed INTEGER, as_expected "
                           "INTEGER, value REAL, \"limit\" REAL, unit TEXT)", error) &&
                    d.exec("BEGIN", error) && insert_runs(d, sw, rows, error) && insert_checks(d, rows, error) &&
                    d.exec("COMMIT", error) && d.exec("CREATE INDEX checks_by_run ON checks(run)", error);
    if (!ok) return false;
    sqlite3_close(d.db);
    d.db = nullptr;
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        error = "cannot rename " + tmp + " to " + path;
        return false;
    }
    return true;
}

}  // namespace hilbench::bench
