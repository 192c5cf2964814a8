#include "report/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "hilbench/common/stats.hpp"

namespace hilbench::bench {
namespace {

Percentiles percentiles(const stats::StreamingQuantiles& q) {
    return {q.percentile(0.5), q.percentile(0.99), q.percentile(0.999), q.max()};
}

}  // namespace

nlohmann::json summary_schema() {
    nlohmann::json s = fields::schema<Summary>();
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = "hilbench summary.json";
    s["description"] = "What one run of hilbench run measured and decided; written from the field tables of bench/src/summary.hpp";
    return s;
}

Metrics summarise(const RunRecord& r) {
    Metrics m;
    const RowStats& rs = r.rows;
    const double n = rs.mse_rows == 0 ? 1.0 : static_cast<double>(rs.mse_rows);
    m.mse_roll_deg2 = rs.sq_err_deg2[0] / n;
    m.mse_pitch_deg2 = rs.sq_err_deg2[1] / n;
    m.mse_attitude_deg2 = (rs.sq_err_deg2[0] + rs.sq_err_deg2[1]) / (2.0 * n);
    m.mse_roll_rate_dps2 = rs.sq_err_dps2[0] / n;
    m.mse_pitch_rate_dps2 = rs.sq_err_dps2[1] / n;
    m.mse_yaw_rate_dps2 = rs.sq_err_dps2[2] / n;
    m.max_motor_cmd = rs.max_motor;
    m.motor_ripple_rms_per_motor.clear();
    for (int i = 0; i < rs.chatter.rotors; ++i) m.motor_ripple_rms_per_motor.push_back(rs.chatter.ripple_rms(i));
    m.motor_ripple_rms = rs.chatter.ripple_rms();
    m.motor_band_edge_fraction = rs.chatter.edge_fraction();
    m.motor_band = {rs.band_lo, rs.band_hi};
    m.cycles = rs.cycles;
    m.deadline_misses = r.deadline_misses;
    m.missing_answers = r.missing_answers;
    m.frames_tx = r.frames_tx;
    m.frames_rx = r.frames_rx;
    m.codec_errors = r.codec_errors;
    m.crc_errors = r.codec_errors.of(can::CodecStatus::kBadCrc);
    m.lost_frames = r.injected.dropped + r.injected.silenced;
    m.late_frames = r.late_frames;
    m.late_answers = r.late_answers;
    m.duplicate_frames = r.duplicates;
    m.controller_restarts = r.controller_restarts;
    m.replayed_frames = r.replayed_frames;
    m.replay_mismatches = r.replay_mismatches;
    m.foreign_frames_sent = r.foreign_sent;
    m.foreign_frames_rx = r.foreign_rx;
    m.error_frames = r.error_frames;
    m.max_consecutive_lost = r.max_consecutive_lost;
    m.injected = r.injected;
    if (!r.period_lateness_us.empty()) m.period_lateness_us = percentiles(r.period_lateness_us);
    m.realtime_options = r.realtime_options;
    m.latency_us = percentiles(r.latency_us);
    for (std::size_t b = 0; b < kLatencyBins; ++b) m.latency_histogram.push_back({kLatencyEdgesUs[b], r.latency_bins[b]});
    m.controller_compute_us_max = r.max_compute_us;
    m.controller_compute_us_mean = r.compute_us_mean();
    m.unencodable_frames = r.unencodable_frames;
    if (r.unencodable_frames > 0) m.first_unencodable_s = r.first_unencodable_s;
    if (r.autotune.frames > 0) {
        const auto& a = r.autotune;
        m.autotune = AutotuneSummary{a.state == can::AutotuneState::kDone     ? "done"
                                     : a.state == can::AutotuneState::kFailed ? "failed"
                                                                              : "running",
                                     a.Kp, a.delay_s,
                                     a.period_s, a.done_at_s};
    }
    m.sim_s = rs.last_t_s;
    m.wall_s = r.wall_s;
    m.realtime_factor = r.wall_s > 0 ? m.sim_s / r.wall_s : 0;
    m.max_rss_kB = r.max_rss_kB;
    return m;
}

bool write_file_atomic(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << text;
        if (!out) return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
}

nlohmann::json to_json(const Summary& s) { return fields::write(s); }

bool write_summary(const std::string& path, const Summary& s) {
    return write_file_atomic(path, to_json(s).dump(2) + "\n");
}

std::optional<Summary> read_summary(const std::string& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    try {
        nlohmann::json j;
        in >> j;
        if (!j.is_object()) return std::nullopt;
        Summary s;
        fields::read(j, s);
        return s;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    } catch (const fields::ReadError&) {
        return std::nullopt;
    }
}

Summary summary_header(const Scenario& s, const std::string& iface, const std::string& controller_process) {
    Summary j;
    j.scenario = s.name;
    j.scenario_file = s.path;
    j.mode = to_string(s.mode);
    j.interface = iface;
    j.controller_kind = s.controller_kind;
    j.controller_gains = s.gains_path;
    j.controller_process = controller_process;
    j.airframe_frame = s.frame;
    j.airframe_rotors = s.rotors;
    j.airframe_positions_B_m = s.rotor_positions_B_m;
    j.airframe_spins = s.rotor_spins;
    return j;
}

}  // namespace hilbench::bench
