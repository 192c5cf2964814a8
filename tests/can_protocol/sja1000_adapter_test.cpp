// Real CAN controller drivers (label: vcan): two emulated SJA1000s on one
// emulated bus (QEMU kvaser_pci, with-vcan --can-adapters 2) give can0 and
// can1, driven by the kernel's sja1000/kvaser_pci drivers. Unlike vcan, a
// real driver has a short TX queue (qlen 10) and refuses frames with
// ENOBUFS when it is full: the transport must wait that out, never drop.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hilbench/can_protocol/interface_info.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/testing/vcan.hpp"

using namespace std::chrono_literals;
using hilbench::can::Frame;
using hilbench::can::SocketCan;
using hilbench::can::SocketCanOptions;
using hilbench::can::TransportStatus;

namespace {

std::unique_ptr<SocketCan> open_on(const std::string& iface) {
    SocketCanOptions o;
    o.interface_name = iface;
    o.filters = {{0x300, 0x7F0}};
    TransportStatus st{};
    std::string err;
    auto s = SocketCan::open(o, st, err);
    EXPECT_EQ(st, TransportStatus::kOk) << err;
    return s;
}

// One counter of /sys/class/net/IFACE/statistics; 0 when unreadable.
std::uint64_t sysfs_stat(const char* iface, const char* stat) {
    const std::string path = std::string("/sys/class/net/") + iface + "/statistics/" + stat;
    unsigned long long v = 0;
    if (std::FILE* f = std::fopen(path.c_str(), "r")) {
        if (std::fscanf(f, "%llu", &v) != 1) v = 0;
        std::fclose(f);
    }
    return v;
}

}  // namespace

TEST(Sja1000, InterfaceInfoNamesTheDriverAndTheControllerState) {
    HILBENCH_REQUIRE_CAN_INTERFACE("can0");
    std::string err;
    const auto info = hilbench::can::query_interface("can0", err);
    ASSERT_TRUE(info.has_value()) << err;
    EXPECT_EQ(info->kind, "can");
    EXPECT_EQ(info->driver, "kvaser_pci");
    EXPECT_EQ(info->arphrd, 280u);
    EXPECT_EQ(info->mtu, 16u);
    EXPECT_EQ(info->tx_queue_len, 10u);
    ASSERT_TRUE(info->state.has_value());
    EXPECT_EQ(*info->state, "error-active");
    ASSERT_TRUE(info->bitrate_bps.has_value());
    EXPECT_EQ(*info->bitrate_bps, 1000000u);  // with-vcan's default, set by vcan_setup/can-adapter
    ASSERT_TRUE(info->restart_ms.has_value());
    EXPECT_EQ(*info->restart_ms, 100u);
    EXPECT_TRUE(info->tx_error_counter.has_value() && info->rx_error_counter.has_value());
    EXPECT_TRUE(info->bus_off.has_value());
    // The netdev's traffic counters, as /sys/class/net/can0/statistics has them.
    ASSERT_TRUE(info->tx_packets && info->rx_packets && info->rx_over_errors && info->tx_dropped);
    EXPECT_EQ(*info->rx_over_errors, sysfs_stat("can0", "rx_over_errors"));
    // vcan, for contrast: no controller state, and its own kind.
    const auto v = hilbench::can::query_interface("vcan0", err);
    ASSERT_TRUE(v.has_value()) << err;
    EXPECT_EQ(v->kind, "vcan");
    EXPECT_FALSE(v->state.has_value());
    EXPECT_FALSE(hilbench::can::query_interface("nosuchcan7", err).has_value());
    EXPECT_NE(err.find("nosuchcan7"), std::string::npos) << err;
}

