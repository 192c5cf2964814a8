// The answer collector under the pure-lockstep policy, on a fake bus: a step
// waits for every expected frame, never for one the bench's own injector
// destroyed, and gives up only on its wall-clock silence timeout. The
// timeouts here are an hour where the step must not wait: a wait would hang
// the test (ctest's timeout), not slow it.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "run/exchange.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/testing/fake_bus.hpp"

using namespace hilbench;
using namespace hilbench::bench;

namespace {

using FakeBus = hilbench::testing::RecordingBus;

// The node's four answer frames for a step.
void answer(FakeBus& bus, std::uint32_t step, double m0, double dob_roll_Nm = 0.01) {
    const auto c = can::counter_for_step(step);
    can::Frame f;
    can::encode_motors(can::Motors{{m0, 0.5, 0.5}}, false, c, f);
    bus.inbox.push_back(f);
    can::encode_motors(can::Motors{{0.5, 0.5, 0.5}}, true, c, f);
    bus.inbox.push_back(f);
    can::encode(can::Status{can::Mode::kRun, 0, step, 0}, c, f);
    bus.inbox.push_back(f);
    can::encode(can::DobEstimate{{dob_roll_Nm, 0.0, 0.0}}, c, f);
    bus.inbox.push_back(f);
}

StepRequest request(std::uint32_t step) {
    StepRequest r;
    r.step = step;
    r.counter = can::counter_for_step(step);
    r.expected_frames = 4;
    r.expects_dob = true;
    return r;
}

CanFault fault(CanFault::Kind k, CanFault::Direction d) {
    CanFault f{};
    f.kind = k;
    f.start_s = 0;
    f.end_s = 100;
    f.direction = d;
    return f;
}

can::Frame boot_frame() {
    can::Frame f;
    can::encode_boot_announcement(f);
    return f;
}

// One collector on a fake bus, with the faults given and the policy P.
template <class P>
struct Rig {
    template <class... Args>
    explicit Rig(std::vector<CanFault> f, Args... policy_args)
        : faults(std::move(f)), inj(bus, faults), policy(policy_args...), c(policy, inj, rec) {}
    bool collect(const StepRequest& req) { return c.collect(req, esc, a, err); }
    FakeBus bus;
    std::vector<CanFault> faults;
    FaultInjector inj;
    RunRecord rec;
    P policy;
    AnswerCollector c;
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
};

}  // namespace

TEST(PureLockstep, ACompleteAnswerIsTaken) {
    Rig<LockstepWaitPolicy> r({}, 3600);
    answer(r.bus, 7, 0.61);
    ASSERT_TRUE(r.collect(request(7)));
    EXPECT_TRUE(r.a.answered());
    EXPECT_DOUBLE_EQ(r.a.motors[0], 0.61);
    EXPECT_TRUE(r.a.dob_seen);
    EXPECT_TRUE(r.a.heard);
    EXPECT_FALSE(r.a.gave_up);
}

TEST(PureLockstep, ALostSyncIsKnownAtOnce) {
    Rig<LockstepWaitPolicy> r({fault(CanFault::Kind::kDrop, CanFault::Direction::kToController)}, 3600);
    can::Frame sync;
    can::encode(can::BenchSync{9, can::Mode::kRun, 0.5}, sync);
    r.inj.send(sync);  // dropped on its way to the controller
    EXPECT_TRUE(r.bus.sent.empty());
    ASSERT_TRUE(r.collect(request(9)));  // returns: no answer will come
    EXPECT_TRUE(r.a.sync_lost);
    EXPECT_FALSE(r.a.answered());
    EXPECT_FALSE(r.a.gave_up);
}

