// The DroneCAN flight controller's binding (dronecan_binding.hpp), on its
// own: what it answers a RawIMU with, against the bench-protocol binding
// given the same attitude, and its housekeeping transfers' timing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/dronecan.hpp"
#include "hilbench/controller_binding/dronecan_binding.hpp"

namespace b = hilbench::binding;
namespace can = hilbench::can;
namespace dc = hilbench::can::dronecan;

namespace {

constexpr double kImuPeriod_s = 0.008;
constexpr double kStandardGravity_mps2 = 9.80665;

// The frames of one RawIMU at rest at roll phi, from the default IMU node.
std::vector<can::Frame> imu_frames(std::uint64_t t_us, double phi, std::uint8_t tid) {
    dc::RawImu m;
    m.timestamp_us = t_us;
    m.integration_interval_s = static_cast<float>(kImuPeriod_s);
    m.accelerometer_latest_mps2 = {0.0F, static_cast<float>(-kStandardGravity_mps2 * std::sin(phi)), static_cast<float>(-kStandardGravity_mps2 * std::cos(phi))};
    can::Frame f[dc::kMaxFrames];
    std::size_t n = 0;
    EXPECT_EQ(dc::encode_message(dc::MessageId{dc::kPriorityRawImu, dc::kRawImu.id, dc::kDefaultImuNode}, dc::kRawImu, tid, m,
                                 f, dc::kMaxFrames, n),
              dc::Status::kOk);
    return {f, f + n};
}

// A whole period: SETPOINT and BENCH_SYNC, then the RawIMU; true when the
// binding asked to answer (on the RawIMU's last frame, and only there).
bool feed_period(b::DroneCanBinding& d, std::uint32_t step, double phi, double roll_ref) {
    can::Frame sp, sync;
    EXPECT_EQ(can::encode(can::Setpoint{roll_ref, 0, 0}, can::counter_for_step(step), sp), can::CodecStatus::kOk);
    EXPECT_EQ(can::encode(can::BenchSync{step, can::Mode::kRun, 0.5}, sync), can::CodecStatus::kOk);
    EXPECT_FALSE(d.on_frame(sp, 0));
    EXPECT_FALSE(d.on_frame(sync, 0));
    const auto frames = imu_frames(static_cast<std::uint64_t>(std::llround(step * kImuPeriod_s * 1e6)), phi, step & 0x1FU);
    bool answer = false;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const bool a = d.on_frame(frames[i], 0);
        EXPECT_EQ(a, i + 1 == frames.size()) << "frame " << i;
        answer = answer || a;
    }
    return answer;
}

struct Reply {
    int arming = 0, status = 0, command = 0;
    dc::RawCommand cmd;
    std::uint8_t command_tid = 0xFF;
    dc::NodeStatus node_status;
};

Reply decode_reply(const b::DroneCanReply& r) {
    Reply out;
    dc::Receiver cmd_rx(dc::kRawCommand, dc::kDefaultControllerNode);
    dc::Receiver arm_rx(dc::kArmingStatus, dc::kDefaultControllerNode);
    dc::Receiver st_rx(dc::kNodeStatus, dc::kDefaultControllerNode);
    for (int i = 0; i < r.count; ++i) {
        if (cmd_rx.accept(r.frames[i]) == dc::Status::kOk) {
            EXPECT_EQ(dc::decode(cmd_rx.payload(), cmd_rx.size(), out.cmd), dc::Status::kOk);
            out.command_tid = cmd_rx.transfer_id();
            ++out.command;
            EXPECT_EQ(i + 1, r.count) << "RawCommand ends the answer";
        }
        if (arm_rx.accept(r.frames[i]) == dc::Status::kOk) ++out.arming;
        if (st_rx.accept(r.frames[i]) == dc::Status::kOk) {
            EXPECT_EQ(dc::decode(st_rx.payload(), st_rx.size(), out.node_status), dc::Status::kOk);
            ++out.status;
        }
    }
    return out;
}

}  // namespace

