// The DroneCAN codec against transfers encoded by an independent
// implementation (pydronecan 1.0.x: tests/can_protocol/data/
// dronecan_golden.json, with every field value): every frame reassembles
// and decodes into the listed values, and those values encode back into
// the same bytes. Malformed transfers are refused with their stable codes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hilbench/can_protocol/dronecan.hpp"

using namespace hilbench::can;
using nlohmann::json;
namespace dc = hilbench::can::dronecan;

namespace {

// A float16 field holds the nearest half: within half its spacing.
constexpr double kHalfRelTol = 1.0 / 2048;
constexpr double kFloatRelTol = 1e-7;  // float32 fields

json golden() {
    std::ifstream f(HILBENCH_DRONECAN_GOLDEN);
    return json::parse(f);
}

std::vector<Frame> frames_of(const json& t) {
    std::vector<Frame> out;
    for (const auto& fj : t["frames"]) {
        Frame f;
        f.id = static_cast<std::uint32_t>(std::stoul(fj["can_id"].get<std::string>(), nullptr, 16));
        f.extended = fj["extended"].get<bool>();
        const std::string hex = fj["data"].get<std::string>();
        f.len = static_cast<std::uint8_t>(hex.size() / 2);
        for (std::size_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
        out.push_back(f);
    }
    return out;
}

dc::DataType type_of(const std::string& name) {
    if (name == "uavcan.equipment.esc.RawCommand") return dc::kRawCommand;
    if (name == "uavcan.equipment.esc.Status") return dc::kEscStatus;
    if (name == "uavcan.equipment.ahrs.RawIMU") return dc::kRawImu;
    if (name == "uavcan.equipment.ahrs.MagneticFieldStrength2") return dc::kMagneticFieldStrength2;
    if (name == "uavcan.equipment.air_data.StaticPressure") return dc::kStaticPressure;
    if (name == "uavcan.equipment.air_data.StaticTemperature") return dc::kStaticTemperature;
    if (name == "uavcan.equipment.gnss.Fix2") return dc::kFix2;
    if (name == "uavcan.equipment.safety.ArmingStatus") return dc::kArmingStatus;
    if (name == "uavcan.protocol.NodeStatus") return dc::kNodeStatus;
    return {0, 0};
}

// Reassembles a golden transfer's frames; the payload.
std::vector<std::uint8_t> reassemble(const json& t) {
    const auto frames = frames_of(t);
    dc::Receiver rx(type_of(t["type"]), t["source_node_id"].get<std::uint8_t>());
    dc::Status st = dc::Status::kNotOurs;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        st = rx.accept(frames[i]);
        EXPECT_EQ(st, i + 1 == frames.size() ? dc::Status::kOk : dc::Status::kInProgress) << t["type"] << " frame " << i;
    }
    EXPECT_EQ(rx.transfer_id(), t["transfer_id"].get<int>());
    return {rx.payload(), rx.payload() + rx.size()};
}

void near_half(float got_f, double want, const std::string& what) {
    const auto got = static_cast<double>(got_f);
    EXPECT_NEAR(got, want, std::max(1e-7, std::fabs(want) * kHalfRelTol)) << what;
}
void near_float(float got_f, double want, const std::string& what) {
    const auto got = static_cast<double>(got_f);
    EXPECT_NEAR(got, want, std::max(1e-12, std::fabs(want) * kFloatRelTol)) << what;
}
template <class A>
void near_half3(const A& got, const json& want, const std::string& what) {
    for (std::size_t i = 0; i < 3; ++i) near_half(got[i], want[i].get<double>(), what + "[" + std::to_string(i) + "]");
}
template <class A>
void near_float3(const A& got, const json& want, const std::string& what) {
    for (std::size_t i = 0; i < 3; ++i) near_float(got[i], want[i].get<double>(), what + "[" + std::to_string(i) + "]");
}

// Encodes m as a transfer with t's ids and compares the frames byte for byte.
template <class M>
void encodes_back(const M& m, const json& t) {
    std::uint8_t payload[dc::kMaxPayload];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode(m, payload, sizeof payload, n), dc::Status::kOk) << t["type"];
    dc::MessageId id{t["priority"].get<std::uint8_t>(), type_of(t["type"]).id, t["source_node_id"].get<std::uint8_t>()};
    Frame out[dc::kMaxFrames];
    std::size_t n_frames = 0;
    ASSERT_EQ(dc::encode_transfer(id, type_of(t["type"]).signature, t["transfer_id"].get<std::uint8_t>(), payload, n, out,
                                  dc::kMaxFrames, n_frames),
              dc::Status::kOk);
    const auto want = frames_of(t);
    ASSERT_EQ(n_frames, want.size()) << t["type"];
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(out[i] == want[i]) << t["type"] << " frame " << i;
}

