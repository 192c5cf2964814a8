// CAN FD containers: golden bytes laid out by hand (not by the packer), the
// container CRC from a bitwise reference CRC-8 written here, and every
// refusal code.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hilbench/can_protocol/container.hpp"

using namespace hilbench::can;

namespace {

// CRC-8 SAE J1850, bit by bit (poly 0x1D, init 0xFF, xorout 0xFF): the
// reference the table-driven crc8.cpp is not allowed to be.
std::uint8_t crc8_bitwise(const std::vector<std::uint8_t>& bytes) {
    std::uint8_t c = 0xFF;
    for (const std::uint8_t b : bytes) {
        c ^= b;
        for (int i = 0; i < 8; ++i) c = static_cast<std::uint8_t>((c & 0x80) != 0 ? (c << 1) ^ 0x1D : c << 1);
    }
    return static_cast<std::uint8_t>(c ^ 0xFF);
}

Frame classic(std::uint32_t id, std::uint8_t first) {
    Frame f;
    f.id = id;
    f.len = 8;
    for (int i = 0; i < 8; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(first + i);
    return f;
}

}  // namespace

TEST(Container, GoldenBytesOfABenchContainer) {
    const Frame pdus[2] = {classic(0x101, 0x01), classic(0x100, 0x11)};  // ATTITUDE, SYNC
    Frame fd;
    ASSERT_EQ(pack_container(kBenchContainerId, pdus, 2, fd), CodecStatus::kOk);
    // By hand: ATTITUDE is slot 0 (bytes 0-7), SYNC slot 4 (bytes 32-39);
    // mask 0b10001; CRC over (0x07, 0xB1, bytes 0..40).
    std::array<std::uint8_t, 48> want{};
    for (int i = 0; i < 8; ++i) {
        want[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0x01 + i);
        want[static_cast<std::size_t>(32 + i)] = static_cast<std::uint8_t>(0x11 + i);
    }
    want[40] = 0x11;
    std::vector<std::uint8_t> crc_in = {0x07, 0xB1};
    crc_in.insert(crc_in.end(), want.begin(), want.begin() + 41);
    want[41] = crc8_bitwise(crc_in);
    EXPECT_EQ(fd.id, 0x107u);
    EXPECT_TRUE(fd.fd);
    EXPECT_FALSE(fd.extended);
    ASSERT_EQ(fd.len, 48);
    for (std::size_t i = 0; i < 48; ++i) EXPECT_EQ(fd.data[i], want[i]) << "byte " << i;
}

TEST(Container, UnpacksInSlotOrderWithSyncLast) {
    const Frame pdus[4] = {classic(0x100, 0x40), classic(0x103, 0x30), classic(0x101, 0x10), classic(0x102, 0x20)};
    Frame fd;
    ASSERT_EQ(pack_container(kBenchContainerId, pdus, 4, fd), CodecStatus::kOk);
    Frame out[kContainerSlots];
    std::size_t n = 99;
    ASSERT_EQ(unpack_container(fd, out, kContainerSlots, n), CodecStatus::kOk);
    ASSERT_EQ(n, 4u);
    const std::uint32_t order[4] = {0x101, 0x102, 0x103, 0x100};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(out[i].id, order[i]);
        EXPECT_FALSE(out[i].fd);
        EXPECT_EQ(out[i].len, 8);
    }
    EXPECT_EQ(out[3], pdus[0]);  // SYNC, byte for byte
}

TEST(Container, ControllerContainerRoundTrip) {
    const Frame pdus[5] = {classic(0x110, 1), classic(0x111, 9), classic(0x112, 17), classic(0x113, 25), classic(0x114, 33)};
    Frame fd;
    ASSERT_EQ(pack_container(kControllerContainerId, pdus, 5, fd), CodecStatus::kOk);
    EXPECT_EQ(fd.id, 0x117u);
    EXPECT_EQ(fd.data[40], 0x1F);
    Frame out[5];
    std::size_t n = 0;
    ASSERT_EQ(unpack_container(fd, out, 5, n), CodecStatus::kOk);
    ASSERT_EQ(n, 5u);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(out[i], pdus[i]);
    EXPECT_EQ(container_slot_id(kControllerContainerId, 2), 0x112u);
    EXPECT_EQ(container_slot_id(kBenchContainerId, 4), 0x100u);
    EXPECT_EQ(container_slot_id(0x200, 0), 0u);
}

