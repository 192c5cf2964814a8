// Cost of one 8 ms control period of plant integration (CVODE at default
// tolerances, Adams and BDF) against a fixed-step RK4 at 1 kHz, with the
// accuracy of each against a tight CVODE reference (rtol 1e-12).
//
//   build/default/bench/hilbench_plant_benchmark
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "hilbench/plant_model/plant.hpp"

using namespace hilbench::plant;

namespace {

// The default vehicle: the paper's hexacopter.
constexpr int kRotors = 6;


constexpr double kDt = 0.008;     // control period, s (paper: 8 ms)
constexpr int kPeriods = 250;     // 2 s trajectory for the accuracy figures

// Two input profiles. kSmooth: all six commands varying slowly (0.55 +-
// 0.05) and a smooth disturbance. kSwitching: what the SMC inner loop sends
// in the paper's scenarios (docs/performance.md): every command jumping
// between the mixer band's edges (0.28 and 0.86) from period to period in a
// fixed pseudo-random pattern, under a disturbance torque that steps every
// period like the sampled Dryden turbulence.
enum Profile : int { kSmooth = 0, kSwitching = 1 };
// kContinuous (the default: the body rate's and the Euler angles' held
// parts in closed form), kRestart (CVODE re-initialised every period), kContinuous with
// SUNDIALS' serial vector operations instead of the fixed-length ones
// (plant_model/src/fixed_nvector.hpp; the same numbers, more instructions),
// and kContinuous with the body rate's split alone (split_angles = false).
enum PathArg : int { kPathContinuous = 0, kPathRestart = 1, kPathSerialOps = 2, kPathRateSplit = 3 };

Inputs inputs_at(int k, int profile) {
    const double t = k * kDt;
    Inputs in;
    if (profile == kSmooth) {
        for (int i = 0; i < kRotors; ++i) {
            in.esc_cmd(i) = 0.55 + 0.05 * std::sin(2.0 * t + i);
        }
        in.disturbance_torque_B_Nm = Vec3(0.02 * std::cos(3 * t), -0.01, 0.005);
        return in;
    }
    // A multiplicative hash of (k, i): deterministic, roughly balanced, and
    // pairs of opposite rotors differ so the body really is pushed about.
    for (int i = 0; i < kRotors; ++i) {
        const unsigned h = (static_cast<unsigned>(k) * 2654435761u) ^ (static_cast<unsigned>(i) * 40503u);
        in.esc_cmd(i) = ((h >> 13) & 1u) != 0 ? 0.86 : 0.28;
    }
    const unsigned h = static_cast<unsigned>(k) * 2246822519u;
    const double step = static_cast<double>((h >> 8) & 0xffu) / 255.0 - 0.5;  // [-0.5, 0.5]
    in.disturbance_torque_B_Nm = Vec3(0.02 * std::cos(3 * t) + 0.01 * step, -0.01 - 0.01 * step, 0.002 * step);
    return in;
}

std::vector<State> cvode_trajectory(const SolverOptions& o, int profile) {
    VehicleParameters p;
    Plant plant(p, o);
    plant.reset(hover_state(p));
    std::vector<State> out;
    for (int k = 0; k < kPeriods; ++k) {
        out.push_back(plant.step(kDt, inputs_at(k, profile)).state);
    }
    return out;
}

// Classic RK4 at h over one period, with the same ZOH inputs and ESC stage.
class Rk4Plant {
public:
    explicit Rk4Plant(const VehicleParameters& p, double h) : m_(p), h_(h) {}
    void reset(const State& s) { pack(s, x_); applied_ = RotorVec::Zero(); }
    State step(double dt, const Inputs& in) {
        applied_ = m_.apply_esc(in.esc_cmd, applied_, dt);
        const RotorVec target = m_.target_speed_radps(applied_);
        const int n = static_cast<int>(std::lround(dt / h_));
        double k1[State::kMaxSize], k2[State::kMaxSize], k3[State::kMaxSize], k4[State::kMaxSize], tmp[State::kMaxSize];
        for (int s = 0; s < n; ++s) {
            m_.derivative(x_, target, in.disturbance_torque_B_Nm, k1);
            for (int i = 0; i < State::kMaxSize; ++i) tmp[i] = x_[i] + 0.5 * h_ * k1[i];
            m_.derivative(tmp, target, in.disturbance_torque_B_Nm, k2);
            for (int i = 0; i < State::kMaxSize; ++i) tmp[i] = x_[i] + 0.5 * h_ * k2[i];
            m_.derivative(tmp, target, in.disturbance_torque_B_Nm, k3);
            for (int i = 0; i < State::kMaxSize; ++i) tmp[i] = x_[i] + h_ * k3[i];
            m_.derivative(tmp, target, in.disturbance_torque_B_Nm, k4);
            for (int i = 0; i < State::kMaxSize; ++i) x_[i] += h_ / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        }
        return unpack(x_, kRotors);
    }

private:
    MultirotorModel m_;
    double h_;
    double x_[State::kMaxSize]{};
    RotorVec applied_ = RotorVec::Zero();
};

double max_error(const std::vector<State>& a, const std::vector<State>& ref) {
    double e = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        e = std::max(e, max_attitude_error(a[k], ref[k]));
    }
    return e;
}