TEST(DroneCanBinding, AnswersEachRawImuWithTheCommandOfTheSameAttitude) {
    b::BindingConfig cfg;  // SMC-DOB/PID, the paper's gains
    b::DroneCanBinding d;
    d.configure(cfg, b::DroneCanNodeConfig{});
    // The bench-protocol binding, given the attitude the estimate holds.
    b::Binding ref;
    ref.configure(cfg);
    for (std::uint32_t step = 0; step < 40; ++step) {
        const double phi = 0.05 * std::sin(0.3 * step);
        ASSERT_TRUE(feed_period(d, step, phi, 0.1));
        d.step();
        b::DroneCanReply r;
        ASSERT_TRUE(d.encode_reply(r));
        const Reply rep = decode_reply(r);
        ASSERT_EQ(rep.command, 1);
        EXPECT_EQ(rep.command_tid, step & 0x1FU);
        ASSERT_EQ(rep.cmd.n, 6);

        const auto& e = d.estimate();
        const std::uint8_t ctr = can::counter_for_step(step);
        can::Frame f[4];
        ASSERT_EQ(can::encode(can::Attitude{e.roll_rad, e.pitch_rad, e.yaw_rad}, ctr, f[0]), can::CodecStatus::kOk);
        ASSERT_EQ(can::encode(can::Rates{e.p_radps, e.q_radps, e.r_radps}, ctr, f[1]), can::CodecStatus::kOk);
        ASSERT_EQ(can::encode(can::Setpoint{0.1, 0, 0}, ctr, f[2]), can::CodecStatus::kOk);
        ASSERT_EQ(can::encode(can::BenchSync{step, can::Mode::kRun, 0.5}, f[3]), can::CodecStatus::kOk);
        for (const auto& x : f) ref.on_frame(x, 0);
        // The same command, but for RawCommand's rounding to whole counts
        // (one count is 1/8191 of full scale); the ATTITUDE frame's
        // quantisation moves the command by less than a count here.
        ref.step(true);
        constexpr double kRoundingTol = 0.5 + 1e-9;  // counts
        for (int i = 0; i < 6; ++i) {
            const double want = ref.last_command().motor[i] * dc::kRawCommandMax;
            EXPECT_NEAR(rep.cmd.cmd[static_cast<std::size_t>(i)], want, kRoundingTol) << "step " << step << " motor " << i;
        }
    }
}

TEST(DroneCanBinding, SendsArmingStatusAt2HzAndNodeStatusAt1HzOfImuTime) {
    b::DroneCanBinding d;
    d.configure(b::BindingConfig{}, b::DroneCanNodeConfig{});
    int arming = 0, status = 0;
    // 2.5 s of IMU time at 8 ms: ArmingStatus at 0, 0.5, ..., 2.5 s; NodeStatus at 0, 1, 2 s.
    for (std::uint32_t step = 0; step <= 312; ++step) {
        ASSERT_TRUE(feed_period(d, step, 0, 0));
        d.step();
        b::DroneCanReply r;
        ASSERT_TRUE(d.encode_reply(r));
        const Reply rep = decode_reply(r);
        arming += rep.arming;
        status += rep.status;
        if (rep.status > 0) {
            EXPECT_EQ(rep.node_status.health, dc::kHealthOk);
            EXPECT_EQ(rep.node_status.uptime_s, static_cast<std::uint32_t>(step * kImuPeriod_s));
        }
    }
    EXPECT_EQ(arming, 5);  // 0, 0.5, 1.0, 1.5, 2.0 (2.496 s is the last sample)
    EXPECT_EQ(status, 3);
}

TEST(DroneCanBinding, ARunStartsAfresh) {
    // BENCH_SYNC step 0 in a new mode: transfer ids and timers start again,
    // so that what the readiness probes left does not reach the run.
    b::DroneCanBinding d;
    d.configure(b::BindingConfig{}, b::DroneCanNodeConfig{});
    for (std::uint32_t step = 0; step < 5; ++step) {
        can::Frame idle;
        ASSERT_EQ(can::encode(can::BenchSync{step, can::Mode::kIdle, 0}, idle), can::CodecStatus::kOk);
        d.on_frame(idle, 0);
        for (const auto& f : imu_frames(0, 0, static_cast<std::uint8_t>(step))) d.on_frame(f, 0);
        d.step();
        b::DroneCanReply r;
        ASSERT_TRUE(d.encode_reply(r));
    }
    ASSERT_TRUE(feed_period(d, 0, 0, 0));
    d.step();
    b::DroneCanReply r;
    ASSERT_TRUE(d.encode_reply(r));
    const Reply rep = decode_reply(r);
    EXPECT_EQ(rep.command_tid, 0);
    EXPECT_EQ(rep.arming, 1);
    EXPECT_EQ(rep.status, 1);
}

