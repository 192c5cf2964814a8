#include "report/signals_csv.hpp"

#include <charconv>
#include <cstring>
#include <type_traits>

#include "report/exact_format.hpp"

namespace hilbench::bench {

std::string signals_header(int rotors) {
    // One motor and one rotor column per rotor, numbered from 1.
    std::string h = "t_s,roll_ref_deg,roll_deg,pitch_ref_deg,pitch_deg,yaw_rate_ref_dps,yaw_rate_dps,yaw_deg,p_dps,q_dps,r_dps";
    for (int i = 1; i <= rotors; ++i) h += ",motor" + std::to_string(i) + "_esc";
    for (int i = 1; i <= rotors; ++i) h += ",rotor" + std::to_string(i) + "_radps";
    h += ",dist_x_Nm,dist_y_Nm,dist_z_Nm,dhat_x_Nm,dhat_y_Nm,dhat_z_Nm,answered,status_faults,"
         "roll_rate_ref_dps,pitch_rate_ref_dps\n";
    return h;
}

SignalsCsv::SignalsCsv(const std::string& path, int rotors) {
    std::string error;
    log_ = mapped_log::Log::create(path, true, error);
    if (!log_) return;
    log_->append(signals_header(rotors));
    log_->commit();
}

SignalsCsv::~SignalsCsv() { close(); }

void SignalsCsv::close() {
    if (log_) log_->close();
    log_.reset();
}

std::size_t format_row(const Row& r, char* buf, std::size_t size) {
    // %.9g and %.6f exactly as std::to_chars gives them, without its
    // general multi-precision path (exact_format.hpp; docs/performance.md).
    // A row is at most (21 + 2 n) * 25 characters, n <= 12 rotors.
    char* p = buf;
    char* const end = buf + size;
    auto num = [&](double v) {
        *p++ = ',';
        p = format_g9(p, end - 1, v);
    };
    p = format_fixed6(p, end, r.t_s);
    const double head[] = {r.ref_deg[0], r.euler_deg[0], r.ref_deg[1], r.euler_deg[1], r.ref_deg[2],
                           r.rate_dps[2], r.euler_deg[2], r.rate_dps[0], r.rate_dps[1], r.rate_dps[2]};
    for (double v : head) num(v);
    for (int i = 0; i < r.rotors; ++i) num(r.motor[i]);
    for (int i = 0; i < r.rotors; ++i) num(r.rotor_radps[i]);
    for (double d : r.dist_Nm) num(d);
    for (double d : r.dhat_Nm) num(d);
    *p++ = ',';
    *p++ = r.answered ? '1' : '0';
    *p++ = ',';
    p = std::to_chars(p, end, static_cast<unsigned>(r.faults)).ptr;
    num(r.rate_ref_dps[0]);
    num(r.rate_ref_dps[1]);
    *p++ = '\n';
    return static_cast<std::size_t>(p - buf);
}

namespace {

static_assert(std::is_trivially_copyable_v<Row> && sizeof(Row) <= mapped_log::kMaxRecord,
              "a Row goes to the log keeper as its bytes");
static_assert(mapped_log::kMaxFormatted >= 1024, "a row is at most 45 numbers of 9 digits and their exponents");

// Runs in the log keeper (mapped_log.hpp: kKeeper), or here on the other paths.
std::size_t format_row_record(const void* record, char* out, std::size_t cap) {
    Row r;
    std::memcpy(&r, record, sizeof r);
    return format_row(r, out, cap);
}

}  // namespace

void SignalsCsv::write(const Row& r) {
    if (!log_) return;
    // The row's numbers are formatted by the keeper, on the other core.
    log_->append_record(&format_row_record, &r, sizeof r);
    log_->commit();  // every period: a killed run keeps what it had
}

void SignalsCsv::sync() {
    if (log_) log_->sync();
}

}  // namespace hilbench::bench
