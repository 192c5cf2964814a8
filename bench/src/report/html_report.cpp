#include "report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/common/process.hpp"

namespace hilbench::bench {

std::string html_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (const char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string base64(const std::string& in) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const auto n = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
        out += kAlphabet[(n >> 18) & 63];
        out += kAlphabet[(n >> 12) & 63];
        out += kAlphabet[(n >> 6) & 63];
        out += kAlphabet[n & 63];
    }
    if (i + 1 == in.size()) {
        const auto n = static_cast<unsigned char>(in[i]) << 16;
        out += kAlphabet[(n >> 18) & 63];
        out += kAlphabet[(n >> 12) & 63];
        out += "==";
    } else if (i + 2 == in.size()) {
        const auto n = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
        out += kAlphabet[(n >> 18) & 63];
        out += kAlphabet[(n >> 12) & 63];
        out += kAlphabet[(n >> 6) & 63];
        out += '=';
    }
    return out;
}

namespace {

std::string num(double v, int digits = 4) {
    if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return {};
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

const char* kStyle = R"(
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1100px;color:#111;padding:0 1em}
h1{font-size:1.5em;margin-bottom:.2em} h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0;font-size:.92em} th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f2f2f2} td.n{text-align:right;font-variant-numeric:tabular-nums}
.pass{background:#d8f0d8} .fail{background:#f6d0d0} .incomplete{background:#f6ecc8}
.badge{display:inline-block;padding:.2em .7em;border-radius:.3em;font-weight:bold}
.meta{color:#444} img{max-width:100%;border:1px solid #ddd;margin:.4em 0}
.bar{background:#0072B2;height:1em;display:inline-block;vertical-align:middle}
.note{background:#f6ecc8;padding:.4em .7em} .undecided{background:#f6ecc8}
)";

void table_row(std::ostringstream& h, const std::string& k, const std::string& v, bool numeric = true) {
    h << "<tr><th>" << html_escape(k) << "</th><td" << (numeric ? " class=\"n\"" : "") << ">" << html_escape(v)
      << "</td></tr>\n";
}

void verdict_table(std::ostringstream& h, const Summary& s) {
    h << "<h2>Checks</h2>\n<table id=\"verdict-table\">\n<tr><th>check</th><th>result</th><th>value</th><th>limit</th>"
         "<th>unit</th><th>detail</th></tr>\n";
    for (const auto& c : s.checks) {
        const char* cls = c.as_expected ? "pass" : "fail";
        h << "<tr class=\"" << cls << "\"><td>" << html_escape(c.name) << "</td><td>"
          << (c.passed ? "pass" : "fail") << (c.as_expected ? "" : " (not as expected)") << "</td><td class=\"n\">"
          << num(c.value) << "</td><td class=\"n\">" << num(c.limit) << "</td><td>" << html_escape(c.unit) << "</td><td>"
          << html_escape(c.detail) << "</td></tr>\n";
    }
    if (s.checks.empty()) h << "<tr><td colspan=\"6\">no checks were evaluated (the run did not finish)</td></tr>\n";
    h << "</table>\n";
}

// The injected faults on the run's time axis, drawn as SVG bars (one lane
// per fault), with the same list as a table under it.
// A summary's metrics; all zero when it has none (a file written before them).
const Metrics& metrics_of(const Summary& s) {
    static const Metrics kNone;
    return s.metrics ? *s.metrics : kNone;
}

void fault_timeline(std::ostringstream& h, const Summary& s) {
    const double T = std::max(metrics_of(s).sim_s, 1e-3);
    h << "<h2>Injected faults</h2>\n";
    const int lanes = static_cast<int>(s.injected_faults.size());
    const int w = 1000, lane_h = 22, top = 20;
    const int height = top + std::max(lanes, 1) * lane_h + 24;
    // Drawn in a 1200-unit box and scaled to the page's width: at 1280 px
    // (and narrower) the axis ends inside the page.
    h << "<svg id=\"fault-timeline\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << w + 200 << " " << height
      << "\" style=\"width:100%;max-width:" << w + 200 << "px;height:auto\" preserveAspectRatio=\"xMinYMin meet\""
      << " role=\"img\" aria-label=\"injected faults on the time axis\">\n"
      << "<line x1=\"190\" y1=\"" << height - 20 << "\" x2=\"" << 190 + w << "\" y2=\"" << height - 20
      << "\" stroke=\"#444\"/>\n";
    for (int k = 0; k <= 10; ++k) {
        const double x = 190 + w * k / 10.0;
        h << "<text x=\"" << x << "\" y=\"" << height - 4 << "\" font-size=\"11\" text-anchor=\"middle\">"
          << num(T * k / 10.0, 3) << " s</text>\n";
    }
    for (int i = 0; i < lanes; ++i) {
        const auto& f = s.injected_faults[static_cast<std::size_t>(i)];
        const double t0 = std::clamp(f.start_s, 0.0, T);
        const double t1 = std::clamp(f.end_s.value_or(T), t0, T);
        const double x0 = 190 + w * t0 / T;
        const double x1 = std::max(190 + w * t1 / T, x0 + 2);
        const int y = top + i * lane_h;
        h << "<text x=\"185\" y=\"" << y + 14 << "\" font-size=\"12\" text-anchor=\"end\">" << html_escape(f.kind)
          << (f.direction ? " (" + html_escape(*f.direction) + ")" : "") << "</text>\n"
          << "<rect class=\"fault\" x=\"" << x0 << "\" y=\"" << y + 3 << "\" width=\"" << x1 - x0 << "\" height=\""
          << lane_h - 6 << "\" fill=\"#D55E00\"><title>" << html_escape(f.kind) << ": " << num(t0) << " - "
          << (f.end_s ? num(t1) + " s" : std::string("end of run")) << "</title></rect>\n";
    }
    if (lanes == 0) {
        h << "<text x=\"190\" y=\"" << top + 14 << "\" font-size=\"12\">none: this scenario injects no faults</text>\n";
    }
    h << "</svg>\n";
    const auto& in = metrics_of(s).injected;
    h << "<table id=\"injected-counts\"><tr><th>frames dropped</th><th>duplicated</th><th>corrupted</th><th>silenced</th>"
         "<th>delayed</th><th>reordered</th></tr><tr><td class=\"n\">"
      << in.dropped << "</td><td class=\"n\">" << in.duplicated << "</td><td class=\"n\">" << in.corrupted
      << "</td><td class=\"n\">" << in.silenced << "</td><td class=\"n\">" << in.delayed << "</td><td class=\"n\">"
      << in.reordered << "</td></tr></table>\n";
}

// protocol: dronecan: what the vehicle's side of the bus saw, every field
// of summary.json's dronecan block with its unit and meaning.
void dronecan_block(std::ostringstream& h, const DroneCanSummary& d) {
    h << "<h2>DroneCAN</h2>\n<table id=\"dronecan\">\n";
    DroneCanSummary::fields(d, [&h](const fields::Field& f, const auto& v) {
        std::ostringstream value;
        if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(v)>>) {
            value << num(static_cast<double>(v));
        } else {
            value << fields::write(v).dump();
        }
        const std::string unit(f.unit);
        table_row(h, std::string(f.meaning) + " (" + std::string(f.key) + ")",
                  value.str() + (unit.empty() ? "" : " " + unit));
    });
    h << "</table>\n";
}

void bus_stats(std::ostringstream& h, const Summary& s) {
    const auto& m = metrics_of(s);
    h << "<h2>Bus</h2>\n<table id=\"bus-stats\">\n";
    table_row(h, "frames sent by the bench", std::to_string(m.frames_tx));
    table_row(h, "frames received", std::to_string(m.frames_rx));
    table_row(h, "control periods", std::to_string(m.cycles));
    table_row(h, "deadline misses", std::to_string(m.deadline_misses));
    table_row(h, "missing answers", std::to_string(m.missing_answers));
    table_row(h, "lost frames (most in a row)", std::to_string(m.lost_frames) + " (" +
                                                      std::to_string(m.max_consecutive_lost) + ")");
    table_row(h, "late frames", std::to_string(m.late_frames));
    table_row(h, "late answers (after their period; latency measured)", std::to_string(m.late_answers));
    table_row(h, "duplicate frames", std::to_string(m.duplicate_frames));
    table_row(h, "foreign frames sent / received", std::to_string(m.foreign_frames_sent) + " / " +
                                                         std::to_string(m.foreign_frames_rx));
    table_row(h, "error frames", std::to_string(m.error_frames));
    table_row(h, "controller restarts", std::to_string(m.controller_restarts));
    for (std::size_t i = 1; i < m.codec_errors.by_code.size(); ++i) {
        if (m.codec_errors.by_code[i] == 0) continue;
        table_row(h, std::string("refused frames: ") + can::to_string(static_cast<can::CodecStatus>(i)),
                  std::to_string(m.codec_errors.by_code[i]));
    }
    table_row(h, "latency p50 / p99 / p99.9 / max", num(m.latency_us.p50) + " / " + num(m.latency_us.p99) + " / " +
                                                          num(m.latency_us.p999) + " / " + num(m.latency_us.max) + " us");
    if (s.protocol) {
        const auto& p = *s.protocol;
        table_row(h, "protocol", p.kind + ", " + num(p.frames_per_period) + " frames per period");
        table_row(h, "bus load (worst-case stuffing)",
                  num(p.bus_load_percent, 3) + " % at " + num(p.bitrate_bps / 1e6) + " Mbit/s" +
                      (p.data_bitrate_bps ? " / " + num(*p.data_bitrate_bps / 1e6) + " Mbit/s data" : ""));
    }
    h << "</table>\n";
    if (s.protocol && s.protocol->dronecan) dronecan_block(h, *s.protocol->dronecan);
    if (s.link) {
        h << "<table id=\"link\">\n";
        const nlohmann::json link = fields::write(*s.link);
        for (const auto& [k, v] : link.items()) table_row(h, "link: " + k, v.is_string() ? v.get<std::string>() : v.dump(), false);
        h << "</table>\n";
    }
}

void latency_histogram(std::ostringstream& h, const Summary& s) {
    const bool dronecan = s.protocol && s.protocol->kind == "dronecan";
    h << (dronecan ? "<h2>Latency (ahrs.RawIMU sent to the esc.RawCommand back)</h2>\n"
                   : "<h2>Latency (SYNC sent to the last motor frame back)</h2>\n")
      << "<table id=\"latency-histogram\">\n"
         "<tr><th>up to</th><th>periods</th><th></th></tr>\n";
    std::uint64_t most = 1;
    for (const auto& b : metrics_of(s).latency_histogram) most = std::max(most, b.count);
    for (const auto& b : metrics_of(s).latency_histogram) {
        const double w = 400.0 * static_cast<double>(b.count) / static_cast<double>(most);
        h << "<tr><td class=\"n\">" << (std::isinf(b.le_us) ? std::string("more") : num(b.le_us) + " us")
          << "</td><td class=\"n\">" << b.count << "</td><td><span class=\"bar\" style=\"width:" << num(w, 4)
          << "px\"></span></td></tr>\n";
    }
    h << "</table>\n";
}

void plots(std::ostringstream& h, const std::string& dir, const Summary& s) {
    h << "<h2>Plots</h2>\n<section id=\"plots\">\n";
    const std::string note = !s.plots_note.empty()       ? s.plots_note
                             : s.verdict == "incomplete" ? std::string("the run did not finish: no plots were drawn")
                                                         : std::string();
    if (!note.empty()) {
        h << "<p class=\"note\" id=\"plots-note\">" << html_escape(note) << "</p>\n</section>\n";
        return;
    }
    for (const auto& name : report_plot_names()) {
        const std::string png = slurp(dir + "/plots/" + name + ".png");
        if (png.empty()) {
            if (s.plots_note.empty()) h << "<p class=\"note\">plots/" << html_escape(name) << ".png is missing</p>\n";
            continue;
        }
        h << "<figure><img id=\"plot-" << name << "\" alt=\"" << html_escape(name) << "\" src=\"data:image/png;base64,"
          << base64(png) << "\"></figure>\n";
    }
    h << "</section>\n";
}

// The airframe seen from above: forward is up the page, right is right
// (x_B up, y_B to the right), each rotor a disc at its hub with its number
// and an arrow for its spin; a coaxial pair's lower rotor is drawn as a ring
// beside its upper one.
void airframe_svg(std::ostringstream& h, const Summary& s) {
    const auto& p = s.airframe_positions_B_m;
    if (p.empty() || p.size() != s.airframe_spins.size()) return;
    double reach = 0;
    for (const auto& r : p) reach = std::max(reach, std::hypot(r[0], r[1]));
    if (!(reach > 0)) return;
    constexpr double kSize = 340, kMid = kSize / 2, kDisc = 17;
    const double scale = (kMid - 2.5 * kDisc) / reach;  // px per m
    h << "<h2>Airframe</h2>\n<figure id=\"airframe\"><svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kSize
      << "\" height=\"" << kSize << "\" viewBox=\"0 0 " << kSize << " " << kSize << "\" role=\"img\" aria-label=\""
      << html_escape(s.airframe_frame) << ", " << p.size() << " rotors, top view\">\n"
      << "<defs><marker id=\"spin-tip\" markerWidth=\"6\" markerHeight=\"6\" refX=\"3\" refY=\"3\" orient=\"auto\">"
         "<path d=\"M0,0 L6,3 L0,6 z\" fill=\"#333\"/></marker></defs>\n"
      << "<line x1=\"" << kMid << "\" y1=\"" << kMid + 12 << "\" x2=\"" << kMid << "\" y2=\"" << kMid - 24
      << "\" stroke=\"#333\" stroke-width=\"2\" marker-end=\"url(#spin-tip)\"/><text x=\"" << kMid + 6 << "\" y=\""
      << kMid - 16 << "\" font-size=\"11\">front (x)</text>\n";
    // A lower rotor (z > 0 in FRD) of a pair sits under an upper one: it is
    // drawn offset, first, so that both show.
    const auto under = [&](std::size_t i) {
        for (std::size_t j = 0; j < p.size(); ++j) {
            if (j != i && std::hypot(p[j][0] - p[i][0], p[j][1] - p[i][1]) < 1e-3 && p[j][2] < p[i][2]) return true;
        }
        return false;
    };
    const auto cx = [&](std::size_t i) { return kMid + p[i][1] * scale + (under(i) ? 1.1 * kDisc : 0); };
    const auto cy = [&](std::size_t i) { return kMid - p[i][0] * scale + (under(i) ? 1.1 * kDisc : 0); };
    for (std::size_t i = 0; i < p.size(); ++i) {
        h << "<line x1=\"" << kMid << "\" y1=\"" << kMid << "\" x2=\"" << num(cx(i)) << "\" y2=\"" << num(cy(i))
          << "\" stroke=\"#bbb\" stroke-width=\"3\"/>\n";
    }
    for (const bool lower : {true, false}) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (under(i) != lower) continue;
            const double x = cx(i), y = cy(i);
            const bool ccw = s.airframe_spins[i] > 0;
            const char* colour = ccw ? "#0072B2" : "#D55E00";
            h << "<circle class=\"rotor " << (ccw ? "ccw" : "cw") << "\" cx=\"" << num(x) << "\" cy=\"" << num(y)
              << "\" r=\"" << kDisc << "\" fill=\"" << (lower ? "white" : colour) << "\" fill-opacity=\""
              << (lower ? "1" : "0.3") << "\" stroke=\"" << colour << "\" stroke-width=\"2\"><title>rotor " << i + 1 << ": ("
              << num(p[i][0], 3) << ", " << num(p[i][1], 3) << ", " << num(p[i][2], 3) << ") m, "
              << (ccw ? "counter-clockwise" : "clockwise") << "</title></circle>\n";
            // The spin: an arc just outside the disc's top, its arrow head
            // the way the rotor turns seen from above (screen y grows down).
            const double r = kDisc + 5;
            h << "<path d=\"M" << num(ccw ? x + r : x - r) << "," << num(y) << " A" << r << "," << r << " 0 0 "
              << (ccw ? 0 : 1) << " " << num(ccw ? x - r : x + r) << "," << num(y) << "\" fill=\"none\" stroke=\""
              << colour << "\" stroke-width=\"1.5\" marker-end=\"url(#spin-tip)\"/>\n<text x=\"" << num(x) << "\" y=\""
              << num(y + 5) << "\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" << i + 1 << "</text>\n";
        }
    }
    h << "</svg><figcaption>" << html_escape(s.airframe_frame) << ", " << p.size()
      << " rotors, seen from above: <span style=\"color:#0072B2\">counter-clockwise</span>, "
         "<span style=\"color:#D55E00\">clockwise</span>; a ring beside a disc is the lower rotor of a coaxial pair"
         "</figcaption></figure>\n";
}

