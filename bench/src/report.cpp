#include "report.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hilbench/controller/autotune.hpp"

extern char** environ;

namespace hilbench::bench {
namespace {

std::string xml_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::ceil(p * static_cast<double>(v.size())) - 1));
    return v[i];
}

// Atomic replace, so a reader never sees half a summary.
void write_file(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << text;
    }
    std::rename(tmp.c_str(), path.c_str());
}

// Only flags that signal a detected problem (not output saturation).
constexpr std::uint8_t kDetectionFlags = 0x3F;

}  // namespace

Report::Report(const Scenario& s, const RunOptions& o) : s_(s), o_(o) {
    csv_ = std::fopen((o.out_dir + "/signals.csv").c_str(), "w");
    if (csv_ != nullptr) {
        std::fprintf(csv_,
                     "t_s,roll_ref_deg,roll_deg,pitch_ref_deg,pitch_deg,yaw_rate_ref_dps,yaw_rate_dps,yaw_deg,"
                     "p_dps,q_dps,r_dps,motor1_esc,motor2_esc,motor3_esc,motor4_esc,motor5_esc,motor6_esc,"
                     "rotor1_radps,rotor2_radps,rotor3_radps,rotor4_radps,rotor5_radps,rotor6_radps,"
                     "dist_x_Nm,dist_y_Nm,dist_z_Nm,dhat_x_Nm,dhat_y_Nm,dhat_z_Nm,answered,status_faults,"
                     "roll_rate_ref_dps,pitch_rate_ref_dps\n");
        std::fflush(csv_);
    }
}

Report::~Report() {
    if (csv_ != nullptr) std::fclose(csv_);
}

void Report::add_row(const Row& r) {
    rows_.push_back(r);
    if (csv_ == nullptr) return;
    // One row of 33 columns, formatted with std::to_chars (%.9g semantics,
    // about 3x cheaper than fprintf; docs/performance.md) and written at once.
    char buf[1024];
    char* p = buf;
    char* const end = buf + sizeof buf;
    auto num = [&](double v) {
        *p++ = ',';
        p = std::to_chars(p, end - 1, v, std::chars_format::general, 9).ptr;
    };
    p = std::to_chars(p, end, r.t_s, std::chars_format::fixed, 6).ptr;
    const double head[] = {r.ref_deg[0], r.euler_deg[0], r.ref_deg[1], r.euler_deg[1], r.ref_deg[2],
                           r.rate_dps[2], r.euler_deg[2], r.rate_dps[0], r.rate_dps[1], r.rate_dps[2]};
    for (double v : head) num(v);
    for (double m : r.motor) num(m);
    for (double w : r.rotor_radps) num(w);
    for (double d : r.dist_Nm) num(d);
    for (double d : r.dhat_Nm) num(d);
    *p++ = ',';
    *p++ = r.answered ? '1' : '0';
    *p++ = ',';
    p = std::to_chars(p, end, static_cast<unsigned>(r.faults)).ptr;
    num(r.rate_ref_dps[0]);
    num(r.rate_ref_dps[1]);
    *p++ = '\n';
    std::fwrite(buf, 1, static_cast<std::size_t>(p - buf), csv_);
    std::fflush(csv_);  // flushed every period: a killed run keeps what it had
}

void Report::on_status(double t_s, std::uint8_t faults, std::uint16_t compute_us) {
    max_compute_us_ = std::max(max_compute_us_, compute_us);
    if ((faults & kDetectionFlags) != 0) fault_times_.push_back(t_s);
}