namespace {

struct FloodResult {
    int received = 0;
    int out_of_order = 0;  // a sequence number not above the one before: reordered or duplicated
    int last = -1;
};

// What the receiving interface's driver counted as lost on its side:
// SJA1000 data overruns (its 64-byte RX FIFO full), and frames the kernel
// dropped before a socket saw them.
std::uint64_t rx_losses_reported(const char* iface) {
    std::uint64_t sum = 0;
    for (const char* stat : {"rx_over_errors", "rx_fifo_errors", "rx_dropped", "rx_missed_errors"}) {
        sum += sysfs_stat(iface, stat);
    }
    return sum;
}

// Sends `frames` back to back on tx, each with its sequence number, draining
// rx as it goes, then waits up to `wait` for the rest.
FloodResult flood(SocketCan& tx, SocketCan& rx, int frames, std::chrono::milliseconds wait) {
    FloodResult r;
    Frame in;
    hilbench::can::RxMeta meta;
    auto take = [&](std::chrono::microseconds timeout) {
        if (rx.receive(in, meta, timeout) != TransportStatus::kOk) return false;
        const int seq = in.data[0] | (in.data[1] << 8);
        r.out_of_order += seq <= r.last;
        r.last = seq;
        ++r.received;
        return true;
    };
    for (int i = 0; i < frames; ++i) {
        Frame f;
        f.id = 0x301;
        f.len = 2;
        f.data[0] = static_cast<std::uint8_t>(i & 0xFF);
        f.data[1] = static_cast<std::uint8_t>(i >> 8);
        EXPECT_EQ(tx.send(f), TransportStatus::kOk) << "frame " << i << ": " << tx.last_error();
        while (take(0us)) {
        }
    }
    const auto until = std::chrono::steady_clock::now() + wait;
    while (r.received < frames && std::chrono::steady_clock::now() < until) take(100ms);
    return r;
}

// A qdisc on can0 for the test's lifetime (tc needs CAP_NET_ADMIN).
struct Qdisc {
    bool ok = false;
    explicit Qdisc(const char* spec) {
        const std::string cmd = std::string("tc qdisc replace dev can0 root ") + spec + " 2>&1";
        ok = std::system(cmd.c_str()) == 0;
    }
    ~Qdisc() { (void)std::system("tc qdisc del dev can0 root 2>/dev/null"); }
};

// The sender lost nothing (every frame sent, none refused: what
// SocketCan::send's wait on a full queue is for), the frames arrived in
// order, and any frame that did not arrive was counted as lost by the
// receiving driver (an RX overrun of the emulated SJA1000 depends on how
// fast the VM serves its interrupts: counted and reported, never silent).
void expect_delivered(const FloodResult& r, const hilbench::can::TxStats& t, int frames,
                      std::uint64_t rx_losses_before) {
    EXPECT_EQ(t.frames_sent, static_cast<std::uint64_t>(frames));
    EXPECT_EQ(t.frames_refused, 0u);
    EXPECT_EQ(r.out_of_order, 0);
    EXPECT_LE(r.received, frames);
    const std::uint64_t reported = rx_losses_reported("can1") - rx_losses_before;
    if (r.received < frames) {
        EXPECT_GT(reported, 0u) << frames - r.received << " frames missing and can1's driver reported no loss";
    }
    std::printf("%d of %d frames received in order; can1 reported %llu RX losses (overruns, drops)\n", r.received,
                frames, static_cast<unsigned long long>(reported));
}

}  // namespace

TEST(Sja1000, AFloodThroughTheRealDriverArrivesInOrderWithEveryLossReported) {
    HILBENCH_REQUIRE_CAN_INTERFACE("can0");
    HILBENCH_REQUIRE_CAN_INTERFACE("can1");
    auto tx = open_on("can0");
    auto rx = open_on("can1");
    ASSERT_TRUE(tx && rx);
    constexpr int kFrames = 2000;
    const std::uint64_t losses_before = rx_losses_reported("can1");
    const FloodResult r = flood(*tx, *rx, kFrames, 5000ms);
    const auto& t = tx->tx_stats();
    expect_delivered(r, t, kFrames, losses_before);
    // Whether the driver's own queue (qlen 10) filled depends on how fast the
    // emulated SJA1000's interrupts are served: reported, not asserted (the
    // next test fills a queue on purpose).
    std::printf("2000 frames can0 -> can1: %llu met a full TX queue, %llu waits, longest %lld us\n",
                static_cast<unsigned long long>(t.frames_delayed), static_cast<unsigned long long>(t.full_waits),
                static_cast<long long>(t.max_wait_us));
}

