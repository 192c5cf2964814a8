// The portable protocol binding and its parameter image, on their own (the
// Linux node's tests exercise the binding through the node as well).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/controller_binding/binding.hpp"
#include "hilbench/controller_binding/params.hpp"

namespace b = hilbench::binding;
namespace can = hilbench::can;

namespace {

b::BindingConfig distinct_config() {
    // Every field a different value, so that a swapped pair in the image
    // layout shows up.
    b::BindingConfig c;
    c.kind = b::ControllerKind::kCascadePid;
    c.smc.common.dt_s = 0.004;
    c.smc.roll.K1 = 0.61;
    c.smc.pitch.K2 = 0.27;
    c.smc.yaw.boundary_layer = 0.05;
    c.smc.yaw.variant = hilbench::controller::DobVariant::kPaperEq17;
    c.smc.outer.tauD_s = 0.0021;
    c.pid.common.model.Izz_kgm2 = 0.0451;
    c.pid.common.model.mixer.u_max_N = 2.5;
    c.pid.inner.Kc = 0.13;
    c.pid.yaw.out_max = 7;
    c.pid.outer.tauI_s = 0.71;
    c.failsafe.hold_periods = 7;
    c.failsafe.max_abs_rate_radps = 25;
    c.stale_periods = 5;
    return c;
}

std::size_t image_of(const b::BindingConfig& c, std::uint8_t (&buf)[b::kParamsMaxBytes]) {
    return b::write_params(c, buf, sizeof buf);
}

}  // namespace

TEST(ParamsImage, HeaderIsAsDocumented) {
    std::uint8_t img[b::kParamsMaxBytes];
    const std::size_t n = image_of(distinct_config(), img);
    ASSERT_GT(n, 12u);
    // 'H' 'B' 'P' '1', version 2, payload length, ..., CRC-32 of what precedes it.
    EXPECT_EQ(std::memcmp(img, "HBP1", 4), 0);
    EXPECT_EQ(img[4] | (img[5] << 8), 2);
    const std::size_t payload = static_cast<std::size_t>(img[6] | (img[7] << 8));
    EXPECT_EQ(n, 8 + payload + 4);
    const std::uint32_t crc = static_cast<std::uint32_t>(img[n - 4]) | (static_cast<std::uint32_t>(img[n - 3]) << 8) |
                              (static_cast<std::uint32_t>(img[n - 2]) << 16) | (static_cast<std::uint32_t>(img[n - 1]) << 24);
    EXPECT_EQ(crc, b::crc32_ieee(img, n - 4));
    // The CRC-32 check value of "123456789" (IEEE 802.3), independent of us.
    EXPECT_EQ(b::crc32_ieee(reinterpret_cast<const std::uint8_t*>("123456789"), 9), 0xCBF43926u);
    EXPECT_EQ(b::write_params(distinct_config(), img, n - 1), 0u);  // too small: nothing
}

TEST(ParamsImage, RoundTripKeepsEveryFieldToFloatPrecision) {
    const b::BindingConfig c = distinct_config();
    std::uint8_t img[b::kParamsMaxBytes];
    const std::size_t n = image_of(c, img);
    b::BindingConfig r;
    ASSERT_EQ(b::read_params(img, n, r), b::ParamsStatus::kOk);
    auto near = [](double a, double x) { return std::abs(a - x) <= 1e-6 * std::max(1.0, std::abs(x)); };
    EXPECT_EQ(r.kind, c.kind);
    EXPECT_TRUE(near(r.smc.common.dt_s, c.smc.common.dt_s));
    EXPECT_TRUE(near(r.smc.roll.K1, c.smc.roll.K1));
    EXPECT_TRUE(near(r.smc.pitch.K2, c.smc.pitch.K2));
    EXPECT_TRUE(near(r.smc.yaw.boundary_layer, c.smc.yaw.boundary_layer));
    EXPECT_EQ(r.smc.yaw.variant, c.smc.yaw.variant);
    EXPECT_EQ(r.smc.roll.variant, c.smc.roll.variant);
    EXPECT_TRUE(near(r.smc.outer.tauD_s, c.smc.outer.tauD_s));
    EXPECT_TRUE(near(r.pid.common.model.Izz_kgm2, c.pid.common.model.Izz_kgm2));
    EXPECT_TRUE(near(r.pid.common.model.mixer.u_max_N, c.pid.common.model.mixer.u_max_N));
    EXPECT_TRUE(near(r.pid.inner.Kc, c.pid.inner.Kc));
    EXPECT_TRUE(near(r.pid.yaw.out_max, c.pid.yaw.out_max));
    EXPECT_TRUE(near(r.pid.outer.tauI_s, c.pid.outer.tauI_s));
    EXPECT_EQ(r.failsafe.hold_periods, c.failsafe.hold_periods);
    EXPECT_TRUE(near(r.failsafe.max_abs_rate_radps, c.failsafe.max_abs_rate_radps));
    EXPECT_EQ(r.stale_periods, c.stale_periods);
    // Stored as float32: a double build reads the firmware's rounding.
    EXPECT_EQ(r.smc.roll.K1, static_cast<double>(static_cast<float>(0.61)));
}