std::vector<CheckOutcome> Report::evaluate() const {
    std::vector<CheckOutcome> out;
    for (const auto& c : s_.checks) {
        CheckOutcome o;
        o.name = c.name;
        o.limit = c.limit;
        // Error series of the check's axis inside its window.
        auto in_window = [&](const Row& r) { return r.t_s >= c.window_start_s && r.t_s <= c.window_end_s; };
        // Axes: 0 roll, 1 pitch (deg); 2 yaw rate, 3 roll rate, 4 pitch rate (deg/s).
        auto ref = [](const Row& r, int axis) { return axis < 3 ? r.ref_deg[axis] : r.rate_ref_dps[axis - 3]; };
        auto resp = [](const Row& r, int axis) {
            return axis < 2 ? r.euler_deg[axis] : axis == 2 ? r.rate_dps[2] : r.rate_dps[axis - 3];
        };
        auto err = [&](const Row& r, int axis) { return resp(r, axis) - ref(r, axis); };
        std::vector<int> axes;
        if (c.axis == "roll") axes = {0};
        if (c.axis == "pitch") axes = {1};
        if (c.axis == "yaw_rate") axes = {2};
        if (c.axis == "roll_rate") axes = {3};
        if (c.axis == "pitch_rate") axes = {4};
        if (c.axis == "attitude") axes = {0, 1};
        const std::string angle_unit = axes.front() >= 2 ? "deg/s" : "deg";
        switch (c.kind) {
            case Check::Kind::kMotorLimit: {
                double m = 0;
                for (const auto& r : rows_) for (double v : r.motor) m = std::max(m, v);
                o.value = m;
                o.unit = "ESC units";
                o.passed = m <= c.limit;
                break;
            }
            case Check::Kind::kMse: {
                // Eq. (24): mean of (response - reference)^2; "attitude" averages roll and pitch.
                double sum = 0;
                long n = 0;
                for (const auto& r : rows_) {
                    if (!in_window(r)) continue;
                    for (int a : axes) {
                        const double e = err(r, a);
                        sum += e * e;
                        ++n;
                    }
                }
                o.value = n > 0 ? sum / static_cast<double>(n) : 0;
                o.unit = angle_unit + "^2";
                o.passed = n > 0 && o.value <= c.limit;
                if (n == 0) o.detail = "no samples in the window";
                break;
            }
            case Check::Kind::kMaxAbsError: {
                double m = 0;
                for (const auto& r : rows_) {
                    if (!in_window(r)) continue;
                    for (int a : axes) m = std::max(m, std::abs(err(r, a)));
                }
                o.value = m;
                o.unit = angle_unit;
                o.passed = m <= c.limit;
                break;
            }
            case Check::Kind::kOvershoot:
            case Check::Kind::kSettlingTime:
            case Check::Kind::kSteadyStateError: {
                // Around the first reference step in the window, on the first axis.
                const int a = axes.front();
                std::size_t i0 = 0;
                double before = 0, after = 0;
                bool found = false;
                for (std::size_t i = 1; i < rows_.size(); ++i) {
                    if (!in_window(rows_[i])) continue;
                    if (ref(rows_[i], a) != ref(rows_[i - 1], a)) {
                        i0 = i;
                        before = ref(rows_[i - 1], a);
                        after = ref(rows_[i], a);
                        found = true;
                        break;
                    }
                }
                std::size_t i1 = rows_.size();
                for (std::size_t i = i0 + 1; found && i < rows_.size(); ++i) {
                    if (!in_window(rows_[i]) || ref(rows_[i], a) != after) {
                        i1 = i;
                        break;
                    }
                }
                if (!found || i1 <= i0 + 1) {
                    o.detail = "no reference step in the window";
                    o.unit = c.kind == Check::Kind::kSettlingTime ? "s" : (c.kind == Check::Kind::kOvershoot ? "%" : angle_unit);
                    o.passed = false;
                    break;
                }
                const double step = after - before;
                auto y = [&](std::size_t i) { return resp(rows_[i], a); };
                if (c.kind == Check::Kind::kOvershoot) {
                    double peak = 0;
                    for (std::size_t i = i0; i < i1; ++i) peak = std::max(peak, (y(i) - after) * (step > 0 ? 1 : -1));
                    o.value = std::abs(step) > 0 ? 100.0 * peak / std::abs(step) : 0;
                    o.unit = "%";
                } else if (c.kind == Check::Kind::kSettlingTime) {
                    const double band = c.band_fraction * std::abs(step);
                    std::size_t last_out = i0;
                    for (std::size_t i = i0; i < i1; ++i) if (std::abs(y(i) - after) > band) last_out = i;
                    o.value = rows_[std::min(last_out + 1, i1 - 1)].t_s - rows_[i0].t_s;
                    o.unit = "s";
                    if (last_out + 1 >= i1) o.detail = "never settled inside the window";
                } else {
                    // Mean |error| over the last 0.5 s before the next step or the window end.
                    double sum = 0;
                    long n = 0;
                    for (std::size_t i = i0; i < i1; ++i) {
                        if (rows_[i].t_s >= rows_[i1 - 1].t_s - 0.5) {
                            sum += std::abs(y(i) - after);
                            ++n;
                        }
                    }
                    o.value = n > 0 ? sum / static_cast<double>(n) : 0;
                    o.unit = angle_unit;
                }
                o.passed = o.value <= c.limit && o.detail.empty();
                break;
            }
            case Check::Kind::kDeadlineMisses:
                o.value = static_cast<double>(deadline_misses);
                o.unit = "periods";
                o.passed = o.value <= c.limit;
                break;
            case Check::Kind::kConsecutiveLost:
                o.value = max_consecutive_lost;
                o.unit = "periods";
                o.passed = o.value <= c.limit;
                break;
            case Check::Kind::kLatencyP99:
                o.value = percentile(latency_us, 0.99);
                o.unit = "us";
                o.passed = !latency_us.empty() && o.value <= c.limit;
                break;
            case Check::Kind::kFaultDetected: {
                o.unit = "periods";
                double first = -1;
                for (double t : fault_times_) {
                    if (t + 1e-9 >= fault_start_s) {
                        first = t;
                        break;
                    }
                }
                if (fault_start_s > 1e299) {
                    o.detail = "the scenario injects no CAN fault";
                } else if (first < 0) {
                    o.detail = "the controller never reported a fault";
                    o.value = 1e9;
                } else {
                    o.value = std::round((first - fault_start_s) / s_.dt_s);
                }
                o.passed = o.detail.empty() && o.value <= c.limit;
                break;
            }
            case Check::Kind::kAutotuneCompleted:
                o.unit = "s";
                if (autotune_.done_at_s >= 0) {
                    o.value = autotune_.done_at_s;
                } else {
                    o.value = rows_.empty() ? 0 : rows_.back().t_s;
                    o.detail = autotune_.frames == 0          ? "the controller sent no CTRL_AUTOTUNE frame"
                               : autotune_.failed_at_s >= 0 ? "the controller reported a failed identification"
                                                            : "the identification did not finish";
                }
                o.passed = o.detail.empty() && o.value <= c.limit;
                break;
        }
        o.as_expected = o.passed == (c.expect == "pass");
        out.push_back(o);
    }
    return out;
}