// The reference is the restart path (twelve states, every period started
// afresh: no history carried over an input change) at rtol 1e-12, so the
// continuous path is measured against a solution that does not share its
// closed-form motors or its run across boundaries.
const std::vector<State>& reference(int profile) {
    static const std::vector<State> ref[2] = {[] {
                                                  SolverOptions o;
                                                  o.integration = Integration::kRestart;
                                                  o.rtol = 1e-12;
                                                  o.atol = 1e-14;
                                                  return cvode_trajectory(o, kSmooth);
                                              }(),
                                              [] {
                                                  SolverOptions o;
                                                  o.integration = Integration::kRestart;
                                                  o.rtol = 1e-12;
                                                  o.atol = 1e-14;
                                                  return cvode_trajectory(o, kSwitching);
                                              }()};
    return ref[profile];
}

// range(0) = 0: the default tolerances; otherwise rtol = 10^-range(0).
// range(1): the input profile; range(2): the path (kPath*).
void cvode_period(benchmark::State& st, Method method) {
    VehicleParameters p;
    SolverOptions o;
    if (st.range(0) != 0) {
        o.rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
        o.atol = o.rtol * 1e-3;
    }
    o.method = method;
    const int profile = static_cast<int>(st.range(1));
    o.integration = st.range(2) == kPathRestart ? Integration::kRestart : Integration::kContinuous;
    o.fixed_length_vector_ops = st.range(2) != kPathSerialOps;
    o.split_angles = st.range(2) != kPathRateSplit;
    Plant plant(p, o);
    plant.reset(hover_state(p));
    int k = 0;
    long steps = 0, rhs = 0, etf = 0, periods = 0;
    for (auto _ : st) {
        const auto r = plant.step(kDt, inputs_at(k, profile));
        benchmark::DoNotOptimize(r.state.euler_rad.data());
        steps += r.stats.steps;
        rhs += r.stats.rhs_evals;
        etf += r.stats.error_test_failures;
        ++periods;
        if (++k == kPeriods) {  // keep the trajectory in its validated range
            st.PauseTiming();
            k = 0;
            plant.reset(hover_state(p));
            st.ResumeTiming();
        }
    }
    st.counters["cvode_steps_per_period"] = static_cast<double>(steps) / static_cast<double>(periods);
    st.counters["rhs_evals_per_period"] = static_cast<double>(rhs) / static_cast<double>(periods);
    st.counters["err_test_fails_per_period"] = static_cast<double>(etf) / static_cast<double>(periods);
    st.counters["rtol"] = o.rtol;
    st.counters["max_err_vs_ref"] = max_error(cvode_trajectory(o, profile), reference(profile));
    st.SetLabel(std::string(profile == kSmooth ? "smooth" : "switching") +
                (st.range(2) == kPathRestart      ? " restart"
                 : st.range(2) == kPathSerialOps ? " continuous, serial vector ops"
                 : st.range(2) == kPathRateSplit ? " continuous, rate split only"
                                                 : " continuous"));
}

void BM_PlantPeriod_CvodeAdams(benchmark::State& st) { cvode_period(st, Method::kAdams); }
void BM_PlantPeriod_CvodeBdf(benchmark::State& st) { cvode_period(st, Method::kBdf); }

void BM_PlantPeriod_Rk4_1kHz(benchmark::State& st) {
    const int profile = static_cast<int>(st.range(0));
    VehicleParameters p;
    Rk4Plant plant(p, 1e-3);
    plant.reset(hover_state(p));
    int k = 0;
    for (auto _ : st) {
        const State s = plant.step(kDt, inputs_at(k, profile));
        benchmark::DoNotOptimize(s.euler_rad.data());
        if (++k == kPeriods) {
            st.PauseTiming();
            k = 0;
            plant.reset(hover_state(p));
            st.ResumeTiming();
        }
    }
    Rk4Plant acc(p, 1e-3);
    acc.reset(hover_state(p));
    std::vector<State> traj;
    for (int j = 0; j < kPeriods; ++j) {
        traj.push_back(acc.step(kDt, inputs_at(j, profile)));
    }
    st.counters["rhs_evals_per_period"] = 32;  // 8 steps x 4 stages, by construction
    st.counters["max_err_vs_ref"] = max_error(traj, reference(profile));
    st.SetLabel(profile == kSmooth ? "smooth" : "switching");
}

}  // namespace

// Args: {tolerance, profile, path}. Each continuous case is listed beside
// its restart case and its rate-split-only case
// and, at the default tolerance, beside the continuous path with SUNDIALS'
// serial vector ops.
BENCHMARK(BM_PlantPeriod_CvodeAdams)
    ->ArgNames({"rtol_exp", "profile", "path"})
    ->Args({0, kSmooth, kPathRestart})
    ->Args({0, kSmooth, kPathSerialOps})
    ->Args({0, kSmooth, kPathRateSplit})
    ->Args({0, kSmooth, kPathContinuous})
    ->Args({0, kSwitching, kPathRestart})
    ->Args({0, kSwitching, kPathSerialOps})
    ->Args({0, kSwitching, kPathRateSplit})
    ->Args({0, kSwitching, kPathContinuous})
    ->Args({8, kSwitching, kPathRestart})
    ->Args({8, kSwitching, kPathRateSplit})
    ->Args({8, kSwitching, kPathContinuous})
    ->Args({10, kSwitching, kPathRestart})
    ->Args({10, kSwitching, kPathRateSplit})
    ->Args({10, kSwitching, kPathContinuous});
BENCHMARK(BM_PlantPeriod_CvodeBdf)
    ->ArgNames({"rtol_exp", "profile", "path"})
    ->Args({0, kSwitching, kPathRestart})
    ->Args({0, kSwitching, kPathContinuous});
BENCHMARK(BM_PlantPeriod_Rk4_1kHz)->ArgNames({"profile"})->Arg(kSmooth)->Arg(kSwitching);
BENCHMARK_MAIN();
