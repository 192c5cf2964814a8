// Real CAN controller drivers (label: vcan): two emulated SJA1000s on one
// emulated bus (QEMU kvaser_pci, with-vcan --can-adapters 2) give can0 and
// can1, driven by the kernel's sja1000/kvaser_pci drivers. Unlike vcan, a
// real driver has a short TX queue (qlen 10) and refuses frames with
// ENOBUFS when it is full: the transport must wait that out, never drop.
#include <gtest/gtest.h>

#include <chrono>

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
    // vcan, for contrast: no controller state, and its own kind.
    const auto v = hilbench::can::query_interface("vcan0", err);
    ASSERT_TRUE(v.has_value()) << err;
    EXPECT_EQ(v->kind, "vcan");
    EXPECT_FALSE(v->state.has_value());
    EXPECT_FALSE(hilbench::can::query_interface("nosuchcan7", err).has_value());
    EXPECT_NE(err.find("nosuchcan7"), std::string::npos) << err;
}

TEST(Sja1000, AFullDriverQueueIsWaitedOutAndNoFrameIsLost) {
    HILBENCH_REQUIRE_CAN_INTERFACE("can0");
    HILBENCH_REQUIRE_CAN_INTERFACE("can1");
    auto tx = open_on("can0");
    auto rx = open_on("can1");
    ASSERT_TRUE(tx && rx);
    // Far more frames, back to back, than the driver's queue holds; each
    // carries its sequence number.
    constexpr int kFrames = 2000;
    int received = 0;
    int out_of_order = 0;
    Frame in;
    hilbench::can::RxMeta meta;
    for (int i = 0; i < kFrames; ++i) {
        Frame f;
        f.id = 0x301;
        f.len = 2;
        f.data[0] = static_cast<std::uint8_t>(i & 0xFF);
        f.data[1] = static_cast<std::uint8_t>(i >> 8);
        ASSERT_EQ(tx->send(f), TransportStatus::kOk) << "frame " << i << ": " << tx->last_error();
        // Drain the receiver as we go, so that can1's socket buffer is never
        // what limits the test.
        while (rx->receive(in, meta, 0us) == TransportStatus::kOk) {
            out_of_order += (in.data[0] | (in.data[1] << 8)) != received;
            ++received;
        }
    }
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (received < kFrames && std::chrono::steady_clock::now() < until) {
        if (rx->receive(in, meta, 100ms) == TransportStatus::kOk) {
            out_of_order += (in.data[0] | (in.data[1] << 8)) != received;
            ++received;
        }
    }
    const auto& t = tx->tx_stats();
    EXPECT_EQ(received, kFrames);
    EXPECT_EQ(out_of_order, 0);
    EXPECT_EQ(t.frames_sent, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(t.frames_refused, 0u);
    // The point of the test: the queue did fill, and was waited out.
    EXPECT_GT(t.full_waits, 0u) << "the driver never refused a frame: the ENOBUFS path was not exercised";
    std::printf("2000 frames can0 -> can1: %llu met a full TX queue, %llu waits, longest %lld us\n",
                static_cast<unsigned long long>(t.frames_delayed), static_cast<unsigned long long>(t.full_waits),
                static_cast<long long>(t.max_wait_us));
}
