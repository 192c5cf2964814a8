// The controller node: gains files, and the node over the in-process bus.
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <chrono>
#include <thread>
#include <vector>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/virtual_bus.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/controller_node/inline_node.hpp"
#include "hilbench/controller_node/node.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/config/config_error.hpp"

using namespace hilbench;
using namespace std::chrono_literals;

namespace {

void send_set(can::Transport& bus, std::uint32_t step, can::Mode mode, double roll, double p, bool with_attitude = true) {
    const std::uint8_t c = can::counter_for_step(step);
    can::Frame f;
    if (with_attitude) {
        ASSERT_EQ(can::encode(can::Attitude{roll, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
        ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    }
    ASSERT_EQ(can::encode(can::Rates{p, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    ASSERT_EQ(can::encode(can::Setpoint{0.1, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    ASSERT_EQ(can::encode(can::BenchSync{step, mode, 0.55}, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
}

struct Reply {
    can::Motors a, b;
    can::Status status;
    bool got_a = false, got_b = false, got_status = false, got_dob = false;
    std::uint8_t counter = 0xFF;
};

Reply collect(can::Transport& bus, bool expect_dob) {
    Reply r;
    can::Frame f;
    can::RxMeta m;
    const int want = expect_dob ? 4 : 3;
    for (int i = 0; i < want; ++i) {
        if (bus.receive(f, m, 2s) != can::TransportStatus::kOk) {
            break;
        }
        std::uint8_t c = 0;
        int frame = -1;
        can::Motors mo;
        if (can::decode_motors(f, mo, frame, c) == can::CodecStatus::kOk) {
            const bool second = frame == 1;
            (second ? r.b : r.a) = mo;
            (second ? r.got_b : r.got_a) = true;
        } else if (can::decode(f, r.status, c) == can::CodecStatus::kOk) {
            r.got_status = true;
        } else {
            can::DobEstimate d;
            r.got_dob = can::decode(f, d, c) == can::CodecStatus::kOk;
        }
        r.counter = c;
    }
    return r;
}

bool is_boot_frame(const can::Frame& f) {
    can::Status st;
    std::uint8_t c = 0xFF;
    return can::decode(f, st, c) == can::CodecStatus::kOk && can::is_boot_announcement(st) && c == 0;
}

}  // namespace

TEST(GainsFile, ShippedFilesLoad) {
    const auto smc = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid.yaml");
    EXPECT_EQ(smc.kind, node::ControllerKind::kSmcDobPid);
    EXPECT_DOUBLE_EQ(smc.smc.roll.K1, 0.5);
    EXPECT_DOUBLE_EQ(smc.smc.yaw.K2, 0.92);
    EXPECT_DOUBLE_EQ(smc.smc.outer.Kc, 3.61);
    EXPECT_DOUBLE_EQ(smc.smc.common.dt_s, 0.008);
    const auto pid = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/baseline_cascade_pid.yaml");
    EXPECT_EQ(pid.kind, node::ControllerKind::kCascadePid);
    EXPECT_DOUBLE_EQ(pid.pid.inner.Kc, 0.11);
    EXPECT_DOUBLE_EQ(pid.pid.outer.tauI_s, 0.7037);
    const auto eq23 = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/eq23_smc_dob_pid.yaml");
    EXPECT_DOUBLE_EQ(eq23.smc.outer.tauI_s, 0.9912);
}

TEST(GainsFile, BadFilesNameLineAndKey) {
    const std::string base =
        "controller: smc_dob_pid\n"                                                   // 1
        "model: {Ixx_kgm2: 0.02, Iyy_kgm2: 0.02, Izz_kgm2: 0.04, arm_length_m: 0.275,\n"  // 2
        "        yaw_moment_arm_m: 0.0166, thrust_per_esc_N: 10, u_max_N: 3}\n"       // 3
        "smc:\n"                                                                      // 4
        "  roll: {K1: 0.5, K2: 0.2}\n"                                                // 5
        "  pitch: {K1: 0.5, K2: 0.2}\n"                                               // 6
        "  yaw: {K1: 2.44, K2: 0.92}\n"                                               // 7
        "outer_pid: {Kc: 3.61, tauI_s: 0.2}\n";                                       // 8
    EXPECT_NO_THROW(node::load_gains_from_string(base, "g.yaml"));
    struct Case {
        std::string text;
        int line;
        std::string key;
    };
    const Case cases[] = {
        {base + "extra: 1\n", 9, "extra"},
        {"controller: lqr\n", 1, "controller"},
        {base + "dt_s: fast\n", 9, "dt_s"},
        {base + "dt_s: .nan\n", 9, "dt_s"},
        {base + "dt_s: 5\n", 9, "dt_s"},
        {"controller: smc_dob_pid\nsmc: {}\n", 1, "model"},
        {base + "controller: cascade_pid\n", 9, "controller"},  // a duplicate key, as a file's loader refuses it
    };
    for (const auto& c : cases) {
        try {
            node::load_gains_from_string(c.text, "g.yaml");
            ADD_FAILURE() << "accepted:\n" << c.text;
        } catch (const config::ConfigError& e) {
            EXPECT_EQ(e.line(), c.line) << e.what();
            EXPECT_EQ(e.key(), c.key) << e.what();
        }
    }
    // A typo inside a nested section is caught at its own line.
    std::string typo = base;
    typo.replace(typo.find("roll: {K1"), 9, "roll: {K3");
    try {
        node::load_gains_from_string(typo, "g.yaml");
        ADD_FAILURE();
    } catch (const config::ConfigError& e) {
        EXPECT_EQ(e.line(), 5) << e.what();
    }
}

TEST(GainsFile, NormalisedReadingScalesTheInnerGainsByTheReachableTorque) {
    const auto si = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid.yaml");
    const auto nm = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid_normalised.yaml");
    EXPECT_EQ(si.gain_units, "si");
    EXPECT_EQ(nm.gain_units, "normalised");
    // By hand, l = 0.275 m, d = 0.0166 m, u_max = 3 N: 2 sqrt(3) l u, 4 l u, 6 d u.
    const double tau[3] = {2.8578838324886475, 3.3, 0.2988};
    const controller::SmcDobGains* a[3] = {&si.smc.roll, &si.smc.pitch, &si.smc.yaw};
    const controller::SmcDobGains* b[3] = {&nm.smc.roll, &nm.smc.pitch, &nm.smc.yaw};
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(b[k]->K1, a[k]->K1 * tau[k], 1e-12) << "axis " << k;
        EXPECT_NEAR(b[k]->K2, a[k]->K2 * tau[k], 1e-12) << "axis " << k;
    }
    EXPECT_EQ(nm.smc.outer.Kc, si.smc.outer.Kc) << "the outer loop's gains have units either way";
    const auto psi = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/baseline_cascade_pid.yaml");
    const auto pnm = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/baseline_cascade_pid_normalised.yaml");
    EXPECT_NEAR(pnm.pid.inner.Kc, psi.pid.inner.Kc * tau[0], 1e-12);
    EXPECT_NEAR(pnm.pid.yaw.Kc, psi.pid.yaw.Kc * tau[2], 1e-12);
    std::ifstream in(std::string(HILBENCH_GAINS_DIR) + "/baseline_cascade_pid.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("gain_units: si");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 14, "gain_units: furlongs");
    try {
        node::load_gains_from_string(text, "g.yaml");
        ADD_FAILURE() << "an unknown gain_units was accepted";
    } catch (const config::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("gain_units"), std::string::npos) << e.what();
    }
}

class NodeOnVirtualBus : public ::testing::Test {
protected:
    void start(const std::string& gains_file, std::uint64_t raise_after = 0, int signo = 0) {
        gains_ = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/" + gains_file);
        bus_ = can::VirtualBus::create();
        node_port_ = bus_->attach({{can::kBenchIdBase, can::kIdGroupMask}});
        bench_ = bus_->attach({{can::kControllerIdBase, can::kIdGroupMask}});
        node_ = std::make_unique<node::ControllerNode>(gains_);
        if (raise_after > 0) node_->raise_after(raise_after, signo);
        thread_ = std::thread([this] { rc_ = node_->run_lockstep(*node_port_, stop_); });
        // Before anything else, the node announces its boot.
        can::Frame f;
        can::RxMeta m;
        ASSERT_EQ(bench_->receive(f, m, 2s), can::TransportStatus::kOk) << "no boot announcement";
        ASSERT_TRUE(is_boot_frame(f)) << "the first frame is not the boot announcement";
    }
    // Joins the node thread: its statistics may be read only afterwards.
    void stop() {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
    }
    void TearDown() override {
        stop();
        EXPECT_EQ(rc_, 0);
    }
    node::GainsFile gains_;
    std::shared_ptr<can::VirtualBus> bus_;
    std::unique_ptr<can::VirtualPort> node_port_, bench_;
    std::unique_ptr<node::ControllerNode> node_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    int rc_ = -1;
};

TEST_F(NodeOnVirtualBus, AnswersEachSetInLockstepAndReportsStatus) {
    start("paper_smc_dob_pid.yaml");
    for (std::uint32_t step = 0; step < 40; ++step) {
        send_set(*bench_, step, can::Mode::kRun, 0.0, 0.0);
        const Reply r = collect(*bench_, true);
        ASSERT_TRUE(r.got_a && r.got_b && r.got_status && r.got_dob) << "step " << step;
        EXPECT_EQ(r.counter, can::counter_for_step(step));
        EXPECT_EQ(r.status.step_echo, step);
        EXPECT_EQ(r.status.mode, can::Mode::kRun);
        EXPECT_EQ(r.status.faults & (controller::kFlagInputStale | controller::kFlagFailsafeIdle), 0);
        for (double m : r.a.cmd) EXPECT_TRUE(m >= 0.0 && m <= 1.0);
    }
    stop();
    EXPECT_EQ(node_->stats().steps, 40u);
}

std::atomic<int> g_usr1{0};

// --raise-after's mechanism, with SIGUSR1 for the SIGSTOP or SIGKILL the
// node program raises: once, right after the Nth reply, never before.
TEST_F(NodeOnVirtualBus, RaisesItsSignalOnceRightAfterTheNthReply) {
    struct sigaction sa {}, old {};
    sa.sa_handler = [](int) { g_usr1.fetch_add(1); };
    ASSERT_EQ(::sigaction(SIGUSR1, &sa, &old), 0);
    g_usr1 = 0;
    start("paper_smc_dob_pid.yaml", 5, SIGUSR1);
    const auto raised_within = [](std::chrono::milliseconds t) {
        const auto until = std::chrono::steady_clock::now() + t;
        while (g_usr1.load() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(1ms);
        return g_usr1.load();
    };
    for (std::uint32_t step = 0; step < 4; ++step) {
        send_set(*bench_, step, can::Mode::kRun, 0.0, 0.0);
        ASSERT_TRUE(collect(*bench_, true).got_status) << "step " << step;
    }
    // After 4 replies nothing; the node thread raises right after its 5th.
    EXPECT_EQ(raised_within(50ms), 0);
    send_set(*bench_, 4, can::Mode::kRun, 0.0, 0.0);
    ASSERT_TRUE(collect(*bench_, true).got_status);
    EXPECT_EQ(raised_within(5s), 1);
    for (std::uint32_t step = 5; step < 9; ++step) {
        send_set(*bench_, step, can::Mode::kRun, 0.0, 0.0);
        ASSERT_TRUE(collect(*bench_, true).got_status) << "step " << step;
    }
    stop();
    EXPECT_EQ(g_usr1.load(), 1) << "raised once";
    ::sigaction(SIGUSR1, &old, nullptr);
}

TEST(BootAnnouncement, IsAnIdleStatusNoRunAnswerCanLookLike) {
    // Golden bytes by hand: ID 0x112; byte 1 = counter 0 | mode idle (0) << 4;
    // byte 2 = faults 0; bytes 3..5 = 0xFFFFFF (step echo, little-endian);
    // bytes 6..7 = compute time 0. Byte 0 is the CRC, checked by decode.
    can::Frame f;
    ASSERT_EQ(can::encode_boot_announcement(f), can::CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x112u);
    const std::uint8_t want[7] = {0x00, 0x00, 0xFF, 0xFF, 0xFF, 0x00, 0x00};
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(f.data[i + 1], want[i]) << "byte " << i + 1;
    EXPECT_TRUE(is_boot_frame(f));
    // The same echo in a run mode is an answer (step 2^24 - 1), not a boot.
    can::Status s;
    s.mode = can::Mode::kRun;
    s.step_echo = can::kStepEchoBoot;
    EXPECT_FALSE(can::is_boot_announcement(s));
}

TEST_F(NodeOnVirtualBus, IncompleteSetIsStaleAndRaisesTheFailsafe) {
    start("baseline_cascade_pid.yaml");
    send_set(*bench_, 0, can::Mode::kRun, 0.0, 0.0);
    Reply r = collect(*bench_, false);
    ASSERT_TRUE(r.got_status);
    EXPECT_EQ(r.status.faults & controller::kFlagInputStale, 0);
    // Attitude missing for 5 steps: hold for hold_periods (3), then idle.
    for (std::uint32_t step = 1; step <= 5; ++step) {
        send_set(*bench_, step, can::Mode::kRun, 0.0, 0.0, false);
        r = collect(*bench_, false);
        ASSERT_TRUE(r.got_status);
        EXPECT_TRUE(r.status.faults & controller::kFlagInputStale) << "step " << step;
        if (step <= 3) {
            EXPECT_TRUE(r.status.faults & controller::kFlagFailsafeHold) << "step " << step;
        } else {
            EXPECT_TRUE(r.status.faults & controller::kFlagFailsafeIdle) << "step " << step;
            for (double m : r.a.cmd) EXPECT_EQ(m, 0.0);
        }
    }
}

TEST_F(NodeOnVirtualBus, DuplicatesAndCorruptionAreCountedNotUsed) {
    start("paper_smc_dob_pid.yaml");
    send_set(*bench_, 0, can::Mode::kRun, 0.0, 0.0);
    collect(*bench_, true);
    // A duplicated SYNC must not produce a second answer.
    can::Frame sync;
    ASSERT_EQ(can::encode(can::BenchSync{0, can::Mode::kRun, 0.55}, sync), can::CodecStatus::kOk);
    bench_->send(sync);
    can::Frame corrupt = sync;
    corrupt.data[3] ^= 0x10;
    bench_->send(corrupt);
    can::Frame foreign;
    foreign.id = 0x100;
    foreign.extended = true;
    foreign.len = 8;
    bench_->send(foreign);  // extended ID 0x100: not a protocol frame; the standard-ID filter keeps it out
    can::Frame f;
    can::RxMeta m;
    EXPECT_EQ(bench_->receive(f, m, 100ms), can::TransportStatus::kTimeout);
    send_set(*bench_, 1, can::Mode::kRun, 0.0, 0.0);
    const Reply r = collect(*bench_, true);
    EXPECT_TRUE(r.status.faults & can::kFaultE2E) << "the E2E errors are reported in the next status";
    stop();
    EXPECT_EQ(node_->stats().errors[static_cast<int>(can::CodecStatus::kCounterRepeat)], 1u);
    EXPECT_EQ(node_->stats().errors[static_cast<int>(can::CodecStatus::kBadCrc)], 1u);
    EXPECT_EQ(node_->stats().steps, 2u);
}

TEST(NodeFreeRunning, AnswersOnItsOwnTimerAndGoesStaleWithoutSensors) {
    auto gains = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid.yaml");
    // A window of 10 periods in a run of 40: a thread that starts up to 70 ms
    // late still answers inside the window, one that stalls up to 0.2 s
    // still answers after it.
    gains.stale_periods = 10;
    auto bus = can::VirtualBus::create();
    auto node_port = bus->attach({{can::kBenchIdBase, can::kIdGroupMask}});
    auto bench = bus->attach({{0x112, 0x7FF}});  // STATUS only
    node::ControllerNode n(gains);
    std::atomic<bool> stop{false};
    int rc = -1;
    constexpr int kReplies = 40;
    const std::int64_t period_ns = static_cast<std::int64_t>(gains.common().dt_s * 1e9);
    const std::int64_t stale_ns = gains.stale_periods * period_ns;
    // The node judges freshness on CLOCK_MONOTONIC, the virtual bus stamps on
    // CLOCK_REALTIME: the two may differ by a slew over a run of 0.3 s.
    constexpr std::int64_t kClockSkewTolNs = 1'000'000;
    const std::int64_t sent_ns = clock::realtime_ns();
    send_set(*bench, 7, can::Mode::kRun, 0.0, 0.0);
    std::thread t([&] { rc = n.run_free(*node_port, stop, kReplies); });
    {
        can::Frame boot;
        can::RxMeta bm;
        ASSERT_EQ(bench->receive(boot, bm, 1s), can::TransportStatus::kOk);
        EXPECT_TRUE(is_boot_frame(boot)) << "the free-running node announces its boot too";
    }
    // 40 periods on the node's own clock, with no further sensor sets.
    std::vector<std::int64_t> stamp_ns;
    std::vector<bool> fresh;
    can::Frame f;
    can::RxMeta m;
    while (static_cast<int>(stamp_ns.size()) < kReplies && bench->receive(f, m, 1s) == can::TransportStatus::kOk) {
        can::Status s;
        std::uint8_t c = 0;
        ASSERT_EQ(can::decode(f, s, c), can::CodecStatus::kOk);
        EXPECT_EQ(s.step_echo, 7u) << "the latest sensor set answered";
        fresh.push_back((s.faults & controller::kFlagInputStale) == 0);
        stamp_ns.push_back(m.timestamp_ns);
    }
    t.join();
    EXPECT_EQ(rc, 0);
    ASSERT_EQ(static_cast<int>(stamp_ns.size()), kReplies);
    // Freshness is wall time since the node read the SYNC, not a count of
    // ticks: a late thread catches up on its absolute deadlines, and those
    // bunched answers are all within the window. What holds on any load: the
    // node read the SYNC after it was sent and before its first answer, and
    // it checks each answer's age after the previous answer went out and
    // before this one does.
    int fresh_seen = 0, stale_seen = 0;
    for (int i = 0; i < kReplies; ++i) {
        if (i > 0 && fresh[i]) {
            EXPECT_TRUE(fresh[i - 1]) << "answer " << i << ": fresh again with no new SYNC";
        }
        if (stamp_ns[i] - sent_ns + kClockSkewTolNs <= stale_ns) {
            ++fresh_seen;
            EXPECT_TRUE(fresh[i]) << "answer " << i << " went out " << (stamp_ns[i] - sent_ns) / 1000
                                  << " us after the SYNC, inside the " << stale_ns / 1000 << " us window";
        }
        if (i > 0 && stamp_ns[i - 1] - stamp_ns[0] > stale_ns + kClockSkewTolNs) {
            EXPECT_FALSE(fresh[i]) << "answer " << i << " is past the window and still fresh";
            ++stale_seen;
        }
    }
    // Paced by the node's timer, not by the bench: the Nth answer is due at
    // N periods after the node started, which was after the SYNC was sent.
    EXPECT_GE(stamp_ns.back() - sent_ns + kClockSkewTolNs, kReplies * period_ns);
    EXPECT_GE(fresh_seen, 1) << "no answer came inside the window: the node's thread started late";
    EXPECT_GE(stale_seen, 1) << "no answer came after the window: the node answered in one burst";
}

namespace {

// A rate-mode sensor set: ATTITUDE, RATES, RATE_SETPOINT (not SETPOINT), SYNC.
void send_rate_set(can::Transport& bus, std::uint32_t step, double p, double p_ref, bool with_rate_sp = true) {
    const std::uint8_t c = can::counter_for_step(step);
    can::Frame f;
    ASSERT_EQ(can::encode(can::Attitude{0.0, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    ASSERT_EQ(can::encode(can::Rates{p, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    if (with_rate_sp) {
        ASSERT_EQ(can::encode(can::RateSetpoint{p_ref, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    } else {
        ASSERT_EQ(can::encode(can::Setpoint{0.0, 0.0, 0.0}, c, f), can::CodecStatus::kOk);
    }
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    ASSERT_EQ(can::encode(can::BenchSync{step, can::Mode::kRate, 0.55}, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
}

// A quantity proportional to the roll torque the commands ask for: rotors 2
// and 3 sit at azimuth 240 and 300 deg (y < 0), rotors 5 and 6 at 60 and 120
// deg (y > 0), rotors 1 and 4 on the x axis. Only its sign is used.
double roll_command(const Reply& r) { return (r.a.cmd[1] + r.a.cmd[2]) - (r.b.cmd[1] + r.b.cmd[2]); }

}  // namespace

TEST_F(NodeOnVirtualBus, RateModeTracksTheRateSetpointAndNeedsIt) {
    start("paper_smc_dob_pid.yaml");
    // p* = +1 rad/s with p = 0: a positive roll torque is requested.
    send_rate_set(*bench_, 0, 0.0, 1.0);
    Reply up = collect(*bench_, true);
    ASSERT_TRUE(up.got_status);
    EXPECT_EQ(up.status.mode, can::Mode::kRate);
    EXPECT_EQ(up.status.faults & controller::kFlagInputStale, 0);
    send_rate_set(*bench_, 1, 0.0, -1.0);
    Reply down = collect(*bench_, true);
    ASSERT_TRUE(down.got_status);
    EXPECT_NE(roll_command(up), roll_command(down));
    EXPECT_LT(roll_command(up) * roll_command(down), 0.0) << "opposite rate references give opposite roll torques";
    // In rate mode BENCH_SETPOINT does not complete a set: stale, failsafe.
    send_rate_set(*bench_, 2, 0.0, 1.0, false);
    const Reply stale = collect(*bench_, true);
    ASSERT_TRUE(stale.got_status);
    EXPECT_TRUE(stale.status.faults & controller::kFlagInputStale);
}

TEST_F(NodeOnVirtualBus, RelayAutotuneSendsItsStateEveryPeriod) {
    start("paper_smc_dob_pid.yaml");
    for (std::uint32_t step = 0; step < 5; ++step) {
        send_set(*bench_, step, can::Mode::kRelayAutotune, 0.0, 0.0);
        bool got_autotune = false;
        can::Frame f;
        can::RxMeta m;
        for (int i = 0; i < 5; ++i) {  // MOTORS_A, MOTORS_B, STATUS, DOB, AUTOTUNE
            ASSERT_EQ(bench_->receive(f, m, 2s), can::TransportStatus::kOk) << "frame " << i << " of step " << step;
            can::AutotuneReport at;
            std::uint8_t c = 0;
            if (can::decode(f, at, c) == can::CodecStatus::kOk) {
                got_autotune = true;
                EXPECT_EQ(c, can::counter_for_step(step));
                EXPECT_EQ(at.state, can::AutotuneState::kRunning) << "five samples cannot finish a relay test";
                EXPECT_EQ(at.Kp, 0.0);
            }
        }
        EXPECT_TRUE(got_autotune) << "step " << step;
    }
}

// The inline node: the bench's in-process path, in the caller's thread.
TEST(InlineNode, AnswersInsideSendAndIgnoresWhatItsFilterDrops) {
    const auto gains = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid.yaml");
    node::InlineNode bus(gains);
    can::Frame f;
    can::RxMeta m;
    // It boots as a node does: the announcement is the first thing queued.
    ASSERT_EQ(bus.receive(f, m, std::chrono::microseconds(0)), can::TransportStatus::kOk);
    EXPECT_TRUE(is_boot_frame(f));
    EXPECT_EQ(bus.receive(f, m, std::chrono::microseconds(0)), can::TransportStatus::kTimeout);
    // A frame outside the bench's group (here a controller ID) never reaches it.
    ASSERT_EQ(can::encode_motors(can::Motors{{0.1, 0.1, 0.1}}, false, 0, f), can::CodecStatus::kOk);
    ASSERT_EQ(bus.send(f), can::TransportStatus::kOk);
    EXPECT_EQ(bus.stats().foreign, 0u);
    EXPECT_EQ(bus.stats().frames_rx, 0u);
    // A complete set: the answer is there as soon as SYNC was sent, no wait.
    send_set(bus, 0, can::Mode::kRun, 0.05, 0.0);
    const Reply r = collect(bus, true);
    EXPECT_TRUE(r.got_a && r.got_b && r.got_status && r.got_dob);
    EXPECT_EQ(r.status.step_echo, 0u);
    EXPECT_EQ(bus.stats().steps, 1u);
}

TEST(InlineNode, AnUnreadQueueLosesItsOldestAnswersAndCountsThem) {
    const auto gains = node::load_gains(std::string(HILBENCH_GAINS_DIR) + "/baseline_cascade_pid.yaml");
    node::InlineNode bus(gains);
    // 1 boot frame + 20 answers of 3 frames (no DOB) = 61, within 64.
    for (std::uint32_t k = 0; k < 20; ++k) send_set(bus, k, can::Mode::kRun, 0.0, 0.0);
    EXPECT_EQ(bus.overflows(), 0u);
    send_set(bus, 20, can::Mode::kRun, 0.0, 0.0);  // 64 queued
    send_set(bus, 21, can::Mode::kRun, 0.0, 0.0);  // 3 over
    EXPECT_EQ(bus.overflows(), 3u);
    can::Frame f;
    can::RxMeta m;
    ASSERT_EQ(bus.receive(f, m, std::chrono::microseconds(0)), can::TransportStatus::kOk);
    EXPECT_FALSE(is_boot_frame(f));  // the boot frame was the oldest, and went first
}