void metrics_table(std::ostringstream& h, const Summary& s) {
    const auto& m = metrics_of(s);
    h << "<h2>Tracking and motors</h2>\n<table id=\"metrics\">\n";
    table_row(h, "attitude MSE (roll / pitch / both)", num(m.mse_roll_deg2) + " / " + num(m.mse_pitch_deg2) + " / " +
                                                             num(m.mse_attitude_deg2) + " deg^2");
    table_row(h, "rate MSE (p / q / r)", num(m.mse_roll_rate_dps2) + " / " + num(m.mse_pitch_rate_dps2) + " / " +
                                             num(m.mse_yaw_rate_dps2) + " (deg/s)^2");
    table_row(h, "largest motor command (limit)", num(m.max_motor_cmd) + " (" + num(m.motor_cmd_limit) + ")");
    table_row(h, "mixer band", "[" + num(m.motor_band[0]) + ", " + num(m.motor_band[1]) + "]");
    table_row(h, "motor ripple (RMS period-to-period change)", num(m.motor_ripple_rms) + " ESC units");
    table_row(h, "motor samples at the band's edges", num(100.0 * m.motor_band_edge_fraction, 3) + " %");
    table_row(h, "simulated / wall time", num(m.sim_s) + " s / " + num(m.wall_s) + " s (" + num(m.realtime_factor) + "x)");
    h << "</table>\n";
    if (s.plant_solver) {
        h << "<table id=\"plant-solver\">\n";
        const nlohmann::json solver = fields::write(*s.plant_solver);
        for (const auto& [k, v] : solver.items()) {
            table_row(h, "plant: " + k, v.is_string() ? v.get<std::string>() : v.is_number_float() ? num(v.get<double>()) : v.dump());
        }
        h << "</table>\n";
    }
}