void check_raw_command(const json& t, const std::vector<std::uint8_t>& p) {
    dc::RawCommand m;
    ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
    const auto& cmd = t["fields"]["cmd"];
    ASSERT_EQ(m.n, cmd.size());
    for (std::size_t i = 0; i < cmd.size(); ++i) EXPECT_EQ(m.cmd[i], cmd[i].get<int>());
    encodes_back(m, t);
}

void check_esc_status(const json& t, const std::vector<std::uint8_t>& p) {
    dc::EscStatus m;
    ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
    const auto& f = t["fields"];
    EXPECT_EQ(m.error_count, f["error_count"].get<std::uint32_t>());
    near_half(m.voltage_V, f["voltage"].get<double>(), "voltage");
    near_half(m.current_A, f["current"].get<double>(), "current");
    near_half(m.temperature_K, f["temperature"].get<double>(), "temperature");
    EXPECT_EQ(m.rpm, f["rpm"].get<int>());
    EXPECT_EQ(m.power_rating_pct, f["power_rating_pct"].get<int>());
    EXPECT_EQ(m.esc_index, f["esc_index"].get<int>());
    encodes_back(m, t);
}

void check_raw_imu(const json& t, const std::vector<std::uint8_t>& p) {
    dc::RawImu m;
    ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
    const auto& f = t["fields"];
    near_float(m.integration_interval_s, f["integration_interval"].get<double>(), "integration_interval");
    near_half3(m.rate_gyro_latest_radps, f["rate_gyro_latest"], "rate_gyro_latest");
    near_float3(m.rate_gyro_integral_rad, f["rate_gyro_integral"], "rate_gyro_integral");
    near_half3(m.accelerometer_latest_mps2, f["accelerometer_latest"], "accelerometer_latest");
    near_float3(m.accelerometer_integral_mps, f["accelerometer_integral"], "accelerometer_integral");
    EXPECT_EQ(m.n_covariance, 0);
    encodes_back(m, t);
}

void check_fix2(const json& t, const std::vector<std::uint8_t>& p) {
    dc::Fix2 m;
    ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
    const auto& f = t["fields"];
    EXPECT_EQ(m.latitude_deg_1e8, f["latitude_deg_1e8"].get<std::int64_t>());
    EXPECT_EQ(m.longitude_deg_1e8, f["longitude_deg_1e8"].get<std::int64_t>());
    EXPECT_EQ(m.height_msl_mm, f["height_msl_mm"].get<int>());
    EXPECT_EQ(m.height_ellipsoid_mm, f["height_ellipsoid_mm"].get<int>());
    near_float3(m.ned_velocity_mps, f["ned_velocity"], "ned_velocity");
    EXPECT_EQ(m.sats_used, f["sats_used"].get<int>());
    EXPECT_EQ(m.status, f["status"].get<int>());
    ASSERT_EQ(m.n_covariance, f["covariance"].size());
    for (std::size_t i = 0; i < m.n_covariance; ++i) near_half(m.covariance[i], f["covariance"][i].get<double>(), "covariance");
    encodes_back(m, t);
}

void check_small(const std::string& type, const json& t, const std::vector<std::uint8_t>& p) {
    const auto& f = t["fields"];
    if (type == "uavcan.equipment.ahrs.MagneticFieldStrength2") {
        dc::MagneticFieldStrength2 m;
        ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
        EXPECT_EQ(m.sensor_id, f["sensor_id"].get<int>());
        near_half3(m.field_ga, f["magnetic_field_ga"], "magnetic_field_ga");
        encodes_back(m, t);
    } else if (type == "uavcan.equipment.air_data.StaticPressure") {
        dc::StaticPressure m;
        ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
        near_float(m.pressure_Pa, f["static_pressure"].get<double>(), "static_pressure");
        near_half(m.variance_Pa2, f["static_pressure_variance"].get<double>(), "variance");
        encodes_back(m, t);
    } else if (type == "uavcan.equipment.air_data.StaticTemperature") {
        dc::StaticTemperature m;
        ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
        near_half(m.temperature_K, f["static_temperature"].get<double>(), "static_temperature");
        near_half(m.variance_K2, f["static_temperature_variance"].get<double>(), "variance");
        encodes_back(m, t);
    } else if (type == "uavcan.equipment.safety.ArmingStatus") {
        dc::ArmingStatus m;
        ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
        EXPECT_EQ(m.status, f["status"].get<int>());
        encodes_back(m, t);
    } else if (type == "uavcan.protocol.NodeStatus") {
        dc::NodeStatus m;
        ASSERT_EQ(dc::decode(p.data(), p.size(), m), dc::Status::kOk);
        EXPECT_EQ(m.uptime_s, f["uptime_sec"].get<std::uint32_t>());
        EXPECT_EQ(m.health, f["health"].get<int>());
        EXPECT_EQ(m.mode, f["mode"].get<int>());
        EXPECT_EQ(m.sub_mode, f["sub_mode"].get<int>());
        EXPECT_EQ(m.vendor_status, f["vendor_specific_status_code"].get<int>());
        encodes_back(m, t);
    } else {
        ADD_FAILURE() << "no check for " << type;
    }
}

}  // namespace

