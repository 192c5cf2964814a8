// The CAN fault injector against a fake bus that records what was sent and
// serves what it is given; plant and sensor faults on a real plant.
#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <deque>

#include "run/faults.hpp"
#include "hilbench/testing/fake_bus.hpp"
#include "hilbench/plant_model/vehicle.hpp"

using namespace hilbench;
using namespace hilbench::bench;
using namespace std::chrono_literals;

namespace {

using hilbench::testing::RecordingBus;

can::Frame frame(std::uint32_t id, std::uint8_t fill) {
    can::Frame f;
    f.id = id;
    f.len = 8;
    f.data.fill(fill);
    return f;
}

CanFault fault(CanFault::Kind k, double start, double end, CanFault::Direction d = CanFault::Direction::kBoth) {
    CanFault f{};
    f.kind = k;
    f.start_s = start;
    f.end_s = end;
    f.direction = d;
    return f;
}

}  // namespace

TEST(FaultInjector, DropActsOnlyInsideItsWindowAndDirection) {
    RecordingBus bus;
    const std::vector<CanFault> faults{fault(CanFault::Kind::kDrop, 1.0, 2.0, CanFault::Direction::kToController)};
    FaultInjector inj(bus, faults);
    inj.set_time(0.5);
    inj.send(frame(0x101, 1));
    inj.set_time(1.0);
    inj.send(frame(0x101, 2));  // start is inside: dropped
    inj.set_time(1.99);
    inj.send(frame(0x101, 3));
    inj.set_time(2.0);
    inj.send(frame(0x101, 4));  // end is outside: passes
    ASSERT_EQ(bus.sent.size(), 2u);
    EXPECT_EQ(bus.sent[0].data[0], 1);
    EXPECT_EQ(bus.sent[1].data[0], 4);
    EXPECT_EQ(inj.dropped, 2u);
    // The bench's direction is untouched.
    inj.set_time(1.5);
    bus.inbox.push_back(frame(0x110, 9));
    can::Frame f;
    can::RxMeta m;
    ASSERT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 9);
}

TEST(FaultInjector, BurstDropsExactlyNConsecutiveFrames) {
    RecordingBus bus;
    auto f = fault(CanFault::Kind::kDrop, 0, 10, CanFault::Direction::kToController);
    f.burst_frames = 3;
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    for (int i = 0; i < 6; ++i) inj.send(frame(0x101, static_cast<std::uint8_t>(i)));
    ASSERT_EQ(bus.sent.size(), 3u);
    EXPECT_EQ(bus.sent[0].data[0], 3);
    EXPECT_EQ(inj.dropped, 3u);
}

TEST(FaultInjector, CorruptFlipsTheConfiguredNumberOfBitsOrFewer) {
    RecordingBus bus;
    auto f = fault(CanFault::Kind::kCorrupt, 0, 10);
    f.bits = 3;
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    for (int i = 0; i < 50; ++i) inj.send(frame(0x101, 0));
    ASSERT_EQ(bus.sent.size(), 50u);
    int flipped_total = 0;
    for (const auto& s : bus.sent) {
        int flipped = 0;
        for (auto b : s.data) flipped += static_cast<int>(std::bitset<8>(b).count());
        // Two draws can hit the same bit and cancel: odd counts 1 or 3.
        EXPECT_TRUE(flipped == 1 || flipped == 3) << flipped;
        flipped_total += flipped;
    }
    EXPECT_GT(flipped_total, 50);
    EXPECT_EQ(inj.corrupted, 50u);
}

TEST(FaultInjector, SameSeedSameDecisions) {
    auto f = fault(CanFault::Kind::kDrop, 0, 10);
    f.probability = 0.5;
    f.seed = 77;
    const std::vector<CanFault> faults{f};
    std::vector<std::uint8_t> kept[2];
    for (auto& k : kept) {
        RecordingBus bus;
        FaultInjector inj(bus, faults);
        for (int i = 0; i < 200; ++i) inj.send(frame(0x101, static_cast<std::uint8_t>(i)));
        for (const auto& s : bus.sent) k.push_back(s.data[0]);
    }
    EXPECT_EQ(kept[0], kept[1]);
    EXPECT_GT(kept[0].size(), 60u);
    EXPECT_LT(kept[0].size(), 140u);
}

