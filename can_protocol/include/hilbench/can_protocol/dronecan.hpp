#pragma once
// DroneCAN (UAVCAN v0): the transfer layer and the data types the bench
// needs to be a vehicle's ESCs and sensors. Portable like the rest of the
// codec: no heap, no exceptions, fixed buffers.
//
// Transport (the DroneCAN specification, "CAN bus transport layer"):
//  - 29-bit ids. A message: priority (bits 28-24), data type id (23-8),
//    service flag 0 (7), source node id (6-0). A service: priority, type id
//    (23-16), request flag (15), destination node id (14-8), service flag 1,
//    source node id.
//  - The last byte of every frame is the tail byte: start of transfer (7),
//    end of transfer (6), toggle (5), transfer id (4-0). The toggle is 0 in
//    the first frame and alternates.
//  - A transfer of more than 7 bytes is split into frames of 7 payload
//    bytes; its first frame starts with the transfer CRC (CRC-16-CCITT,
//    polynomial 0x1021, initial 0xFFFF, seeded with the data type
//    signature's 8 bytes, little-endian, then the payload), low byte first.
//  - Payload bits are written most significant first; a value of n bits is
//    first laid out little-endian, and its last, partial byte shifted up to
//    fill from the top (as libcanard's canardEncodeScalar does).
//  - A dynamic array that is a type's last field and whose elements are at
//    least 8 bits has no length prefix (tail array optimisation).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::can::dronecan {

// Stable codes: the receiver counts refused frames by them.
enum class Status : std::uint8_t {
    kOk = 0,
    kNotOurs = 1,          // not a DroneCAN transfer the receiver follows (not an error)
    kInProgress = 2,       // a frame of a multi-frame transfer, accepted
    kMissingStart = 3,     // a continuation with no transfer started
    kBadToggle = 4,        // the toggle bit does not alternate
    kBadTransferId = 5,    // a continuation of another transfer id
    kBadCrc = 6,           // the transfer CRC does not match
    kOverlong = 7,         // more payload than the receiver's buffer (or the type) holds
    kEmptyFrame = 8,       // no tail byte
    kBadPayload = 9,       // the payload is too short for its data type
    kNoRoom = 10,          // encode: the frames do not fit the caller's array
    kCount
};

// A data type: its id and its signature (from the DSDL).
struct DataType {
    std::uint16_t id;
    std::uint64_t signature;
};

inline constexpr DataType kRawCommand{1030, 0x217F5C87D7EC951DULL};
inline constexpr DataType kEscStatus{1034, 0xA9AF28AEA2FBB254ULL};
inline constexpr DataType kRawImu{1003, 0x8280632C40E574B5ULL};
inline constexpr DataType kMagneticFieldStrength2{1002, 0xB6AC0C442430297EULL};
inline constexpr DataType kStaticPressure{1028, 0xCDC7C43412BDC89AULL};
inline constexpr DataType kStaticTemperature{1029, 0x49272A6477D96271ULL};
inline constexpr DataType kFix2{1063, 0xCA41E7000F37435FULL};
inline constexpr DataType kArmingStatus{1100, 0x8700F375556A8003ULL};
inline constexpr DataType kNodeStatus{341, 0x0F0868D0C1A7C6F1ULL};
inline constexpr DataType kGetNodeInfo{1, 0xEE468A8121C46A9EULL};

struct MessageId {
    std::uint8_t priority = 16;  // 0 (highest) .. 31
    std::uint16_t type_id = 0;
    std::uint8_t source = 0;     // 1 .. 127
};
std::uint32_t message_can_id(const MessageId& m);
// false: not a message id (a service, or not extended).
bool parse_message_id(const Frame& f, MessageId& m);

struct ServiceId {
    std::uint8_t priority = 16;
    std::uint8_t type_id = 0;      // 0 .. 255
    bool request = true;           // false: a response
    std::uint8_t destination = 0;  // 1 .. 127
    std::uint8_t source = 0;       // 1 .. 127
};
std::uint32_t service_can_id(const ServiceId& s);
// false: not a service id (a message, or not extended).
bool parse_service_id(const Frame& f, ServiceId& s);