TEST(DroneCan, EveryGoldenTransferDecodesAndEncodesBack) {
    const json g = golden();
    int transfers = 0, frames = 0;
    for (const auto& t : g["transfers"]) {
        const std::string type = t["type"];
        SCOPED_TRACE(type);
        const auto p = reassemble(t);
        if (type == "uavcan.equipment.esc.RawCommand") check_raw_command(t, p);
        else if (type == "uavcan.equipment.esc.Status") check_esc_status(t, p);
        else if (type == "uavcan.equipment.ahrs.RawIMU") check_raw_imu(t, p);
        else if (type == "uavcan.equipment.gnss.Fix2") check_fix2(t, p);
        else check_small(type, t, p);
        ++transfers;
        frames += static_cast<int>(t["frames"].size());
    }
    EXPECT_EQ(transfers, 11);
    EXPECT_EQ(frames, 30);
}

TEST(DroneCan, TheDataTypesAreTheGoldenFilesIdsAndSignatures) {
    const json g = golden();
    for (const auto& [name, d] : g["data_types"].items()) {
        if (name == "uavcan.protocol.GetNodeInfo") {
            EXPECT_EQ(dc::kGetNodeInfo.id, d["dtid"].get<int>());
            EXPECT_EQ(dc::kGetNodeInfo.signature, std::stoull(d["signature"].get<std::string>(), nullptr, 16));
            continue;
        }
        const dc::DataType t = type_of(name);
        EXPECT_EQ(t.id, d["dtid"].get<int>()) << name;
        EXPECT_EQ(t.signature, std::stoull(d["signature"].get<std::string>(), nullptr, 16)) << name;
    }
}

namespace {

// The golden esc.Status transfer (3 frames), for planting faults in.
std::vector<Frame> status_frames() {
    const json g = golden();
    for (const auto& t : g["transfers"]) {
        if (t["type"] == "uavcan.equipment.esc.Status") return frames_of(t);
    }
    return {};
}

}  // namespace