TEST(FaultInjector, DuplicateToTheBenchDeliversTwice) {
    RecordingBus bus;
    const std::vector<CanFault> faults{fault(CanFault::Kind::kDuplicate, 0, 10, CanFault::Direction::kToBench)};
    FaultInjector inj(bus, faults);
    bus.inbox.push_back(frame(0x110, 5));
    can::Frame f;
    can::RxMeta m;
    ASSERT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kOk);
    ASSERT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 5);
    EXPECT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kTimeout);
    EXPECT_EQ(inj.duplicated, 1u);
}

TEST(FaultInjector, SilenceLosesEverythingToTheBenchOnly) {
    RecordingBus bus;
    const std::vector<CanFault> faults{fault(CanFault::Kind::kSilence, 0, 10)};
    FaultInjector inj(bus, faults);
    inj.send(frame(0x101, 1));
    EXPECT_EQ(bus.sent.size(), 1u);
    bus.inbox.push_back(frame(0x110, 1));
    can::Frame f;
    can::RxMeta m;
    EXPECT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kTimeout);
    EXPECT_EQ(inj.silenced, 1u);
}

TEST(FaultInjector, ReorderLetsTheNextFrameOvertake) {
    RecordingBus bus;
    auto f = fault(CanFault::Kind::kReorder, 0, 10, CanFault::Direction::kToController);
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    inj.send(frame(0x101, 1));  // held
    inj.send(frame(0x102, 2));  // a second hold is not taken while one is held: goes, then the held one
    ASSERT_EQ(bus.sent.size(), 2u);
    EXPECT_EQ(bus.sent[0].data[0], 2);
    EXPECT_EQ(bus.sent[1].data[0], 1);
    EXPECT_EQ(inj.reordered, 1u);
}

TEST(FaultInjector, FloodFramesOnlyWhileActive) {
    RecordingBus bus;
    auto f = fault(CanFault::Kind::kForeignFlood, 1, 2);
    f.frames_per_period = 5;
    const std::vector<CanFault> faults{f};
    FaultInjector inj(bus, faults);
    inj.set_time(0.5);
    EXPECT_EQ(inj.flood_frames(), 0);
    inj.set_time(1.5);
    EXPECT_EQ(inj.flood_frames(), 5);
    FloodSource src;
    EXPECT_EQ(src.next().id, 0x7E0u);
    for (int i = 0; i < 15; ++i) (void)src.next();
    EXPECT_EQ(src.next().id, 0x7E0u);  // 16 IDs round robin
}

TEST(SensorFaults, NanInItsWindowAndFreezeHoldsTheFirstValue) {
    std::vector<PlantFault> faults(2);
    faults[0].kind = PlantFault::Kind::kSensorNan;
    faults[0].at_s = 1.0;
    faults[0].duration_s = 0.5;
    faults[0].signal = 4;  // q
    faults[1].kind = PlantFault::Kind::kSensorFreeze;
    faults[1].at_s = 2.0;
    faults[1].duration_s = 1.0;
    SensorFaults sf(faults);
    EXPECT_DOUBLE_EQ(sf.first_start_s(), 1.0);
    plant::Measurement m;
    m.omega_B_radps(1) = 0.3;
    sf.apply(0.9, m);
    EXPECT_DOUBLE_EQ(m.omega_B_radps(1), 0.3);
    sf.apply(1.2, m);
    EXPECT_TRUE(std::isnan(m.omega_B_radps(1)));
    plant::Measurement a;
    a.euler_rad(0) = 0.1;
    sf.apply(2.0, a);  // the frozen value
    plant::Measurement b;
    b.euler_rad(0) = 0.2;
    sf.apply(2.5, b);
    EXPECT_DOUBLE_EQ(b.euler_rad(0), 0.1);
    plant::Measurement c;
    c.euler_rad(0) = 0.3;
    sf.apply(3.0, c);  // the window is over
    EXPECT_DOUBLE_EQ(c.euler_rad(0), 0.3);
}