// True when some value of the parameter has runs with an attitude MSE.
// One check's values over the runs as an empirical CDF (a step line), with
// the limit and the quantile bound as vertical lines: inline SVG, no tool.
void ecdf_svg(std::ostringstream& h, const CheckStatistics& c) {
    if (c.values.empty()) return;
    std::vector<double> v = c.values;
    std::sort(v.begin(), v.end());
    constexpr double W = 640, H = 220, L = 60, R = 20, T = 10, B = 40;
    double lo = std::min(v.front(), c.limit), hi = std::max(v.back(), c.limit);
    if (hi - lo < 1e-12) {
        lo -= 1;
        hi += 1;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    auto x = [&](double a) { return L + (a - lo) / (hi - lo) * (W - L - R); };
    auto y = [&](double f) { return T + (1 - f) * (H - T - B); };
    h << "<svg width=\"" << W << "\" height=\"" << H << "\" class=\"ecdf\" role=\"img\"><title>" << html_escape(c.name)
      << ": empirical distribution over " << v.size() << " runs</title>\n";
    h << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
      << "\" fill=\"none\" stroke=\"#999\"/>\n<polyline fill=\"none\" stroke=\"#0072B2\" stroke-width=\"1.5\" points=\"" << x(lo)
      << "," << y(0);
    const double n = static_cast<double>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        h << " " << x(v[i]) << "," << y(static_cast<double>(i) / n) << " " << x(v[i]) << "," << y(static_cast<double>(i + 1) / n);
    }
    h << " " << x(hi) << "," << y(1) << "\"/>\n";
    h << "<line x1=\"" << x(c.limit) << "\" x2=\"" << x(c.limit) << "\" y1=\"" << T << "\" y2=\"" << H - B
      << "\" stroke=\"#D55E00\" stroke-width=\"2\"/><text x=\"" << x(c.limit) + 4 << "\" y=\"" << T + 14
      << "\" fill=\"#D55E00\" font-size=\"12\">limit " << num(c.limit) << "</text>\n";
    if (c.quantile_bound) {
        h << "<line x1=\"" << x(*c.quantile_bound) << "\" x2=\"" << x(*c.quantile_bound) << "\" y1=\"" << T << "\" y2=\""
          << H - B << "\" stroke=\"#009E73\" stroke-dasharray=\"4 3\"/><text x=\"" << x(*c.quantile_bound) + 4 << "\" y=\""
          << T + 30 << "\" fill=\"#009E73\" font-size=\"12\">" << num(100 * c.quantile) << "th percentile bound</text>\n";
    }
    for (double f : {0.0, 0.5, 1.0}) {
        h << "<text x=\"" << L - 6 << "\" y=\"" << y(f) + 4 << "\" text-anchor=\"end\" font-size=\"11\">" << f << "</text>\n";
    }
    h << "<text x=\"" << L << "\" y=\"" << H - B + 16 << "\" font-size=\"11\">" << num(lo) << "</text><text x=\"" << W - R
      << "\" y=\"" << H - B + 16 << "\" text-anchor=\"end\" font-size=\"11\">" << num(hi) << "</text><text x=\""
      << (W + L - R) / 2 << "\" y=\"" << H - 6 << "\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(c.unit)
      << " (fraction of runs at or below)</text>\n</svg>\n";
}