TEST(Container, PackIsAllOrNothing) {
    Frame fd = classic(0x7FF, 0xEE);  // sentinel: must survive every refusal
    const Frame sentinel = fd;
    const Frame wrong_group[1] = {classic(0x110, 0)};  // a controller PDU in the bench's container
    EXPECT_EQ(pack_container(kBenchContainerId, wrong_group, 1, fd), CodecStatus::kWrongMessage);
    const Frame twice[2] = {classic(0x101, 0), classic(0x101, 1)};
    EXPECT_EQ(pack_container(kBenchContainerId, twice, 2, fd), CodecStatus::kWrongMessage);
    Frame short_pdu = classic(0x101, 0);
    short_pdu.len = 7;
    EXPECT_EQ(pack_container(kBenchContainerId, &short_pdu, 1, fd), CodecStatus::kWrongLength);
    EXPECT_EQ(pack_container(0x123, wrong_group, 1, fd), CodecStatus::kWrongMessage);
    EXPECT_EQ(fd, sentinel);
}

TEST(Container, UnpackRefusesWithSpecificCodes) {
    const Frame pdus[2] = {classic(0x101, 0x01), classic(0x100, 0x11)};
    Frame good;
    ASSERT_EQ(pack_container(kBenchContainerId, pdus, 2, good), CodecStatus::kOk);
    Frame out[kContainerSlots];
    std::size_t n = 0;

    Frame other = classic(0x101, 0);  // a classic protocol frame: not a container, not an error
    EXPECT_EQ(unpack_container(other, out, kContainerSlots, n), CodecStatus::kNotOurFrame);

    Frame f = good;
    f.data[5] ^= 0x04;  // one bit in a slot
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kBadCrc);
    f = good;
    f.data[40] ^= 0x02;  // a slot claimed present that is not
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kBadCrc);

    f = good;
    f.fd = false;  // the container ID as a classic frame
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kWrongLength);
    f = good;
    f.len = 32;
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kWrongLength);

    f = good;
    f.data[45] = 1;  // reserved byte (outside the CRC)
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);
    EXPECT_EQ(n, 0u);

    // Mask bits past the last slot, with the CRC made to match by the
    // bitwise reference: still refused.
    f = good;
    f.data[40] |= 0x80;
    std::vector<std::uint8_t> crc_in = {0x07, 0xB1};
    crc_in.insert(crc_in.end(), f.data.begin(), f.data.begin() + 41);
    f.data[41] = crc8_bitwise(crc_in);
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);

    // A byte in an empty slot (RATES, slot 1), the CRC made to match: refused,
    // so that every container accepted is what packing its PDUs makes.
    f = good;
    f.data[9] = 0x5A;
    crc_in = {0x07, 0xB1};
    crc_in.insert(crc_in.end(), f.data.begin(), f.data.begin() + 41);
    f.data[41] = crc8_bitwise(crc_in);
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);

    EXPECT_EQ(unpack_container(good, out, 1, n), CodecStatus::kWrongLength);  // room for 1, 2 present
    EXPECT_EQ(n, 0u);
}

// Rotors 7-12: CTRL_MOTORS_C and D travel in page 1 of 0x117, a second
// 48-byte frame whose page byte (42) is 1 and whose CRC is seeded with page
// 1's data ID 0xB217. Laid out by hand: MOTORS_C in slot 0 (bytes 0-7),
// MOTORS_D in slot 1 (bytes 8-15), mask 0b11, CRC over (0x17, 0xB2, bytes
// 0..40), page byte 1, bytes 43-47 zero.
TEST(Container, GoldenBytesOfTheControllerSecondPage) {
    const Frame pdus[2] = {classic(0x116, 0x51), classic(0x115, 0x41)};  // D before C: slot order decides
    Frame fd;
    ASSERT_EQ(pack_container(kControllerContainerId, pdus, 2, fd), CodecStatus::kOk);
    std::array<std::uint8_t, 48> want{};
    for (int i = 0; i < 8; ++i) {
        want[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0x41 + i);
        want[static_cast<std::size_t>(8 + i)] = static_cast<std::uint8_t>(0x51 + i);
    }
    want[40] = 0x03;
    std::vector<std::uint8_t> crc_in = {0x17, 0xB2};
    crc_in.insert(crc_in.end(), want.begin(), want.begin() + 41);
    want[41] = crc8_bitwise(crc_in);
    want[42] = 1;
    EXPECT_EQ(fd.id, 0x117u);
    ASSERT_EQ(fd.len, 48);
    for (std::size_t i = 0; i < 48; ++i) EXPECT_EQ(fd.data[i], want[i]) << "byte " << i;

    Frame out[kContainerSlots];
    std::size_t n = 0;
    ASSERT_EQ(unpack_container(fd, out, kContainerSlots, n), CodecStatus::kOk);
    ASSERT_EQ(n, 2u);
    EXPECT_EQ(out[0], pdus[1]);
    EXPECT_EQ(out[1], pdus[0]);
    EXPECT_EQ(container_pages(kControllerContainerId), 2u);
    EXPECT_EQ(container_pages(kBenchContainerId), 1u);
    EXPECT_EQ(container_slot_id(kControllerContainerId, 1, 1), 0x116u);
    EXPECT_EQ(container_slot_id(kControllerContainerId, 2, 1), 0u);  // page 1 has two slots
}