// CRC-16-CCITT over the signature (8 bytes, little-endian) and the payload.
std::uint16_t transfer_crc(std::uint64_t signature, const std::uint8_t* payload, std::size_t n);

inline constexpr std::size_t kMaxPayload = 384;  // bytes: the largest transfer the bench sends or follows (a NodeInfo with every array full: 377)
inline constexpr std::size_t kMaxFrames = (kMaxPayload + 2 + 6) / 7;

// One transfer into frames, all or nothing: kNoRoom (and n_frames 0) when
// max_frames cannot hold it, kOverlong past kMaxPayload.
Status encode_transfer(const MessageId& id, std::uint64_t signature, std::uint8_t transfer_id, const std::uint8_t* payload,
                       std::size_t n, Frame* frames, std::size_t max_frames, std::size_t& n_frames);
// The same for a service request or response (its own id layout).
Status encode_service_transfer(const ServiceId& id, std::uint64_t signature, std::uint8_t transfer_id,
                               const std::uint8_t* payload, std::size_t n, Frame* frames, std::size_t max_frames,
                               std::size_t& n_frames);

// Reassembles the transfers of one data type from one source at a time
// (the bench follows each data type of each node with its own receiver).
class Receiver {
public:
    Receiver(DataType type, std::uint8_t source) : type_(type), source_(source), from_(source) {}
    // A service's responses to node `destination`, from any node, one
    // transfer at a time: a start frame from another node replaces the
    // transfer in progress (source() says whose the last transfer was).
    static Receiver responses_to(DataType service, std::uint8_t destination) {
        Receiver r(service, 0);
        r.service_ = true;
        r.destination_ = destination;
        return r;
    }
    [[nodiscard]] std::uint8_t source() const { return from_; }
    // kOk: a whole transfer is in payload()/size(); kInProgress; kNotOurs
    // (another id); an error code otherwise, counted. A continuation of
    // another transfer id or with a repeated toggle is only set aside (a
    // duplicate frame must not cost the transfer); every other error drops
    // the transfer in progress.
    Status accept(const Frame& f);
    [[nodiscard]] const std::uint8_t* payload() const { return buf_.data(); }
    [[nodiscard]] std::size_t size() const { return size_; }
    [[nodiscard]] std::uint8_t transfer_id() const { return tid_; }
    [[nodiscard]] std::uint32_t errors(Status s) const { return errors_[static_cast<std::size_t>(s)]; }

private:
    Status refuse(Status s);
    Status ignore(Status s);
    // The frame's source, or false when the receiver does not follow it.
    bool follows(const Frame& f, std::uint8_t& source) const;
    DataType type_;
    std::uint8_t source_;
    bool service_ = false;
    std::uint8_t destination_ = 0;
    std::uint8_t from_ = 0;  // the source of the transfer in progress (or last completed)
    bool active_ = false;
    bool toggle_ = false;
    std::uint8_t tid_ = 0;
    std::uint16_t crc_ = 0;
    std::size_t size_ = 0;
    std::array<std::uint8_t, kMaxPayload> buf_{};
    std::array<std::uint32_t, static_cast<std::size_t>(Status::kCount)> errors_{};
};

// ---- the data types (each one field list, for encoding and decoding) ------