// A statistical run: the decisions, and each check's distribution.
void statistics_section(std::ostringstream& h, const StatisticsSummary& st) {
    h << "<h2>Decisions over seeds</h2>\n<p class=\"meta\">" << st.runs << " runs from seed " << st.first_seed << " ("
      << html_escape(st.stopped) << "); each check must pass with probability &ge; " << num(st.pass_probability) << ", shown at "
      << num(100 * st.confidence) << " % confidence (" << st.looks << " looks, each at " << num(st.look_confidence)
      << "). Every run's values: <a href=\"runs.csv\">runs.csv</a>.</p>\n<table id=\"statistics-table\">\n<tr><th>check</th>"
         "<th>decision</th><th>runs</th><th>passes</th><th>lower</th><th>upper</th><th>decided at</th><th>claim</th></tr>\n";
    for (const auto& c : st.checks) {
        h << "<tr class=\"" << (c.decision == "undecided" || c.decision == "withheld" ? "undecided" : c.as_expected ? "pass" : "fail") << "\"><td>"
          << html_escape(c.name) << "</td><td>" << html_escape(c.decision) << "</td><td class=\"n\">" << c.runs
          << "</td><td class=\"n\">" << c.passes << "</td><td class=\"n\">" << num(c.lower_bound) << "</td><td class=\"n\">"
          << num(c.upper_bound) << "</td><td class=\"n\">" << (c.decided_at_run < 0 ? "-" : std::to_string(c.decided_at_run))
          << "</td><td>" << html_escape(c.claim) << "</td></tr>\n";
    }
    h << "</table>\n";
    if (!st.kept_runs.empty()) {
        h << "<p class=\"meta\">runs kept with every output:";
        for (const auto i : st.kept_runs) {
            char d[16];
            std::snprintf(d, sizeof d, "%04ld", static_cast<long>(i));
            h << " <a href=\"runs/" << d << "/report.html\">" << d << "</a>";
        }
        h << "</p>\n";
    }
    for (const auto& c : st.checks) {
        h << "<h3>" << html_escape(c.name) << "</h3>\n<p class=\"meta\">mean " << num(c.mean) << " &plusmn; " << num(c.sd)
          << " " << html_escape(c.unit) << " (sd), from " << num(c.min) << " to " << num(c.max) << "; worst run " << c.worst_run
          << "</p>\n";
        ecdf_svg(h, c);
    }
}