void Report::write_summary(const std::string& verdict, int exit_code, const std::string& cause,
                           const std::vector<CheckOutcome>& checks) const {
    using nlohmann::json;
    json j;
    j["scenario"] = s_.name;
    j["scenario_file"] = s_.path;
    j["verdict"] = verdict;
    j["exit_code"] = exit_code;
    j["cause"] = cause;
    j["mode"] = s_.mode;
    j["interface"] = o_.iface;
    j["controller"] = {{"kind", s_.controller_kind}, {"gains", s_.gains_path}, {"process", o_.controller}};
    // What the scenario injected, so that the verdict names the fault.
    j["injected_faults"] = json::array();
    static const char* const plant_kinds[] = {"rotor_efficiency", "rotor_failure", "payload", "sensor_bias",
                                              "sensor_nan", "sensor_freeze"};
    static const char* const can_kinds[] = {"drop", "duplicate", "corrupt", "delay", "reorder", "silence", "foreign_flood"};
    for (const auto& f : s_.plant_faults) {
        json e = {{"kind", plant_kinds[static_cast<int>(f.kind)]}, {"start_s", f.at_s}};
        if (f.duration_s < 1e299) e["end_s"] = f.at_s + f.duration_s;
        j["injected_faults"].push_back(e);
    }
    for (const auto& f : s_.can_faults) {
        j["injected_faults"].push_back({{"kind", std::string("can_") + can_kinds[static_cast<int>(f.kind)]},
                                        {"start_s", f.start_s}, {"end_s", f.end_s}, {"direction", f.direction}});
    }
    j["checks"] = json::array();
    for (const auto& c : checks) {
        j["checks"].push_back({{"name", c.name}, {"passed", c.passed}, {"as_expected", c.as_expected},
                               {"value", c.value}, {"limit", c.limit}, {"unit", c.unit}, {"detail", c.detail}});
    }
    double mse[2] = {0, 0};
    long n = 0;
    double max_motor = 0;
    for (const auto& r : rows_) {
        for (int a = 0; a < 2; ++a) mse[a] += (r.euler_deg[a] - r.ref_deg[a]) * (r.euler_deg[a] - r.ref_deg[a]);
        for (double m : r.motor) max_motor = std::max(max_motor, m);
        ++n;
    }
    const double sim_s = rows_.empty() ? 0 : rows_.back().t_s;
    json m;
    const double nd = n > 0 ? static_cast<double>(n) : 1.0;
    m["mse_deg2"] = {{"roll", mse[0] / nd}, {"pitch", mse[1] / nd}, {"attitude", (mse[0] + mse[1]) / (2.0 * nd)}};
    m["max_motor_cmd"] = max_motor;
    m["motor_cmd_limit"] = 1.0;
    m["cycles"] = rows_.size();
    m["deadline_misses"] = deadline_misses;
    m["missing_answers"] = missing_answers;
    m["frames_tx"] = frames_tx;
    m["frames_rx"] = frames_rx;
    m["crc_errors"] = codec_errors[3];
    m["codec_errors"] = json::array();
    for (std::uint64_t e : codec_errors) m["codec_errors"].push_back(e);
    m["lost_frames"] = injected.dropped + injected.silenced;
    m["late_frames"] = late_frames;
    m["duplicate_frames"] = duplicates;
    m["foreign_frames_sent"] = foreign_sent;
    m["foreign_frames_rx"] = foreign_rx;
    m["error_frames"] = error_frames;
    m["max_consecutive_lost"] = max_consecutive_lost;
    m["injected"] = {{"dropped", injected.dropped}, {"duplicated", injected.duplicated},
                     {"corrupted", injected.corrupted}, {"silenced", injected.silenced},
                     {"delayed", injected.delayed}, {"reordered", injected.reordered}};
    if (!period_lateness_us.empty()) {
        m["period_lateness_us"] = {{"p50", percentile(period_lateness_us, 0.5)},
                                   {"p99", percentile(period_lateness_us, 0.99)},
                                   {"p999", percentile(period_lateness_us, 0.999)},
                                   {"max", *std::max_element(period_lateness_us.begin(), period_lateness_us.end())}};
    }
    if (!realtime_options.empty()) {
        json ro = json::object();
        for (const auto& [k, v] : realtime_options) ro[k] = v;
        m["realtime_options"] = ro;
    }
    m["latency_us"] = {{"p50", percentile(latency_us, 0.5)}, {"p99", percentile(latency_us, 0.99)},
                       {"p999", percentile(latency_us, 0.999)},
                       {"max", latency_us.empty() ? 0 : *std::max_element(latency_us.begin(), latency_us.end())}};
    {
        // Sensor-to-command latency histogram, bin upper edges in us.
        static const double edges[] = {50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 1e300};
        json h = json::array();
        std::size_t counts[std::size(edges)] = {};
        for (double v : latency_us) {
            std::size_t b = 0;
            while (v > edges[b]) ++b;
            ++counts[b];
        }
        for (std::size_t b = 0; b < std::size(edges); ++b) {
            h.push_back({{"le_us", edges[b] > 1e299 ? json("inf") : json(edges[b])}, {"count", counts[b]}});
        }
        m["latency_histogram"] = h;
    }
    m["controller_compute_us_max"] = max_compute_us_;
    m["unencodable_frames"] = unencodable_frames;
    if (unencodable_frames > 0) m["first_unencodable_s"] = first_unencodable_s;
    {
        double e[3] = {0, 0, 0};
        for (const auto& r : rows_) {
            const double d[3] = {r.rate_dps[0] - r.rate_ref_dps[0], r.rate_dps[1] - r.rate_ref_dps[1],
                                 r.rate_dps[2] - r.ref_deg[2]};
            for (int a = 0; a < 3; ++a) e[a] += d[a] * d[a];
        }
        const double nr = rows_.empty() ? 1.0 : static_cast<double>(rows_.size());
        m["mse_rate_dps2"] = {{"roll_rate", e[0] / nr}, {"pitch_rate", e[1] / nr}, {"yaw_rate", e[2] / nr}};
    }
    if (autotune_.frames > 0) {
        m["autotune"] = {{"state", autotune_.state == 1 ? "done" : autotune_.state == 2 ? "failed" : "running"},
                         {"Kp", autotune_.Kp}, {"delay_s", autotune_.delay_s}, {"period_s", autotune_.period_s},
                         {"done_at_s", autotune_.done_at_s}};
    }
    m["sim_s"] = sim_s;
    m["wall_s"] = wall_s;
    m["realtime_factor"] = wall_s > 0 ? sim_s / wall_s : 0;
    j["metrics"] = m;
    if (!warnings.empty()) j["warnings"] = warnings;
    if (!plots_note_.empty()) j["plots_note"] = plots_note_;
    write_file(o_.out_dir + "/summary.json", j.dump(2) + "\n");
}

