// The sensor path (sensor_path.hpp) and the motor/ESC stage (hexacopter.hpp),
// each against an independent reference: the analytic gain of a Butterworth
// filter, the exact delay line, the closed-form first-order lag, and the
// inverse of the thrust curve. Tolerances are named where they are used.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hilbench/config/config_error.hpp"
#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/sensor_path.hpp"
#include "hilbench/plant_model/vehicle.hpp"

using namespace hilbench::plant;

namespace {

// Steady-state amplitude of a unit sine through the filter: the output's
// Fourier coefficient at the input frequency over the second half of 4 s
// (whole periods for the frequencies used), after the transient.
double measured_gain(int order, double fc_hz, double fs_hz, double f_hz) {
    LowPass3 lp(order, fc_hz, fs_hz);
    lp.reset(Vec3::Zero());
    double re = 0, im = 0;
    const int n = static_cast<int>(fs_hz * 4.0);
    for (int k = 0; k < n; ++k) {
        const double ph = 2.0 * std::numbers::pi * f_hz * k / fs_hz;
        const double y = lp.update(Vec3(std::sin(ph), 0, 0))(0);
        if (k >= n / 2) {
            re += y * std::sin(ph);
            im += y * std::cos(ph);
        }
    }
    return 2.0 * std::hypot(re, im) / (n - n / 2);
}

// The discrete Butterworth designed by the bilinear transform with
// pre-warping: |H| = 1 / sqrt(1 + (tan(pi f/fs) / tan(pi fc/fs))^(2n)).
double analytic_gain(int order, double fc_hz, double fs_hz, double f_hz) {
    const double r = std::tan(std::numbers::pi * f_hz / fs_hz) / std::tan(std::numbers::pi * fc_hz / fs_hz);
    return 1.0 / std::sqrt(1.0 + std::pow(r, 2 * order));
}

VehicleParameters with_path() {
    VehicleParameters p;
    p.imu_rate_hz = 1000;
    return p;
}

State level() { return hover_state(VehicleParameters{}); }

}  // namespace

TEST(LowPass3, GainMatchesTheButterworthDesign) {
    constexpr double kGainTol = 1e-3;  // the leftover transient after 2 s
    for (int order : {1, 2}) {
        for (double f : {5.0, 30.0, 60.0, 100.0}) {
            EXPECT_NEAR(measured_gain(order, 30.0, 1000.0, f), analytic_gain(order, 30.0, 1000.0, f), kGainTol)
                << "order " << order << ", " << f << " Hz";
        }
        // -3 dB exactly at the cutoff (pre-warped).
        EXPECT_NEAR(measured_gain(order, 30.0, 1000.0, 30.0), 1.0 / std::sqrt(2.0), kGainTol);
    }
}

TEST(LowPass3, StartsAtSteadyStateAndPassesDc) {
    LowPass3 lp(2, 20.0, 1000.0);
    lp.reset(Vec3(0.3, -0.2, 1.0));
    for (int k = 0; k < 10; ++k) {
        const Vec3 y = lp.update(Vec3(0.3, -0.2, 1.0));
        EXPECT_NEAR((y - Vec3(0.3, -0.2, 1.0)).norm(), 0.0, 1e-12) << "no start-up transient";
    }
}

TEST(SensorPath, OffIsTheStateItself) {
    SensorPath path(VehicleParameters{}, 1);
    EXPECT_FALSE(path.enabled());
    State s = level();
    s.euler_rad = Vec3(0.1, 0.2, 0.3);
    const State out = path.output(s);
    EXPECT_EQ(out.euler_rad, s.euler_rad);
    EXPECT_EQ(out.omega_B_radps, s.omega_B_radps);
}

TEST(SensorPath, TransportDelayIsExactlyItsSamples) {
    VehicleParameters p = with_path();
    p.sensor_delay_samples = 5;
    SensorPath path(p, 1);
    State s = level();
    path.reset(s, 0.0);
    // A roll-rate ramp: sample k carries k.
    for (int k = 1; k <= 20; ++k) {
        s.omega_B_radps(0) = k;
        path.on_sample(k * 1e-3, s);
        EXPECT_DOUBLE_EQ(path.output(s).omega_B_radps(0), std::max(0, k - 5)) << "sample " << k;
    }
}

TEST(SensorPath, EstimatorLagIsAFirstOrderLag) {
    VehicleParameters p = with_path();
    p.attitude_path_lag_s = 0.05;
    SensorPath path(p, 1);
    State s = level();
    path.reset(s, 0.0);
    s.euler_rad(0) = 0.1;  // a roll step
    for (int k = 1; k <= 50; ++k) path.on_sample(k * 1e-3, s);
    // After 50 ms = one time constant: 1 - e^-1 of the step.
    constexpr double kLagTol = 1e-12;  // exact discretisation of the lag
    EXPECT_NEAR(path.output(s).euler_rad(0), 0.1 * (1.0 - std::exp(-1.0)), kLagTol);
}