bool any_mse(const nlohmann::json& rows) {
    return std::any_of(rows.begin(), rows.end(), [](const nlohmann::json& r) { return r["mse_attitude_deg2_mean"].is_number(); });
}

// gnuplot: MSE mean +- sigma against each parameter, with min and max.
std::string sweep_plot(const std::string& dir, const std::string& name, const nlohmann::json& rows,
                       const std::string& sweep) {
    const std::string gnuplot = "/usr/bin/gnuplot";
    if (::access(gnuplot.c_str(), X_OK) != 0) return {};
    const std::string dat = dir + "/plots/sweep_" + name + ".dat";
    const std::string png = dir + "/plots/sweep_" + name + ".png";
    bool any_sigma = false;
    double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0, max_sd = 0;
    bool any_x = false;
    {
        std::ofstream d(dat);
        d << "# value mse_mean sigma min max runs\n";
        for (const auto& r : rows) {
            const bool sd = r.contains("mse_attitude_deg2_sd") && r["mse_attitude_deg2_sd"].is_number();
            any_sigma = any_sigma || sd;
            if (!r["mse_attitude_deg2_mean"].is_number()) continue;
            const double x = r["value"].get<double>();
            const double sigma = sd ? r["mse_attitude_deg2_sd"].get<double>() : 0.0;
            const double y_min = r["mse_attitude_deg2_min"].get<double>();
            const double y_max = r["mse_attitude_deg2_max"].get<double>();
            x_lo = any_x ? std::min(x_lo, x) : x;
            x_hi = any_x ? std::max(x_hi, x) : x;
            y_lo = any_x ? std::min(y_lo, y_min) : y_min;
            y_hi = any_x ? std::max(y_hi, y_max) : y_max;
            max_sd = std::max(max_sd, sigma);
            any_x = true;
            d << x << " " << r["mse_attitude_deg2_mean"].get<double>() << " " << sigma << " " << y_min << " " << y_max
              << " " << r["runs"].get<int>() << "\n";
        }
    }
    const std::string gp = dir + "/plots/sweep_" + name + ".gp";
    {
        std::ofstream g(gp);
        g << "set terminal pngcairo size 1000,500 noenhanced\nset output '" << png << "'\nset grid\nset key outside\n"
          << "set title 'attitude MSE against " << name << ": " << sweep << "'\nset xlabel '" << name
          << "'\nset ylabel 'attitude MSE [deg^2]'\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n";
        // A parameter swept over one value (a Monte Carlo sweep at one
        // setting): gnuplot cannot size an empty x range and warns on the
        // user's terminal, so the range is given.
        if (any_x && x_lo == x_hi) {
            const double pad = std::max(1.0, 0.1 * std::fabs(x_lo));
            g << "set xrange [" << x_lo - pad << ":" << x_hi + pad << "]\n";
        }
        // The same for the MSE: one run in all (a sweep stopped early), or
        // runs that all came out alike.
        if (any_x && y_lo == y_hi && max_sd == 0) {
            const double pad = std::max(1e-3, 0.1 * std::fabs(y_lo));
            g << "set yrange [" << y_lo - pad << ":" << y_hi + pad << "]\n";
        }
        g << "plot '" << dat << "' using 1:2:3 with yerrorlines lw 2 pt 7 lc '#0072B2' title '"
          << (any_sigma ? "mean +- sigma over the runs at this value" : "one run per value (no sigma)") << "', '" << dat
          << "' using 1:4 with points pt 6 lc '#D55E00' title 'min', '" << dat
          << "' using 1:5 with points pt 4 lc '#D55E00' title 'max'\n";
    }
    const auto child = process::spawn({gnuplot, gp});
    if (child.pid <= 0) return {};
    const int st = process::wait_for(child.pid);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) return {};
    return slurp(png);
}

