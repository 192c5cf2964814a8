#include "hilbench/bench/calibrate.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// chi^2 within this of the minimum: the 95 % profile-likelihood interval of
// one parameter (the chi-square quantile with one degree of freedom).
constexpr double kProfileDeltaChi2 = 3.84;

struct Evaluation {
    std::vector<double> x;
    bool done = false;
    std::string why;                         // why a seed's run did not give an observation
    std::vector<std::vector<double>> obs;    // per seed: the observed components
    std::vector<double> mean, sd;
    double Kp = 0, delay_s = 0;              // relay: means over the seeds
    double chi2 = kInf;
    double chi2_se = 0;                      // its seed noise: the jackknife standard error over the seeds
    std::uint64_t first_seed = 0;            // its seeds: first_seed .. first_seed + seeds - 1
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

std::string complex_text(std::complex<double> g) {
    return number(g.real()) + (g.imag() < 0 ? " - " : " + ") + number(std::abs(g.imag())) + "i";
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

constexpr const char* kWrittenBy =
    "# Written by hilbench calibrate: the base vehicle's text, then under each \"# Fitted by\" block the keys\n"
    "# that fit set. Do not edit by hand; re-run the commands the blocks name.\n";

// The base vehicle file with `values` replacing (or adding) their keys, and
// `header` as a comment block in front of them.
std::string vehicle_text(const std::string& base, const std::map<std::string, double>& values, const std::string& header,
                         const std::string& name) {
    std::istringstream in(base);
    std::string out = base.rfind(kWrittenBy, 0) == 0 || header.empty() ? "" : kWrittenBy;
    std::string line;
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

// Grid points per parameter: --grid, or 9 for one key, 6 for two, 4 for more.
int grid_points_of(const CalibrateOptions& o) {
    if (o.grid_points > 0) return o.grid_points;
    return o.params.size() == 1 ? 9 : o.params.size() == 2 ? 6 : 4;
}

// Every seed key of the scenario, set for seed index k: dryden disturbances
// in their order, then sensors.seed.
void apply_seed(Scenario& s, std::uint64_t seed) {
    std::uint64_t j = 0;
    for (auto& [axis, c] : s.disturbances) {
        if (c.kind == plant::DisturbanceKind::kDryden) c.seed = seed + kSeedKeyStride * j++;
    }
    s.sensors.seed = seed + kSeedKeyStride * j;
}

// One line of why a run gave no observation: its cause, or the checks that
// did not go as expected.
std::string why_not(const RunResult& r, const std::optional<Summary>& sum) {
    std::string w = "exit " + std::to_string(r.exit_code) + ", verdict " + r.verdict;
    if (!r.cause.empty()) w += ": " + r.cause;
    if (sum) {
        for (const auto& c : sum->checks) {
            if (!c.as_expected) w += "; check '" + c.name + "' " + (c.passed ? "passed" : "failed") + " (" + number(c.value) + ")";
        }
        if (sum->metrics->autotune && sum->metrics->autotune->state != "done") {
            w += "; the relay test is " + sum->metrics->autotune->state + " at the end of the run";
        }
    } else if (!r.wrote_outputs) {
        w += "; the run was refused before it wrote anything";
    }
    return w;
}

class Calibrator {
public:
    Calibrator(const CalibrateOptions& o, const Scenario& s, std::string base, const plant::VehicleParameters& bp,
               const std::atomic<bool>& stop)
        : o_(o), s_(s), base_(std::move(base)), bp_(bp), stop_(stop), relay_(o.target_mse_deg2 <= 0.0) {
        if (relay_) {
            target_ = {o.target_G.real(), o.target_G.imag(), o.target_period_s};
            names_ = {"G_re", "G_im", "period_s"};
        } else {
            target_ = {o.target_mse_deg2};
            names_ = {"mse_attitude_deg2"};
        }
    }

    // The values a parameter vector sets, with the spin-down lag kept in its
    // base ratio to the spin-up lag when the latter is fitted.
    std::map<std::string, double> values(const std::vector<double>& x) const {
        std::map<std::string, double> v;
        for (std::size_t i = 0; i < x.size(); ++i) v[o_.params[i].key] = x[i];
        const auto up = v.find("motor_time_constant_s");
        if (up != v.end() && v.count("motor_time_constant_down_s") == 0 && bp_.motor_time_constant_down_s > 0.0) {
            v["motor_time_constant_down_s"] = up->second * bp_.motor_time_constant_down_s / bp_.motor_time_constant_s;
        }
        return v;
    }

    std::string candidate_text(const std::vector<double>& x) const { return vehicle_text(base_, values(x), "", ""); }

    // The evaluation of x (flown once: a repeated x is looked up).
    const Evaluation& evaluate(const std::vector<double>& x) { return evaluate(x, o_.first_seed); }

    // x flown over the seeds first .. first + seeds - 1.
    const Evaluation& evaluate(const std::vector<double>& x, std::uint64_t first) {
        std::vector<double> key = x;
        key.push_back(static_cast<double>(first));
        if (const auto it = memo_.find(key); it != memo_.end()) return evals_[it->second];
        Evaluation e;
        e.x = x;
        e.first_seed = first;
        const std::string dir = o_.work_dir + "/eval_" + std::to_string(evals_.size());
        ::mkdir(dir.c_str(), 0755);
        const std::string vehicle = dir + "/vehicle.yaml";
        std::ofstream(vehicle) << candidate_text(x);
        for (int k = 0; k < o_.seeds && !stop_.load(); ++k) {
            Scenario s = s_;
            s.vehicle_path = vehicle;
            apply_seed(s, first + static_cast<std::uint64_t>(k));
            RunOptions ro;
            ro.iface = kVirtualIface;
            ro.out_dir = dir + "/seed_" + std::to_string(first + static_cast<std::uint64_t>(k));
            ro.progress = false;
            ro.plots = false;
            ro.log_format = LogFormat::kCsv;  // its logs are removed below: no signals.mcap to write
            const RunResult r = run_scenario(s, ro, stop_);
            const auto sum = read_summary(ro.out_dir + "/summary.json");
            std::vector<double> y;
            if (r.wrote_outputs && sum && relay_ && sum->metrics->autotune && sum->metrics->autotune->state == "done") {
                const auto& a = *sum->metrics->autotune;
                const auto G = ipd_response(a.Kp, a.delay_s, 2.0 * std::numbers::pi / a.period_s);
                y = {G.real(), G.imag(), a.period_s};
                e.Kp += a.Kp / o_.seeds;
                e.delay_s += a.delay_s / o_.seeds;
            } else if (r.wrote_outputs && sum && !relay_ && r.exit_code <= 1 && sum->metrics &&
                       std::isfinite(sum->metrics->mse_attitude_deg2) && sum->metrics->cycles > 0 &&
                       r.verdict != "incomplete") {
                y = {sum->metrics->mse_attitude_deg2};
            }
            if (y.empty()) {
                // Every seed must give an observation, or the point is not a
                // candidate; the run's own folder keeps its outputs, and
                // console.txt says why.
                e.why = "seed " + std::to_string(first + static_cast<std::uint64_t>(k)) + ": " + why_not(r, sum);
                std::ofstream(dir + "/console.txt") << e.why << "\n";
                break;
            }
            e.obs.push_back(std::move(y));
            // A run that gave its observation keeps its summary (and
            // junit.xml, autotune.json); its logs and plots go, or a fit of
            // thousands of runs would fill the disk (2.5 MB a run).
            for (const char* f : {"bus.log", "signals.csv", "report.html", "plots"}) {
                std::error_code ec;
                std::filesystem::remove_all(ro.out_dir + "/" + f, ec);
            }
        }
        if (static_cast<int>(e.obs.size()) == o_.seeds) {
            e.done = true;
            const std::size_t m = target_.size();
            e.mean.assign(m, 0.0);
            e.sd.assign(m, 0.0);
            for (const auto& y : e.obs) {
                for (std::size_t c = 0; c < m; ++c) e.mean[c] += y[c] / o_.seeds;
            }
            for (const auto& y : e.obs) {
                for (std::size_t c = 0; c < m; ++c) e.sd[c] += (y[c] - e.mean[c]) * (y[c] - e.mean[c]) / (o_.seeds - 1);
            }
            for (double& v : e.sd) v = std::sqrt(v);
            if (!se_.empty()) score(e);
        } else if (e.why.empty()) {
            e.why = "stopped";
        }
        memo_[key] = evals_.size();
        evals_.push_back(e);
        report(evals_.back());
        return evals_.back();
    }

    [[nodiscard]] double chi2_of(const std::vector<double>& mean) const {
        double c2 = 0.0;
        for (std::size_t c = 0; c < target_.size(); ++c) c2 += std::pow((mean[c] - target_[c]) / se_[c], 2);
        return c2;
    }

    // chi^2 of the seeds' mean, and its jackknife standard error: how much
    // the cost itself moves with the seeds. With a model that cannot meet
    // the target, chi^2 is large and noisy, and only a difference beyond
    // that noise tells two candidates apart.
    void score(Evaluation& e) const {
        e.chi2 = chi2_of(e.mean);
        const auto n = static_cast<double>(e.obs.size());
        std::vector<double> loo;
        for (const auto& y : e.obs) {
            std::vector<double> m = e.mean;
            for (std::size_t c = 0; c < m.size(); ++c) m[c] = (n * e.mean[c] - y[c]) / (n - 1.0);
            loo.push_back(chi2_of(m));
        }
        double avg = 0.0, ss = 0.0;
        for (const double v : loo) avg += v / n;
        for (const double v : loo) ss += (v - avg) * (v - avg);
        e.chi2_se = std::sqrt((n - 1.0) / n * ss);
    }

    // The seed noise of a candidate's mean: the median over the completed
    // candidates of sd / sqrt(seeds). A component that never varies (no
    // random input reaches it) gets a floor of 1e-9 of its target's scale.
    void set_seed_noise() {
        se_.assign(target_.size(), 0.0);
        for (std::size_t c = 0; c < target_.size(); ++c) {
            std::vector<double> v;
            for (const auto& e : evals_) {
                if (e.done) v.push_back(e.sd[c] / std::sqrt(static_cast<double>(o_.seeds)));
            }
            se_[c] = std::max(median(v), 1e-9 * std::max(std::abs(target_[c]), 1e-9));
        }
        for (auto& e : evals_) {
            if (e.done) score(e);
        }
    }

    // Grid, pattern search, scans. Returns the index of the best candidate,
    // or -1 when none completed.
    long search() {
        const std::size_t n = o_.params.size();
        const int g = grid_points();
        std::vector<int> idx(n, 0);
        for (;;) {
            std::vector<double> x(n);
            for (std::size_t i = 0; i < n; ++i) x[i] = o_.params[i].lo + (o_.params[i].hi - o_.params[i].lo) * idx[i] / (g - 1);
            (void)evaluate(x);
            if (stop_.load()) return best();
            std::size_t k = 0;
            while (k < n && ++idx[k] == g) idx[k++] = 0;
            if (k == n) break;
        }
        set_seed_noise();
        if (best() < 0) return -1;
        pattern_search(evals_[static_cast<std::size_t>(best())].x, n, 6, g);
        // The profile: each parameter at scan points across its range, the
        // others minimised for each (a pattern search from the best point;
        // with one parameter, the scan itself).
        const std::vector<double> at = evals_[static_cast<std::size_t>(best())].x;
        for (std::size_t i = 0; i < n && room() && !stop_.load(); ++i) {
            for (int j = 0; j < o_.scan_points && room() && !stop_.load(); ++j) {
                std::vector<double> x = at;
                x[i] = o_.params[i].lo + (o_.params[i].hi - o_.params[i].lo) * j / (o_.scan_points - 1);
                if (n > 1) pattern_search(x, i, 4, g);
                else (void)evaluate(x);
            }
        }
        return best();
    }

    // Minimises chi^2 over every coordinate but `fixed` (n: none), from x:
    // one coordinate at a time, both directions, moving on at the first
    // improvement; the steps halve after a round without one.
    void pattern_search(std::vector<double> x, std::size_t fixed, int rounds, int g) {
        double cur = evaluate(x).chi2;
        const std::size_t n = o_.params.size();
        std::vector<double> step(n);
        for (std::size_t i = 0; i < n; ++i) step[i] = (o_.params[i].hi - o_.params[i].lo) / (g - 1) / 2.0;
        for (int round = 0; round < rounds && room() && !stop_.load(); ++round) {
            bool improved = false;
            for (std::size_t i = 0; i < n && room() && !stop_.load(); ++i) {
                if (i == fixed) continue;
                for (const double dir : {-1.0, 1.0}) {
                    std::vector<double> y = x;
                    y[i] = std::clamp(y[i] + dir * step[i], o_.params[i].lo, o_.params[i].hi);
                    if (!room() || stop_.load()) break;
                    const double c = evaluate(y).chi2;
                    if (c < cur) {
                        cur = c;
                        x = y;
                        improved = true;
                        break;
                    }
                }
            }
            if (!improved) {
                for (double& st : step) st /= 2.0;
            }
        }
    }

    struct Choice {
        std::vector<double> x;       // the point written
        bool smoothed = false;       // x is the vertex of a quadratic through the valley, not an evaluated point
        std::size_t fit = 0;         // x on the fit's seeds
        std::size_t reference = 0;   // x on the next block of seeds: an estimate no selection has biased
    };

    // The point to write, and the evaluation every candidate is compared
    // with. The best candidate is the luckiest of many noisy costs, so it
    // is not the reference: with one parameter, the written point is the
    // vertex of a least-squares quadratic through the valley (the candidates
    // with chi^2 within 2 chi^2_min + 7.68), and the reference is the written
    // point flown again on seeds the search never used.
    Choice choose(long b) {
        Choice ch;
        ch.x = evals_[static_cast<std::size_t>(b)].x;
        if (o_.params.size() == 1) {
            const double c0 = evals_[static_cast<std::size_t>(b)].chi2, limit = 2.0 * c0 + 2.0 * kProfileDeltaChi2;
            std::vector<std::pair<double, double>> pts;
            for (const auto& e : evals_) {
                if (e.done && e.first_seed == o_.first_seed && e.chi2 <= limit) pts.emplace_back(e.x[0], e.chi2);
            }
            std::sort(pts.begin(), pts.end());
            pts.erase(std::unique(pts.begin(), pts.end(), [](auto a, auto c) { return a.first == c.first; }), pts.end());
            if (pts.size() >= 3) {
                // Normal equations of y = a u^2 + b u + c, u = x - mean(x).
                double mx = 0.0;
                for (const auto& p : pts) mx += p.first / static_cast<double>(pts.size());
                double S[5] = {0, 0, 0, 0, 0}, T[3] = {0, 0, 0};
                for (const auto& [x, y] : pts) {
                    const double u = x - mx;
                    double up = 1.0;
                    for (double& v : S) {
                        v += up;
                        up *= u;
                    }
                    T[0] += y;
                    T[1] += y * u;
                    T[2] += y * u * u;
                }
                // [S4 S3 S2; S3 S2 S1; S2 S1 S0] [a b c]' = [T2 T1 T0]', by Cramer's rule.
                const auto det3 = [](double a1, double a2, double a3, double b1, double b2, double b3, double c1, double c2,
                                     double c3) { return a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1); };
                const double D = det3(S[4], S[3], S[2], S[3], S[2], S[1], S[2], S[1], S[0]);
                if (std::abs(D) > 0.0) {
                    const double a = det3(T[2], S[3], S[2], T[1], S[2], S[1], T[0], S[1], S[0]) / D;
                    const double bq = det3(S[4], T[2], S[2], S[3], T[1], S[1], S[2], T[0], S[0]) / D;
                    const double v = mx - bq / (2.0 * a);
                    if (a > 0.0 && v >= pts.front().first && v <= pts.back().first) {
                        ch.x = {v};
                        ch.smoothed = true;
                    }
                }
            }
        }
        ch.fit = index_of(evaluate(ch.x));
        ch.reference = index_of(evaluate(ch.x, o_.first_seed + static_cast<std::uint64_t>(o_.seeds)));
        return ch;
    }

    [[nodiscard]] std::size_t index_of(const Evaluation& e) const { return static_cast<std::size_t>(&e - evals_.data()); }

    [[nodiscard]] long best() const {
        long b = -1;
        for (std::size_t i = 0; i < evals_.size(); ++i) {
            if (evals_[i].done && evals_[i].first_seed == o_.first_seed &&
                (b < 0 || evals_[i].chi2 < evals_[static_cast<std::size_t>(b)].chi2)) {
                b = static_cast<long>(i);
            }
        }
        return b;
    }

    [[nodiscard]] int grid_points() const { return grid_points_of(o_); }
    [[nodiscard]] bool room() const { return static_cast<int>(evals_.size()) < o_.max_evaluations; }
    [[nodiscard]] bool relay() const { return relay_; }
    [[nodiscard]] const std::vector<Evaluation>& evaluations() const { return evals_; }
    [[nodiscard]] const std::vector<double>& seed_noise() const { return se_; }
    [[nodiscard]] const std::vector<double>& target() const { return target_; }
    [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

private:
    void report(const Evaluation& e) const {
        if (!o_.progress) return;
        std::fprintf(stderr, "[calibrate] %3zu:", evals_.size());
        for (std::size_t i = 0; i < e.x.size(); ++i) std::fprintf(stderr, " %s=%s", o_.params[i].key.c_str(), number(e.x[i]).c_str());
        if (!e.done) {
            std::fprintf(stderr, " -> no candidate: %s\n", e.why.c_str());
        } else if (relay_) {
            std::fprintf(stderr, " -> Kp %.4f d %.4f s period %.3f +- %.3f s", e.Kp, e.delay_s, e.mean[2], e.sd[2]);
            if (std::isfinite(e.chi2)) std::fprintf(stderr, ", chi2 %.4g", e.chi2);
            std::fprintf(stderr, "\n");
        } else {
            std::fprintf(stderr, " -> MSE %.4g +- %.3g deg^2", e.mean[0], e.sd[0]);
            if (std::isfinite(e.chi2)) std::fprintf(stderr, ", chi2 %.4g", e.chi2);
            std::fprintf(stderr, "\n");
        }
    }

    const CalibrateOptions& o_;
    const Scenario& s_;
    std::string base_;
    const plant::VehicleParameters& bp_;  // the base vehicle, loaded once
    const std::atomic<bool>& stop_;
    const bool relay_;
    std::vector<double> target_;
    std::vector<std::string> names_;
    std::vector<double> se_;
    std::vector<Evaluation> evals_;
    std::map<std::vector<double>, std::size_t> memo_;
};

struct Profile {
    std::string key;
    double range_lo = 0, range_hi = 0;
    double lo = 0, hi = 0;                      // the accepted candidates' extent
    double bracket_lo = -kInf, bracket_hi = kInf;  // the nearest rejected values outside it
    std::string status;                          // identified | bounded above only | bounded below only | not identified
};

// Whether a candidate fits as well as the best, within the seed noise: its
// chi^2 exceeds the best's by less than twice the noise of that difference
// (both candidates' jackknife errors), and in any case by less than 3.84
// (the 95 % profile-likelihood threshold of one parameter, what remains when
// the best meets the target exactly and the noise of chi^2 vanishes).
bool fits_as_well(const Evaluation& e, const Evaluation& best) {
    if (!e.done) return false;
    const double noise = 2.0 * std::sqrt(e.chi2_se * e.chi2_se + best.chi2_se * best.chi2_se);
    return e.chi2 - best.chi2 <= std::max(kProfileDeltaChi2, noise);
}

std::vector<Profile> profiles(const CalibrateOptions& o, const std::vector<Evaluation>& evals, const Evaluation& best) {
    // The candidates on the fit's seeds, and which of them fit as well as
    // the reference.
    std::vector<const Evaluation*> fit;
    std::vector<bool> accepted;
    for (const auto& e : evals) {
        if (e.first_seed != o.first_seed) continue;
        fit.push_back(&e);
        accepted.push_back(fits_as_well(e, best));
    }
    std::vector<Profile> out;
    for (std::size_t i = 0; i < o.params.size(); ++i) {
        Profile p;
        p.key = o.params[i].key;
        p.range_lo = o.params[i].lo;
        p.range_hi = o.params[i].hi;
        p.lo = kInf;
        p.hi = -kInf;
        for (std::size_t k = 0; k < fit.size(); ++k) {
            if (accepted[k]) {
                p.lo = std::min(p.lo, fit[k]->x[i]);
                p.hi = std::max(p.hi, fit[k]->x[i]);
            }
        }
        for (std::size_t k = 0; k < fit.size(); ++k) {
            if (accepted[k]) continue;
            if (fit[k]->x[i] < p.lo) p.bracket_lo = std::max(p.bracket_lo, fit[k]->x[i]);
            if (fit[k]->x[i] > p.hi) p.bracket_hi = std::min(p.bracket_hi, fit[k]->x[i]);
        }
        const double tol = 1e-9 * (p.range_hi - p.range_lo);
        const bool at_lo = p.lo <= p.range_lo + tol, at_hi = p.hi >= p.range_hi - tol;
        p.status = at_lo && at_hi ? "not identified" : at_lo ? "bounded above only" : at_hi ? "bounded below only" : "identified";
        out.push_back(p);
    }
    return out;
}

std::string profile_line(const Profile& p) {
    std::string s = p.key + ": " + p.status + ", within the seed noise over [" + number(p.lo) + ", " + number(p.hi) + "]";
    if (p.status == "not identified") s += " = the whole search range";
    s += " (searched [" + number(p.range_lo) + ", " + number(p.range_hi) + "]";
    if (std::isfinite(p.bracket_lo) || std::isfinite(p.bracket_hi)) {
        s += "; outside it from " + (std::isfinite(p.bracket_lo) ? number(p.bracket_lo) : std::string("-")) + " and " +
             (std::isfinite(p.bracket_hi) ? number(p.bracket_hi) : std::string("-"));
    }
    return s + ")";
}

// One line of what an evaluation observed.
std::string observed(const CalibrateOptions& o, const Calibrator& c, const Evaluation& e) {
    std::ostringstream h;
    if (c.relay()) {
        const std::complex<double> G{e.mean[0], e.mean[1]};
        h << "G(jw1) = " << complex_text(G) << " at period " << number(e.mean[2]) << " +- " << number(e.sd[2])
          << " s (Kp " << number(e.Kp) << ", d " << number(e.delay_s) << " s; |G - G_target| / |G_target| = "
          << number(std::abs(G - o.target_G) / std::abs(o.target_G)) << ", period "
          << number(100.0 * (e.mean[2] / o.target_period_s - 1.0)) << " %)";
    } else {
        h << "attitude MSE " << number(e.mean[0]) << " +- " << number(e.sd[0]) << " deg^2";
    }
    h << ", chi2 " << number(e.chi2) << " +- " << number(e.chi2_se);
    return h.str();
}

std::string seed_range(const CalibrateOptions& o, std::uint64_t first) {
    return std::to_string(first) + "-" + std::to_string(first + static_cast<std::uint64_t>(o.seeds) - 1);
}

std::string header(const CalibrateOptions& o, const Calibrator& c, const Calibrator::Choice& ch, const std::vector<Profile>& prof) {
    const Evaluation& fit = c.evaluations()[ch.fit];
    const Evaluation& ref = c.evaluations()[ch.reference];
    std::ostringstream h;
    h << "\n# Fitted by " << (o.provenance.empty() ? "`" + o.command_line + "`" : o.provenance) << "\n"
      << "# (" << c.evaluations().size() << " candidates, each " << o.seeds << " lockstep runs in process, seeds "
      << seed_range(o, o.first_seed) << "; chi2 in units of the seed noise of a candidate's mean, +- its own seed noise)\n";
    if (c.relay()) {
        h << "# target: G(jw1) = " << complex_text(o.target_G) << " at period " << number(o.target_period_s) << " s\n";
    } else {
        h << "# target: attitude MSE " << number(o.target_mse_deg2) << " deg^2 over the scenario's metrics window\n";
    }
    h << "# written point" << (ch.smoothed ? " (the vertex of a quadratic through the valley's candidates)" : " (the best candidate)")
      << ", seeds " << seed_range(o, o.first_seed) << ": " << observed(o, c, fit) << "\n"
      << "# the same point on seeds " << seed_range(o, ref.first_seed) << ", which the search never saw: " << observed(o, c, ref) << "\n"
      << "# pinned (every candidate whose chi2 is above the latter's by less than 2 sigma of their seed noise, or 3.84):\n";
    for (const auto& p : prof) h << "#   " << profile_line(p) << "\n";
    return h.str();
}

nlohmann::json trace(const CalibrateOptions& o, const Calibrator& c, long best, const Calibrator::Choice* ch,
                     const std::vector<Profile>& prof, bool complete) {
    nlohmann::json j;
    j["complete"] = complete;
    j["scenario"] = o.scenario;
    j["command"] = o.command_line;
    j["seeds_per_evaluation"] = o.seeds;
    j["first_seed"] = o.first_seed;
    j["target_kind"] = c.relay() ? "relay" : "mse";
    for (std::size_t k = 0; k < c.target().size(); ++k) {
        j["target"][c.names()[k]] = c.target()[k];
        if (!c.seed_noise().empty()) j["seed_noise_se"][c.names()[k]] = c.seed_noise()[k];
    }
    j["profile_delta_chi2"] = kProfileDeltaChi2;
    for (const auto& p : o.params) j["parameters"].push_back({{"key", p.key}, {"lo", p.lo}, {"hi", p.hi}});
    j["evaluations"] = nlohmann::json::array();
    for (const auto& e : c.evaluations()) {
        nlohmann::json r = {{"x", e.x}, {"done", e.done}, {"observations", e.obs}};
        r["first_seed"] = e.first_seed;
        if (ch != nullptr && e.first_seed == o.first_seed) r["fits_as_well_as_reference"] = fits_as_well(e, c.evaluations()[ch->reference]);
        if (e.done) {
            for (std::size_t k = 0; k < e.mean.size(); ++k) {
                r["mean"][c.names()[k]] = e.mean[k];
                r["sd"][c.names()[k]] = e.sd[k];
            }
            if (c.relay()) r.update({{"Kp", e.Kp}, {"delay_s", e.delay_s}});
            if (std::isfinite(e.chi2)) r.update({{"chi2", e.chi2}, {"chi2_se", e.chi2_se}});
        } else {
            r["why"] = e.why;
        }
        j["evaluations"].push_back(r);
    }
    if (best >= 0) j["best"] = static_cast<std::size_t>(best);
    if (ch != nullptr) {
        j["written"] = {{"x", ch->x}, {"smoothed", ch->smoothed}, {"evaluation", ch->fit}, {"reference_evaluation", ch->reference}};
    }
    for (const auto& p : prof) {
        j["profile"].push_back({{"key", p.key},
                                {"range", {p.range_lo, p.range_hi}},
                                {"interval", {p.lo, p.hi}},
                                {"bracket", {std::isfinite(p.bracket_lo) ? nlohmann::json(p.bracket_lo) : nlohmann::json(nullptr),
                                             std::isfinite(p.bracket_hi) ? nlohmann::json(p.bracket_hi) : nlohmann::json(nullptr)}},
                                {"identified", p.status == "identified"},
                                {"status", p.status}});
    }
    return j;
}

// Every input checked before the first run; "" when usable.
std::string check_inputs(const CalibrateOptions& o, const Scenario& s, const plant::VehicleParameters& bp,
                         const std::string& base_text) {
    const bool relay = o.target_mse_deg2 <= 0.0;
    if (relay && s.control != Scenario::Control::kRelayAutotune) {
        return o.scenario + ": the relay target needs control: relay_autotune (the relay test identifies G); "
               "give --target-mse for an MSE target";
    }
    if (!relay && s.control == Scenario::Control::kRelayAutotune) {
        return o.scenario + ": --target-mse needs a scenario that flies attitude references, not the relay test";
    }
    if (relay && (!(o.target_period_s > 0.0) || !std::isfinite(std::abs(o.target_G)) || std::abs(o.target_G) == 0.0)) {
        return "the relay target needs a non-zero G and a positive period";
    }
    if (!relay && !std::isfinite(o.target_mse_deg2)) return "--target-mse must be a finite number of deg^2";
    if (o.seeds < 2) return "--seeds must be at least 2: the seed noise that judges the fit needs them";
    const int g = grid_points_of(o);
    const double grid = std::pow(static_cast<double>(g), static_cast<double>(o.params.size()));
    if (grid > o.max_evaluations) {
        return "the grid alone is " + number(grid) + " candidates, more than --max-evaluations " +
               std::to_string(o.max_evaluations) + ": fewer --fit keys, a smaller --grid, or more evaluations";
    }
    for (std::size_t i = 0; i < o.params.size(); ++i) {
        for (std::size_t k = 0; k < i; ++k) {
            if (o.params[k].key == o.params[i].key) return "--fit " + o.params[i].key + " is given twice";
        }
    }
    // (Sensor-path keys on a base without an IMU rate are refused below:
    // a corner of their box does not load, by the vehicle loader's own rule.)
    for (const auto& p : o.params) {
        if (p.key == "turbulence_sigma_Nm" && s.vehicle_sigma_disturbances.empty()) {
            return "--fit turbulence_sigma_Nm: no disturbance of " + o.scenario +
                   " has sigma_Nm: vehicle, so this key changes nothing";
        }
        if (p.key == "motor_time_constant_down_s" && bp.motor_time_constant_down_s == 0.0) {
            return "--fit motor_time_constant_down_s: the base vehicle has no spin-down lag of its own "
                   "(motor_time_constant_down_s: 0 means the spin-up lag); set one in the base first";
        }
    }
    // Every corner of the box must give a vehicle that loads.
    for (std::size_t i = 0; i < o.params.size(); ++i) {
        for (const double v : {o.params[i].lo, o.params[i].hi}) {
            std::map<std::string, double> values{{o.params[i].key, v}};
            try {
                (void)plant::load_vehicle_from_string(vehicle_text(base_text, values, "", ""),
                                                      s.vehicle_path + " with " + o.params[i].key + " = " + number(v));
            } catch (const config::ConfigError& e) {
                return std::string("--fit ") + o.params[i].key + ": " + e.what();
            }
        }
    }
    // The outputs: the vehicle file's folder exists, the file itself is new
    // (or --force), and the scratch folder is new.
    const std::filesystem::path out(o.out_vehicle);
    std::error_code ec;
    const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(parent, ec)) return "--out " + o.out_vehicle + ": no such folder " + parent.string();
    if (::access(parent.c_str(), W_OK) != 0) return "--out " + o.out_vehicle + ": the folder " + parent.string() + " is not writable";
    if (std::filesystem::is_directory(out, ec)) return "--out " + o.out_vehicle + " is a folder; give a vehicle file's path";
    if (std::filesystem::exists(out, ec) && !o.force) {
        return "--out " + o.out_vehicle + " exists; give --force to replace it, or a new path";
    }
    struct stat st {};
    if (::stat(o.work_dir.c_str(), &st) == 0) return o.work_dir + " exists; give a new --work-dir";
    return "";
}

}  // namespace

std::vector<FitParameter> default_fit_parameters() { return {{"attitude_path_lag_s", 0.0, 0.15}}; }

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
    if (o.command_line.empty()) o.command_line = "hilbench calibrate " + o.scenario;
    Scenario s;
    plant::VehicleParameters bp;
    try {
        s = load_scenario(o.scenario, o.base_vehicle);
        bp = plant::load_vehicle(s.vehicle_path);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", e.what());
        return 2;
    }
    const std::string base = read_text(s.vehicle_path);
    if (const std::string bad = check_inputs(o, s, bp, base); !bad.empty()) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", bad.c_str());
        return 2;
    }
    std::string err;
    if (!run_dir::create(o.work_dir, err)) {
        std::fprintf(stderr, "hilbench calibrate: %s\n", err.c_str());
        return 3;
    }
    const std::string trace_path = o.work_dir + "/calibration.json";
    Calibrator c(o, s, base, bp, stop);
    (void)write_file_atomic(trace_path, trace(o, c, -1, nullptr, {}, false).dump(1) + "\n");
    const long b = c.search();
    if (b < 0 || stop.load()) {
        (void)write_file_atomic(trace_path, trace(o, c, b, nullptr, {}, false).dump(1) + "\n");
        std::fprintf(stderr, "hilbench calibrate: %s (trace, marked incomplete: %s)\n",
                     stop.load() ? "stopped before the fit ended; nothing written"
                                 : "no candidate completed every seed; each candidate's console.txt says why",
                     trace_path.c_str());
        return 1;
    }
    const Calibrator::Choice ch = c.choose(b);
    if (!c.evaluations()[ch.fit].done || !c.evaluations()[ch.reference].done || stop.load()) {
        (void)write_file_atomic(trace_path, trace(o, c, b, nullptr, {}, false).dump(1) + "\n");
        std::fprintf(stderr, "hilbench calibrate: the written point did not complete every seed (%s); nothing written (trace, "
                     "marked incomplete: %s)\n", (c.evaluations()[ch.fit].why + c.evaluations()[ch.reference].why).c_str(),
                     trace_path.c_str());
        return 1;
    }
    const auto prof = profiles(o, c.evaluations(), c.evaluations()[ch.reference]);
    if (!write_file_atomic(trace_path, trace(o, c, b, &ch, prof, true).dump(1) + "\n")) {
        std::fprintf(stderr, "hilbench calibrate: cannot write %s\n", trace_path.c_str());
        return 3;
    }
    const std::string h = header(o, c, ch, prof);
    const std::string text = vehicle_text(base, c.values(ch.x), h, o.name);
    try {
        (void)plant::load_vehicle_from_string(text, o.out_vehicle);  // what is written must load
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench calibrate: internal: the fitted vehicle does not load: %s\n", e.what());
        return 3;
    }
    if (!write_file_atomic(o.out_vehicle, text)) {
        std::fprintf(stderr, "hilbench calibrate: cannot write %s\n", o.out_vehicle.c_str());
        return 3;
    }
    std::printf("%s", h.c_str());
    std::vector<std::string> loose;
    for (const auto& p : prof) {
        if (p.status == "not identified") loose.push_back(p.key);
    }
    if (!loose.empty()) {
        std::string names;
        for (const auto& k : loose) names += (names.empty() ? "" : ", ") + k;
        std::printf("warning: the target does not pin %s: every value searched fits within the seed noise, so the written "
                    "value is one of many equal fits. Fix %s from a source instead, and fit fewer keys.\n",
                    names.c_str(), loose.size() == 1 ? "it" : "them");
    }
    std::printf("wrote %s (trace: %s)\n", o.out_vehicle.c_str(), trace_path.c_str());
    return 0;
}

}  // namespace hilbench::bench
