// The in-process virtual bus, the candump -L log and the logging decorator.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/virtual_bus.hpp"

using namespace hilbench::can;
using namespace std::chrono_literals;

namespace {

Frame make(std::uint32_t id, std::uint8_t tag) {
    Frame f;
    f.id = id;
    f.len = 3;
    f.data[0] = tag;
    f.data[1] = 0xAB;
    f.data[2] = 0xCD;
    return f;
}

std::string temp_path(const char* stem) {
    return ::testing::TempDir() + stem + std::to_string(::getpid()) + ".log";
}

}  // namespace

TEST(VirtualBus, FiltersOrderTimeoutsAndOwnFrames) {
    auto bus = VirtualBus::create();
    auto a = bus->attach({{0x110, 0x7F0}});         // 0x110-0x11F
    auto b = bus->attach({{0x100, 0x7FF}}, true);   // 0x100 and its own frames
    auto silent = bus->attach({});                   // receives nothing
    ASSERT_EQ(b->send(make(0x111, 1)), TransportStatus::kOk);
    ASSERT_EQ(b->send(make(0x200, 2)), TransportStatus::kOk);  // nobody's
    ASSERT_EQ(b->send(make(0x112, 3)), TransportStatus::kOk);
    Frame f;
    RxMeta m;
    ASSERT_EQ(a->receive(f, m, 10ms), TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 1);
    EXPECT_GT(m.timestamp_ns, 0);
    ASSERT_EQ(a->receive(f, m, 10ms), TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 3) << "0x200 must have been filtered out";
    EXPECT_EQ(a->receive(f, m, 5ms), TransportStatus::kTimeout);
    EXPECT_EQ(silent->receive(f, m, 1ms), TransportStatus::kTimeout);
    // b asked for its own frames but filters on 0x100 only.
    EXPECT_EQ(b->receive(f, m, 1ms), TransportStatus::kTimeout);
    ASSERT_EQ(b->send(make(0x100, 4)), TransportStatus::kOk);
    ASSERT_EQ(b->receive(f, m, 10ms), TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 4);
    EXPECT_EQ(bus->frames_carried(), 4u);
}

TEST(VirtualBus, DownAndOverflowAndThreads) {
    auto bus = VirtualBus::create("vbus0", 4);
    auto tx = bus->attach({});
    auto rx = bus->attach({{0x100, 0x700}});
    for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(tx->send(make(0x100, static_cast<std::uint8_t>(i))), TransportStatus::kOk);
    }
    EXPECT_EQ(rx->overflows(), 2u);
    bus->set_down(true);
    EXPECT_EQ(tx->send(make(0x100, 9)), TransportStatus::kNetworkDown);
    bus->set_down(false);
    Frame f;
    RxMeta m;
    for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(rx->receive(f, m, 1ms), TransportStatus::kOk);
    }
    // A receiver blocked in another thread wakes for a frame.
    std::thread t([&] {
        std::this_thread::sleep_for(20ms);
        tx->send(make(0x101, 42));
    });
    ASSERT_EQ(rx->receive(f, m, 2s), TransportStatus::kOk);
    EXPECT_EQ(f.data[0], 42);
    t.join();
}

TEST(CandumpLog, GoldenLines) {
    LogEntry e;
    e.timestamp_us = 1436509052249713;
    e.interface_name = "vcan0";
    e.frame.id = 0x44;
    e.frame.len = 5;
    const std::uint8_t d[] = {0x2A, 0x36, 0x6C, 0x2B, 0xBA};
    std::copy(d, d + 5, e.frame.data.begin());
    EXPECT_EQ(format_candump_line(e), "(1436509052.249713) vcan0 044#2A366C2BBA");
    e.frame.extended = true;
    e.frame.id = 0x1ABCDE0F;
    e.frame.len = 0;
    EXPECT_EQ(format_candump_line(e), "(1436509052.249713) vcan0 1ABCDE0F#");
    LogEntry fd;
    fd.timestamp_us = 5;
    fd.interface_name = "can0";
    fd.frame.id = 0x123;
    fd.frame.fd = true;
    fd.frame.len = 12;
    EXPECT_EQ(format_candump_line(fd), "(0000000000.000005) can0 123##1000000000000000000000000");
    LogEntry err;  // an error frame: CAN_ERR_FLAG (0x20000000) and the class bits, 8 digits
    err.timestamp_us = 1000000;
    err.interface_name = "can1";
    err.error_frame = true;
    err.frame.id = 0x004;
    err.frame.len = 8;
    EXPECT_EQ(format_candump_line(err), "(0000000001.000000) can1 20000004#0000000000000000");
    char small[20];
    EXPECT_EQ(format_candump_line(err, small, sizeof small), 0u);  // too small: nothing
    std::string long_name(200, 'x');  // longer than the fixed buffer: the string form still works
    err.interface_name = long_name;
    EXPECT_EQ(format_candump_line(err), "(0000000001.000000) " + long_name + " 20000004#0000000000000000");
}