// The sweep report's table of runs: those the caller chose (a sweep past a
// thousand runs lists those that did not pass and the worst by attitude
// MSE; every run is in sweep.csv and results.db).
void runs_table(std::ostringstream& h, const std::string& dir, const std::vector<std::string>& names,
                const std::vector<SweepRunRow>& shown, long total) {
    h << "<h2>Runs</h2>\n";
    if (static_cast<long>(shown.size()) < total) {
        h << "<p class=\"meta\">" << shown.size() << " of " << total
          << " runs: those that did not pass and the passing ones with the largest attitude MSE; every run is in sweep.csv "
             "and results.db</p>\n";
    }
    h << "<table id=\"runs-table\"><tr><th>run</th>";
    for (const auto& n : names) h << "<th>" << html_escape(n) << "</th>";
    h << "<th>seed</th><th>interface</th><th>verdict</th><th>attitude MSE</th><th>max motor</th><th>lost frames</th>"
         "<th>cause</th></tr>\n";
    for (const SweepRunRow& r : shown) {
        const std::string& v = r.verdict;
        // A passing run keeps only its result: no page to link.
        const bool page = ::access((dir + "/" + r.dir + "/report.html").c_str(), R_OK) == 0;
        h << "<tr class=\"" << (v == "pass" ? "pass" : v == "fail" ? "fail" : "incomplete") << "\"><td>";
        if (page) {
            h << "<a href=\"" << html_escape(r.dir) << "/report.html\">" << r.index << "</a></td>";
        } else {
            h << r.index << "</td>";
        }
        for (const double x : r.values) h << "<td class=\"n\">" << num(x) << "</td>";
        h << "<td class=\"n\">" << (r.seed >= 0 ? std::to_string(r.seed) : std::string("-")) << "</td><td>"
          << html_escape(r.iface) << "</td><td>" << html_escape(v) << "</td>";
        if (r.has_metrics) {
            h << "<td class=\"n\">" << num(r.mse_attitude_deg2) << "</td><td class=\"n\">" << num(r.max_motor_cmd)
              << "</td><td class=\"n\">" << static_cast<long long>(r.lost_frames) << "</td>";
        } else {
            h << "<td></td><td></td><td></td>";
        }
        h << "<td>" << html_escape(r.cause) << "</td></tr>\n";
    }
    h << "</table>\n";
}

}  // namespace

