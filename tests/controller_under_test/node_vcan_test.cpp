// The controller node as a separate process on a real vcan0 (label: vcan),
// and its exit codes for bad interfaces and gains files.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/testing/vcan.hpp"

extern char** environ;
using namespace hilbench;
using namespace std::chrono_literals;

namespace {

pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
    return pid;
}

int wait_exit(pid_t pid, std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        std::this_thread::sleep_for(10ms);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;  // hung
}

const std::string kGains = std::string(HILBENCH_GAINS_DIR) + "/paper_smc_dob_pid.yaml";

}  // namespace

TEST(NodeProcess, BadInterfaceAndBadGainsGiveClearExitCodes) {
    EXPECT_EQ(wait_exit(spawn({HILBENCH_NODE_EXE, "--iface", "vcan99", "--gains", kGains}), 10s), 3);
    EXPECT_EQ(wait_exit(spawn({HILBENCH_NODE_EXE, "--iface", "vcan0", "--gains", "/nonexistent.yaml"}), 10s), 2);
    EXPECT_EQ(wait_exit(spawn({HILBENCH_NODE_EXE, "--mode", "sometimes", "--gains", kGains}), 10s), 2);
}

TEST(NodeProcessVcan, AnswersInLockstepReportsStatusAndStopsOnSigterm) {
    const auto iface = hilbench::testing::test_interface();
    HILBENCH_REQUIRE_CAN_INTERFACE(iface);
    can::SocketCanOptions o;
    o.interface_name = iface;
    o.filters = {{can::kControllerIdBase, can::kIdGroupMask}};
    can::TransportStatus st{};
    std::string err;
    auto bench = can::SocketCan::open(o, st, err);
    ASSERT_TRUE(bench) << err;
    const pid_t pid = spawn({HILBENCH_NODE_EXE, "--iface", iface, "--gains", kGains, "--mode", "lockstep"});
    // The node needs a moment to bind; until then the sets go unanswered.
    bool up = false;
    std::uint32_t step = 0;
    can::Frame f;
    can::RxMeta m;
    auto send_set = [&](std::uint32_t s) {
        const std::uint8_t c = can::counter_for_step(s);
        can::Frame g;
        can::encode(can::Attitude{0.02, -0.01, 0.0}, c, g);
        bench->send(g);
        can::encode(can::Rates{0.1, 0.0, 0.0}, c, g);
        bench->send(g);
        can::encode(can::Setpoint{0.0, 0.0, 0.0}, c, g);
        bench->send(g);
        can::encode(can::BenchSync{s, can::Mode::kRun, 0.55}, g);
        bench->send(g);
    };
    for (int attempt = 0; attempt < 100 && !up; ++attempt) {
        send_set(step);
        up = bench->receive(f, m, 100ms) == can::TransportStatus::kOk;
        ++step;
    }
    ASSERT_TRUE(up) << "the node never answered";
    while (bench->receive(f, m, 50ms) == can::TransportStatus::kOk) {
    }
    int answered = 0;
    for (int k = 0; k < 200; ++k, ++step) {
        send_set(step);
        int frames = 0;
        bool status_ok = false;
        while (frames < 4 && bench->receive(f, m, 1s) == can::TransportStatus::kOk) {
            // An answer to a warm-up step can still be on its way after the
            // drain above on a loaded machine: it carries an older
            // counter, and only the first set may meet one.
            can::Message any;
            if (can::decode(f, any) == can::CodecStatus::kOk && any.counter != can::counter_for_step(step)) {
                EXPECT_EQ(k, 0) << "an answer to an earlier step in the middle of the run";
                continue;
            }
            ++frames;
            std::uint8_t c = 0;
            can::Status s;
            if (can::decode(f, s, c) == can::CodecStatus::kOk) {
                EXPECT_EQ(s.step_echo, step & 0xFFFFFFu);
                EXPECT_EQ(s.mode, can::Mode::kRun);
                EXPECT_EQ(c, can::counter_for_step(step));
                status_ok = true;
            }
        }
        EXPECT_EQ(frames, 4) << "motors A, B, status, DOB for step " << step;
        answered += status_ok ? 1 : 0;
    }
    EXPECT_EQ(answered, 200);
    kill(pid, SIGTERM);
    EXPECT_EQ(wait_exit(pid, 10s), 0) << "clean stop on SIGTERM";
}