TEST(SensorPath, VibrationGrowsWithRotorSpeedAndCommandRipple) {
    VehicleParameters p = with_path();
    p.vibration_gyro_radps = 0.02;
    p.vibration_ripple_radps_per_cmd = 0.5;
    SensorPath path(p, 7);
    State s = level();
    path.reset(s, 0.0);
    path.on_sample(1e-3, s);
    EXPECT_NEAR(path.vibration_amplitude_radps()(0), 0.02, 1e-12) << "at hover speed, no ripple";
    // Commands switching by 0.5 every period for long: the ripple's low-pass
    // settles at 0.5, and the amplitude at 0.02 + 0.5 * 0.5.
    RotorVec cmd = RotorVec::Constant(0.3);
    for (int k = 0; k < 2000; ++k) {
        cmd = RotorVec::Constant(k % 2 == 0 ? 0.8 : 0.3);
        path.set_commands(cmd, 0.008);
    }
    path.on_sample(2e-3, s);
    EXPECT_NEAR(path.vibration_amplitude_radps()(0), 0.02 + 0.5 * 0.5, 1e-6);
    // Twice the speed: four times the imbalance term.
    s.rotor_speed_radps(0) *= 2;
    path.on_sample(3e-3, s);
    EXPECT_NEAR(path.vibration_amplitude_radps()(0), 0.08 + 0.25, 1e-6);
}

TEST(SensorPath, VibrationReachesTheGyroOnlyThroughItsFilter) {
    VehicleParameters p = with_path();
    p.vibration_gyro_radps = 0.05;
    SensorPath raw(p, 3);
    p.gyro_lpf_cutoff_hz = 20;
    SensorPath filtered(p, 3);
    State s = level();
    raw.reset(s, 0.0);
    filtered.reset(s, 0.0);
    double sq_raw = 0, sq_f = 0;
    for (int k = 1; k <= 4000; ++k) {
        raw.on_sample(k * 1e-3, s);
        filtered.on_sample(k * 1e-3, s);
        if (k > 1000) {
            sq_raw += std::pow(raw.output(s).omega_B_radps(0), 2);
            sq_f += std::pow(filtered.output(s).omega_B_radps(0), 2);
        }
        EXPECT_EQ(raw.output(s).euler_rad, s.euler_rad) << "vibration is on the gyro only";
    }
    // The rotor lines at the hover speed (1/rev) and twice it (blade pass),
    // through a 2nd-order 20 Hz Butterworth: the filtered power lies between
    // the raw power times the two lines' squared gains.
    const double f1 = VehicleParameters{}.hover_speed_radps() / (2.0 * std::numbers::pi);
    const double g1 = analytic_gain(2, 20.0, 1000.0, f1), g2 = analytic_gain(2, 20.0, 1000.0, 2.0 * f1);
    ASSERT_GT(sq_raw, 0.0);
    constexpr double kPowerTol = 0.05;  // relative: a 3 s record of two lines
    EXPECT_LT(sq_f, g1 * g1 * sq_raw * (1.0 + kPowerTol));
    EXPECT_GT(sq_f, g2 * g2 * sq_raw * (1.0 - kPowerTol));
    EXPECT_LT(g1, 0.1) << "the lines lie well above the cutoff";
}

TEST(MotorLag, SpinUpAndSpinDownHaveTheirOwnTimeConstants) {
    VehicleParameters p;
    p.motor_time_constant_s = 0.04;
    p.motor_time_constant_down_s = 0.08;
    Plant plant(p);
    State s;
    s.rotor_speed_radps = RotorVec::Constant(400.0);
    plant.reset(s);
    Inputs in;
    in.esc_cmd = RotorVec::Constant(0.5);  // target 400 rad/s
    in.esc_cmd(0) = 0.75;                   // rotor 1 up to 600
    in.esc_cmd(1) = 0.25;                   // rotor 2 down to 200
    for (int k = 0; k < 5; ++k) plant.step(0.008, in);
    constexpr double kLagTol = 1e-3;  // rad/s: CVODE at rtol 1e-6 on a 200 rad/s step
    EXPECT_NEAR(plant.state().rotor_speed_radps(0), 600.0 - 200.0 * std::exp(-0.04 / 0.04), kLagTol);
    EXPECT_NEAR(plant.state().rotor_speed_radps(1), 200.0 + 200.0 * std::exp(-0.04 / 0.08), kLagTol);
}

TEST(EscDelay, TheNewCommandActsOnlyAfterTheDelay) {
    VehicleParameters p;
    p.esc_delay_s = 0.003;
    Plant plant(p);
    State s;
    s.rotor_speed_radps = RotorVec::Constant(400.0);
    plant.reset(s);
    Inputs in;
    in.esc_cmd = RotorVec::Constant(0.75);  // target 600 from 400
    plant.step(0.008, in);
    // The first 3 ms hold 400 rad/s (the command that held it), then 5 ms of lag.
    constexpr double kLagTol = 1e-3;
    EXPECT_NEAR(plant.state().rotor_speed_radps(0), 600.0 - 200.0 * std::exp(-0.005 / p.motor_time_constant_s), kLagTol);
    EXPECT_THROW(plant.step(0.002, in), std::invalid_argument) << "a delay as long as the period is refused";
}