TEST(Sja1000, AFullQueueIsWaitedOutAndTheSenderLosesNothing) {
    HILBENCH_REQUIRE_CAN_INTERFACE("can0");
    HILBENCH_REQUIRE_CAN_INTERFACE("can1");
    // The emulated SJA1000 completes each transmission at once, so its queue
    // fills only by chance. netem in front of the driver, holding each frame
    // 20 ms with room for 10 (the qlen of real adapters), makes the kernel
    // refuse the 11th frame of a burst with ENOBUFS, as a saturated bus does.
    Qdisc q("netem delay 20ms limit 10");
    ASSERT_TRUE(q.ok) << "tc qdisc replace dev can0 root netem failed (needs CAP_NET_ADMIN and sch_netem)";
    auto tx = open_on("can0");
    auto rx = open_on("can1");
    ASSERT_TRUE(tx && rx);
    constexpr int kFrames = 300;  // about 0.6 s at 10 frames per 20 ms
    const std::uint64_t losses_before = rx_losses_reported("can1");
    const FloodResult r = flood(*tx, *rx, kFrames, 5000ms);
    const auto& t = tx->tx_stats();
    expect_delivered(r, t, kFrames, losses_before);
    // At least every 10th frame met a full queue; each waited for one to leave.
    EXPECT_GE(t.frames_delayed, static_cast<std::uint64_t>(kFrames / 10 - 1));
    EXPECT_GT(t.full_waits, t.frames_delayed);
    std::printf("300 frames through netem (limit 10, 20 ms): %llu met a full queue, %llu waits, longest %lld us\n",
                static_cast<unsigned long long>(t.frames_delayed), static_cast<unsigned long long>(t.full_waits),
                static_cast<long long>(t.max_wait_us));
}

TEST(Sja1000, ASendTimeoutSaysWhatTheDriverDidMeanwhile) {
    HILBENCH_REQUIRE_CAN_INTERFACE("can0");
    // netem holding every frame 2 s with room for 10: the driver completes
    // nothing for 2 s, so the 11th frame meets a full queue and the 100 ms
    // send timeout, as on a bus where nobody acknowledges or a stalled
    // controller. The error must say so: no frame completed meanwhile.
    Qdisc q("netem delay 2s limit 10");
    ASSERT_TRUE(q.ok) << "tc qdisc replace dev can0 root netem failed (needs CAP_NET_ADMIN and sch_netem)";
    SocketCanOptions o;
    o.interface_name = "can0";
    o.filters = {{0x300, 0x7F0}};
    o.tx_full_timeout = 100ms;
    TransportStatus st{};
    std::string err;
    auto tx = SocketCan::open(o, st, err);
    ASSERT_TRUE(tx) << err;
    TransportStatus last = TransportStatus::kOk;
    int sent = 0;
    for (; sent < 20; ++sent) {
        Frame f;
        f.id = 0x302;
        f.len = 1;
        f.data[0] = static_cast<std::uint8_t>(sent);
        last = tx->send(f);
        if (last != TransportStatus::kOk) break;
    }
    ASSERT_NE(last, TransportStatus::kOk) << "20 frames went into a queue of 10 held for 2 s";
    EXPECT_GE(sent, 10);
    EXPECT_EQ(tx->tx_stats().frames_refused, 1u);
    const std::string& e = tx->last_error();
    EXPECT_NE(e.find("TX queue still full after the send timeout"), std::string::npos) << e;
    EXPECT_NE(e.find("the driver completed 0 frames in the last"), std::string::npos) << e;
    EXPECT_NE(e.find("controller error-active, error counters tx 0 rx 0"), std::string::npos) << e;
    std::printf("after %d frames: %s\n", sent, e.c_str());
}