struct RawCommand {                  // uavcan.equipment.esc.RawCommand
    std::array<std::int16_t, 20> cmd{};  // -8192 .. 8191
    std::uint8_t n = 0;                  // commands used
};
struct EscStatus {                   // uavcan.equipment.esc.Status
    std::uint32_t error_count = 0;
    float voltage_V = 0, current_A = 0, temperature_K = 0;  // float16
    std::int32_t rpm = 0;                                    // int18
    std::uint8_t power_rating_pct = 0;                       // uint7
    std::uint8_t esc_index = 0;                              // uint5
};
struct RawImu {                      // uavcan.equipment.ahrs.RawIMU
    std::uint64_t timestamp_us = 0;  // uint56
    float integration_interval_s = 0;
    std::array<float, 3> rate_gyro_latest_radps{};       // float16
    std::array<float, 3> rate_gyro_integral_rad{};
    std::array<float, 3> accelerometer_latest_mps2{};    // float16
    std::array<float, 3> accelerometer_integral_mps{};
    std::array<float, 9> covariance{};                   // float16[<=9]
    std::uint8_t n_covariance = 0;
};
struct MagneticFieldStrength2 {      // uavcan.equipment.ahrs.MagneticFieldStrength2
    std::uint8_t sensor_id = 0;
    std::array<float, 3> field_ga{};  // float16
    std::array<float, 9> covariance{};
    std::uint8_t n_covariance = 0;
};
struct StaticPressure {              // uavcan.equipment.air_data.StaticPressure
    float pressure_Pa = 0;
    float variance_Pa2 = 0;  // float16
};
struct StaticTemperature {           // uavcan.equipment.air_data.StaticTemperature
    float temperature_K = 0;  // float16
    float variance_K2 = 0;    // float16
};
struct Fix2 {                        // uavcan.equipment.gnss.Fix2 (without ecef_position_velocity)
    std::uint64_t timestamp_us = 0, gnss_timestamp_us = 0;  // uint56
    std::uint8_t gnss_time_standard = 0;                    // uint3
    std::uint8_t num_leap_seconds = 0;
    std::int64_t longitude_deg_1e8 = 0, latitude_deg_1e8 = 0;  // int37
    std::int32_t height_ellipsoid_mm = 0, height_msl_mm = 0;   // int27
    std::array<float, 3> ned_velocity_mps{};
    std::uint8_t sats_used = 0;  // uint6
    std::uint8_t status = 0;     // uint2
    std::uint8_t mode = 0;       // uint4
    std::uint8_t sub_mode = 0;   // uint6
    std::array<float, 36> covariance{};  // float16[<=36]
    std::uint8_t n_covariance = 0;
    float pdop = 0;  // float16
};
struct ArmingStatus {                // uavcan.equipment.safety.ArmingStatus
    std::uint8_t status = 0;  // 0 disarmed, 255 fully armed
};
struct NodeStatus {                  // uavcan.protocol.NodeStatus
    std::uint32_t uptime_s = 0;
    std::uint8_t health = 0;    // uint2
    std::uint8_t mode = 0;      // uint3
    std::uint8_t sub_mode = 0;  // uint3
    std::uint16_t vendor_status = 0;
};
// uavcan.protocol.GetNodeInfo's response (its request is empty): the
// node's status, SoftwareVersion, HardwareVersion and name.
struct NodeInfo {
    NodeStatus status;
    std::uint8_t sw_major = 0, sw_minor = 0;
    std::uint8_t sw_optional_field_flags = 0;  // 1: vcs_commit set, 2: image_crc set
    std::uint32_t sw_vcs_commit = 0;
    std::uint64_t sw_image_crc = 0;
    std::uint8_t hw_major = 0, hw_minor = 0;
    std::array<std::uint8_t, 16> hw_unique_id{};
    std::array<std::uint8_t, 255> hw_certificate{};  // uint8[<=255]
    std::uint8_t n_hw_certificate = 0;
    std::array<char, 80> name{};  // uint8[<=80], the tail array: reverse-domain, e.g. org.hilbench.esc
    std::uint8_t n_name = 0;
};

// Serialise into out (at most cap bytes), all or nothing: kOk and the
// payload's length in n (0 is a valid length: a RawCommand with no
// command), or kNoRoom and n 0. Values beyond a field's range saturate, as
// DSDL's default cast mode says (float16 beyond +-65504 becomes +-65504).
Status encode(const RawCommand& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const EscStatus& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const RawImu& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const MagneticFieldStrength2& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const StaticPressure& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const StaticTemperature& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const Fix2& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const ArmingStatus& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const NodeStatus& m, std::uint8_t* out, std::size_t cap, std::size_t& n);
Status encode(const NodeInfo& m, std::uint8_t* out, std::size_t cap, std::size_t& n);

