// The answer collector under the pure-lockstep policy, on a fake bus: a step
// waits for every expected frame, never for one the bench's own injector
// destroyed, and gives up only on its wall-clock silence timeout. The
// timeouts here are an hour where the step must not wait: a wait would hang
// the test (ctest's timeout), not slow it.
#include <gtest/gtest.h>

#include <deque>

#include "exchange.hpp"
#include "hilbench/testing/fake_bus.hpp"

using namespace hilbench;
using namespace hilbench::bench;

namespace {

using FakeBus = hilbench::testing::RecordingBus;

// The node's four answer frames for a step.
void answer(FakeBus& bus, std::uint32_t step, double m0) {
    const auto c = can::counter_for_step(step);
    can::Frame f;
    can::encode_motors(can::Motors{{m0, 0.5, 0.5}}, false, c, f);
    bus.inbox.push_back(f);
    can::encode_motors(can::Motors{{0.5, 0.5, 0.5}}, true, c, f);
    bus.inbox.push_back(f);
    can::encode(can::Status{can::Mode::kRun, 0, step, 0}, c, f);
    bus.inbox.push_back(f);
    can::encode(can::DobEstimate{{0.01, 0.0, 0.0}}, c, f);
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

}  // namespace

TEST(PureLockstep, ACompleteAnswerIsTaken) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const LockstepWaitPolicy policy(3600);
    AnswerCollector c(policy, inj, rec);
    answer(bus, 7, 0.61);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(7), esc, a, err));
    EXPECT_TRUE(a.answered());
    EXPECT_DOUBLE_EQ(a.motors[0], 0.61);
    EXPECT_TRUE(a.dob_seen);
    EXPECT_FALSE(a.gave_up);
}

TEST(PureLockstep, ALostSyncIsKnownAtOnce) {
    FakeBus bus;
    const std::vector<CanFault> faults{fault(CanFault::Kind::kDrop, CanFault::Direction::kToController)};
    FaultInjector inj(bus, faults);
    can::Frame sync;
    can::encode(can::BenchSync{9, can::Mode::kRun, 0.5}, sync);
    inj.send(sync);  // dropped on its way to the controller
    EXPECT_TRUE(bus.sent.empty());
    RunRecord rec;
    const LockstepWaitPolicy policy(3600);
    AnswerCollector c(policy, inj, rec);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(9), esc, a, err));  // returns: no answer will come
    EXPECT_TRUE(a.sync_lost);
    EXPECT_FALSE(a.answered());
    EXPECT_FALSE(a.gave_up);
}

TEST(PureLockstep, AnAnswerFrameTheInjectorDroppedIsNotWaitedFor) {
    FakeBus bus;
    auto f = fault(CanFault::Kind::kDrop, CanFault::Direction::kToBench);
    f.burst_frames = 1;  // exactly the first frame to the bench: MOTORS_A
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    RunRecord rec;
    const LockstepWaitPolicy policy(3600);
    AnswerCollector c(policy, inj, rec);
    answer(bus, 3, 0.7);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(3), esc, a, err));
    EXPECT_FALSE(a.answered());  // MOTORS_A is gone: the step holds
    EXPECT_TRUE(a.got_b);
    EXPECT_TRUE(a.status_seen);
    EXPECT_NE(a.lost_mask & (1u << static_cast<unsigned>(can::Msg::kCtrlMotorsA)), 0u);
    EXPECT_FALSE(a.gave_up);
}

TEST(PureLockstep, AFrameCorruptedBeyondRecognitionIsKnownLost) {
    FakeBus bus;
    auto f = fault(CanFault::Kind::kCorrupt, CanFault::Direction::kToBench);
    f.bits = 1;  // CRC-8 J1850 detects every 1-bit error
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    RunRecord rec;
    const LockstepWaitPolicy policy(3600);
    AnswerCollector c(policy, inj, rec);
    answer(bus, 5, 0.7);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(5), esc, a, err));  // every frame corrupted: all known lost, no wait
    EXPECT_FALSE(a.answered());
    EXPECT_EQ(rec.codec_errors.of(can::CodecStatus::kBadCrc), 4u);
}

TEST(PureLockstep, SilenceEndsTheStepOnlyAtTheWallClockTimeout) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const LockstepWaitPolicy policy(0.2);
    AnswerCollector c(policy, inj, rec);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(1), esc, a, err));
    EXPECT_TRUE(a.gave_up);
    EXPECT_FALSE(a.answered());
}

TEST(HoldLockstep, TheOldPolicyGivesUpAfterItsAnswerTimeoutAndHolds) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const LockstepPolicy policy(0.05);
    AnswerCollector c(policy, inj, rec);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(1), esc, a, err));
    EXPECT_FALSE(a.gave_up);  // not silence: the step holds and the run goes on
    EXPECT_FALSE(a.answered());
}

TEST(Realtime, ABenchBehindItsDeadlineStillReadsWhatArrived) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const RealtimePolicy policy;
    AnswerCollector c(policy, inj, rec);
    answer(bus, 4, 0.66);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    StepRequest req = request(4);
    req.period_end = SteadyClock::now() - std::chrono::milliseconds(300);  // 300 ms late already
    ASSERT_TRUE(c.collect(req, esc, a, err));
    EXPECT_TRUE(a.answered());
    EXPECT_DOUBLE_EQ(a.motors[0], 0.66);
    EXPECT_TRUE(bus.inbox.empty());  // everything that had arrived was read
}

namespace {

can::Frame boot_frame() {
    can::Frame f;
    can::encode_boot_announcement(f);
    return f;
}

}  // namespace

TEST(PureLockstep, ABootAnnouncementEndsTheWaitForAReplayAndTheWaitResumes) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const LockstepWaitPolicy policy(3600);
    AnswerCollector c(policy, inj, rec);
    // The old controller got MOTORS_A of step 4 out before it died.
    answer(bus, 4, 0.66);
    bus.inbox.resize(1);
    bus.inbox.push_back(boot_frame());
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(4), esc, a, err));
    EXPECT_TRUE(a.restarted);
    EXPECT_TRUE(a.got_a);
    EXPECT_FALSE(a.gave_up);
    EXPECT_EQ(rec.controller_restarts, 1u);
    EXPECT_EQ(rec.late_frames, 0u) << "the boot announcement is not an answer to an earlier step";
    // The new controller, after the replay, answers the rest of the step.
    a.restarted = false;
    answer(bus, 4, 0.66);
    bus.inbox.pop_front();  // its MOTORS_A went to the replay, which compared it with the logged one
    ASSERT_TRUE(c.collect(request(4), esc, a, err));
    EXPECT_TRUE(a.answered());
    EXPECT_DOUBLE_EQ(a.motors[0], 0.66) << "what had arrived before the restart is kept";
    EXPECT_EQ(rec.duplicates, 0u);
}

TEST(HoldLockstep, ABootAnnouncementIsCountedButNotReplayed) {
    FakeBus bus;
    const std::vector<CanFault> none;
    FaultInjector inj(bus, none);
    RunRecord rec;
    const LockstepPolicy policy(0.001);
    AnswerCollector c(policy, inj, rec);
    bus.inbox.push_back(boot_frame());
    answer(bus, 2, 0.5);
    plant::RotorVec esc = plant::RotorVec::Constant(0.4);
    StepAnswer a;
    std::string err;
    ASSERT_TRUE(c.collect(request(2), esc, a, err));
    EXPECT_FALSE(a.restarted);
    EXPECT_TRUE(a.answered());
    EXPECT_EQ(rec.controller_restarts, 1u);
}