void Report::on_unencodable(double t_s, int, can::CodecStatus) {
    if (unencodable_frames++ == 0) first_unencodable_s = t_s;
}

void Report::on_autotune(double t_s, int state, double Kp, double delay_s, double period_s) {
    ++autotune_.frames;
    autotune_.state = state;
    if (state == 1 && autotune_.done_at_s < 0) {
        autotune_.done_at_s = t_s;
        autotune_.Kp = Kp;
        autotune_.delay_s = delay_s;
        autotune_.period_s = period_s;
    }
    if (state == 2 && autotune_.failed_at_s < 0) autotune_.failed_at_s = t_s;
}

void Report::write_autotune() const {
    if (autotune_.frames == 0) return;
    using nlohmann::json;
    json j;
    j["scenario"] = s_.name;
    j["state"] = autotune_.done_at_s >= 0 ? "done" : autotune_.failed_at_s >= 0 ? "failed" : "running";
    if (autotune_.done_at_s >= 0) {
        // The controller identified G(s) = Kp e^(-ds)/s (eqs. 19-22); the gains
        // follow from eq. (23) with the scenario's beta, as section 3.2 does.
        const auto g = controller::tune_from_ipd(controller::IpdModel{autotune_.Kp, autotune_.delay_s}, s_.autotune_beta);
        j["done_at_s"] = autotune_.done_at_s;
        j["model"] = {{"Kp", autotune_.Kp}, {"delay_s", autotune_.delay_s}, {"period_s", autotune_.period_s},
                      {"omega1_radps", autotune_.period_s > 0 ? 2 * 3.141592653589793 / autotune_.period_s : 0.0}};
        j["beta"] = s_.autotune_beta;
        j["gains_eq23"] = {{"Kc", g.Kc}, {"tauI_s", g.tauI_s}, {"tauD_s", g.tauD_s}};
        j["paper"] = {{"Kp", 0.9675}, {"delay_s", 0.108}, {"Kc", 3.61}, {"tauI_s", 0.2}, {"tauD_s", 0.0019},
                      {"note", "Table 2 / section 4.2; its tauI and tauD are not eq. (23)'s, see docs/controller.md"}};
    }
    write_file(o_.out_dir + "/autotune.json", j.dump(2) + "\n");
}