// Deserialise: kOk, kBadPayload (too short), kOverlong (more than the type holds).
Status decode(const std::uint8_t* in, std::size_t n, RawCommand& m);
Status decode(const std::uint8_t* in, std::size_t n, EscStatus& m);
Status decode(const std::uint8_t* in, std::size_t n, RawImu& m);
Status decode(const std::uint8_t* in, std::size_t n, MagneticFieldStrength2& m);
Status decode(const std::uint8_t* in, std::size_t n, StaticPressure& m);
Status decode(const std::uint8_t* in, std::size_t n, StaticTemperature& m);
Status decode(const std::uint8_t* in, std::size_t n, Fix2& m);
Status decode(const std::uint8_t* in, std::size_t n, ArmingStatus& m);
Status decode(const std::uint8_t* in, std::size_t n, NodeStatus& m);
Status decode(const std::uint8_t* in, std::size_t n, NodeInfo& m);

// IEEE 754 binary16, round to nearest even; saturating: finite values past
// the largest half become it (NaN and infinities stay).
std::uint16_t float_to_half(float v);
float half_to_float(std::uint16_t h);

}  // namespace hilbench::can::dronecan

namespace hilbench::can::dronecan {

// The vehicle the bench plays, and the node ids and priorities it uses by
// default (docs/dronecan.md's message map; a scenario's dronecan block
// changes the ids). The priorities are those of the autopilots'
// publishers: RawCommand at the highest, the sensors above the node's
// housekeeping.
inline constexpr std::uint8_t kDefaultControllerNode = 10;  // ArduPilot's default flight-controller node id
inline constexpr std::uint8_t kDefaultEscNodeFirst = 60;    // ESC i is node kDefaultEscNodeFirst + i
inline constexpr std::uint8_t kDefaultImuNode = 46;
inline constexpr std::uint8_t kDefaultMagNode = 42;
inline constexpr std::uint8_t kDefaultGnssNode = 43;
inline constexpr std::uint8_t kDefaultBaroNode = 44;
inline constexpr std::uint8_t kPriorityRawCommand = 0;
inline constexpr std::uint8_t kPriorityRawImu = 8;
inline constexpr std::uint8_t kPriorityEscStatus = 16;
inline constexpr std::uint8_t kPriorityArmingStatus = 16;
inline constexpr std::uint8_t kPriorityAirData = 20;  // mag, pressure, temperature
inline constexpr std::uint8_t kPriorityFix2 = 24;
inline constexpr std::uint8_t kPriorityNodeStatus = 24;
// RawCommand's full scale: 8191 is full throttle (esc/RawCommand.uavcan).
inline constexpr int kRawCommandMax = 8191;
inline constexpr int kRawCommandMin = -8192;
// NodeStatus health and mode values (protocol/NodeStatus.uavcan).
inline constexpr std::uint8_t kHealthOk = 0, kHealthWarning = 1, kHealthError = 2, kHealthCritical = 3;
inline constexpr std::uint8_t kModeOperational = 0, kModeInitialization = 1;
inline constexpr std::uint8_t kArmingDisarmed = 0, kArmingFullyArmed = 255;

// One message into its frames: the payload serialised, then split; all or
// nothing (n_frames 0 unless kOk).
template <class M>
Status encode_message(const MessageId& id, DataType type, std::uint8_t transfer_id, const M& m, Frame* frames,
                      std::size_t max_frames, std::size_t& n_frames) {
    n_frames = 0;
    std::uint8_t payload[kMaxPayload];
    std::size_t n = 0;
    const Status st = encode(m, payload, sizeof payload, n);
    if (st != Status::kOk) return st;
    return encode_transfer(id, type.signature, transfer_id, payload, n, frames, max_frames, n_frames);
}

}  // namespace hilbench::can::dronecan
