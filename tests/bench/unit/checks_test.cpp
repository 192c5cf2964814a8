// Checks and verdicts on synthetic rows: every figure here is worked out by
// hand from the rows, independently of checks.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "report/checks.hpp"
#include "report/summary.hpp"

using namespace hilbench::bench;

namespace {

constexpr double kTol = 1e-9;

// A run's rows (fed to the streaming checks) and its counters.
struct SyntheticRun {
    std::vector<Row> rows;
    RunRecord rec;
};

// Rows every 0.1 s from 0.1 to n*0.1 s, all zero.
SyntheticRun rows(int n) {
    SyntheticRun r;
    for (int i = 1; i <= n; ++i) {
        Row row;
        row.t_s = 0.1 * i;
        r.rows.push_back(row);
        r.rec.rows.add(row);
    }
    return r;
}

Check check(Check::Kind k, double limit, Check::Axis axis = Check::Axis::kRoll) {
    Check c{};
    c.kind = k;
    c.name = "c";
    c.axis = axis;
    c.limit = limit;
    return c;
}

CheckOutcome one(const Check& c, const SyntheticRun& r, double dt_s = 0.1) {
    Scenario s;
    s.dt_s = dt_s;
    s.checks = {c};
    return evaluate(s, r.rows, r.rec).at(0);
}

}  // namespace

TEST(Checks, MseOverWindowAndAttitudeAveragesRollAndPitch) {
    SyntheticRun r = rows(10);
    for (auto& row : r.rows) {
        row.euler_deg[0] = 2.0;   // roll error 2 -> 4 deg^2
        row.euler_deg[1] = -4.0;  // pitch error 4 -> 16 deg^2
    }
    r.rows[9].euler_deg[0] = 100.0;  // t = 1.0 s, outside the window below
    Check c = check(Check::Kind::kMse, 5.0);
    c.window_start_s = 0.05;
    c.window_end_s = 0.95;
    auto o = one(c, r);
    EXPECT_NEAR(o.value, 4.0, kTol);
    EXPECT_TRUE(o.passed);
    EXPECT_EQ(o.unit, "deg^2");
    c.axis = Check::Axis::kAttitude;
    o = one(c, r);
    EXPECT_NEAR(o.value, (4.0 + 16.0) / 2, kTol);
    EXPECT_FALSE(o.passed);
}

TEST(Checks, MseWithNoSamplesFailsAndSaysSo) {
    Check c = check(Check::Kind::kMse, 1e6);
    c.window_start_s = 50;
    c.window_end_s = 60;
    const auto o = one(c, rows(10));
    EXPECT_FALSE(o.passed);
    EXPECT_EQ(o.detail, "no samples in the window");
}

TEST(Checks, RateAxesReadRatesAgainstRateReferences) {
    SyntheticRun r = rows(4);
    for (auto& row : r.rows) {
        row.rate_ref_dps[0] = 30;
        row.rate_dps[0] = 27;  // p error -3
        row.ref_deg[2] = 10;
        row.rate_dps[2] = 15;  // r error +5 against the yaw-rate reference
    }
    auto o = one(check(Check::Kind::kMaxAbsError, 4, Check::Axis::kRollRate), r);
    EXPECT_NEAR(o.value, 3, kTol);
    EXPECT_EQ(o.unit, "deg/s");
    EXPECT_TRUE(o.passed);
    o = one(check(Check::Kind::kMse, 30, Check::Axis::kYawRate), r);
    EXPECT_NEAR(o.value, 25, kTol);
    EXPECT_EQ(o.unit, "deg/s^2");
}

TEST(Checks, MotorLimitIsTheLargestCommand) {
    SyntheticRun r = rows(3);
    r.rows[1].motor[4] = 0.91;
    auto o = one(check(Check::Kind::kMotorLimit, 0.9), r);
    EXPECT_NEAR(o.value, 0.91, kTol);
    EXPECT_FALSE(o.passed);
    EXPECT_TRUE(one(check(Check::Kind::kMotorLimit, 0.91), r).passed);
}