TEST(PureLockstep, AnAnswerFrameTheInjectorDroppedIsNotWaitedFor) {
    auto f = fault(CanFault::Kind::kDrop, CanFault::Direction::kToBench);
    f.burst_frames = 1;  // exactly the first frame to the bench: MOTORS_A
    Rig<LockstepWaitPolicy> r({f}, 3600);
    answer(r.bus, 3, 0.7);
    ASSERT_TRUE(r.collect(request(3)));
    EXPECT_FALSE(r.a.answered());  // MOTORS_A is gone: the step holds
    EXPECT_TRUE(r.a.got_motor_frame(1));
    EXPECT_TRUE(r.a.status_seen);
    EXPECT_NE(r.a.lost_mask & (1u << static_cast<unsigned>(can::Msg::kCtrlMotorsA)), 0u);
    EXPECT_FALSE(r.a.gave_up);
}

TEST(PureLockstep, AFrameCorruptedBeyondRecognitionIsKnownLost) {
    auto f = fault(CanFault::Kind::kCorrupt, CanFault::Direction::kToBench);
    f.bits = 1;  // CRC-8 J1850 detects every 1-bit error
    Rig<LockstepWaitPolicy> r({f}, 3600);
    answer(r.bus, 5, 0.7);
    ASSERT_TRUE(r.collect(request(5)));  // every frame corrupted: all known lost, no wait
    EXPECT_FALSE(r.a.answered());
    EXPECT_FALSE(r.a.heard) << "a frame that fails its CRC is not the controller being heard";
    EXPECT_EQ(r.rec.codec_errors.of(can::CodecStatus::kBadCrc), 4u);
}

TEST(PureLockstep, SilenceEndsTheStepOnlyAtTheWallClockTimeout) {
    Rig<LockstepWaitPolicy> r({}, 0.2);
    ASSERT_TRUE(r.collect(request(1)));
    EXPECT_TRUE(r.a.gave_up);
    EXPECT_FALSE(r.a.answered());
    EXPECT_FALSE(r.a.heard);
}

// A bus that always has a frame waiting (here: foreign ones) lets the
// collector read without looking at the clock, but only so many frames in a
// row: the step still ends at its silence timeout instead of reading for
// ever (the collection looks at the clock every 64 frames at the most).
struct EndlessForeignBus final : can::Transport {
    can::TransportStatus send(const can::Frame&) override { return can::TransportStatus::kOk; }
    can::TransportStatus receive(can::Frame& f, can::RxMeta& m, std::chrono::microseconds) override {
        ++reads;
        f = can::Frame{};
        f.id = 0x7FF;  // no message of the protocol
        f.len = 8;
        m = can::RxMeta{};
        return can::TransportStatus::kOk;
    }
    [[nodiscard]] bool frame_waiting() const override { return true; }
    [[nodiscard]] const std::string& last_error() const override { return err; }
    [[nodiscard]] const std::string& name() const override { return nm; }
    long reads = 0;
    std::string err = "none", nm = "endless0";
};

TEST(PureLockstep, ABusThatAlwaysHasAFrameWaitingStillEndsAtTheTimeout) {
    EndlessForeignBus bus;
    std::vector<CanFault> faults;
    FaultInjector inj(bus, faults);
    RunRecord rec;
    LockstepWaitPolicy policy(0.2);
    AnswerCollector c(policy, inj, rec);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(1), esc, a, err)) << err;
    EXPECT_TRUE(a.gave_up);
    EXPECT_FALSE(a.answered());
    EXPECT_GT(rec.foreign_rx, 64u);
    EXPECT_EQ(static_cast<long>(rec.foreign_rx), bus.reads);
}

TEST(HoldLockstep, TheOldPolicyGivesUpAfterItsAnswerTimeoutAndHolds) {
    Rig<LockstepPolicy> r({}, 0.05);
    ASSERT_TRUE(r.collect(request(1)));
    EXPECT_FALSE(r.a.gave_up);  // not silence: the step holds and the run goes on
    EXPECT_FALSE(r.a.answered());
}