TEST(ParamsImage, EachCorruptionHasItsStatusAndLeavesTheConfigAlone) {
    std::uint8_t img[b::kParamsMaxBytes];
    const std::size_t n = image_of(distinct_config(), img);
    b::BindingConfig r;
    r.stale_periods = 42;  // a marker: must survive every refused read
    auto with = [&](std::size_t at, std::uint8_t v) {
        std::uint8_t c[b::kParamsMaxBytes];
        std::memcpy(c, img, n);
        c[at] = v;
        return b::read_params(c, n, r);
    };
    EXPECT_EQ(b::read_params(img, 4, r), b::ParamsStatus::kTooSmall);
    EXPECT_EQ(b::read_params(img, n - 1, r), b::ParamsStatus::kTooSmall);
    std::uint8_t erased[b::kParamsMaxBytes];
    std::memset(erased, 0xFF, sizeof erased);  // blank flash
    EXPECT_EQ(b::read_params(erased, sizeof erased, r), b::ParamsStatus::kBadMagic);
    EXPECT_EQ(with(4, 1), b::ParamsStatus::kBadVersion);  // the layout without the airframe
    EXPECT_EQ(with(6, static_cast<std::uint8_t>(img[6] + 4)), b::ParamsStatus::kBadLength);
    EXPECT_EQ(with(20, static_cast<std::uint8_t>(img[20] ^ 0x01)), b::ParamsStatus::kBadCrc);
    EXPECT_EQ(with(n - 1, static_cast<std::uint8_t>(img[n - 1] ^ 0x80)), b::ParamsStatus::kBadCrc);
    EXPECT_EQ(r.stale_periods, 42);
}

TEST(ParamsImage, ANonFiniteValueIsRefusedEvenWithAGoodCrc) {
    b::BindingConfig c = distinct_config();
    c.smc.roll.K1 = std::nan("");
    std::uint8_t img[b::kParamsMaxBytes];
    const std::size_t n = image_of(c, img);
    b::BindingConfig r;
    EXPECT_EQ(b::read_params(img, n, r), b::ParamsStatus::kBadValue);
}

TEST(Binding, AnswersACompleteSetWithMotorsStatusAndDob) {
    b::Binding bind;
    bind.configure(b::BindingConfig{});  // SMC-DOB: four frames per answer
    can::Frame f;
    auto feed = [&](auto msg, std::uint8_t counter) {
        ASSERT_EQ(can::encode(msg, counter, f), can::CodecStatus::kOk);
        bind.on_frame(f, 0);
    };
    feed(can::Attitude{0.01, -0.02, 0.0}, 0);
    feed(can::Rates{0.0, 0.0, 0.0}, 0);
    feed(can::Setpoint{0.0, 0.0, 0.0}, 0);
    ASSERT_FALSE(bind.has_sync());
    ASSERT_EQ(can::encode(can::BenchSync{0, can::Mode::kRun, 0.5}, f), can::CodecStatus::kOk);
    ASSERT_TRUE(bind.on_frame(f, 0));
    EXPECT_TRUE(bind.set_complete());
    bind.step(true);
    b::Reply r;
    ASSERT_TRUE(bind.encode_reply(123, r));
    ASSERT_EQ(r.count, 4);
    can::Message m;
    ASSERT_EQ(can::decode(r.frames[0], m), can::CodecStatus::kOk);
    EXPECT_EQ(m.msg, can::Msg::kCtrlMotorsA);
    ASSERT_EQ(can::decode(r.frames[2], m), can::CodecStatus::kOk);
    ASSERT_EQ(m.msg, can::Msg::kCtrlStatus);
    EXPECT_EQ(m.status.compute_time_us, 123);
    EXPECT_EQ(m.status.mode, can::Mode::kRun);
    EXPECT_EQ(m.status.step_echo, 0u);
    ASSERT_EQ(can::decode(r.frames[3], m), can::CodecStatus::kOk);
    EXPECT_EQ(m.msg, can::Msg::kCtrlDob);
    EXPECT_EQ(bind.stats().steps, 1u);
    EXPECT_EQ(bind.stats().frames_rx, 4u);
}

TEST(Binding, AMissingPartMakesTheSetIncompleteAndACorruptFrameIsCounted) {
    b::Binding bind;
    bind.configure(b::BindingConfig{});
    can::Frame f;
    ASSERT_EQ(can::encode(can::Attitude{0, 0, 0}, 0, f), can::CodecStatus::kOk);
    bind.on_frame(f, 0);
    ASSERT_EQ(can::encode(can::Rates{0, 0, 0}, 0, f), can::CodecStatus::kOk);
    f.data[3] ^= 0x10;  // payload bit flip: the CRC no longer matches
    EXPECT_FALSE(bind.on_frame(f, 0));
    EXPECT_EQ(bind.stats().errors[static_cast<int>(can::CodecStatus::kBadCrc)], 1u);
    ASSERT_EQ(can::encode(can::Setpoint{0, 0, 0}, 0, f), can::CodecStatus::kOk);
    bind.on_frame(f, 0);
    ASSERT_EQ(can::encode(can::BenchSync{0, can::Mode::kRun, 0.5}, f), can::CodecStatus::kOk);
    ASSERT_TRUE(bind.on_frame(f, 0));
    EXPECT_FALSE(bind.set_complete());  // RATES never arrived intact
    bind.step(false);
    b::Reply r;
    ASSERT_TRUE(bind.encode_reply(0, r));
    can::Message m;
    ASSERT_EQ(can::decode(r.frames[2], m), can::CodecStatus::kOk);
    EXPECT_NE(m.status.faults & can::kFaultInputStale, 0);
    EXPECT_NE(m.status.faults & can::kFaultE2E, 0);  // the bad frame is reported once
    EXPECT_EQ(bind.stats().stale_steps, 1u);
}
