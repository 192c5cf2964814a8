#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "hilbench/common/stats.hpp"

namespace hilbench::bench {
namespace {

using nlohmann::json;

Percentiles percentiles(const stats::StreamingQuantiles& q) {
    return {q.percentile(0.5), q.percentile(0.99), q.percentile(0.999), q.max()};
}

Percentiles percentiles_from(const json& j) {
    return {j.value("p50", 0.0), j.value("p99", 0.0), j.value("p999", 0.0), j.value("max", 0.0)};
}

json injected_json(const InjectedCounts& c) {
    return {{"dropped", c.dropped},     {"duplicated", c.duplicated}, {"corrupted", c.corrupted},
            {"silenced", c.silenced},   {"delayed", c.delayed},       {"reordered", c.reordered}};
}
InjectedCounts injected_from(const json& j) {
    InjectedCounts c;
    c.dropped = j.value("dropped", std::uint64_t{0});
    c.duplicated = j.value("duplicated", std::uint64_t{0});
    c.corrupted = j.value("corrupted", std::uint64_t{0});
    c.silenced = j.value("silenced", std::uint64_t{0});
    c.delayed = j.value("delayed", std::uint64_t{0});
    c.reordered = j.value("reordered", std::uint64_t{0});
    return c;
}


json metrics_json(const Metrics& m) {
    json j;
    j["mse_deg2"] = {{"roll", m.mse_roll_deg2}, {"pitch", m.mse_pitch_deg2}, {"attitude", m.mse_attitude_deg2}};
    j["mse_rate_dps2"] = {{"roll_rate", m.mse_roll_rate_dps2}, {"pitch_rate", m.mse_pitch_rate_dps2},
                          {"yaw_rate", m.mse_yaw_rate_dps2}};
    j["max_motor_cmd"] = m.max_motor_cmd;
    j["motor_cmd_limit"] = m.motor_cmd_limit;
    j["motor_ripple_rms"] = m.motor_ripple_rms;
    j["motor_ripple_rms_per_motor"] = m.motor_ripple_rms_per_motor;
    j["motor_band_edge_fraction"] = m.motor_band_edge_fraction;
    j["motor_band"] = {m.motor_band_lo, m.motor_band_hi};
    j["cycles"] = m.cycles;
    j["deadline_misses"] = m.deadline_misses;
    j["missing_answers"] = m.missing_answers;
    j["frames_tx"] = m.frames_tx;
    j["frames_rx"] = m.frames_rx;
    j["crc_errors"] = m.codec_errors.of(can::CodecStatus::kBadCrc);
    j["codec_errors"] = m.codec_errors.by_code;
    j["lost_frames"] = m.lost_frames;
    j["late_frames"] = m.late_frames;
    j["late_answers"] = m.late_answers;
    j["duplicate_frames"] = m.duplicate_frames;
    j["controller_restarts"] = m.controller_restarts;
    j["replayed_frames"] = m.replayed_frames;
    j["replay_mismatches"] = m.replay_mismatches;
    j["foreign_frames_sent"] = m.foreign_frames_sent;
    j["foreign_frames_rx"] = m.foreign_frames_rx;
    j["error_frames"] = m.error_frames;
    j["max_consecutive_lost"] = m.max_consecutive_lost;
    j["injected"] = injected_json(m.injected);
    if (m.period_lateness_us) j["period_lateness_us"] = to_json(*m.period_lateness_us);
    if (!m.realtime_options.empty()) j["realtime_options"] = to_json(m.realtime_options);
    j["latency_us"] = to_json(m.latency_us);
    j["latency_histogram"] = to_json(m.latency_histogram);
    j["controller_compute_us_max"] = m.controller_compute_us_max;
    j["controller_compute_us_mean"] = m.controller_compute_us_mean;
    j["unencodable_frames"] = m.unencodable_frames;
    if (m.first_unencodable_s) j["first_unencodable_s"] = *m.first_unencodable_s;
    if (m.autotune) {
        const auto& a = *m.autotune;
        j["autotune"] = {{"state", a.state}, {"Kp", a.Kp}, {"delay_s", a.delay_s}, {"period_s", a.period_s},
                         {"done_at_s", a.done_at_s}};
    }
    j["sim_s"] = m.sim_s;
    j["wall_s"] = m.wall_s;
    j["realtime_factor"] = m.realtime_factor;
    j["max_rss_kB"] = m.max_rss_kB;
    return j;
}

void read_realtime_parts(const json& j, Metrics& m) {
    if (j.contains("period_lateness_us")) m.period_lateness_us = percentiles_from(j["period_lateness_us"]);
    if (j.contains("realtime_options")) {
        for (const auto& [k, v] : j["realtime_options"].items()) m.realtime_options.emplace_back(k, v.get<std::string>());
    }
    if (j.contains("latency_us")) m.latency_us = percentiles_from(j["latency_us"]);
    for (const auto& b : j.value("latency_histogram", json::array())) {
        const auto& le = b.at("le_us");
        m.latency_histogram.push_back({le.is_string() ? std::numeric_limits<double>::infinity() : le.get<double>(),
                                       b.value("count", std::uint64_t{0})});
    }
}

Metrics metrics_from(const json& j) {
    Metrics m;
    const json mse = j.value("mse_deg2", json::object());
    m.mse_roll_deg2 = mse.value("roll", 0.0);
    m.mse_pitch_deg2 = mse.value("pitch", 0.0);
    m.mse_attitude_deg2 = mse.value("attitude", 0.0);
    const json rmse = j.value("mse_rate_dps2", json::object());
    m.mse_roll_rate_dps2 = rmse.value("roll_rate", 0.0);
    m.mse_pitch_rate_dps2 = rmse.value("pitch_rate", 0.0);
    m.mse_yaw_rate_dps2 = rmse.value("yaw_rate", 0.0);
    m.max_motor_cmd = j.value("max_motor_cmd", 0.0);
    m.motor_cmd_limit = j.value("motor_cmd_limit", 1.0);
    m.motor_ripple_rms = j.value("motor_ripple_rms", 0.0);
    if (j.contains("motor_ripple_rms_per_motor")) m.motor_ripple_rms_per_motor = j["motor_ripple_rms_per_motor"].get<std::array<double, 6>>();
    m.motor_band_edge_fraction = j.value("motor_band_edge_fraction", 0.0);
    if (j.contains("motor_band") && j["motor_band"].size() == 2) {
        m.motor_band_lo = j["motor_band"][0].get<double>();
        m.motor_band_hi = j["motor_band"][1].get<double>();
    }
    auto u64 = [&](const char* k) { return j.value(k, std::uint64_t{0}); };
    m.cycles = u64("cycles");
    m.deadline_misses = u64("deadline_misses");
    m.missing_answers = u64("missing_answers");
    m.frames_tx = u64("frames_tx");
    m.frames_rx = u64("frames_rx");
    const json ce = j.value("codec_errors", json::array());
    for (std::size_t i = 0; i < ce.size() && i < kCodecStatusCount; ++i) m.codec_errors.by_code[i] = ce[i].get<std::uint64_t>();
    m.lost_frames = u64("lost_frames");
    m.late_frames = u64("late_frames");
    m.late_answers = u64("late_answers");
    m.duplicate_frames = u64("duplicate_frames");
    m.controller_restarts = u64("controller_restarts");
    m.replayed_frames = u64("replayed_frames");
    m.replay_mismatches = u64("replay_mismatches");
    m.foreign_frames_sent = u64("foreign_frames_sent");
    m.foreign_frames_rx = u64("foreign_frames_rx");
    m.error_frames = u64("error_frames");
    m.max_consecutive_lost = j.value("max_consecutive_lost", 0);
    m.injected = injected_from(j.value("injected", json::object()));
    read_realtime_parts(j, m);
    m.controller_compute_us_max = j.value("controller_compute_us_max", std::uint16_t{0});
    m.controller_compute_us_mean = j.value("controller_compute_us_mean", 0.0);
    m.unencodable_frames = u64("unencodable_frames");
    if (j.contains("first_unencodable_s")) m.first_unencodable_s = j["first_unencodable_s"].get<double>();
    if (j.contains("autotune")) {
        const auto& a = j["autotune"];
        m.autotune = AutotuneSummary{a.value("state", ""), a.value("Kp", 0.0), a.value("delay_s", 0.0),
                                     a.value("period_s", 0.0), a.value("done_at_s", -1.0)};
    }
    m.sim_s = j.value("sim_s", 0.0);
    m.wall_s = j.value("wall_s", 0.0);
    m.realtime_factor = j.value("realtime_factor", 0.0);
    m.max_rss_kB = j.value("max_rss_kB", std::int64_t{0});
    return m;
}

json summary_json(const Summary& s) {
    json j;
    j["scenario"] = s.scenario;
    j["scenario_file"] = s.scenario_file;
    j["verdict"] = s.verdict;
    j["exit_code"] = s.exit_code;
    j["cause"] = s.cause;
    j["mode"] = s.mode;
    j["interface"] = s.interface;
    j["controller"] = {{"kind", s.controller_kind}, {"gains", s.controller_gains}, {"process", s.controller_process}};
    j["injected_faults"] = json::array();
    for (const auto& f : s.injected_faults) {
        json e = {{"kind", f.kind}, {"start_s", f.start_s}};
        if (f.end_s) e["end_s"] = *f.end_s;
        if (f.direction) e["direction"] = *f.direction;
        j["injected_faults"].push_back(e);
    }
    j["checks"] = json::array();
    for (const auto& c : s.checks) {
        j["checks"].push_back({{"name", c.name}, {"passed", c.passed}, {"as_expected", c.as_expected},
                               {"value", c.value}, {"limit", c.limit}, {"unit", c.unit}, {"detail", c.detail}});
    }
    j["metrics"] = metrics_json(s.metrics);
    if (!s.warnings.empty()) j["warnings"] = s.warnings;
    if (!s.plots_note.empty()) j["plots_note"] = s.plots_note;
    if (!s.link.empty()) j["link"] = s.link;
    if (!s.plant_solver.empty()) j["plant_solver"] = s.plant_solver;
    if (!s.protocol.empty()) j["protocol"] = s.protocol;
    return j;
}

Summary summary_from(const json& j) {
    Summary s;
    s.scenario = j.value("scenario", "");
    s.scenario_file = j.value("scenario_file", "");
    s.verdict = j.value("verdict", "incomplete");
    s.exit_code = j.value("exit_code", -1);
    s.cause = j.value("cause", "");
    s.mode = j.value("mode", "");
    s.interface = j.value("interface", "");
    const json c = j.value("controller", json::object());
    s.controller_kind = c.value("kind", "");
    s.controller_gains = c.value("gains", "");
    s.controller_process = c.value("process", "");
    for (const auto& f : j.value("injected_faults", json::array())) {
        InjectedFaultSummary e{f.value("kind", ""), f.value("start_s", 0.0), {}, {}};
        if (f.contains("end_s")) e.end_s = f["end_s"].get<double>();
        if (f.contains("direction")) e.direction = f["direction"].get<std::string>();
        s.injected_faults.push_back(e);
    }
    for (const auto& x : j.value("checks", json::array())) {
        s.checks.push_back({x.value("name", ""), x.value("passed", false), x.value("as_expected", false),
                            x.value("value", 0.0), x.value("limit", 0.0), x.value("unit", ""), x.value("detail", "")});
    }
    s.has_metrics = j.contains("metrics") && j["metrics"].is_object();
    if (s.has_metrics) s.metrics = metrics_from(j["metrics"]);
    for (const auto& w : j.value("warnings", json::array())) s.warnings.push_back(w.get<std::string>());
    s.plots_note = j.value("plots_note", "");
    s.link = j.value("link", json::object());
    s.plant_solver = j.value("plant_solver", json::object());
    s.protocol = j.value("protocol", json::object());
    return s;
}

}  // namespace

json to_json(const Percentiles& p) { return {{"p50", p.p50}, {"p99", p.p99}, {"p999", p.p999}, {"max", p.max}}; }

json to_json(const std::vector<HistogramBin>& hist) {
    json h = json::array();
    for (const auto& b : hist) h.push_back({{"le_us", std::isinf(b.le_us) ? json("inf") : json(b.le_us)}, {"count", b.count}});
    return h;
}

json to_json(const std::vector<std::pair<std::string, std::string>>& options) {
    json ro = json::object();
    for (const auto& [k, v] : options) ro[k] = v;
    return ro;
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
    for (int i = 0; i < 6; ++i) m.motor_ripple_rms_per_motor[static_cast<std::size_t>(i)] = rs.chatter.ripple_rms(i);
    m.motor_ripple_rms = rs.chatter.ripple_rms();
    m.motor_band_edge_fraction = rs.chatter.edge_fraction();
    m.motor_band_lo = rs.band_lo;
    m.motor_band_hi = rs.band_hi;
    m.cycles = rs.cycles;
    m.deadline_misses = r.deadline_misses;
    m.missing_answers = r.missing_answers;
    m.frames_tx = r.frames_tx;
    m.frames_rx = r.frames_rx;
    m.codec_errors = r.codec_errors;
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
        m.autotune = AutotuneSummary{a.state == 1 ? "done" : a.state == 2 ? "failed" : "running", a.Kp, a.delay_s,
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

nlohmann::json to_json(const Summary& s) { return summary_json(s); }

bool write_summary(const std::string& path, const Summary& s) {
    return write_file_atomic(path, summary_json(s).dump(2) + "\n");
}

std::optional<Summary> read_summary(const std::string& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    try {
        json j;
        in >> j;
        if (!j.is_object()) return std::nullopt;
        return summary_from(j);
    } catch (const json::exception&) {
        return std::nullopt;
    }
}

}  // namespace hilbench::bench