TEST(HoldLockstep, ALateAnswerIsCountedButNotKeptForThePlant) {
    Rig<LockstepPolicy> r({}, 0.05);
    answer(r.bus, 3, 0.77);  // step 3's answer arrives while step 4 waits
    ASSERT_TRUE(r.collect(request(4)));
    EXPECT_FALSE(r.a.answered());
    EXPECT_EQ(r.rec.late_frames, 4u);
    for (int i = 0; i < 6; ++i) EXPECT_FALSE(r.a.late_set[i]) << "lockstep holds the step's own commands";
    EXPECT_DOUBLE_EQ(r.a.held(0, r.esc), 0.4);
}

TEST(Realtime, ABenchBehindItsDeadlineStillReadsWhatArrived) {
    Rig<RealtimePolicy> r({});
    answer(r.bus, 4, 0.66);
    StepRequest req = request(4);
    req.period_end = SteadyClock::now() - std::chrono::milliseconds(300);  // 300 ms late already
    ASSERT_TRUE(r.collect(req));
    EXPECT_TRUE(r.a.answered());
    EXPECT_DOUBLE_EQ(r.a.motors[0], 0.66);
    EXPECT_TRUE(r.bus.inbox.empty());  // everything that had arrived was read
}

// A controller that answers every step one step late (a slow board, or a
// loaded machine): the answers are applied, counted as late, their latency is
// measured from the step their STATUS echoes, and the controller is heard,
// so the run does not call it silent.
TEST(Realtime, ALateAnswerIsAppliedHeardAndItsLatencyMeasured) {
    Rig<RealtimePolicy> r({});
    const std::int64_t now = clock::realtime_ns();
    StepRequest s10 = request(10);
    s10.t_send_ns = now - 20'000'000;  // step 10's sensor set went out 20 ms ago
    s10.period_end = SteadyClock::now();
    ASSERT_TRUE(r.collect(s10));  // nothing yet
    EXPECT_FALSE(r.a.answered());
    EXPECT_FALSE(r.a.heard);

    StepRequest s11 = request(11);
    s11.t_send_ns = now - 12'000'000;
    s11.period_end = SteadyClock::now();
    r.a = StepAnswer{};
    answer(r.bus, 10, 0.71);  // step 10's answer arrives during step 11
    ASSERT_TRUE(r.collect(s11));
    EXPECT_FALSE(r.a.answered()) << "an answer to step 10 does not answer step 11";
    EXPECT_TRUE(r.a.heard);
    EXPECT_TRUE(r.a.late_set[0] && r.a.late_set[5]) << "realtime keeps the late commands for the plant";
    EXPECT_DOUBLE_EQ(r.a.held(0, r.esc), 0.71);
    EXPECT_DOUBLE_EQ(r.esc(0), 0.4) << "the collector does not write the plant's input: RunLoop::settle does";
    EXPECT_EQ(r.rec.late_answers, 1u);
    EXPECT_EQ(r.rec.late_frames, 4u);
    ASSERT_FALSE(r.rec.latency_us.empty());
    EXPECT_GE(r.rec.latency_us.percentile(0.5), 20'000.0) << "measured from step 10's send, not step 11's";
}

// The 4-bit counter repeats every 16 steps: an answer to step 2 arriving
// while step 18 waits carries step 18's counter. Its STATUS echoes step 2,
// so it is late, and its latency is taken from step 2's send.
// Step 2 sent 130 ms ago and collected (nothing answered it), then step 18,
// which has step 2's counter, sent 2 ms ago: its request, with the rig's
// answer cleared for it.
StepRequest step18_after_step2(Rig<RealtimePolicy>& r) {
    const std::int64_t now = clock::realtime_ns();
    StepRequest s2 = request(2);
    s2.t_send_ns = now - 130'000'000;
    s2.period_end = SteadyClock::now();
    EXPECT_TRUE(r.collect(s2));
    StepRequest s18 = request(18);
    EXPECT_EQ(s18.counter, s2.counter);
    s18.t_send_ns = now - 2'000'000;
    s18.period_end = SteadyClock::now();
    r.a = StepAnswer{};
    return s18;
}

TEST(Realtime, AnAnswerSixteenStepsLateIsToldApartByItsStepEcho) {
    Rig<RealtimePolicy> r({});
    const StepRequest s18 = step18_after_step2(r);
    answer(r.bus, 2, 0.52);
    ASSERT_TRUE(r.collect(s18));
    EXPECT_FALSE(r.a.answered());
    EXPECT_EQ(r.rec.late_answers, 1u);
    EXPECT_GE(r.rec.latency_us.percentile(0.5), 130'000.0);
    // All four frames are step 2's, the DOB after its STATUS too.
    EXPECT_FALSE(r.a.dob_seen);
    EXPECT_EQ(r.a.got, 0);
    EXPECT_EQ(r.rec.late_frames, 4u);
}

// The same backlog, followed by step 18's own answer: every value taken is
// step 18's (motor 0 and the DOB's roll estimate tell the two apart).
TEST(Realtime, TheDobOfALateAnswerWithTheSameCounterIsNotTakenForThisStep) {
    Rig<RealtimePolicy> r({});
    const StepRequest s18 = step18_after_step2(r);
    answer(r.bus, 2, 0.52, -0.25);
    answer(r.bus, 18, 0.61, 0.125);
    ASSERT_TRUE(r.collect(s18));
    EXPECT_TRUE(r.a.answered());
    EXPECT_TRUE(r.a.dob_seen);
    EXPECT_TRUE(r.a.status_seen);
    EXPECT_EQ(r.a.got, 4);
    EXPECT_NEAR(r.a.motors[0], 0.61, 1e-4);
    EXPECT_NEAR(r.a.dhat_Nm[0], 0.125, 1e-3);
    EXPECT_EQ(r.rec.late_frames, 4u);
}

// An answer older than the send-time ring cannot be placed: its slot holds
// a newer step. It is counted as late frames, and no latency is invented.
TEST(Realtime, AnAnswerOlderThanTheRingGetsNoLatency) {
    Rig<RealtimePolicy> r({});
    StepRequest s999 = request(999);  // 999 and 743 share a slot of the 256-step ring
    s999.t_send_ns = clock::realtime_ns() - 1'000'000;
    s999.period_end = SteadyClock::now();
    ASSERT_TRUE(r.collect(s999));
    StepRequest s1000 = request(1000);
    s1000.t_send_ns = clock::realtime_ns();
    s1000.period_end = SteadyClock::now();
    ASSERT_NE(can::counter_for_step(743), s1000.counter);
    r.a = StepAnswer{};
    answer(r.bus, 743, 0.5);
    ASSERT_TRUE(r.collect(s1000));
    EXPECT_EQ(r.rec.late_answers, 0u);
    EXPECT_TRUE(r.rec.latency_us.empty());
    EXPECT_EQ(r.rec.late_frames, 4u);
    EXPECT_TRUE(r.a.heard);
}

TEST(PureLockstep, ABootAnnouncementEndsTheWaitForAReplayAndTheWaitResumes) {
    Rig<LockstepWaitPolicy> r({}, 3600);
    // The old controller got MOTORS_A of step 4 out before it died.
    answer(r.bus, 4, 0.66);
    r.bus.inbox.resize(1);
    r.bus.inbox.push_back(boot_frame());
    ASSERT_TRUE(r.collect(request(4)));
    EXPECT_TRUE(r.a.restarted);
    EXPECT_TRUE(r.a.got_motor_frame(0));
    EXPECT_FALSE(r.a.gave_up);
    EXPECT_EQ(r.rec.controller_restarts, 1u);
    EXPECT_EQ(r.rec.late_frames, 0u) << "the boot announcement is not an answer to an earlier step";
    // The new controller, after the replay, answers the rest of the step.
    r.a.restarted = false;
    answer(r.bus, 4, 0.66);
    r.bus.inbox.pop_front();  // its MOTORS_A went to the replay, which compared it with the logged one
    ASSERT_TRUE(r.collect(request(4)));
    EXPECT_TRUE(r.a.answered());
    EXPECT_DOUBLE_EQ(r.a.motors[0], 0.66) << "what had arrived before the restart is kept";
    EXPECT_EQ(r.rec.duplicates, 0u);
}

TEST(HoldLockstep, ABootAnnouncementIsCountedButNotReplayed) {
    Rig<LockstepPolicy> r({}, 0.001);
    r.bus.inbox.push_back(boot_frame());
    answer(r.bus, 2, 0.5);
    ASSERT_TRUE(r.collect(request(2)));
    EXPECT_FALSE(r.a.restarted);
    EXPECT_TRUE(r.a.answered());
    EXPECT_EQ(r.rec.controller_restarts, 1u);
}

namespace {

// The node's answer for an airframe of n rotors: ceil(n/3) motor frames,
// no_rotor (NaN) past the last rotor, then STATUS and DOB.
void answer_rotors(FakeBus& bus, std::uint32_t step, int n, double cmd) {
    const auto c = can::counter_for_step(step);
    can::Frame f;
    for (int g = 0; g < can::motor_frames(n); ++g) {
        can::Motors mo;
        for (int k = 0; k < 3; ++k) mo.cmd[k] = 3 * g + k < n ? cmd + 0.01 * (3 * g + k) : std::nan("");
        can::encode_motors(mo, g, c, f);
        bus.inbox.push_back(f);
    }
    can::encode(can::Status{can::Mode::kRun, 0, step, 0}, c, f);
    bus.inbox.push_back(f);
    can::encode(can::DobEstimate{{0.0, 0.0, 0.0}}, c, f);
    bus.inbox.push_back(f);
}

StepRequest request_rotors(std::uint32_t step, int n) {
    StepRequest r = request(step);
    r.rotors = n;
    r.expected_frames = can::motor_frames(n) + 2;
    return r;
}

}  // namespace

TEST(Airframes, AnEightRotorAnswerWaitsForItsThirdMotorFrame) {
    Rig<LockstepWaitPolicy> r({}, 3600);
    r.a = StepAnswer::for_rotors(8);
    answer_rotors(r.bus, 5, 8, 0.5);
    ASSERT_TRUE(r.collect(request_rotors(5, 8))) << r.err;
    EXPECT_TRUE(r.a.answered());
    EXPECT_TRUE(r.a.got_motor_frame(2));
    for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(r.a.motors[i], 0.5 + 0.01 * i) << "motor " << i + 1;
    // Without CTRL_MOTORS_C the answer is not complete.
    StepAnswer two = StepAnswer::for_rotors(8);
    two.got_motor_frames = 0x3;
    EXPECT_FALSE(two.answered());
}

TEST(Airframes, AQuadsAnswerCarriesNoRotorPastItsFourth) {
    Rig<LockstepWaitPolicy> r({}, 3600);
    r.a = StepAnswer::for_rotors(4);
    answer_rotors(r.bus, 9, 4, 0.6);
    ASSERT_TRUE(r.collect(request_rotors(9, 4))) << r.err;
    EXPECT_TRUE(r.a.answered());
    EXPECT_DOUBLE_EQ(r.a.motors[3], 0.63);
}

TEST(Airframes, AControllerWithAnotherMotorCountIsAClearError) {
    // A hexacopter's controller on a quad (motors 5 and 6 carry commands
    // where the quad has no rotor), a quad's on a hexacopter (slot 5 is
    // no_rotor), an octocopter's on a hexacopter (CTRL_MOTORS_C with motors
    // 7 and 8).
    const struct {
        int controller, airframe;
        const char* says;
    } cases[] = {{6, 4, "answers step 3 with 6 motor commands, the airframe has 4 rotors"},
                 {4, 6, "with 4 motor commands, the airframe has 6 rotors"},
                 {8, 6, "with 8 motor commands"}};
    for (const auto& c : cases) {
        Rig<LockstepWaitPolicy> r({}, 3600);
        r.a = StepAnswer::for_rotors(c.airframe);
        answer_rotors(r.bus, 3, c.controller, 0.5);
        EXPECT_FALSE(r.collect(request_rotors(3, c.airframe))) << c.controller << " on " << c.airframe;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    }
}