TEST(PlantFaultSchedule, AppliesEachFaultOnceWhenItsTimeComes) {
    const auto vp = plant::load_vehicle(std::string(HILBENCH_VEHICLES_DIR) + "/f550.yaml");
    plant::Plant p(vp);
    plant::SensorModel sensors;
    std::vector<PlantFault> faults(2);
    faults[0].kind = PlantFault::Kind::kRotorFailure;
    faults[0].at_s = 1.0;
    faults[0].rotor = 2;
    faults[1].kind = PlantFault::Kind::kSensorBias;
    faults[1].at_s = 2.0;
    faults[1].angle_bias_rad = plant::Vec3(0.01, 0, 0);
    PlantFaultSchedule sched(faults);
    sched.apply_due(0.5, p, sensors);
    EXPECT_FALSE(p.model().health().failed[2]);
    sched.apply_due(1.0, p, sensors);
    EXPECT_TRUE(p.model().health().failed[2]);
    EXPECT_DOUBLE_EQ(sensors.parameters().angle_bias_rad(0), 0.0);
    sched.apply_due(2.0, p, sensors);
    EXPECT_DOUBLE_EQ(sensors.parameters().angle_bias_rad(0), 0.01);
}

// Once a delay's window closes, frames go straight through again, but never
// past a frame the delay still holds: in both directions the order stays.
TEST(FaultInjector, AFrameStillDelayedWhenTheWindowClosesKeepsItsPlace) {
    RecordingBus bus;
    auto d = fault(CanFault::Kind::kDelay, 1.0, 2.0);
    d.delay_s = 0.05;
    const std::vector<CanFault> faults{d};
    FaultInjector inj(bus, faults);
    inj.set_time(0.5);
    ASSERT_EQ(inj.send(frame(0x101, 1)), can::TransportStatus::kOk);
    EXPECT_EQ(bus.sent.size(), 1u);  // before the window: at once
    inj.set_time(1.5);
    ASSERT_EQ(inj.send(frame(0x101, 2)), can::TransportStatus::kOk);
    EXPECT_EQ(bus.sent.size(), 1u);  // held for 50 ms
    inj.set_time(2.5);
    ASSERT_EQ(inj.send(frame(0x101, 3)), can::TransportStatus::kOk);
    EXPECT_EQ(bus.sent.size(), 1u) << "a frame after the window overtook the one still delayed";
    ASSERT_EQ(inj.flush(), can::TransportStatus::kOk);
    ASSERT_EQ(bus.sent.size(), 3u);
    EXPECT_EQ(bus.sent[1].data[0], 2);
    EXPECT_EQ(bus.sent[2].data[0], 3);
    inj.set_time(3.0);
    ASSERT_EQ(inj.send(frame(0x101, 4)), can::TransportStatus::kOk);
    EXPECT_EQ(bus.sent.size(), 4u);  // nothing held any more: at once
    // Towards the bench: a frame delayed in the window, then one after it.
    inj.set_time(1.5);
    bus.inbox.push_back(frame(0x110, 5));
    can::Frame f;
    can::RxMeta m;
    EXPECT_EQ(inj.receive(f, m, 0us), can::TransportStatus::kTimeout);  // held
    inj.set_time(2.5);
    bus.inbox.push_back(frame(0x110, 6));
    ASSERT_EQ(inj.receive(f, m, 200ms), can::TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 5) << "the frame after the window came first";
    ASSERT_EQ(inj.receive(f, m, 200ms), can::TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 6);
}