TEST(DroneCan, MalformedTransfersAreRefusedWithTheirCodes) {
    const auto good = status_frames();
    ASSERT_EQ(good.size(), 3U);
    {  // a continuation without its start
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(good[1]), dc::Status::kMissingStart);
        EXPECT_EQ(rx.errors(dc::Status::kMissingStart), 1U);
    }
    {  // the middle frame lost: the last one's toggle does not alternate, and
       // the transfer never completes; the next start replaces it
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(good[0]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(good[2]), dc::Status::kBadToggle);
        EXPECT_EQ(rx.accept(good[2]), dc::Status::kBadToggle);
        EXPECT_EQ(rx.errors(dc::Status::kBadToggle), 2U);
        EXPECT_EQ(rx.accept(good[0]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(good[1]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(good[2]), dc::Status::kOk);
    }
    {  // a frame repeated (a retransmission): set aside, the transfer completes
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(good[0]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(good[1]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(good[1]), dc::Status::kBadToggle);
        EXPECT_EQ(rx.accept(good[2]), dc::Status::kOk);
        EXPECT_EQ(rx.errors(dc::Status::kBadToggle), 1U);
    }
    {  // a payload bit flipped: the CRC does not match
        auto bad = good;
        bad[1].data[3] ^= 0x10;
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(bad[0]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(bad[1]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(bad[2]), dc::Status::kBadCrc);
        EXPECT_EQ(rx.errors(dc::Status::kBadCrc), 1U);
    }
    {  // a continuation of another transfer id
        auto bad = good;
        bad[1].data[bad[1].len - 1] = static_cast<std::uint8_t>((bad[1].data[bad[1].len - 1] & 0xE0U) | 8U);
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(bad[0]), dc::Status::kInProgress);
        EXPECT_EQ(rx.accept(bad[1]), dc::Status::kBadTransferId);
    }
    {  // overlong: continuations past the buffer
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(good[0]), dc::Status::kInProgress);
        Frame more = good[1];
        dc::Status st = dc::Status::kInProgress;
        bool toggle = true;
        for (int i = 0; i < 60 && st == dc::Status::kInProgress; ++i, toggle = !toggle) {
            more.data[more.len - 1] = static_cast<std::uint8_t>((toggle ? 0x20U : 0U) | 7U);
            st = rx.accept(more);
        }
        EXPECT_EQ(st, dc::Status::kOverlong);
    }
    {  // another node's, another type's, a standard frame: not ours, not errors
        dc::Receiver rx(dc::kEscStatus, 61);
        EXPECT_EQ(rx.accept(good[0]), dc::Status::kNotOurs);
        Frame std_frame = good[0];
        std_frame.extended = false;
        dc::Receiver rx2(dc::kEscStatus, 60);
        EXPECT_EQ(rx2.accept(std_frame), dc::Status::kNotOurs);
        EXPECT_EQ(rx2.errors(dc::Status::kNotOurs), 0U);
    }
    {  // a start frame with the toggle set
        auto bad = good;
        bad[0].data[bad[0].len - 1] |= 0x20U;
        dc::Receiver rx(dc::kEscStatus, 60);
        EXPECT_EQ(rx.accept(bad[0]), dc::Status::kBadToggle);
    }
}

TEST(DroneCan, EncodingIsAllOrNothing) {
    dc::EscStatus m;
    std::uint8_t payload[32];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode(m, payload, sizeof payload, n), dc::Status::kOk);
    ASSERT_EQ(n, 14U);
    std::size_t short_n = 9;
    EXPECT_EQ(dc::encode(m, payload, 13, short_n), dc::Status::kNoRoom);  // does not fit: nothing
    EXPECT_EQ(short_n, 0U);
    dc::RawCommand none;  // no command: a valid, empty payload
    std::size_t none_n = 9;
    EXPECT_EQ(dc::encode(none, payload, sizeof payload, none_n), dc::Status::kOk);
    EXPECT_EQ(none_n, 0U);
    Frame out[3];
    std::size_t n_frames = 9;
    EXPECT_EQ(dc::encode_transfer({16, dc::kEscStatus.id, 60}, dc::kEscStatus.signature, 0, payload, n, out, 2, n_frames),
              dc::Status::kNoRoom);
    EXPECT_EQ(n_frames, 0U);
    std::uint8_t big[dc::kMaxPayload + 1] = {};
    Frame many[dc::kMaxFrames + 1];
    EXPECT_EQ(dc::encode_transfer({16, 1, 1}, 0, 0, big, sizeof big, many, dc::kMaxFrames + 1, n_frames), dc::Status::kOverlong);
}

TEST(DroneCan, ValuesSaturateAsDsdlSays) {
    dc::RawCommand m;
    m.n = 2;
    m.cmd[0] = 9000;    // past int14: 8191
    m.cmd[1] = -12000;  // -8192
    std::uint8_t p[8];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode(m, p, sizeof p, n), dc::Status::kOk);
    dc::RawCommand back;
    ASSERT_EQ(dc::decode(p, n, back), dc::Status::kOk);
    EXPECT_EQ(back.cmd[0], 8191);
    EXPECT_EQ(back.cmd[1], -8192);
    // float16: past 65504 it is 65504; NaN and infinities stay; subnormals round.
    EXPECT_EQ(dc::half_to_float(dc::float_to_half(1e6F)), 65504.0F);
    EXPECT_EQ(dc::half_to_float(dc::float_to_half(-1e6F)), -65504.0F);
    EXPECT_TRUE(std::isnan(dc::half_to_float(dc::float_to_half(std::nanf("")))));
    EXPECT_TRUE(std::isinf(dc::half_to_float(dc::float_to_half(INFINITY))));
    EXPECT_EQ(dc::float_to_half(1.0F), 0x3C00U);
    EXPECT_EQ(dc::float_to_half(-2.0F), 0xC000U);
    EXPECT_EQ(dc::float_to_half(5.9604645e-08F), 0x0001U);  // the smallest subnormal
    EXPECT_EQ(dc::float_to_half(65504.0F), 0x7BFFU);
    EXPECT_EQ(dc::float_to_half(1.0009765625F), 0x3C01U);
    EXPECT_EQ(dc::float_to_half(1.00048828125F), 0x3C00U);  // a tie rounds to even
    EXPECT_EQ(dc::float_to_half(1.00146484375F), 0x3C02U);  // a tie rounds to even (up)
}