// Four rows, t = 0.1 .. 0.4 s, in a band [0.1, 0.5]: motor 0 goes 0.3, 0.5,
// 0.5, 0.1 (changes 0.2, 0, -0.4; three samples at a band edge), the other
// five stay at 0.3 (inside the band, no change).
SyntheticRun chatter_rows() {
    SyntheticRun r;
    const double m0[4] = {0.3, 0.5, 0.5, 0.1};
    for (int i = 0; i < 4; ++i) {
        Row row;
        row.t_s = 0.1 * (i + 1);
        row.band_lo = 0.1;
        row.band_hi = 0.5;
        for (double& m : row.motor) m = 0.3;
        row.motor[0] = m0[i];
        r.rows.push_back(row);
        r.rec.rows.add(row);
    }
    return r;
}

TEST(Checks, MotorRippleIsTheRmsChangeBetweenRowsInsideTheWindow) {
    const SyntheticRun r = chatter_rows();
    // Whole run: (0.04 + 0 + 0.16) over 3 changes of 6 motors.
    Check c = check(Check::Kind::kMotorRipple, 0.1);
    EXPECT_NEAR(one(c, r).value, std::sqrt(0.20 / 18.0), kTol);
    EXPECT_FALSE(one(c, r).passed);
    // Rows 2-4: 0 and 0.16 over 2 changes; the change from row 1 into the
    // window is not counted.
    c.window_start_s = 0.15;
    c.window_end_s = 0.45;
    EXPECT_NEAR(one(c, r).value, std::sqrt(0.16 / 12.0), kTol);
    // One row: no change to measure, and the outcome says so.
    c.window_start_s = 0.25;
    c.window_end_s = 0.35;
    const CheckOutcome o = one(c, r);
    EXPECT_EQ(o.value, 0.0);
    EXPECT_EQ(o.detail, "no samples in the window");
}

TEST(Checks, MotorBandEdgeFractionCountsSamplesAtEitherEdge) {
    const SyntheticRun r = chatter_rows();
    Check c = check(Check::Kind::kMotorBandEdge, 0.5);
    EXPECT_NEAR(one(c, r).value, 3.0 / 24.0, kTol);  // 0.5, 0.5 (upper), 0.1 (lower)
    c.window_start_s = 0.15;
    c.window_end_s = 0.45;
    EXPECT_NEAR(one(c, r).value, 3.0 / 18.0, kTol);
    c.window_start_s = 0.05;
    c.window_end_s = 0.15;
    EXPECT_NEAR(one(c, r).value, 0.0, kTol);  // 0.3 is inside the band
}

// summary.json's whole-run figures and the checks over the whole run are
// one computation: they agree to the bit.
TEST(Checks, WholeRunChecksAgreeWithTheSummaryMetrics) {
    const SyntheticRun r = chatter_rows();
    const Metrics m = summarise(r.rec);
    EXPECT_EQ(one(check(Check::Kind::kMotorRipple, 1), r).value, m.motor_ripple_rms);
    EXPECT_EQ(one(check(Check::Kind::kMotorBandEdge, 1), r).value, m.motor_band_edge_fraction);
    EXPECT_NEAR(m.motor_ripple_rms_per_motor[0], std::sqrt(0.20 / 3.0), kTol);
    EXPECT_EQ(m.motor_ripple_rms_per_motor[1], 0.0);
}

// A 10 deg roll step at t = 1.0 s; the response rises to 12 at 1.2 s, then
// 10.3 from 1.5 s on.
SyntheticRun step_rows() {
    SyntheticRun r = rows(30);
    for (auto& row : r.rows) {
        const double t = row.t_s + 1e-9;
        row.ref_deg[0] = t >= 1.0 ? 10.0 : 0.0;
        row.euler_deg[0] = t < 1.0 ? 0.0 : t < 1.2 ? 5.0 : t < 1.3 ? 12.0 : t < 1.5 ? 11.0 : 10.3;
    }
    return r;
}

TEST(Checks, OvershootIsPercentOfTheStep) {
    const auto o = one(check(Check::Kind::kOvershoot, 25), step_rows());
    EXPECT_NEAR(o.value, 20.0, 1e-6);  // (12 - 10) / 10
    EXPECT_EQ(o.unit, "%");
    EXPECT_TRUE(o.passed);
}

TEST(Checks, SettlingTimeIsTheFirstSampleAfterTheLastExcursion) {
    Check c = check(Check::Kind::kSettlingTime, 1.0);
    c.band_fraction = 0.05;  // +-0.5 deg: 11 at 1.4 s is the last sample outside
    const auto o = one(c, step_rows());
    EXPECT_NEAR(o.value, 1.5 - 1.0, 1e-9);
    EXPECT_TRUE(o.passed);
    c.band_fraction = 0.01;  // +-0.1 deg: 10.3 never settles
    const auto never = one(c, step_rows());
    EXPECT_EQ(never.detail, "never settled inside the window");
    EXPECT_FALSE(never.passed);
}

