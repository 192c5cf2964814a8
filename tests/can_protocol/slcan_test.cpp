// SLCAN line codec: golden lines written by hand from the Lawicel format
// ("t" + 3 hex ID digits + DLC + 2 hex digits per byte + CR), independently
// of the encoder, and the errors of each malformed form.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hilbench/can_protocol/slcan.hpp"

using hilbench::can::Frame;
namespace slcan = hilbench::can::slcan;
using slcan::LineStatus;

namespace {

slcan::Line parse(const char* s) { return slcan::parse_line(s, std::strlen(s)); }

std::string encode(const Frame& f) {
    char buf[slcan::kMaxLine + 1];
    const std::size_t n = slcan::encode(f, buf, sizeof buf);
    return std::string(buf, n);
}

Frame frame(std::uint32_t id, bool ext, std::initializer_list<std::uint8_t> bytes) {
    Frame f;
    f.id = id;
    f.extended = ext;
    f.len = static_cast<std::uint8_t>(bytes.size());
    std::size_t i = 0;
    for (auto b : bytes) f.data[i++] = b;
    return f;
}

}  // namespace

TEST(Slcan, EncodesGoldenLines) {
    EXPECT_EQ(encode(frame(0x123, false, {0xDE, 0xAD, 0xBE, 0xEF})), "t1234DEADBEEF\r");
    EXPECT_EQ(encode(frame(0x7FF, false, {})), "t7FF0\r");
    EXPECT_EQ(encode(frame(0x1ABCDEF0, true, {0x01})), "T1ABCDEF0101\r");
    // The boot announcement as the firmware sent it on the emulated board:
    // STATUS 0x112, bytes 1..7 as worked out by hand in node_test.cpp
    // (BootAnnouncement.*), byte 0 its CRC-8.
    EXPECT_EQ(encode(frame(0x112, false, {0xBA, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0x00, 0x00})), "t1128BA0000FFFFFF0000\r");
}

TEST(Slcan, RefusesWhatItCannotCarry) {
    char buf[64];
    Frame fd = frame(0x100, false, {1, 2});
    fd.fd = true;
    EXPECT_EQ(slcan::encode(fd, buf, sizeof buf), 0u);
    Frame nine = frame(0x100, false, {1, 2, 3, 4, 5, 6, 7, 8});
    nine.len = 9;
    EXPECT_EQ(slcan::encode(nine, buf, sizeof buf), 0u);
    EXPECT_EQ(slcan::encode(frame(0x123, false, {1, 2}), buf, 9), 0u);  // needs 10
    EXPECT_EQ(slcan::encode(frame(0x123, false, {1, 2}), buf, 10), 10u);
}

TEST(Slcan, ParsesGoldenLines) {
    const auto l = parse("t32180011223344556677");
    ASSERT_EQ(l.status, LineStatus::kFrame);
    EXPECT_EQ(l.frame.id, 0x321u);
    EXPECT_FALSE(l.frame.extended);
    ASSERT_EQ(l.frame.len, 8);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(l.frame.data[static_cast<std::size_t>(i)], 0x11 * i);
    const auto lower = parse("t1a22beef");  // lower-case hex is accepted
    ASSERT_EQ(lower.status, LineStatus::kFrame);
    EXPECT_EQ(lower.frame.id, 0x1A2u);
    EXPECT_EQ(lower.frame.data[0], 0xBE);
    EXPECT_EQ(lower.frame.data[1], 0xEF);
    const auto ext = parse("T1FFFFFFF0");
    ASSERT_EQ(ext.status, LineStatus::kFrame);
    EXPECT_TRUE(ext.frame.extended);
    EXPECT_EQ(ext.frame.id, 0x1FFFFFFFu);
    EXPECT_EQ(ext.frame.len, 0);
}

TEST(Slcan, EachMalformedFormHasItsStatus) {
    EXPECT_EQ(parse("t12G1AA").status, LineStatus::kBadHex);       // G in the ID
    EXPECT_EQ(parse("t1232AAZZ").status, LineStatus::kBadHex);     // Z in the data
    EXPECT_EQ(parse("t123XAA").status, LineStatus::kBadHex);       // DLC not a digit
    EXPECT_EQ(parse("t1233AABB").status, LineStatus::kBadLength);  // 3 declared, 2 given
    EXPECT_EQ(parse("t1231AABB").status, LineStatus::kBadLength);  // 1 declared, 2 given
    EXPECT_EQ(parse("t1239").status, LineStatus::kBadLength);      // DLC 9
    EXPECT_EQ(parse("t12").status, LineStatus::kBadLength);        // no DLC
    EXPECT_EQ(parse("t8000").status, LineStatus::kBadId);          // 0x800 > 11 bits
    EXPECT_EQ(parse("T200000000").status, LineStatus::kBadId);     // 0x20000000 > 29 bits
    EXPECT_EQ(parse("r1230").status, LineStatus::kRemote);
    EXPECT_EQ(parse("").status, LineStatus::kEmpty);
    const auto open = parse("O");
    EXPECT_EQ(open.status, LineStatus::kCommand);
    EXPECT_EQ(open.command, 'O');
    const auto rate = parse("S8");
    EXPECT_EQ(rate.command, 'S');
    EXPECT_EQ(rate.arg[0], '8');
    EXPECT_EQ(rate.arg[1], 0);
}

TEST(Slcan, LineReaderSplitsOnCarriageReturnAndReportsOverflowOnce) {
    slcan::LineReader r;
    const std::string in = "C\rS8\rO\r\nt1230\r";
    std::string seen;
    for (char c : in) {
        if (r.feed(c)) {
            const auto l = r.line();
            seen += l.status == LineStatus::kCommand ? std::string(1, l.command)
                    : l.status == LineStatus::kFrame ? "F"
                                                      : "?";
        }
    }
    EXPECT_EQ(seen, "CSOF");  // the '\n' after O is ignored
    for (int i = 0; i < 40; ++i) EXPECT_FALSE(r.feed('t'));
    ASSERT_TRUE(r.feed('\r'));
    EXPECT_EQ(r.line().status, LineStatus::kTooLong);
    for (char c : std::string("t1230")) r.feed(c);
    ASSERT_TRUE(r.feed('\r'));
    EXPECT_EQ(r.line().status, LineStatus::kFrame);  // recovered at the next line
}

TEST(Slcan, EncodeThenParseIsTheIdentityForEveryLength) {
    for (int len = 0; len <= 8; ++len) {
        Frame f;
        f.id = 0x100u + static_cast<std::uint32_t>(len);
        f.len = static_cast<std::uint8_t>(len);
        for (int i = 0; i < len; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0xA0 + i);
        const std::string line = encode(f);
        ASSERT_FALSE(line.empty());
        ASSERT_EQ(line.back(), '\r');
        const auto l = slcan::parse_line(line.data(), line.size() - 1);
        ASSERT_EQ(l.status, LineStatus::kFrame) << line;
        EXPECT_TRUE(l.frame == f) << line;
    }
}