// GetNodeInfo is not among the golden transfers: its bytes below are laid
// out by hand from the DSDL (protocol/1.GetNodeInfo.uavcan, NodeStatus,
// SoftwareVersion, HardwareVersion), not by the encoder.
TEST(DroneCan, GetNodeInfoResponseHasTheDsdlLayout) {
    dc::NodeInfo m;
    m.status.uptime_s = 1;
    m.status.health = 1;  // WARNING: the top two bits of the fifth byte
    m.status.vendor_status = 0x1234;
    m.sw_major = 1;
    m.sw_minor = 2;
    m.sw_vcs_commit = 0xDEADBEEF;
    m.sw_image_crc = 0x0102030405060708ULL;
    m.hw_major = 3;
    m.hw_minor = 4;
    for (std::size_t i = 0; i < 16; ++i) m.hw_unique_id[i] = static_cast<std::uint8_t>(0x10 + i);
    m.name[0] = 'a';
    m.name[1] = 'b';
    m.n_name = 2;
    const std::vector<std::uint8_t> want = {
        0x01, 0x00, 0x00, 0x00, 0x40, 0x34, 0x12,                    // NodeStatus: uptime, health|mode|sub_mode, vendor
        0x01, 0x02, 0x00, 0xEF, 0xBE, 0xAD, 0xDE,                    // SoftwareVersion: major, minor, flags, vcs_commit
        0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,              // image_crc
        0x03, 0x04,                                                  // HardwareVersion: major, minor
        0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18, 0x19,  // unique_id
        0x1A, 0x1B, 0x1C, 0x1D, 0x1E, 0x1F,                          //
        0x00,                                                        // certificate: its length, 0
        0x61, 0x62};                                                 // name, the tail array: "ab"
    std::uint8_t out[dc::kMaxPayload];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode(m, out, sizeof out, n), dc::Status::kOk);
    EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), want);
    dc::NodeInfo back;
    ASSERT_EQ(dc::decode(want.data(), want.size(), back), dc::Status::kOk);
    EXPECT_EQ(back.status.uptime_s, 1U);
    EXPECT_EQ(back.status.health, 1);
    EXPECT_EQ(back.status.vendor_status, 0x1234);
    EXPECT_EQ(back.sw_vcs_commit, 0xDEADBEEFU);
    EXPECT_EQ(back.sw_image_crc, 0x0102030405060708ULL);
    EXPECT_EQ(back.hw_unique_id[15], 0x1F);
    ASSERT_EQ(back.n_name, 2);
    EXPECT_EQ(std::string(back.name.data(), back.n_name), "ab");
    // Too short for its fixed part: refused.
    EXPECT_EQ(dc::decode(want.data(), 20, back), dc::Status::kBadPayload);
}

TEST(DroneCan, ServiceIdsHaveTheirOwnLayout) {
    // priority 30, service type 1, a response (bit 15 clear), to node 10,
    // the service bit (7), from node 60: 0x1E000000 | 0x10000 | 0xA00 | 0x80 | 0x3C.
    const dc::ServiceId id{30, 1, false, 10, 60};
    EXPECT_EQ(dc::service_can_id(id), 0x1E010ABCU);
    Frame f;
    f.id = 0x1E010ABCU;
    f.extended = true;
    dc::ServiceId back;
    ASSERT_TRUE(dc::parse_service_id(f, back));
    EXPECT_EQ(back.priority, 30);
    EXPECT_EQ(back.type_id, 1);
    EXPECT_FALSE(back.request);
    EXPECT_EQ(back.destination, 10);
    EXPECT_EQ(back.source, 60);
    dc::MessageId m;
    EXPECT_FALSE(dc::parse_message_id(f, m));  // a service is not a message
    f.id = 0x1E018ABCU;                        // the request bit
    ASSERT_TRUE(dc::parse_service_id(f, back));
    EXPECT_TRUE(back.request);
    // A request's empty payload is one frame: the tail byte alone.
    Frame frames[2];
    std::size_t n = 0;
    ASSERT_EQ(dc::encode_service_transfer(dc::ServiceId{30, 1, true, 60, 10}, dc::kGetNodeInfo.signature, 5, nullptr, 0,
                                          frames, 2, n),
              dc::Status::kOk);
    ASSERT_EQ(n, 1U);
    EXPECT_EQ(frames[0].len, 1);
    EXPECT_EQ(frames[0].data[0], 0xC5);  // start, end, toggle 0, transfer id 5
    EXPECT_EQ(frames[0].id, 0x1E01BC8AU);
}