TEST(Checks, SteadyStateErrorIsTheMeanOverTheLastHalfSecond) {
    const auto o = one(check(Check::Kind::kSteadyStateError, 0.5), step_rows());
    EXPECT_NEAR(o.value, 0.3, 1e-9);
    EXPECT_TRUE(o.passed);
}

TEST(Checks, StepChecksWithoutAStepFail) {
    const auto o = one(check(Check::Kind::kOvershoot, 1e4), rows(10));
    EXPECT_EQ(o.detail, "no reference step in the window");
    EXPECT_FALSE(o.passed);
}

TEST(Checks, CountersAndLatencyPercentile) {
    SyntheticRun r = rows(2);
    r.rec.deadline_misses = 3;
    r.rec.max_consecutive_lost = 2;
    for (int i = 1; i <= 100; ++i) r.rec.add_latency(i);
    EXPECT_NEAR(one(check(Check::Kind::kDeadlineMisses, 3), r).value, 3, kTol);
    EXPECT_TRUE(one(check(Check::Kind::kDeadlineMisses, 3), r).passed);
    EXPECT_FALSE(one(check(Check::Kind::kConsecutiveLost, 1), r).passed);
    const auto p = one(check(Check::Kind::kLatencyP99, 100), r);
    EXPECT_NEAR(p.value, 99, 0.99);  // nearest rank, the 99th of 100, to the streaming histogram's 1 %
    EXPECT_TRUE(p.passed);
    Check lo = check(Check::Kind::kLatencyP50, 40);
    lo.lower_bound = true;
    EXPECT_TRUE(one(lo, r).passed);  // median 50 us is at least 40
    lo.limit = 60;
    EXPECT_FALSE(one(lo, r).passed);
    r.rec.latency_us = hilbench::stats::StreamingQuantiles();
    EXPECT_FALSE(one(check(Check::Kind::kLatencyP99, 1e9), r).passed);  // no answers: no latency to pass
}

TEST(Checks, FaultDetectedCountsPeriodsFromTheFirstFault) {
    SyntheticRun r = rows(2);
    r.rec.fault_start_s = 1.0;
    hilbench::can::Status flagged;
    flagged.faults = hilbench::can::kFaultE2E;
    r.rec.on_status(0.5, flagged);  // before the fault: ignored
    r.rec.on_status(1.024, flagged);
    r.rec.on_status(1.5, flagged);
    auto o = one(check(Check::Kind::kFaultDetected, 3), r, 0.008);
    EXPECT_NEAR(o.value, 3, kTol);
    EXPECT_TRUE(o.passed);
    r.rec.first_fault_status_s = -1;
    hilbench::can::Status saturated;
    saturated.faults = hilbench::can::kFaultOutputSaturated;  // not a detection flag
    r.rec.on_status(2.0, saturated);
    o = one(check(Check::Kind::kFaultDetected, 3), r, 0.008);
    EXPECT_EQ(o.detail, "the controller never reported a fault");
    r.rec.fault_start_s = std::numeric_limits<double>::infinity();
    o = one(check(Check::Kind::kFaultDetected, 3), r, 0.008);
    EXPECT_EQ(o.detail, "the scenario injects no CAN fault");
    EXPECT_FALSE(o.passed);
}

TEST(Checks, AutotuneCompleted) {
    SyntheticRun r = rows(5);
    auto o = one(check(Check::Kind::kAutotuneCompleted, 10), r);
    EXPECT_EQ(o.detail, "the controller sent no CTRL_AUTOTUNE frame");
    r.rec.autotune.on_report(2.5, hilbench::can::AutotuneReport{hilbench::can::AutotuneState::kRunning, 0, 0, 0});
    r.rec.autotune.on_report(3.0, hilbench::can::AutotuneReport{hilbench::can::AutotuneState::kDone, 0.97, 0.1, 2.2});
    o = one(check(Check::Kind::kAutotuneCompleted, 10), r);
    EXPECT_NEAR(o.value, 3.0, kTol);
    EXPECT_TRUE(o.passed);
    EXPECT_NEAR(r.rec.autotune.Kp, 0.97, kTol);
}

