#pragma once
// signals.csv: one row per control period, committed as the run goes
// (mapped_log.hpp: no system call per row), so a killed bench keeps every
// period it finished.
#include <memory>
#include <string>

#include "hilbench/common/mapped_log.hpp"

#include "run_record.hpp"

namespace hilbench::bench {

class SignalsCsv {
public:
    explicit SignalsCsv(const std::string& path);  // writes the header
    ~SignalsCsv();
    SignalsCsv(const SignalsCsv&) = delete;
    SignalsCsv& operator=(const SignalsCsv&) = delete;
    void write(const Row& r);
    // Returns once the file holds every row written (mapped_log.hpp: Log::sync).
    void sync();
    void close();

private:
    std::unique_ptr<mapped_log::Log> log_;
};

// Formats one row (33 columns, with the newline) into buf; returns its length.
std::size_t format_row(const Row& r, char* buf, std::size_t size);

}  // namespace hilbench::bench
