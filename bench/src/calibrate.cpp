#include "hilbench/bench/calibrate.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/common/run_dir.hpp"
#include "hilbench/config/config_error.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "summary.hpp"

namespace hilbench::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Evaluation {
    std::vector<double> x;
    bool done = false;
    double Kp = 0, delay_s = 0, period_s = 0;
    std::complex<double> G{0, 0};
    double cost = kInf;
};

// G(jw) of G(s) = Kp e^(-ds)/s (eq. 21).
std::complex<double> ipd_response(double Kp, double delay_s, double w) {
    return Kp * std::exp(std::complex<double>(0, -w * delay_s)) / std::complex<double>(0, w);
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string number(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

// The base vehicle file with `values` replacing (or adding) their keys, and
// `header` as a comment block in front of them.
std::string vehicle_text(const std::string& base, const std::map<std::string, double>& values, const std::string& header,
                         const std::string& name) {
    std::istringstream in(base);
    std::string out, line;
    while (std::getline(in, line)) {
        const auto colon = line.find(':');
        const std::string key = colon == std::string::npos ? "" : line.substr(0, colon);
        if (values.count(key) != 0) continue;
        if (key == "name" && !name.empty()) {
            out += "name: " + name + "\n";
            continue;
        }
        out += line + "\n";
    }
    out += header;
    for (const auto& [k, v] : values) out += k + ": " + number(v) + "\n";
    return out;
}

class Calibrator {
public:
    Calibrator(const CalibrateOptions& o, const Scenario& s, std::string base, const plant::VehicleParameters& bp,
               const std::atomic<bool>& stop)
        : o_(o), s_(s), base_(std::move(base)), bp_(bp), stop_(stop) {}

    // The values a parameter vector sets, with the spin-down lag kept in its
    // base ratio to the spin-up lag when the latter is fitted.
    std::map<std::string, double> values(const std::vector<double>& x) const {
        std::map<std::string, double> v;
        for (std::size_t i = 0; i < x.size(); ++i) v[o_.params[i].key] = x[i];
        const auto up = v.find("motor_time_constant_s");
        if (up != v.end() && v.count("motor_time_constant_down_s") == 0) {
            if (bp_.motor_time_constant_down_s > 0.0) {
                v["motor_time_constant_down_s"] = up->second * bp_.motor_time_constant_down_s / bp_.motor_time_constant_s;
            }
        }
        return v;
    }

    Evaluation evaluate(const std::vector<double>& x) {
        Evaluation e;
        e.x = x;
        const std::string dir = o_.work_dir + "/eval_" + std::to_string(evals_.size());
        ::mkdir(dir.c_str(), 0755);
        const std::string vehicle = dir + "/vehicle.yaml";
        std::ofstream(vehicle) << vehicle_text(base_, values(x), "", "");
        const int n = std::max(o_.seeds, 1);
        int done = 0;
        for (int k = 0; k < n && !stop_.load(); ++k) {
            Scenario s = s_;
            s.vehicle_path = vehicle;
            s.sensors.seed = s_.sensors.seed + static_cast<std::uint64_t>(k);
            RunOptions ro;
            ro.iface = "virtual";
            ro.out_dir = dir + "/run" + (n > 1 ? "_" + std::to_string(k) : "");
            ro.progress = false;
            ro.plots = false;
            const RunResult r = run_scenario(s, ro, stop_);
            const auto sum = read_summary(ro.out_dir + "/summary.json");
            if (!r.wrote_outputs || !sum || !sum->metrics.autotune || sum->metrics.autotune->state != "done") break;
            const auto& a = *sum->metrics.autotune;
            e.Kp += a.Kp / n;
            e.delay_s += a.delay_s / n;
            e.period_s += a.period_s / n;
            e.G += ipd_response(a.Kp, a.delay_s, 2.0 * std::numbers::pi / a.period_s) / static_cast<double>(n);
            ++done;
        }
        // Every seed must complete the relay test, or the point is not a candidate.
        if (done == n) {
            e.done = true;
            e.cost = std::norm(e.G - o_.target_G) / std::norm(o_.target_G) +
                     std::pow(e.period_s / o_.target_period_s - 1.0, 2);
        }
        evals_.push_back(e);
        if (o_.progress) {
            std::fprintf(stderr, "[calibrate] %3zu:", evals_.size());
            for (std::size_t i = 0; i < x.size(); ++i) std::fprintf(stderr, " %s=%s", o_.params[i].key.c_str(), number(x[i]).c_str());
            if (e.done) {
                std::fprintf(stderr, " -> Kp %.4f d %.4f s period %.3f s, cost %.4g\n", e.Kp, e.delay_s, e.period_s, e.cost);
            } else {
                std::fprintf(stderr, " -> the relay test did not complete\n");
            }
        }
        return e;
    }

    Evaluation search() {
        const std::size_t n = o_.params.size();
        Evaluation best;
        // Coarse grid over the box.
        std::vector<int> idx(n, 0);
        const int g = std::max(o_.grid_points, 2);
        for (;;) {
            std::vector<double> x(n);
            for (std::size_t i = 0; i < n; ++i) {
                x[i] = o_.params[i].lo + (o_.params[i].hi - o_.params[i].lo) * idx[i] / (g - 1);
            }
            const Evaluation e = evaluate(x);
            if (e.cost < best.cost) best = e;
            if (stop_.load() || budget_spent()) return best;
            std::size_t k = 0;
            while (k < n && ++idx[k] == g) idx[k++] = 0;
            if (k == n) break;
        }
        if (!best.done) return best;
        // Pattern search: one coordinate at a time, both directions, the
        // step halving when nothing improves.
        std::vector<double> step(n);
        for (std::size_t i = 0; i < n; ++i) step[i] = (o_.params[i].hi - o_.params[i].lo) / (g - 1) / 2.0;
        for (int round = 0; round < 6 && !budget_spent() && !stop_.load(); ++round) {
            bool improved = false;
            for (std::size_t i = 0; i < n && !budget_spent(); ++i) {
                for (const double dir : {-1.0, 1.0}) {
                    std::vector<double> x = best.x;
                    x[i] = std::clamp(x[i] + dir * step[i], o_.params[i].lo, o_.params[i].hi);
                    if (x[i] == best.x[i]) continue;
                    const Evaluation e = evaluate(x);
                    if (e.cost < best.cost) {
                        best = e;
                        improved = true;
                        break;
                    }
                    if (budget_spent()) break;
                }
            }
            if (!improved) {
                for (double& st : step) st /= 2.0;
            }
        }
        return best;
    }

    [[nodiscard]] bool budget_spent() const { return static_cast<int>(evals_.size()) >= o_.max_evaluations; }
    [[nodiscard]] const std::vector<Evaluation>& evaluations() const { return evals_; }

private:
    const CalibrateOptions& o_;
    const Scenario& s_;
    std::string base_;
    const plant::VehicleParameters& bp_;  // the base vehicle, loaded once
    const std::atomic<bool>& stop_;
    std::vector<Evaluation> evals_;
};

std::string header(const CalibrateOptions& o, const Evaluation& best, std::size_t evaluations) {
    std::ostringstream h;
    const auto dG = best.G - o.target_G;
    h << "\n# Fitted by `hilbench calibrate " << o.scenario << "` (" << evaluations << " evaluations of "
      << std::max(o.seeds, 1) << " lockstep run(s) of the\n"
      << "# relay test in process): the keys below are the fit; everything above is the base vehicle.\n"
      << "# target: G(jw1) = " << number(o.target_G.real()) << (o.target_G.imag() < 0 ? " - " : " + ")
      << number(std::abs(o.target_G.imag())) << "i at period " << number(o.target_period_s) << " s\n"
      << "# fitted: G(jw1) = " << number(best.G.real()) << (best.G.imag() < 0 ? " - " : " + ")
      << number(std::abs(best.G.imag())) << "i at period " << number(best.period_s) << " s (Kp " << number(best.Kp)
      << ", d " << number(best.delay_s) << " s)\n"
      << "# residuals: |G - G_target| / |G_target| = " << number(std::abs(dG) / std::abs(o.target_G))
      << ", period " << number(100.0 * (best.period_s / o.target_period_s - 1.0)) << " %, cost " << number(best.cost)
      << "\n";
    return h.str();
}

void write_trace(const CalibrateOptions& o, const std::vector<Evaluation>& evals) {
    nlohmann::json j;
    j["scenario"] = o.scenario;
    j["seeds_per_evaluation"] = std::max(o.seeds, 1);
    j["target"] = {{"G_re", o.target_G.real()}, {"G_im", o.target_G.imag()}, {"period_s", o.target_period_s}};
    for (const auto& p : o.params) j["parameters"].push_back({{"key", p.key}, {"lo", p.lo}, {"hi", p.hi}});
    for (const auto& e : evals) {
        nlohmann::json r = {{"x", e.x}, {"done", e.done}};
        if (e.done) {
            r.update({{"Kp", e.Kp}, {"delay_s", e.delay_s}, {"period_s", e.period_s}, {"G_re", e.G.real()},
                      {"G_im", e.G.imag()}, {"cost", e.cost}});
        }
        j["evaluations"].push_back(r);
    }
    std::ofstream(o.work_dir + "/calibration.json") << j.dump(1) << "\n";
}

}  // namespace

std::vector<FitParameter> default_fit_parameters() {
    return {{"attitude_estimator_lag_s", 0.0, 0.15}, {"gyro_lpf_cutoff_hz", 8.0, 80.0}, {"motor_time_constant_s", 0.02, 0.08}};
}

bool parse_fit_parameter(const std::string& text, FitParameter& out, std::string& error) {
    const auto eq = text.find('=');
    const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos) {
        error = "'" + text + "': expected key=lo:hi";
        return false;
    }
    out.key = text.substr(0, eq);
    char* end = nullptr;
    const std::string lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
    out.lo = std::strtod(lo.c_str(), &end);
    const bool lo_ok = end != lo.c_str() && *end == '\0';
    out.hi = std::strtod(hi.c_str(), &end);
    const bool hi_ok = end != hi.c_str() && *end == '\0';
    if (!lo_ok || !hi_ok || !std::isfinite(out.lo) || !std::isfinite(out.hi) || !(out.lo < out.hi)) {
        error = "'" + text + "': lo and hi must be numbers with lo < hi";
        return false;
    }
    for (const char* k : {"gyro_lpf_order", "attitude_lpf_order", "sensor_delay_samples"}) {
        if (out.key == k) {
            error = "'" + text + "': " + out.key + " is a whole number; calibrate fits continuous parameters";
            return false;
        }
    }
    for (const auto& spec : plant::vehicle_schema()) {
        if (out.key != spec.key) continue;
        if (out.lo < spec.min || out.hi > spec.max) {
            error = "'" + text + "': " + out.key + " must stay within [" + number(spec.min) + ", " + number(spec.max) + "]";
            return false;
        }
        return true;
    }
    error = "'" + text + "': " + out.key + " is not a vehicle-file key";
    return false;
}