bool write_sweep_report(const std::string& dir, const nlohmann::json& j, const std::vector<std::string>& names,
                        const std::vector<SweepRunRow>& runs, bool want_plots, std::string& error) {
    std::ostringstream h;
    const std::string verdict = j.value("verdict", "incomplete");
    const std::string sweep = j.value("sweep", "");
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>sweep " << html_escape(sweep) << ": "
      << html_escape(verdict) << " - hilbench</title>\n<style>" << kStyle << "</style></head><body>\n";
    h << "<h1>sweep " << html_escape(sweep) << " <span id=\"verdict\" class=\"badge " << html_escape(verdict) << "\">"
      << html_escape(verdict) << "</span></h1>\n<p class=\"meta\">scenario " << html_escape(j.value("scenario", ""))
      << "; " << j.value("passed", 0) << " of " << j.value("runs", 0) << " runs passed, " << j.value("failed", 0)
      << " failed, " << j.value("infrastructure_errors", 0) << " infrastructure errors, " << j.value("not_run", 0)
      << " not run; " << j.value("workers", 1) << " workers, " << num(j.value("wall_s", 0.0)) << " s</p>\n";
    if (j.contains("cause")) h << "<p class=\"note\">" << html_escape(j["cause"].get<std::string>()) << "</p>\n";
    if (j.contains("worst")) {
        h << "<p class=\"meta\" id=\"worst\">largest attitude MSE: run " << j["worst"]["run"].get<int>() << ", "
          << num(j["worst"]["mse_attitude_deg2"].get<double>()) << " deg^2</p>\n";
    }
    h << "<h2>Attitude MSE against each parameter</h2>\n";
    const auto per = j.value("per_parameter", nlohmann::json::object());
    for (const auto& name : names) {
        if (!per.contains(name)) continue;
        h << "<table id=\"parameter-" << html_escape(name) << "\" class=\"parameter\"><tr><th>" << html_escape(name)
          << "</th><th>runs</th><th>passed</th><th>MSE mean</th><th>sigma</th><th>min</th><th>max</th></tr>\n";
        for (const auto& r : per[name]) {
            const auto f = [&](const char* k) { return r.contains(k) && r[k].is_number() ? num(r[k].get<double>()) : std::string("-"); };
            h << "<tr><td class=\"n\">" << num(r["value"].get<double>()) << "</td><td class=\"n\">" << r["runs"].get<int>()
              << "</td><td class=\"n\">" << r["passed"].get<int>() << "</td><td class=\"n\">" << f("mse_attitude_deg2_mean")
              << "</td><td class=\"n\">" << f("mse_attitude_deg2_sd") << "</td><td class=\"n\">" << f("mse_attitude_deg2_min")
              << "</td><td class=\"n\">" << f("mse_attitude_deg2_max") << "</td></tr>\n";
        }
        h << "</table>\n";
        // No run with an MSE (a sweep stopped before any finished): nothing to
        // plot, and gnuplot would only warn about the empty data.
        const bool plottable = any_mse(per[name]);
        const std::string png = want_plots && plottable ? sweep_plot(dir, name, per[name], sweep) : std::string();
        if (!png.empty()) {
            h << "<figure><img id=\"plot-sweep-" << html_escape(name) << "\" alt=\"MSE against " << html_escape(name)
              << "\" src=\"data:image/png;base64," << base64(png) << "\"></figure>\n";
        } else {
            h << "<p class=\"note\">no plot of " << html_escape(name)
              << (!want_plots  ? " (plots not requested)"
                  : !plottable ? " (no run has an attitude MSE yet)"
                               : " (gnuplot not installed or failed)")
              << "</p>\n";
        }
    }
    runs_table(h, dir, names, runs, j.value("runs", static_cast<long>(runs.size())));
    h << "</body></html>\n";
    if (!write_file_atomic(dir + "/sweep_report.html", h.str())) {
        error = "cannot write " + dir + "/sweep_report.html";
        return false;
    }
    return true;
}