TEST(DroneCanBinding, WithoutAReferenceTheMotorsIdle) {
    // RawIMU alone, no BENCH_SYNC: the core stays in mode idle (esc_min on
    // every motor) and counts the step as answered without a fresh set.
    b::DroneCanBinding d;
    d.configure(b::BindingConfig{}, b::DroneCanNodeConfig{});
    bool answered = false;
    for (const auto& f : imu_frames(0, 0, 0)) answered = d.on_frame(f, 0);
    ASSERT_TRUE(answered);
    d.step();
    b::DroneCanReply r;
    ASSERT_TRUE(d.encode_reply(r));
    const Reply rep = decode_reply(r);
    ASSERT_EQ(rep.command, 1);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(rep.cmd.cmd[i], 0);  // esc_min of the default mixer
    EXPECT_EQ(d.stats().stale_steps, 1U);
}

TEST(DroneCanBinding, OtherNodesAndTypesAreNotOurs) {
    b::DroneCanBinding d;
    b::DroneCanNodeConfig cfg;
    cfg.imu_node = 47;
    d.configure(b::BindingConfig{}, cfg);
    for (const auto& f : imu_frames(0, 0, 0)) EXPECT_FALSE(d.on_frame(f, 0));  // node 46's
    EXPECT_EQ(d.dronecan_stats().imu_transfers, 0U);
    EXPECT_EQ(d.dronecan_stats().imu_refused, 0U);
}

TEST(DroneCanBinding, AsksEachNodeItHearsForItsNodeInfo) {
    b::DroneCanBinding d;
    d.configure(b::BindingConfig{}, b::DroneCanNodeConfig{});
    ASSERT_TRUE(feed_period(d, 0, 0, 0));
    // Two nodes' NodeStatus (and the controller's own, which is not a node to ask).
    for (const std::uint8_t node : {std::uint8_t{60}, std::uint8_t{46}, dc::kDefaultControllerNode}) {
        can::Frame f[1];
        std::size_t n = 0;
        ASSERT_EQ(dc::encode_message(dc::MessageId{dc::kPriorityNodeStatus, dc::kNodeStatus.id, node}, dc::kNodeStatus, 0,
                                     dc::NodeStatus{}, f, 1, n),
                  dc::Status::kOk);
        EXPECT_FALSE(d.on_frame(f[0], 0));
    }
    ASSERT_EQ(d.node_count(), 2);
    // One request an answer, before the command.
    std::vector<std::uint8_t> asked;
    for (std::uint32_t step = 1; step <= 3; ++step) {
        ASSERT_TRUE(feed_period(d, step, 0, 0));
        d.step();
        b::DroneCanReply r;
        ASSERT_TRUE(d.encode_reply(r));
        for (int i = 0; i < r.count; ++i) {
            dc::ServiceId s;
            if (!dc::parse_service_id(r.frames[i], s)) continue;
            EXPECT_TRUE(s.request);
            EXPECT_EQ(s.type_id, dc::kGetNodeInfo.id);
            EXPECT_EQ(s.source, dc::kDefaultControllerNode);
            EXPECT_EQ(r.frames[i].len, 1);  // the empty request: its tail byte
            asked.push_back(s.destination);
        }
    }
    EXPECT_EQ(asked, (std::vector<std::uint8_t>{60, 46}));
    // Node 60's response (multi-frame: a name of 16 characters).
    dc::NodeInfo info;
    const std::string name = "org.hilbench.esc";
    for (std::size_t i = 0; i < name.size(); ++i) info.name[i] = name[i];
    info.n_name = static_cast<std::uint8_t>(name.size());
    std::uint8_t payload[dc::kMaxPayload];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode(info, payload, sizeof payload, n), dc::Status::kOk);
    can::Frame frames[dc::kMaxFrames];
    std::size_t nf = 0;
    ASSERT_EQ(dc::encode_service_transfer(dc::ServiceId{24, 1, false, dc::kDefaultControllerNode, 60},
                                          dc::kGetNodeInfo.signature, 0, payload, n, frames, dc::kMaxFrames, nf),
              dc::Status::kOk);
    ASSERT_GT(nf, 1U);
    for (std::size_t i = 0; i < nf; ++i) EXPECT_FALSE(d.on_frame(frames[i], 0));
    EXPECT_EQ(d.dronecan_stats().node_info_responses, 1U);
    EXPECT_TRUE(d.nodes()[0].answered);
    EXPECT_STREQ(d.nodes()[0].name, "org.hilbench.esc");
    EXPECT_FALSE(d.nodes()[1].answered);
}