void Report::write_summary_incomplete() { write_summary("incomplete", -1, "run in progress or killed", {}); }

void Report::write_junit(const std::vector<CheckOutcome>& checks, const std::string& cause) const {
    int failures = 0;
    for (const auto& c : checks) failures += c.as_expected ? 0 : 1;
    if (!cause.empty()) ++failures;
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += "<testsuite name=\"" + xml_escape(s_.name) + "\" tests=\"" + std::to_string(checks.size() + 1) +
         "\" failures=\"" + std::to_string(failures) + "\" time=\"" + std::to_string(wall_s) + "\">\n";
    x += "  <testcase classname=\"" + xml_escape(s_.name) + "\" name=\"run completed\">";
    if (!cause.empty()) x += "<failure message=\"" + xml_escape(cause) + "\"/>";
    x += "</testcase>\n";
    for (const auto& c : checks) {
        x += "  <testcase classname=\"" + xml_escape(s_.name) + "\" name=\"" + xml_escape(c.name) + "\">";
        if (!c.as_expected) {
            x += "<failure message=\"" + xml_escape(c.name + ": value " + std::to_string(c.value) + " " + c.unit +
                                                    ", limit " + std::to_string(c.limit) + (c.passed ? " (expected to fail)" : "") +
                                                    (c.detail.empty() ? "" : ", " + c.detail)) + "\"/>";
        }
        x += "</testcase>\n";
    }
    x += "</testsuite>\n";
    write_file(o_.out_dir + "/junit.xml", x);
}