TEST(CandumpLog, ParseRoundTripAndErrors) {
    LogEntry e;
    std::string err;
    ASSERT_TRUE(parse_candump_line("(1436509052.249713) vcan0 044#2A366C2BBA", e, err)) << err;
    EXPECT_EQ(e.timestamp_us, 1436509052249713);
    EXPECT_EQ(e.interface_name, "vcan0");
    EXPECT_EQ(e.frame.id, 0x44u);
    EXPECT_EQ(e.frame.len, 5);
    EXPECT_EQ(e.frame.data[4], 0xBA);
    ASSERT_TRUE(parse_candump_line("(1.000001) can1 20000004#0000000000000000", e, err)) << err;
    EXPECT_TRUE(e.error_frame);
    EXPECT_EQ(e.frame.id, 4u);
    ASSERT_TRUE(parse_candump_line("(1.000001) can1 123##10011", e, err)) << err;
    EXPECT_TRUE(e.frame.fd);
    EXPECT_EQ(e.frame.len, 2);
    const char* bad[] = {
        "",
        "1436509052.249713 vcan0 044#2A",
        "(1436509052.2497) vcan0 044#2A",
        "(1436509052.249713)vcan0 044#2A",
        "(1436509052.249713) vcan0 44#2A",
        "(1436509052.249713) vcan0 844#2A",
        "(1436509052.249713) vcan0 044#2A3",
        "(1436509052.249713) vcan0 044#2A2A2A2A2A2A2A2A2A",
        "(1436509052.249713) vcan0 044#ZZ",
        "(1436509052.249713) vcan0 044",
        "(1436509052.249713) vcan0 044#R",
        "(1436509052.249713) vcan0 123##1AABBCCDDEEFF112233",  // 9-byte FD payload
    };
    for (const char* line : bad) {
        EXPECT_FALSE(parse_candump_line(line, e, err)) << "accepted: '" << line << "'";
        EXPECT_FALSE(err.empty());
    }
}

TEST(CandumpLog, ReaderNamesTheBadLine) {
    const std::string path = temp_path("bad");
    {
        std::ofstream out(path);
        out << "(1.000000) vcan0 101#00\n(2.000000) vcan0 10#00\n";
    }
    const auto r = read_candump_log(path);
    EXPECT_NE(r.error.find(path + ":2:"), std::string::npos) << r.error;
    std::remove(path.c_str());
}

TEST(CandumpLog, WriterRefusesToOverwrite) {
    const std::string path = temp_path("exist");
    std::string err;
    auto w = CandumpWriter::create(path, false, err);
    ASSERT_TRUE(w) << err;
    EXPECT_EQ(CandumpWriter::create(path, false, err), nullptr);
    EXPECT_NE(err.find("File exists"), std::string::npos) << err;
    w.reset();
    std::remove(path.c_str());
}

TEST(LoggedTransport, LogHoldsExactlyTheFramesSentAndReceived) {
    auto bus = VirtualBus::create("vbus0");
    auto bench_port = bus->attach({{0x110, 0x7F0}});
    auto ctrl_port = bus->attach({{0x100, 0x7F0}});
    const std::string path = temp_path("logged");
    std::string err;
    auto log = CandumpWriter::create(path, true, err);
    ASSERT_TRUE(log) << err;
    LoggedTransport bench(*bench_port, *log);
    std::vector<Frame> sent;
    std::vector<Frame> received;
    for (std::uint32_t step = 0; step < 50; ++step) {
        Frame f;
        ASSERT_EQ(encode(BenchSync{step, Mode::kRun, 0.5}, f), CodecStatus::kOk);
        ASSERT_EQ(bench.send(f), TransportStatus::kOk);
        sent.push_back(f);
        Frame g;
        RxMeta m;
        ASSERT_EQ(ctrl_port->receive(g, m, 10ms), TransportStatus::kOk);
        Frame reply;
        ASSERT_EQ(encode_motors(Motors{{0.5, 0.5, 0.5}}, false, counter_for_step(step), reply), CodecStatus::kOk);
        ASSERT_EQ(ctrl_port->send(reply), TransportStatus::kOk);
        ASSERT_EQ(bench.receive(g, m, 10ms), TransportStatus::kOk);
        received.push_back(g);
        log->flush();
    }
    EXPECT_EQ(bench.frames_tx(), 50u);
    EXPECT_EQ(bench.frames_rx(), 50u);
    log.reset();
    const auto r = read_candump_log(path);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_EQ(r.entries.size(), 100u);
    for (std::size_t i = 0; i < 50; ++i) {
        EXPECT_EQ(r.entries[2 * i].frame, sent[i]);
        EXPECT_EQ(r.entries[2 * i + 1].frame, received[i]);
        EXPECT_EQ(r.entries[2 * i].interface_name, "vbus0");
        EXPECT_LE(r.entries[2 * i].timestamp_us, r.entries[2 * i + 1].timestamp_us);
    }
    std::remove(path.c_str());
}
