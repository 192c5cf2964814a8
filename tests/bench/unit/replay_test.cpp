// Replaying a run's bus.log to a restarted controller (replay.hpp), against
// a scripted controller on a fake bus. Log lines are written by hand in
// candump -L form, independently of the bench's writer.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/testing/fake_bus.hpp"
#include "run/replay.hpp"

using namespace hilbench;
using namespace hilbench::bench;
using namespace std::chrono_literals;
using hilbench::testing::RecordingBus;

namespace {

struct TempLog {
    TempLog() {
        char t[] = "/tmp/hilbench_replay_XXXXXX";
        const int fd = ::mkstemp(t);
        ::close(fd);
        path = t;
    }
    ~TempLog() { std::remove(path.c_str()); }
    void write(const std::vector<std::string>& text) {
        std::ofstream o(path);
        for (const auto& l : text) o << l << "\n";
        lines = text.size();
    }
    std::string path;
    std::uint64_t lines = 0;
};

std::string line(const can::Frame& f) {
    can::LogEntry e;
    e.timestamp_us = 1702566000123456;
    e.interface_name = "vcan1";
    e.frame = f;
    return can::format_candump_line(e);
}

std::vector<can::Frame> bench_set(std::uint32_t step) {
    const auto c = can::counter_for_step(step);
    std::vector<can::Frame> out(4);
    can::encode(can::Attitude{0.01 * step, 0, 0}, c, out[0]);
    can::encode(can::Rates{0, 0, 0}, c, out[1]);
    can::encode(can::Setpoint{0.1, 0, 0}, c, out[2]);
    can::encode(can::BenchSync{step, can::Mode::kRun, 0.5}, out[3]);
    return out;
}

std::vector<can::Frame> answers(std::uint32_t step, double m0) {
    const auto c = can::counter_for_step(step);
    std::vector<can::Frame> out(3);
    can::encode_motors(can::Motors{{m0, 0.5, 0.5}}, false, c, out[0]);
    can::encode_motors(can::Motors{{0.5, 0.5, 0.5}}, true, c, out[1]);
    can::encode(can::Status{can::Mode::kRun, 0, step, 0}, c, out[2]);
    return out;
}

can::Frame boot() {
    can::Frame f;
    can::encode_boot_announcement(f);
    return f;
}

// The log of a run whose controller answered steps 0 and 1 and was then
// killed while step 2 waited; the new controller's boot is the last line.
std::vector<std::string> killed_at_step_2() {
    std::vector<std::string> l;
    for (std::uint32_t s = 0; s < 3; ++s) {
        for (const auto& f : bench_set(s)) l.push_back(line(f));
        if (s == 0) l.push_back("(1702566000.123456) vcan1 7E0#0102030405060708");  // the bench's foreign flood
        if (s == 1) l.push_back("(1702566000.123456) vcan1 20000004#0000080000000000");  // an error frame
        if (s < 2) {
            for (const auto& f : answers(s, 0.6 + 0.1 * s)) l.push_back(line(f));
        }
    }
    l.push_back(line(boot()));
    return l;
}

// A deterministic controller: answers each SYNC as the logged one did.
void answer_like_the_log(const can::Frame& f, std::deque<can::Frame>& inbox) {
    can::BenchSync s;
    std::uint8_t c = 0;
    if (can::decode(f, s, c) != can::CodecStatus::kOk) return;
    for (const auto& a : answers(s.step_index, 0.6 + 0.1 * s.step_index)) inbox.push_back(a);
}

}  // namespace

TEST(Replay, SendsEveryBenchFrameInOrderAndMatchesEachAnswer) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;
    bus.on_send = answer_like_the_log;
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_FALSE(r.silent);
    EXPECT_FALSE(r.rebooted);
    std::vector<can::Frame> want;
    for (std::uint32_t s = 0; s < 3; ++s) {
        for (const auto& f : bench_set(s)) want.push_back(f);
    }
    ASSERT_EQ(bus.sent.size(), 12u) << "the bench frames only: no flood, no error frame, no answers";
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(bus.sent[i] == want[i]) << "frame " << i;
    EXPECT_EQ(r.frames_sent, 12u);
    EXPECT_EQ(r.answers_matched, 6u);
    EXPECT_EQ(r.answers_differed, 0u);
    // Step 2's answer is left for the collector.
    EXPECT_EQ(bus.inbox.size(), 3u);
}