void Report::write_plots() {
    if (!o_.plots) {
        plots_note_ = "plots not requested (--no-plots)";
        return;
    }
    // gnuplot is optional: without it the run still passes, and the summary says so.
    if (::access("/usr/bin/gnuplot", X_OK) != 0) {
        plots_note_ = "gnuplot not installed (Debian gnuplot-nox): no plots";
        return;
    }
    const std::string dir = o_.out_dir;
    const std::string script = dir + "/plots/plots.gp";
    std::ofstream gp(script);
    gp << "set datafile separator ','\nset terminal pngcairo size 1000,500 noenhanced\nset grid\nset key outside\n"
          "set xlabel 't [s]'\n"
       << "set output '" << dir << "/plots/roll.png'\nset ylabel 'roll [deg]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:2 with lines title 'reference', '' every ::1 using 1:3 with lines title 'roll'\n"
       << "set output '" << dir << "/plots/pitch.png'\nset ylabel 'pitch [deg]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:4 with lines title 'reference', '' every ::1 using 1:5 with lines title 'pitch'\n"
       << "set output '" << dir << "/plots/yaw_rate.png'\nset ylabel 'yaw rate [deg/s]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:6 with lines title 'reference', '' every ::1 using 1:7 with lines title 'yaw rate'\n"
       << "set output '" << dir << "/plots/rates.png'\nset ylabel 'body rate [deg/s]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:32 with lines title 'p* (rate mode)', '' every ::1 using 1:9 with lines title 'p', "
       << "'' every ::1 using 1:33 with lines title 'q* (rate mode)', '' every ::1 using 1:10 with lines title 'q'\n"
       << "set output '" << dir << "/plots/motors.png'\nset ylabel 'ESC command'\nset yrange [-0.05:1.05]\n"
       << "plot for [i=12:17] '" << dir << "/signals.csv' every ::1 using 1:i with lines title sprintf('motor %d', i-11), "
       << "1.0 with lines dt 2 lc 'black' title 'limit', 0.0 with lines dt 2 lc 'black' notitle\n"
       << "set autoscale y\nset output '" << dir << "/plots/disturbance.png'\nset ylabel 'torque [N m]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:24 with lines title 'true d_x', '' every ::1 using 1:27 with lines title 'estimate d_x', "
       << "'' every ::1 using 1:25 with lines title 'true d_y', '' every ::1 using 1:28 with lines title 'estimate d_y'\n";
    gp.close();
    std::string gnuplot = "/usr/bin/gnuplot";
    std::string arg = script;
    char* argv[] = {gnuplot.data(), arg.data(), nullptr};
    pid_t pid = -1;
    if (posix_spawn(&pid, gnuplot.c_str(), nullptr, nullptr, argv, environ) == 0) {
        int st = 0;
        ::waitpid(pid, &st, 0);
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            plots_note_ = "gnuplot failed; see plots/plots.gp";
        }
    }
}

RunResult Report::finish(const std::string& early_stop_cause) {
    if (csv_ != nullptr) {
        std::fclose(csv_);
        csv_ = nullptr;
    }
    const auto checks = evaluate();
    RunResult r;
    bool all = early_stop_cause.empty();
    for (const auto& c : checks) all = all && c.as_expected;
    r.verdict = all ? "pass" : "fail";
    r.exit_code = all ? 0 : 1;
    r.cause = early_stop_cause;
    if (r.cause.empty() && !all) {
        for (const auto& c : checks) {
            if (!c.as_expected) {
                r.cause = "check '" + c.name + "' " + (c.passed ? "passed but was expected to fail" : "failed") +
                          ": " + std::to_string(c.value) + " " + c.unit + " vs limit " + std::to_string(c.limit);
                break;
            }
        }
    }
    write_plots();
    write_autotune();
    write_junit(checks, early_stop_cause);
    write_summary(r.verdict, r.exit_code, r.cause, checks);
    return r;
}

void Report::finish_incomplete(const RunResult& r) {
    if (csv_ != nullptr) {
        std::fclose(csv_);
        csv_ = nullptr;
    }
    write_summary("incomplete", r.exit_code, r.cause, {});
    write_junit({}, r.cause.empty() ? "incomplete" : "incomplete: " + r.cause);
}

}  // namespace hilbench::bench