TEST(ThrustCurve, HoverCommandInvertsTheCurveAndTheSag) {
    for (double f : {0.0, 0.3, 0.7, 1.0}) {
        for (double sag : {0.0, 0.08}) {
            VehicleParameters p;
            p.thrust_curve_quadratic_fraction = f;
            p.battery_sag_at_full_cmd = sag;
            const MultirotorModel m(p);
            const double w = p.hover_speed_radps();
            const double u = m.cmd_for_speed(w);
            EXPECT_NEAR(m.target_speed_radps(RotorVec::Constant(u))(0), w, 1e-9) << "f " << f << " sag " << sag;
        }
    }
    // f = 1 is the old plant: speed linear in the command.
    VehicleParameters p;
    const MultirotorModel m(p);
    EXPECT_DOUBLE_EQ(m.target_speed_radps(RotorVec::Constant(0.5))(0), 0.5 * p.rotor_speed_per_cmd_radps);
    // f = 0: thrust linear in the command, so speed ~ sqrt(u).
    p.thrust_curve_quadratic_fraction = 0.0;
    const MultirotorModel lin(p);
    EXPECT_NEAR(lin.target_speed_radps(RotorVec::Constant(0.25))(0), 0.5 * p.rotor_speed_per_cmd_radps, 1e-9);
}

TEST(SensorPathInThePlant, SamplesArriveAtTheImuRateInsideEachPeriod) {
    VehicleParameters p = with_path();
    Plant plant(p);
    State s = level();
    plant.reset(s);
    SensorPath path(p, 1);
    path.reset(s, 0.0);
    struct Counting final : SampleSink {
        SensorPath& inner;
        int n = 0;
        double last = 0;
        explicit Counting(SensorPath& i) : inner(i) {}
        [[nodiscard]] double next_sample_s() const override { return inner.next_sample_s(); }
        void on_sample(double t, const State& st) override {
            ++n;
            last = t;
            inner.on_sample(t, st);
        }
    } sink(path);
    Inputs in;
    in.esc_cmd = RotorVec::Constant(s.rotor_speed_radps(0) / p.rotor_speed_per_cmd_radps);
    for (int k = 0; k < 10; ++k) plant.step(0.008, in, &sink);
    EXPECT_EQ(sink.n, 80) << "1 kHz for 80 ms";
    EXPECT_NEAR(sink.last, 0.08, 1e-12);
}

TEST(VehicleFile, SensorPathKeysNeedAnImuRate) {
    const std::string base =
        "name: t\nmass_kg: 1.8\narm_length_m: 0.275\nIxx_kgm2: 0.0227\nIyy_kgm2: 0.0227\nIzz_kgm2: 0.0443\n"
        "thrust_coeff_N_per_radps2: 1.42e-5\ntorque_coeff_Nm_per_radps2: 2.36e-7\nmotor_time_constant_s: 0.04\n"
        "rotor_speed_per_cmd_radps: 800\nrotor_speed_limit_radps: 820\n";
    // The text must be refused, at `line` (0: any) with `needle` in the
    // message ("": any).
    const auto refused = [&](const std::string& extra, int line, const std::string& needle, const char* what) {
        try {
            load_vehicle_from_string(base + extra, "v.yaml");
            ADD_FAILURE() << what << " was accepted";
        } catch (const hilbench::config::ConfigError& e) {
            if (line > 0) {
                EXPECT_EQ(e.line(), line) << e.what();
            }
            if (!needle.empty()) {
                EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            }
        }
    };
    refused("gyro_lpf_cutoff_hz: 30\n", 12, "imu_rate_hz", "a filter without an IMU rate");
    refused("imu_rate_hz: 100\ngyro_lpf_cutoff_hz: 60\n", 0, "Nyquist", "a cutoff above Nyquist");
    refused("imu_rate_hz: 1000\ngyro_lpf_order: 3\n", 13, "", "order 3");
    refused("mass_kg: 2\n", 12, "duplicate key", "a duplicate key (as a file's loader refuses it)");
    const VehicleParameters ok = load_vehicle_from_string(base + "imu_rate_hz: 1000\ngyro_lpf_cutoff_hz: 30\n", "v.yaml");
    EXPECT_EQ(ok.gyro_lpf_cutoff_hz, 30.0);
}

TEST(VehicleFile, ShippedSensorPathVehiclesLoad) {
    for (const char* f : {"f550_sensor_path.yaml", "paper_calibrated.yaml"}) {
        const VehicleParameters p = load_vehicle(std::string(HILBENCH_VEHICLES_DIR) + "/" + f);
        EXPECT_GT(p.imu_rate_hz, 0.0) << f;
    }
}