TEST(Replay, AnAnswerUnlikeItsPredecessorsIsCounted) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;
    bus.on_send = [](const can::Frame& f, std::deque<can::Frame>& inbox) {
        can::BenchSync s;
        std::uint8_t c = 0;
        if (can::decode(f, s, c) != can::CodecStatus::kOk) return;
        for (const auto& a : answers(s.step_index, s.step_index == 1 ? 0.9 : 0.6)) inbox.push_back(a);
    };
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.answers_differed, 1u) << "step 1's MOTORS_A";
    EXPECT_EQ(r.answers_matched, 5u);
}

TEST(Replay, ASilentControllerEndsItAtTheTimeout) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;  // answers nothing
    const ReplayResult r = replay_history(log.path, log.lines, bus, 2ms);
    EXPECT_TRUE(r.silent);
    EXPECT_EQ(r.frames_sent, 4u) << "it stops at the first answer it waits for";
}

TEST(Replay, AnotherBootDuringItIsReported) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;
    bus.on_send = [](const can::Frame& f, std::deque<can::Frame>& inbox) {
        if (f.id == 0x100) inbox.push_back(boot());
    };
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    EXPECT_TRUE(r.rebooted);
    EXPECT_EQ(r.answers_matched, 0u);
}

TEST(Replay, AMalformedLogLineIsNamed) {
    TempLog log;
    auto l = killed_at_step_2();
    l[2] = "(1702566000.123456) vcan1 nonsense";
    log.write(l);
    RecordingBus bus;
    bus.on_send = answer_like_the_log;
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    EXPECT_NE(r.error.find(log.path + ":3: "), std::string::npos) << r.error;
}

TEST(Replay, ASendFailureIsAnError) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;
    bus.fail_sends = true;
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    EXPECT_NE(r.error.find("send failed on fake0"), std::string::npos) << r.error;
    EXPECT_EQ(r.frames_sent, 0u);
}

// A mapped bus.log (mapped_log.hpp) is sized ahead and zero-filled past the
// committed lines until it is closed; a replay during the run must stop at
// the committed lines (found over vcan with the logs on a tmpfs: the node
// restart test failed on the padding's first byte).
TEST(Replay, StopsAtTheCommittedLinesOfALogSizedAhead) {
    TempLog log;
    log.write(killed_at_step_2());
    {
        std::ofstream o(log.path, std::ios::app | std::ios::binary);
        const std::string zeros(65536, '\0');
        o << zeros;
    }
    RecordingBus bus;
    bus.on_send = answer_like_the_log;
    const ReplayResult r = replay_history(log.path, log.lines, bus, 1h);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.frames_sent, 12u);
    EXPECT_EQ(r.answers_matched, 6u);
}

TEST(Replay, ALogShorterThanItsCommittedLinesIsAnError) {
    TempLog log;
    log.write(killed_at_step_2());
    RecordingBus bus;
    bus.on_send = answer_like_the_log;
    const ReplayResult r = replay_history(log.path, log.lines + 2, bus, 1h);
    EXPECT_NE(r.error.find(": " + std::to_string(log.lines) + " lines, but the run had committed " +
                           std::to_string(log.lines + 2)),
              std::string::npos)
        << r.error;
}

// The bench's own writer, replayed while it is still open, as the run does
// (after sync(): the log keeper formats the lines, mapped_log.hpp).
TEST(Replay, ReadsTheBenchsOwnWriterWhileItIsOpen) {
    TempLog log;
    std::remove(log.path.c_str());
    std::string error;
    auto w = can::CandumpWriter::create(log.path, false, error);
    ASSERT_TRUE(w) << error;
    for (std::uint32_t s = 0; s < 2; ++s) {
        for (const auto& f : bench_set(s)) ASSERT_TRUE(w->write(can::LogEntry{1702566000123456, "vcan1", f, false}));
        for (const auto& f : answers(s, 0.6 + 0.1 * s)) ASSERT_TRUE(w->write(can::LogEntry{1702566000123456, "vcan1", f, false}));
    }
    ASSERT_TRUE(w->sync());
    RecordingBus bus;
    bus.on_send = answer_like_the_log;
    const ReplayResult r = replay_history(log.path, w->lines(), bus, 1h);
    ASSERT_TRUE(r.error.empty()) << r.error << " (log written "
                                 << (w->io() == mapped_log::Io::kKeeper   ? "by the keeper"
                                     : w->io() == mapped_log::Io::kMapped ? "through a mapping"
                                                                          : "with write(2)")
                                 << ")";
    EXPECT_EQ(r.frames_sent, 8u);
    EXPECT_EQ(r.answers_matched, 6u);
}
