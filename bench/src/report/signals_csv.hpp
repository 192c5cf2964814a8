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
    SignalsCsv(const std::string& path, int rotors);  // writes the header for the airframe's rotors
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

// The header: one motor and one rotor column per rotor (for six rotors the
// columns signals.csv always had).
std::string signals_header(int rotors);
// Formats one row (21 + 2 r.rotors columns, with the newline) into buf;
// returns its length.
std::size_t format_row(const Row& r, char* buf, std::size_t size);

}  // namespace hilbench::bench
