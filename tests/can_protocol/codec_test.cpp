// Codec: golden frames worked out independently of the encoder, round trips,
// bit flips, ranges, all-or-nothing encoding and "not our frame".
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "hilbench/can_protocol/bus_load.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/crc8.hpp"

using namespace hilbench::can;

namespace {

Frame frame_of(std::uint32_t id, std::array<std::uint8_t, 8> bytes) {
    Frame f;
    f.id = id;
    f.len = 8;
    for (std::size_t i = 0; i < 8; ++i) {
        f.data[i] = bytes[i];
    }
    return f;
}

void expect_bytes(const Frame& f, std::array<std::uint8_t, 8> want) {
    ASSERT_EQ(f.len, 8);
    for (std::size_t i = 0; i < 8; ++i) {
        EXPECT_EQ(f.data[i], want[i]) << "byte " << i;
    }
}

}  // namespace

// Golden bytes. Each payload was packed by hand from the DBC layout
// (little-endian, two's complement): e.g. ATT roll 0.1 rad / 1e-4 = 1000 =
// 0x03E8 -> E8 03; pitch -0.2 -> -2000 = 0xF830 -> 30 F8; yaw 3.0 -> 30000 =
// 0x7530 -> 30 75; counter 5 in bits 8..11. Byte 0 is CRC-8/SAE-J1850 over
// (data ID low, data ID high, bytes 1..7), computed with a separate bitwise
// implementation, not with this codec.
TEST(CodecGolden, BenchSync) {
    Frame f;
    ASSERT_EQ(encode(BenchSync{0x12345, Mode::kRun, 0.5}, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x100u);
    // step 0x00012345 -> 45 23 01 00; counter = step & 15 = 5; mode 1 in bits 12..15
    // -> byte 1 = 0x15; throttle 0.5 / 2e-5 = 25000 = 0x61A8 -> A8 61.
    expect_bytes(f, {0x3A, 0x15, 0x45, 0x23, 0x01, 0x00, 0xA8, 0x61});
}

TEST(CodecGolden, Attitude) {
    Frame f;
    ASSERT_EQ(encode(Attitude{0.1, -0.2, 3.0}, 5, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x101u);
    expect_bytes(f, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75});
}

TEST(CodecGolden, Rates) {
    Frame f;
    // 1.5 rad/s -> 1500 = 0x05DC; -0.25 -> -250 = 0xFF06; counter 15.
    ASSERT_EQ(encode(Rates{1.5, -0.25, 0.0}, 15, f), CodecStatus::kOk);
    expect_bytes(f, {0xEC, 0x0F, 0xDC, 0x05, 0x06, 0xFF, 0x00, 0x00});
}

TEST(CodecGolden, Setpoint) {
    Frame f;
    // 0.2618 -> 2618 = 0x0A3A; -0.1 -> -1000 = 0xFC18; 1.0 rad/s -> 1000 = 0x03E8.
    ASSERT_EQ(encode(Setpoint{0.2618, -0.1, 1.0}, 0, f), CodecStatus::kOk);
    expect_bytes(f, {0x8F, 0x00, 0x3A, 0x0A, 0x18, 0xFC, 0xE8, 0x03});
}

TEST(CodecGolden, Motors) {
    Frame f;
    // 0.25 -> 12500 = 0x30D4; 0.5 -> 25000 = 0x61A8; 1.0 -> 50000 = 0xC350.
    ASSERT_EQ(encode_motors(Motors{{0.25, 0.5, 1.0}}, false, 9, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x110u);
    expect_bytes(f, {0x06, 0x09, 0xD4, 0x30, 0xA8, 0x61, 0x50, 0xC3});
    // 0 -> 0; one LSB 2e-5 -> 1; 0.75 -> 37500 = 0x927C.
    ASSERT_EQ(encode_motors(Motors{{0.0, 2e-5, 0.75}}, true, 9, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x111u);
    expect_bytes(f, {0xCD, 0x09, 0x00, 0x00, 0x01, 0x00, 0x7C, 0x92});
}

TEST(CodecGolden, MotorsPastSixAndNoRotor) {
    // CTRL_MOTORS_C (0x115, data ID 0xB115): motors 7 and 8 of an
    // octocopter, slot 9 past its last rotor: no_rotor, every bit set,
    // FF FF. The CRC by the separate bitwise CRC-8/SAE-J1850 (check value
    // 0x4B on "123456789") over 15 B1 09 D4 30 A8 61 FF FF.
    Frame f;
    const double none = std::numeric_limits<double>::quiet_NaN();
    ASSERT_EQ(encode_motors(Motors{{0.25, 0.5, none}}, 2, 9, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x115u);
    expect_bytes(f, {0x23, 0x09, 0xD4, 0x30, 0xA8, 0x61, 0xFF, 0xFF});
    // A quad's CTRL_MOTORS_B: motor 4, then two no_rotor slots (data ID
    // 0xB111, counter 3): 11 B1 03 A8 61 FF FF FF FF -> CRC 0x2E.
    ASSERT_EQ(encode_motors(Motors{{0.5, none, none}}, 1, 3, f), CodecStatus::kOk);
    expect_bytes(f, {0x2E, 0x03, 0xA8, 0x61, 0xFF, 0xFF, 0xFF, 0xFF});
    // Decoded: the slots read back as NaN, the frame as the second.
    Motors mo;
    int frame = -1;
    std::uint8_t c = 0;
    ASSERT_EQ(decode_motors(f, mo, frame, c), CodecStatus::kOk);
    EXPECT_EQ(frame, 1);
    EXPECT_EQ(c, 3);
    EXPECT_DOUBLE_EQ(mo.cmd[0], 0.5);
    EXPECT_TRUE(std::isnan(mo.cmd[1]) && std::isnan(mo.cmd[2]));
    // D (0x116) exists; there is no fifth motor frame, and an infinity is
    // still refused (only NaN means no rotor).
    EXPECT_EQ(encode_motors(Motors{{0.1, 0.1, 0.1}}, 3, 0, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x116u);
    EXPECT_EQ(encode_motors(Motors{{0.1, 0.1, 0.1}}, 4, 0, f), CodecStatus::kWrongMessage);
    EXPECT_EQ(encode_motors(Motors{{0.1, std::numeric_limits<double>::infinity(), 0.1}}, 0, 0, f), CodecStatus::kNonFinite);
    // Other signals have no "no value": NaN stays an error there.
    EXPECT_EQ(encode(Rates{none, 0, 0}, 0, f), CodecStatus::kNonFinite);
}

TEST(CodecGolden, Status) {
    Frame f;
    // mode run (1) in bits 12..15, counter 3 -> 0x13; faults 0x28; step echo
    // 0xABCDEF (24 bits) -> EF CD AB; compute time 1234 us = 0x04D2.
    Status s;
    s.mode = Mode::kRun;
    s.faults = 0x28;
    s.step_echo = 0xABCDEF;
    s.compute_time_us = 1234;
    ASSERT_EQ(encode(s, 3, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x112u);
    expect_bytes(f, {0x65, 0x13, 0x28, 0xEF, 0xCD, 0xAB, 0xD2, 0x04});
}

TEST(CodecGolden, Dob) {
    Frame f;
    // 0.01 -> 100 = 0x0064; -0.02 -> -200 = 0xFF38; 0.5 -> 5000 = 0x1388.
    ASSERT_EQ(encode(DobEstimate{{0.01, -0.02, 0.5}}, 7, f), CodecStatus::kOk);
    expect_bytes(f, {0xEF, 0x07, 0x64, 0x00, 0x38, 0xFF, 0x88, 0x13});
}

TEST(CodecGolden, RateSetpoint) {
    Frame f;
    // 1.5 rad/s -> 1500 = 0x05DC; -2.0 -> -2000 = 0xF830; 0.25 -> 250 = 0x00FA; counter 6.
    ASSERT_EQ(encode(RateSetpoint{1.5, -2.0, 0.25}, 6, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x104u);
    expect_bytes(f, {0x8C, 0x06, 0xDC, 0x05, 0x30, 0xF8, 0xFA, 0x00});
}

TEST(CodecGolden, SyncInRateMode) {
    Frame f;
    // As CodecGolden.BenchSync with mode rate (4) in bits 12..15 -> byte 1 = 0x45.
    ASSERT_EQ(encode(BenchSync{0x12345, Mode::kRate, 0.5}, f), CodecStatus::kOk);
    expect_bytes(f, {0x5D, 0x45, 0x45, 0x23, 0x01, 0x00, 0xA8, 0x61});
}

TEST(CodecGolden, Autotune) {
    Frame f;
    // counter 10 in bits 8..11, state done (1) in bits 12..13 -> byte 1 = 0x1A;
    // Kp 0.961 / 1e-4 = 9610 = 0x258A; d 0.041 s / 1e-5 = 4100 = 0x1004;
    // period 2.33 s / 1e-4 = 23300 = 0x5B04.
    ASSERT_EQ(encode(AutotuneReport{AutotuneState::kDone, 0.961, 0.041, 2.33}, 10, f), CodecStatus::kOk);
    EXPECT_EQ(f.id, 0x114u);
    expect_bytes(f, {0x3D, 0x1A, 0x8A, 0x25, 0x04, 0x10, 0x04, 0x5B});
    // Bits 14..15 are reserved: setting one is an error, not a state 4..7.
    Frame bad = frame_of(0x114, {0x3D, 0x5A, 0x8A, 0x25, 0x04, 0x10, 0x04, 0x5B});
    AutotuneReport r;
    std::uint8_t ctr = 0;
    EXPECT_NE(decode(bad, r, ctr), CodecStatus::kOk);
    ASSERT_EQ(decode(f, r, ctr), CodecStatus::kOk);
    EXPECT_EQ(r.state, AutotuneState::kDone);
    EXPECT_NEAR(r.Kp, 0.961, 1e-12);
    EXPECT_NEAR(r.delay_s, 0.041, 1e-12);
    EXPECT_NEAR(r.period_s, 2.33, 1e-12);
    EXPECT_EQ(ctr, 10);
    // All or nothing: a Kp beyond the field's range is refused whole.
    Frame untouched = f;
    EXPECT_EQ(encode(AutotuneReport{AutotuneState::kDone, 7.0, 0.041, 2.33}, 10, untouched), CodecStatus::kValueOutOfRange);
    expect_bytes(untouched, {0x3D, 0x1A, 0x8A, 0x25, 0x04, 0x10, 0x04, 0x5B});
}

TEST(CodecGolden, DecodeHandMadeFrames) {
    std::uint8_t ctr = 0;
    Attitude a;
    ASSERT_EQ(decode(frame_of(0x101, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75}), a, ctr), CodecStatus::kOk);
    EXPECT_EQ(ctr, 5);
    EXPECT_NEAR(a.roll_rad, 0.1, 1e-12);
    EXPECT_NEAR(a.pitch_rad, -0.2, 1e-12);
    EXPECT_NEAR(a.yaw_rad, 3.0, 1e-12);
    Status s;
    ASSERT_EQ(decode(frame_of(0x112, {0x65, 0x13, 0x28, 0xEF, 0xCD, 0xAB, 0xD2, 0x04}), s, ctr), CodecStatus::kOk);
    EXPECT_EQ(s.mode, Mode::kRun);
    EXPECT_EQ(s.faults, 0x28);
    EXPECT_EQ(s.step_echo, 0xABCDEFu);
    EXPECT_EQ(s.compute_time_us, 1234);
    EXPECT_EQ(ctr, 3);
}

// The one-pass decode: the same hand-made frames read into can::Message,
// which names the message and its fields.
TEST(CodecMessage, DecodesHandMadeFramesByName) {
    Message m;
    ASSERT_EQ(decode(frame_of(0x101, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75}), m), CodecStatus::kOk);
    EXPECT_EQ(m.msg, Msg::kBenchAttitude);
    EXPECT_EQ(m.counter, 5);
    EXPECT_NEAR(m.attitude.roll_rad, 0.1, 1e-12);
    EXPECT_NEAR(m.attitude.yaw_rad, 3.0, 1e-12);
    ASSERT_EQ(decode(frame_of(0x112, {0x65, 0x13, 0x28, 0xEF, 0xCD, 0xAB, 0xD2, 0x04}), m), CodecStatus::kOk);
    EXPECT_EQ(m.msg, Msg::kCtrlStatus);
    EXPECT_EQ(m.status.mode, Mode::kRun);
    EXPECT_EQ(m.status.faults, 0x28);
    EXPECT_EQ(m.status.step_echo, 0xABCDEFu);
    EXPECT_EQ(m.status.compute_time_us, 1234);
    EXPECT_EQ(m.counter, 3);
    ASSERT_EQ(decode(frame_of(0x100, {0x3A, 0x15, 0x45, 0x23, 0x01, 0x00, 0xA8, 0x61}), m), CodecStatus::kOk);
    EXPECT_EQ(m.msg, Msg::kBenchSync);
    EXPECT_EQ(m.sync.step_index, 0x12345u);
    EXPECT_EQ(m.sync.mode, Mode::kRun);
    EXPECT_NEAR(m.sync.throttle, 0.5, 1e-12);
}

TEST(CodecMessage, EveryMessageRoundTripsThroughItsTypedEncoder) {
    Frame f[10];
    ASSERT_EQ(encode(BenchSync{33, Mode::kRate, 0.25}, f[0]), CodecStatus::kOk);
    ASSERT_EQ(encode(Attitude{0.01, 0.02, -0.03}, 1, f[1]), CodecStatus::kOk);
    ASSERT_EQ(encode(Rates{0.4, -0.5, 0.6}, 1, f[2]), CodecStatus::kOk);
    ASSERT_EQ(encode(Setpoint{0.1, -0.1, 0.2}, 1, f[3]), CodecStatus::kOk);
    ASSERT_EQ(encode(RateSetpoint{1.0, -1.0, 0.5}, 1, f[4]), CodecStatus::kOk);
    ASSERT_EQ(encode_motors(Motors{{0.1, 0.2, 0.3}}, false, 1, f[5]), CodecStatus::kOk);
    ASSERT_EQ(encode_motors(Motors{{0.4, 0.5, 0.6}}, true, 1, f[6]), CodecStatus::kOk);
    ASSERT_EQ(encode(Status{Mode::kRun, 0x41, 77, 12}, 1, f[7]), CodecStatus::kOk);
    ASSERT_EQ(encode(DobEstimate{{0.01, -0.02, 0.03}}, 1, f[8]), CodecStatus::kOk);
    ASSERT_EQ(encode(AutotuneReport{AutotuneState::kDone, 0.9675, 0.108, 2.26}, 1, f[9]), CodecStatus::kOk);
    const Msg want[10] = {Msg::kBenchSync, Msg::kBenchAttitude, Msg::kBenchRates, Msg::kBenchSetpoint,
                          Msg::kBenchRateSetpoint, Msg::kCtrlMotorsA, Msg::kCtrlMotorsB, Msg::kCtrlStatus,
                          Msg::kCtrlDob, Msg::kCtrlAutotune};
    for (int i = 0; i < 10; ++i) {
        Message m;
        ASSERT_EQ(decode(f[i], m), CodecStatus::kOk) << i;
        EXPECT_EQ(m.msg, want[i]) << i;
    }
    Message m;
    decode(f[0], m);
    EXPECT_EQ(m.sync.mode, Mode::kRate);
    EXPECT_EQ(m.counter, 33 & 15);
    decode(f[6], m);
    EXPECT_NEAR(m.motors.cmd[2], 0.6, 1e-4);
    decode(f[7], m);
    EXPECT_EQ(m.status.step_echo, 77u);
    EXPECT_EQ(m.status.faults, 0x41);
    decode(f[9], m);
    EXPECT_EQ(m.autotune.state, AutotuneState::kDone);
    EXPECT_NEAR(m.autotune.delay_s, 0.108, 1e-3);
    // The typed single-message decoders refuse another message.
    Rates r;
    std::uint8_t c = 0;
    EXPECT_EQ(decode(f[1], r, c), CodecStatus::kWrongMessage);
    Motors mo;
    int frame = -1;
    ASSERT_EQ(decode_motors(f[6], mo, frame, c), CodecStatus::kOk);
    EXPECT_EQ(frame, 1);  // CTRL_MOTORS_B
    EXPECT_EQ(decode_motors(f[7], mo, frame, c), CodecStatus::kWrongMessage);
}

TEST(CodecMessage, ErrorsLeaveTheMessageUntouched) {
    Message m;
    m.msg = Msg::kCtrlDob;
    m.counter = 9;
    Frame foreign = frame_of(0x7E0, {0, 0, 0, 0, 0, 0, 0, 0});
    EXPECT_EQ(decode(foreign, m), CodecStatus::kNotOurFrame);
    Frame bad_crc = frame_of(0x101, {0x0F, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75});
    EXPECT_EQ(decode(bad_crc, m), CodecStatus::kBadCrc);
    Frame short_frame = frame_of(0x101, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75});
    short_frame.len = 7;
    EXPECT_EQ(decode(short_frame, m), CodecStatus::kWrongLength);
    EXPECT_EQ(m.msg, Msg::kCtrlDob);
    EXPECT_EQ(m.counter, 9);
}

TEST(CodecIds, TableIdsAndBitFields) {
    // 11-bit IDs, bench messages 0x100-0x103, controller 0x110-0x113; the
    // data ID is 0xB000 | ID so that every message has its own.
    for (std::size_t i = 0; i < kMessageCount; ++i) {
        const MessageDef& m = messages()[i];
        EXPECT_LE(m.id, 0x7FFu);
        EXPECT_EQ(m.data_id, 0xB000u | m.id) << m.name;
        EXPECT_EQ(m.dlc, 8);
        EXPECT_EQ((m.id & 0x10u) != 0, m.sender == Node::kController) << m.name;
        std::uint64_t used = 0;
        for (std::uint8_t s = 0; s < m.signal_count; ++s) {
            const auto& sig = m.signals[s];
            ASSERT_LE(sig.start_bit + sig.length, 64) << sig.name;
            const std::uint64_t mask = ((sig.length == 64) ? ~0ull : ((1ull << sig.length) - 1)) << sig.start_bit;
            EXPECT_EQ(used & mask, 0u) << "overlapping signal " << sig.name;
            used |= mask;
        }
        EXPECT_EQ(m.signals[0].start_bit, 0);
        EXPECT_EQ(m.signals[0].length, 8);
        EXPECT_EQ(m.signals[1].start_bit, 8);
        EXPECT_EQ(m.signals[1].length, 4);
    }
    EXPECT_EQ(find_message(0x101, false), &message(Msg::kBenchAttitude));
    EXPECT_EQ(find_message(0x101, true), nullptr);
    EXPECT_EQ(find_message(0x7FF, false), nullptr);
}

TEST(CodecErrors, NotOurFrameIsNotAnError) {
    Decoded d;
    EXPECT_EQ(decode(frame_of(0x7FF, {}), d), CodecStatus::kNotOurFrame);
    Frame ext = frame_of(0x101, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75});
    ext.extended = true;
    EXPECT_EQ(decode(ext, d), CodecStatus::kNotOurFrame);
}

TEST(CodecErrors, WrongLengthAndFd) {
    Frame f = frame_of(0x101, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75});
    Decoded d;
    f.len = 7;
    EXPECT_EQ(decode(f, d), CodecStatus::kWrongLength);
    f.len = 8;
    f.fd = true;
    EXPECT_EQ(decode(f, d), CodecStatus::kWrongLength);
}

TEST(CodecErrors, MasqueradeFailsCrc) {
    // A valid ATTITUDE payload sent under the RATES ID: its CRC was computed
    // with ATTITUDE's data ID, so RATES' receiver rejects it.
    Decoded d;
    EXPECT_EQ(decode(frame_of(0x102, {0x0E, 0x05, 0xE8, 0x03, 0x30, 0xF8, 0x30, 0x75}), d), CodecStatus::kBadCrc);
}

TEST(CodecErrors, EverySingleBitFlipOfEveryGoldenFrameIsDetected) {
    std::vector<Frame> golden(9);
    ASSERT_EQ(encode(BenchSync{0x12345, Mode::kRun, 0.5}, golden[0]), CodecStatus::kOk);
    ASSERT_EQ(encode(Attitude{0.1, -0.2, 3.0}, 5, golden[1]), CodecStatus::kOk);
    ASSERT_EQ(encode(Rates{1.5, -0.25, 0.0}, 15, golden[2]), CodecStatus::kOk);
    ASSERT_EQ(encode(Setpoint{0.2618, -0.1, 1.0}, 0, golden[3]), CodecStatus::kOk);
    ASSERT_EQ(encode_motors(Motors{{0.25, 0.5, 1.0}}, false, 9, golden[4]), CodecStatus::kOk);
    ASSERT_EQ(encode(Status{Mode::kRun, 0x28, 0xABCDEF, 1234}, 3, golden[5]), CodecStatus::kOk);
    ASSERT_EQ(encode(DobEstimate{{0.01, -0.02, 0.5}}, 7, golden[6]), CodecStatus::kOk);
    ASSERT_EQ(encode(RateSetpoint{1.5, -2.0, 0.25}, 6, golden[7]), CodecStatus::kOk);
    ASSERT_EQ(encode(AutotuneReport{AutotuneState::kDone, 0.961, 0.041, 2.33}, 10, golden[8]), CodecStatus::kOk);
    int flips = 0;
    for (const Frame& g : golden) {
        Decoded d;
        ASSERT_EQ(decode(g, d), CodecStatus::kOk);
        for (int bit = 0; bit < 64; ++bit) {
            Frame f = g;
            f.data[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
            EXPECT_EQ(decode(f, d), CodecStatus::kBadCrc) << "id " << g.id << " bit " << bit;
            ++flips;
        }
        // Flipping an ID bit makes it another message or not ours; never kOk.
        for (int bit = 0; bit < 11; ++bit) {
            Frame f = g;
            f.id ^= 1u << bit;
            EXPECT_NE(decode(f, d), CodecStatus::kOk) << "id " << g.id << " id bit " << bit;
        }
    }
    EXPECT_EQ(flips, 9 * 64);
}

TEST(CodecErrors, DecodedValueOutOfRange) {
    // Roll raw 32767 (3.2767 rad) is representable but outside [-3.1416, 3.1416];
    // the CRC is valid, so only the range check can catch it.
    Frame f = frame_of(0x101, {0, 0x00, 0xFF, 0x7F, 0, 0, 0, 0});
    f.data[0] = e2e_crc(message(Msg::kBenchAttitude), f.data.data());
    Decoded d;
    EXPECT_EQ(decode(f, d), CodecStatus::kValueOutOfRange);
    // Mode 5 in SYNC's 4-bit mode field (valid 0..3).
    Frame s = frame_of(0x100, {0, 0x50, 0, 0, 0, 0, 0, 0});
    s.data[0] = e2e_crc(message(Msg::kBenchSync), s.data.data());
    EXPECT_EQ(decode(s, d), CodecStatus::kValueOutOfRange);
}

TEST(CodecErrors, ReservedBitsMustBeZero) {
    // ATTITUDE does not define bits 12..15.
    Frame f = frame_of(0x101, {0, 0x35, 0, 0, 0, 0, 0, 0});
    f.data[0] = e2e_crc(message(Msg::kBenchAttitude), f.data.data());
    Decoded d;
    EXPECT_EQ(decode(f, d), CodecStatus::kReservedBitsSet);
}

TEST(CodecEncode, AllOrNothing) {
    Frame f;
    ASSERT_EQ(encode(Attitude{0.1, -0.2, 3.0}, 5, f), CodecStatus::kOk);
    const Frame before = f;
    EXPECT_EQ(encode(Attitude{0.1, 2.0, 0.0}, 6, f), CodecStatus::kValueOutOfRange);  // pitch > pi/2
    EXPECT_EQ(f, before);
    EXPECT_EQ(encode(Attitude{0.1, 0.0, std::nan("")}, 6, f), CodecStatus::kNonFinite);
    EXPECT_EQ(f, before);
    EXPECT_EQ(encode_motors(Motors{{0.5, 1.5, 0.5}}, false, 1, f), CodecStatus::kValueOutOfRange);
    EXPECT_EQ(encode_motors(Motors{{-0.1, 0.5, 0.5}}, false, 1, f), CodecStatus::kValueOutOfRange);
    EXPECT_EQ(encode(Rates{1e300, 0, 0}, 1, f), CodecStatus::kValueOutOfRange);
    EXPECT_EQ(f, before);
}

TEST(CodecRoundTrip, RandomInRangeValuesWithinHalfLsb) {
    std::mt19937_64 rng(12345);
    int checked = 0;
    for (std::size_t m = 0; m < kMessageCount; ++m) {
        const MessageDef& def = messages()[m];
        const std::size_t n = def.signal_count - 2u;
        for (int trial = 0; trial < 20000; ++trial) {
            double v[kMaxAppSignals];
            for (std::size_t i = 0; i < n; ++i) {
                const auto& s = def.signals[i + 2];
                std::uniform_real_distribution<double> u(s.min, s.max);
                v[i] = s.factor == 1.0 ? std::round(u(rng)) : u(rng);
            }
            const auto counter = static_cast<std::uint8_t>(trial & 15);
            Frame f;
            ASSERT_EQ(encode(def, v, n, counter, f), CodecStatus::kOk) << def.name;
            Decoded d;
            ASSERT_EQ(decode(f, d), CodecStatus::kOk) << def.name;
            ASSERT_EQ(d.def, &def);
            EXPECT_EQ(d.counter, counter);
            for (std::size_t i = 0; i < n; ++i) {
                const double half_lsb = 0.5 * def.signals[i + 2].factor * (1 + 1e-9);
                ASSERT_LE(std::abs(d.values[i] - v[i]), half_lsb) << def.signals[i + 2].name;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 400000);
}

TEST(CodecFuzz, MillionRandomFramesNeverCrashAndOnlyValidOnesPass) {
    std::mt19937_64 rng(777);
    int ok = 0;
    for (int i = 0; i < 1'000'000; ++i) {
        Frame f;
        const auto r = rng();
        // Half the frames use protocol IDs, so decoding goes past the ID check.
        f.id = (r & 1) ? messages()[(r >> 1) % kMessageCount].id : static_cast<std::uint32_t>((r >> 8) & 0x1FFFFFFF);
        f.extended = ((r >> 40) & 7) == 0;
        f.fd = ((r >> 43) & 7) == 0;
        f.len = static_cast<std::uint8_t>(((r >> 46) & 1) ? 8 : ((r >> 47) % 65));
        for (auto& b : f.data) {
            b = static_cast<std::uint8_t>(rng());
        }
        Decoded d;
        const CodecStatus st = decode(f, d);
        ASSERT_LE(static_cast<int>(st), static_cast<int>(CodecStatus::kTimeout));
        if (st == CodecStatus::kOk) {
            // Anything accepted must be exactly what the encoder makes of it.
            Frame again;
            ASSERT_EQ(encode(*d.def, d.values, d.value_count, d.counter, again), CodecStatus::kOk);
            ASSERT_EQ(again, f);
            ++ok;
        }
    }
    // A random payload passes an 8-bit CRC about 1/256 of the time, and then
    // range and reserved-bit checks; a handful is expected, not zero.
    EXPECT_GT(ok, 0);
    EXPECT_LT(ok, 1'000'000 / 256);
}

TEST(BusLoad, ClassicFrameBits) {
    EXPECT_EQ(classic_frame_bits(8, false, false), 111u);
    EXPECT_EQ(classic_frame_bits(8, false, true), 135u);
    EXPECT_EQ(classic_frame_bits(0, false, false), 47u);
    EXPECT_EQ(classic_frame_bits(8, true, false), 131u);
    EXPECT_EQ(protocol_bits_per_period(false, true), 7u * 135u);
    // 7 frames at 125 Hz on 500 kbit/s, worst case: 945 * 125 / 5e5.
    EXPECT_NEAR(bus_load(protocol_bits_per_period(false, true), 125, 500e3), 0.23625, 1e-12);
    EXPECT_NEAR(max_loop_rate_hz(protocol_bits_per_period(true, true), 1e6, 0.7), 0.7e6 / 1080.0, 1e-9);
    // An FD frame of 64 bytes at 1M/4M takes less than 8 classic frames at 1M.
    EXPECT_LT(fd_frame_seconds(64, 1e6, 4e6), 8 * 135 / 1e6);
}

// Hamming distance of the protocol CRC on a whole frame (CRC byte included):
// every 1- and 2-bit error is detected; 3-bit errors mostly, not always.
// The residual figure is quoted in docs/reliability.md and in
// scenarios/faults/corrupt_multibit.yaml.
TEST(CodecErrors, EveryTwoBitFlipIsDetectedAndThreeBitResidualIsKnown) {
    Frame g;
    ASSERT_EQ(encode(Attitude{0.1, -0.2, 3.0}, 5, g), CodecStatus::kOk);
    Decoded d;
    int undetected2 = 0, undetected3 = 0, total3 = 0;
    auto flip = [](Frame& f, int bit) { f.data[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8)); };
    for (int a = 0; a < 64; ++a) {
        for (int b = a + 1; b < 64; ++b) {
            Frame f = g;
            flip(f, a);
            flip(f, b);
            if (decode(f, d) != CodecStatus::kBadCrc) ++undetected2;
            for (int c = b + 1; c < 64; ++c) {
                Frame h = f;
                flip(h, c);
                ++total3;
                // Count CRC passes: what the CRC alone lets through.
                if (e2e_crc(message(Msg::kBenchAttitude), h.data.data()) == h.data[0]) ++undetected3;
            }
        }
    }
    EXPECT_EQ(undetected2, 0);
    EXPECT_EQ(total3, 41664);
    // Measured: 198 (0.48 %). The CRC is linear, so this holds for every
    // 8-byte frame, whatever its content; the test guards the documented figure.
    EXPECT_EQ(undetected3, 198);
    RecordProperty("three_bit_patterns_passing_crc", undetected3);
}

// The encoder's rounding (detail::round_half_away) is llround's, on random
// values of every magnitude up to the encoder's bound, on exact ties, and
// next to them (the doubles either side of each .5).
TEST(CodecRounding, RoundHalfAwayIsLlround) {
    std::mt19937_64 rng(20261217);
    std::uniform_real_distribution<double> mant(-1.0, 1.0);
    std::uniform_int_distribution<int> expo(-30, 62);
    for (int i = 0; i < 1000000; ++i) {
        const double x = std::ldexp(mant(rng), expo(rng));
        ASSERT_EQ(detail::round_half_away(x), std::llround(x)) << x;
    }
    for (long k = -100000; k <= 100000; ++k) {
        const double tie = static_cast<double>(k) + 0.5;
        for (const double x : {tie, std::nextafter(tie, -1e300), std::nextafter(tie, 1e300), -tie}) {
            ASSERT_EQ(detail::round_half_away(x), std::llround(x)) << x;
        }
    }
    for (const double x : {0.0, -0.0, 0.49999999999999994, -0.49999999999999994, 4503599627370495.5,
                           4503599627370497.0, 9007199254740993.0, 9.1e18, -9.1e18}) {
        EXPECT_EQ(detail::round_half_away(x), std::llround(x)) << x;
    }
}

// The tables' derived fields, against the DBC's own numbers worked by hand:
// ATT_Roll is 16 bits at bit 16, factor 1e-4, range +-3.1416 rad, so its raw
// range is +-31416; SYNC_StepIndex is 32 bits at 16, factor 1, 0..2^32-1.
TEST(CodecTables, DerivedLimitsAndMasks) {
    const MessageDef& att = message(Msg::kBenchAttitude);
    EXPECT_EQ(att.signals[2].raw_min, -31416);
    EXPECT_EQ(att.signals[2].raw_max, 31416);
    EXPECT_EQ(att.signals[2].mask, 0xFFFFull << 16);
    EXPECT_EQ(att.defined_bits, 0xFFFFFFFFFFFF0FFFull);  // bits 12..15 are reserved
    const MessageDef& sync = message(Msg::kBenchSync);
    EXPECT_EQ(sync.signals[3].raw_min, 0);
    EXPECT_EQ(sync.signals[3].raw_max, 4294967295LL);
    EXPECT_EQ(sync.signals[3].mask, 0xFFFFFFFFull << 16);
    EXPECT_EQ(sync.defined_bits, ~0ull);
    // The E2E seed is the CRC of the data ID's bytes from the initial
    // value, by the table-driven CRC the tests check against a bitwise one.
    for (std::size_t m = 0; m < kMessageCount; ++m) {
        const MessageDef& def = messages()[m];
        const std::uint8_t id[2] = {static_cast<std::uint8_t>(def.data_id & 0xFFu),
                                    static_cast<std::uint8_t>(def.data_id >> 8)};
        EXPECT_EQ(def.e2e_crc_seed, crc8_j1850_update(kCrc8J1850Init, id, 2)) << def.name;
    }
}