TEST(Checks, RotorSpeedMinIsTheSlowestRotorInsideTheWindow) {
    SyntheticRun r = rows(10);
    for (auto& row : r.rows) {
        for (double& w : row.rotor_radps) w = 400.0;
    }
    r.rows[3].rotor_radps[2] = 12.5;  // t = 0.4 s: rotor 3 nearly stopped
    r.rows[8].rotor_radps[5] = 3.0;   // t = 0.9 s, outside the window below
    Check c = check(Check::Kind::kRotorSpeedMin, 50.0);
    c.window_start_s = 0.15;
    c.window_end_s = 0.75;
    const CheckOutcome o = one(c, r);
    EXPECT_NEAR(o.value, 12.5, kTol);
    EXPECT_TRUE(o.passed);  // max: 50 — the spin-down shows
    c.window_start_s = 0.45;  // after the dip: every rotor at 400
    EXPECT_NEAR(one(c, r).value, 400.0, kTol);
    EXPECT_FALSE(one(c, r).passed);
    c.window_start_s = 5;  // past the rows
    c.window_end_s = 6;
    EXPECT_FALSE(one(c, r).passed);
    EXPECT_EQ(one(c, r).detail, "no samples in the window");
}

TEST(Checks, DroneCanChecksReadTheVehiclesCounts) {
    SyntheticRun r = rows(10);
    const Check rate = check(Check::Kind::kEscCommandRate, 100.0);
    Check rate_min = rate;
    rate_min.lower_bound = true;
    // No DroneCAN block (another protocol): cannot be evaluated, fails.
    EXPECT_FALSE(one(rate_min, r).passed);
    EXPECT_EQ(one(rate_min, r).detail, "the run has no DroneCAN vehicle");
    ProtocolSummary p;
    DroneCanSummary d;
    d.command_rate_hz = 124.5;
    d.command_timeouts = 3;
    d.node_status = 4;
    d.node_health_worst = 1;
    p.dronecan = d;
    r.rec.protocol = p;
    EXPECT_NEAR(one(rate_min, r).value, 124.5, kTol);
    EXPECT_TRUE(one(rate_min, r).passed);
    const CheckOutcome to = one(check(Check::Kind::kCommandTimeouts, 0.0), r);
    EXPECT_EQ(to.value, 3.0);
    EXPECT_FALSE(to.passed);
    EXPECT_EQ(to.unit, "events");
    EXPECT_TRUE(one(check(Check::Kind::kNodeHealth, 1.0), r).passed);
    EXPECT_FALSE(one(check(Check::Kind::kNodeHealth, 0.0), r).passed);
    // A controller that never sent NodeStatus: its health is unknown, not OK.
    r.rec.protocol->dronecan->node_status = 0;
    r.rec.protocol->dronecan->node_health_worst = 0;
    EXPECT_FALSE(one(check(Check::Kind::kNodeHealth, 0.0), r).passed);
}

TEST(Checks, ExpectFailFlipsAsExpected) {
    Check c = check(Check::Kind::kMotorLimit, 0.1);
    SyntheticRun r = rows(1);
    r.rows[0].motor[0] = 0.5;
    c.expect_pass = false;
    const auto o = one(c, r);
    EXPECT_FALSE(o.passed);
    EXPECT_TRUE(o.as_expected);
}

TEST(Verdict, PassOnlyWhenEveryCheckIsAsExpectedAndTheRunFinished) {
    CheckOutcome good{"a", true, true, 1, 2, "deg", ""};
    CheckOutcome bad{"b", false, false, 3, 2, "deg", ""};
    auto v = decide({good}, "");
    EXPECT_EQ(v.verdict, "pass");
    EXPECT_EQ(v.exit_code, 0);
    v = decide({good, bad}, "");
    EXPECT_EQ(v.verdict, "fail");
    EXPECT_EQ(v.exit_code, 1);
    EXPECT_EQ(v.cause, "check 'b' failed: 3.000000 deg vs limit 2.000000");
    v = decide({good}, "controller silent: no answer for 50 periods");
    EXPECT_EQ(v.verdict, "fail");
    EXPECT_EQ(v.cause, "controller silent: no answer for 50 periods");
    CheckOutcome unexpected_pass{"c", true, false, 1, 2, "deg", ""};
    EXPECT_EQ(decide({unexpected_pass}, "").cause, "check 'c' passed but was expected to fail: 1.000000 deg vs limit 2.000000");
}