int run_calibrate(const CalibrateOptions& opt, const std::atomic<bool>& stop) {
    CalibrateOptions o = opt;
    if (o.params.empty()) o.params = default_fit_parameters();
    Scenario s;
    try {
        s = load_scenario(o.scenario);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", e.what());
        return 2;
    }
    if (!o.base_vehicle.empty()) s.vehicle_path = o.base_vehicle;
    plant::VehicleParameters bp;
    try {
        bp = plant::load_vehicle(s.vehicle_path);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", e.what());
        return 2;
    }
    if (s.control != Scenario::Control::kRelayAutotune) {
        std::fprintf(stderr, "hilbench calibrate: %s: needs control: relay_autotune (the relay test identifies G)\n",
                     o.scenario.c_str());
        return 2;
    }
    if (!(o.target_period_s > 0.0) || !std::isfinite(std::abs(o.target_G)) || std::abs(o.target_G) == 0.0) {
        std::fprintf(stderr, "hilbench calibrate: the target needs a non-zero G and a positive period\n");
        return 2;
    }
    struct stat st {};
    std::string err;
    if (::stat(o.work_dir.c_str(), &st) == 0) {
        std::fprintf(stderr, "hilbench calibrate: %s exists; give a new --work-dir\n", o.work_dir.c_str());
        return 2;
    }
    if (!run_dir::create(o.work_dir, err)) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", err.c_str());
        return 3;
    }
    const std::string base = read_text(s.vehicle_path);
    Calibrator c(o, s, base, bp, stop);
    const Evaluation best = c.search();
    write_trace(o, c.evaluations());
    if (!best.done) {
        std::fprintf(stderr, "hilbench calibrate: no candidate completed the relay test (trace: %s/calibration.json)\n",
                     o.work_dir.c_str());
        return 1;
    }
    std::ofstream(o.out_vehicle) << vehicle_text(base, c.values(best.x), header(o, best, c.evaluations().size()),
                                                 bp.name + ", calibrated to the paper's relay test");
    try {
        (void)plant::load_vehicle(o.out_vehicle);  // what was written must load
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench calibrate: internal: the written vehicle does not load: %s\n", e.what());
        return 3;
    }
    std::printf("%s", header(o, best, c.evaluations().size()).c_str());
    std::printf("wrote %s (trace: %s/calibration.json)\n", o.out_vehicle.c_str(), o.work_dir.c_str());
    return 0;
}

}  // namespace hilbench::bench