// A six-rotor answer is page 0 alone, byte for byte what pack_container
// makes; an eight-rotor answer is page 0 then page 1, whatever the PDUs'
// order; a PDU from two pages in one pack_container call is refused.
TEST(Container, PackContainersSplitsByPage) {
    const Frame six[4] = {classic(0x110, 1), classic(0x111, 9), classic(0x112, 17), classic(0x113, 25)};
    Frame one;
    ASSERT_EQ(pack_container(kControllerContainerId, six, 4, one), CodecStatus::kOk);
    Frame out[kMaxContainerPages];
    std::size_t count = 0;
    ASSERT_EQ(pack_containers(kControllerContainerId, six, 4, out, kMaxContainerPages, count), CodecStatus::kOk);
    ASSERT_EQ(count, 1u);
    EXPECT_EQ(out[0], one);
    EXPECT_EQ(out[0].data[42], 0);

    const Frame eight[5] = {classic(0x110, 1), classic(0x111, 9), classic(0x115, 0x41), classic(0x112, 17),
                            classic(0x113, 25)};
    ASSERT_EQ(pack_containers(kControllerContainerId, eight, 5, out, kMaxContainerPages, count), CodecStatus::kOk);
    ASSERT_EQ(count, 2u);
    EXPECT_EQ(out[0].data[42], 0);
    EXPECT_EQ(out[0].data[40], 0x0F);
    EXPECT_EQ(out[1].data[42], 1);
    EXPECT_EQ(out[1].data[40], 0x01);

    Frame sentinel = classic(0x7FF, 0xEE);
    const Frame before = sentinel;
    EXPECT_EQ(pack_container(kControllerContainerId, eight, 3, sentinel), CodecStatus::kWrongMessage);
    EXPECT_EQ(sentinel, before);
    Frame small[1];
    EXPECT_EQ(pack_containers(kControllerContainerId, eight, 5, small, 1, count), CodecStatus::kWrongLength);
    const Frame stray[2] = {classic(0x110, 1), classic(0x101, 2)};  // a bench PDU in the controller's containers
    EXPECT_EQ(pack_containers(kControllerContainerId, stray, 2, out, kMaxContainerPages, count),
              CodecStatus::kWrongMessage);
    const Frame c_twice[2] = {classic(0x115, 1), classic(0x115, 2)};
    EXPECT_EQ(pack_containers(kControllerContainerId, c_twice, 2, out, kMaxContainerPages, count),
              CodecStatus::kWrongMessage);
}

// The page byte names a slot table: one the container lacks is refused as
// reserved bits, one it has but the CRC was not seeded for fails the CRC,
// and mask bits past page 1's two slots are refused even under a good CRC.
TEST(Container, PageByteRefusals) {
    const Frame pdus[1] = {classic(0x115, 0x41)};
    Frame good;
    ASSERT_EQ(pack_container(kControllerContainerId, pdus, 1, good), CodecStatus::kOk);
    Frame out[kContainerSlots];
    std::size_t n = 0;
    Frame f = good;
    f.data[42] = 2;  // no page 2
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);
    f.data[42] = 0;  // page 0's data ID does not match the CRC
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kBadCrc);
    f = good;
    f.data[40] |= 0x04;  // slot 2 of page 1 does not exist
    std::vector<std::uint8_t> crc_in = {0x17, 0xB2};
    crc_in.insert(crc_in.end(), f.data.begin(), f.data.begin() + 41);
    f.data[41] = crc8_bitwise(crc_in);
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);
    const Frame bench[1] = {classic(0x101, 1)};
    ASSERT_EQ(pack_container(kBenchContainerId, bench, 1, f), CodecStatus::kOk);
    f.data[42] = 1;  // the bench's container has one page
    EXPECT_EQ(unpack_container(f, out, kContainerSlots, n), CodecStatus::kReservedBitsSet);
    EXPECT_EQ(n, 0u);
}