bool write_run_report(const std::string& dir, const Summary& s, std::string& error) {
    std::ostringstream h;
    const std::string verdict = s.verdict;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(s.scenario) << ": "
      << html_escape(verdict) << " - hilbench</title>\n<style>" << kStyle << "</style></head><body>\n";
    h << "<h1>" << html_escape(s.scenario) << " <span id=\"verdict\" class=\"badge " << html_escape(verdict) << "\">"
      << html_escape(verdict) << "</span></h1>\n";
    h << "<p class=\"meta\">controller " << html_escape(s.controller_kind) << " (" << html_escape(s.controller_gains)
      << "), " << html_escape(s.mode) << " over " << html_escape(s.interface) << "; exit code " << s.exit_code << "</p>\n";
    if (!s.cause.empty()) h << "<p class=\"note\" id=\"cause\">" << html_escape(s.cause) << "</p>\n";
    for (const auto& w : s.warnings) h << "<p class=\"note\">warning: " << html_escape(w) << "</p>\n";
    if (s.statistics) {
        statistics_section(h, *s.statistics);
    } else {
        h << "<p class=\"meta\">outputs beside this file: <a href=\"summary.json\">summary.json</a>, <a href=\"junit.xml\">"
             "junit.xml</a>, <a href=\"signals.csv\">signals.csv</a>, <a href=\"bus.log\">bus.log</a></p>\n";
        verdict_table(h, s);
        if (s.metrics) metrics_table(h, s);
        airframe_svg(h, s);
        plots(h, dir, s);
        fault_timeline(h, s);
        if (s.metrics) {
            bus_stats(h, s);
            latency_histogram(h, s);
        }
    }
    h << "</body></html>\n";
    if (!write_file_atomic(dir + "/report.html", h.str())) {
        error = "cannot write " + dir + "/report.html";
        return false;
    }
    return true;
}

}  // namespace hilbench::bench
