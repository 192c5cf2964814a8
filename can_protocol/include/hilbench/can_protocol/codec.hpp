#pragma once
// The bench protocol codec (portable: no heap, exceptions, RTTI or OS headers;
// firmware can include it). can_protocol/hilbench.dbc is the source of truth;
// the message table in messages.cpp mirrors it and a test compares every
// signal against the DBC.
//
// Every message is a classic CAN 2.0 frame: 11-bit ID, 8 bytes, little-endian
// (Intel) fixed-point signals. Byte 0 is a CRC-8 SAE J1850 over the message's
// 16-bit E2E data ID (low byte, high byte) and payload bytes 1..7; bits 8..11
// are a 4-bit alive counter. A frame on another message's ID fails the CRC,
// because its data ID differs (masquerade).
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "hilbench/can_protocol/crc8.hpp"
#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::can {

// Stable error codes: their numbers are part of the protocol documentation
// (docs/protocol.md) and are logged by the bench. Never renumber.
enum class CodecStatus : std::uint8_t {
    kOk = 0,
    kNotOurFrame = 1,       // ID not in the protocol (or extended): not an error, ignore it
    kWrongLength = 2,       // DLC is not 8, or a CAN FD frame where classic is expected
    kBadCrc = 3,            // CRC mismatch: corruption or masquerade
    kCounterRepeat = 4,     // same alive counter as the last accepted frame
    kCounterJump = 5,       // counter advanced by more than the allowed gap (loss or reorder)
    kValueOutOfRange = 6,   // a decoded or to-be-encoded signal lies outside its DBC [min, max]
    kReservedBitsSet = 7,   // bits the DBC does not define are not zero
    kNonFinite = 8,         // encode: NaN or infinity given
    kWrongMessage = 9,      // typed decode: the frame is a different protocol message
    kTimeout = 10,          // E2E: no valid frame within the message's timeout
};

const char* to_string(CodecStatus s) noexcept;

enum class Node : std::uint8_t { kBench, kController };

namespace detail {
// constexpr floor and ceil to an integer, for the tables' derived fields
// (std::floor and std::ceil are not constexpr in C++20). Exact for |x| < 2^63:
// the cast truncates toward zero, and a double past 2^53 is an integer.
constexpr std::int64_t floor_to_int(double x) {
    const auto i = static_cast<std::int64_t>(x);
    return static_cast<double>(i) > x ? i - 1 : i;
}
constexpr std::int64_t ceil_to_int(double x) {
    const auto i = static_cast<std::int64_t>(x);
    return static_cast<double>(i) < x ? i + 1 : i;
}
// llround for the encoder, without the library call (it ran for every
// signal of every frame): the same result for every finite |x| < 2^63. The
// fraction x - t is exact, so ties round away from zero as llround's do.
constexpr std::int64_t round_half_away(double x) {
    const auto t = static_cast<std::int64_t>(x);  // toward zero
    const double frac = x - static_cast<double>(t);
    if (frac >= 0.5) return t + 1;
    if (frac <= -0.5) return t - 1;
    return t;
}
constexpr std::uint64_t field_mask(std::uint8_t start_bit, std::uint8_t length) {
    return (length >= 64 ? ~0ull : ((1ull << length) - 1)) << start_bit;
}
}  // namespace detail

struct SignalDef {
    const char* name;
    std::uint8_t start_bit;  // Intel (little-endian) start bit = LSB position
    std::uint8_t length;     // bits
    bool is_signed;
    double factor;
    double offset;
    double min;  // physical range, as in the DBC
    double max;
    const char* unit;
    // The raw value with every bit set means "no value here" (a motor slot
    // past the airframe's last rotor, the DBC's value table "no_rotor"):
    // it decodes as NaN and NaN encodes to it, instead of kNonFinite and
    // kValueOutOfRange.
    bool has_none = false;
    // Derived from the fields above when the table is built, not written in
    // it (the codec needs them for every signal of every frame): the raw
    // integer limits equivalent to the physical [min, max], with a small
    // slack for the binary representation of decimal factors (e.g. 0.0001),
    // and the bits the signal occupies.
    std::int64_t raw_min = detail::ceil_to_int((min - offset) / factor - 1e-9);
    std::int64_t raw_max = detail::floor_to_int((max - offset) / factor + 1e-9);
    std::uint64_t mask = detail::field_mask(start_bit, length);
};

namespace detail {
// CRC-8/SAE-J1850 (crc8.hpp) of the E2E data ID's two bytes, low first,
// from the initial value: where every frame's E2E CRC starts (constexpr,
// for the table; crc8.cpp's table-driven update continues it).
constexpr std::uint8_t e2e_crc_seed(std::uint16_t data_id) {
    std::uint8_t c = kCrc8J1850Init;
    for (const std::uint8_t byte : {static_cast<std::uint8_t>(data_id & 0xFFu), static_cast<std::uint8_t>(data_id >> 8)}) {
        c = crc8_j1850_shift8(static_cast<std::uint8_t>(c ^ byte));
    }
    return c;
}
constexpr std::uint64_t defined_bits(const SignalDef* signals, std::uint8_t count) {
    std::uint64_t m = 0;
    for (std::uint8_t i = 0; i < count; ++i) m |= signals[i].mask;
    return m;
}
}  // namespace detail

struct MessageDef {
    const char* name;
    std::uint32_t id;
    std::uint8_t dlc;
    std::uint16_t data_id;   // E2E data ID (DBC attribute E2EDataID)
    std::uint16_t cycle_ms;  // nominal cycle (DBC GenMsgCycleTime); the bench may run faster
    Node sender;
    const SignalDef* signals;  // [0] = CRC, [1] = counter, then the application signals
    std::uint8_t signal_count;
    // Derived: every bit some signal occupies (the rest must be zero), and
    // the E2E CRC's state after the data ID (the same for every frame).
    std::uint64_t defined_bits = detail::defined_bits(signals, signal_count);
    std::uint8_t e2e_crc_seed = detail::e2e_crc_seed(data_id);
};

// Indices into the message table.
enum class Msg : std::uint8_t {
    kBenchSync = 0,
    kBenchAttitude,
    kBenchRates,
    kBenchSetpoint,
    kBenchRateSetpoint,
    kCtrlMotorsA,
    kCtrlMotorsB,
    kCtrlStatus,
    kCtrlDob,
    kCtrlAutotune,
    kCtrlMotorsC,
    kCtrlMotorsD,
};
inline constexpr std::size_t kMessageCount = 12;

// Motor commands travel three to a frame: CTRL_MOTORS_A (motors 1-3), B
// (4-6), C (7-9) and D (10-12). An airframe of n rotors sends the first
// motor_frames(n) of them; the slots past rotor n carry the no_rotor value.
inline constexpr int kMotorsPerFrame = 3;
inline constexpr int kMaxMotorFrames = 4;
inline constexpr int kMaxMotorCommands = kMotorsPerFrame * kMaxMotorFrames;
constexpr int motor_frames(int rotors) noexcept { return (rotors + kMotorsPerFrame - 1) / kMotorsPerFrame; }
// The message of motor frame g (0: A ... 3: D), and the frame a message is
// (-1 for a message that carries no motor commands).
constexpr Msg motor_message(int g) noexcept {
    return g == 0 ? Msg::kCtrlMotorsA : g == 1 ? Msg::kCtrlMotorsB : g == 2 ? Msg::kCtrlMotorsC : Msg::kCtrlMotorsD;
}
constexpr int motor_frame_of(Msg m) noexcept {
    return m == Msg::kCtrlMotorsA ? 0 : m == Msg::kCtrlMotorsB ? 1 : m == Msg::kCtrlMotorsC ? 2 : m == Msg::kCtrlMotorsD ? 3 : -1;
}

// ID groups: the bench sends 0x100-0x107, the controller 0x110-0x117. One
// kernel filter (id, mask) per side selects the other side's group.
inline constexpr std::uint32_t kBenchIdBase = 0x100;
inline constexpr std::uint32_t kControllerIdBase = 0x110;
inline constexpr std::uint32_t kIdGroupMask = 0x7F8;
inline constexpr std::size_t kMaxAppSignals = 4;

const MessageDef& message(Msg m) noexcept;
const MessageDef* messages() noexcept;  // kMessageCount entries
// The message with this standard ID, or nullptr ("not our frame").
const MessageDef* find_message(std::uint32_t id, bool extended) noexcept;

// Application signals (everything after CRC and counter) as physical values.
struct Decoded {
    const MessageDef* def = nullptr;
    std::uint8_t counter = 0;
    double values[kMaxAppSignals]{};
    std::uint8_t value_count = 0;
};

// All-or-nothing: either every signal is finite and in range and `out` is
// written completely, or `out` is left untouched and the error returned.
CodecStatus encode(const MessageDef& def, const double* values, std::size_t value_count, std::uint8_t counter,
                   Frame& out) noexcept;
// Checks ID, length, CRC, reserved bits and ranges; counter checks are the
// E2E receiver's job (e2e.hpp), since they need history.
CodecStatus decode(const Frame& frame, Decoded& out) noexcept;

// CRC of a frame's payload under a message's data ID (byte 0 excluded).
std::uint8_t e2e_crc(const MessageDef& def, const std::uint8_t* payload8) noexcept;

// ---- typed views ------------------------------------------------------------
// kRate: the inner loop alone tracks BENCH_RATE_SETPOINT (paper Figs. 3-5).
enum class Mode : std::uint8_t { kIdle = 0, kRun = 1, kRelayAutotune = 2, kDisarm = 3, kRate = 4 };
enum class AutotuneState : std::uint8_t { kRunning = 0, kDone = 1, kFailed = 2 };

enum FaultFlag : std::uint8_t {
    kFaultInputNonFinite = 1u << 0,
    kFaultInputStale = 1u << 1,
    kFaultInputOutOfRange = 1u << 2,
    kFaultFailsafeHold = 1u << 3,
    kFaultFailsafeIdle = 1u << 4,
    kFaultE2E = 1u << 5,
    kFaultOutputSaturated = 1u << 6,
};

struct BenchSync {
    std::uint32_t step_index = 0;
    Mode mode = Mode::kIdle;
    double throttle = 0.0;  // ESC units (fraction)
};
struct Attitude {
    double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
};
struct Rates {
    double p_radps = 0, q_radps = 0, r_radps = 0;
};
struct Setpoint {
    double roll_ref_rad = 0, pitch_ref_rad = 0, yaw_rate_ref_radps = 0;
};
struct RateSetpoint {
    double p_ref_radps = 0, q_ref_radps = 0, r_ref_radps = 0;
};
struct Motors {
    // ESC units (fraction); A: motors 1-3, B: 4-6, C: 7-9, D: 10-12. NaN: no
    // rotor in this slot (the DBC's no_rotor).
    double cmd[3] = {0, 0, 0};
};
struct Status {
    Mode mode = Mode::kIdle;
    std::uint8_t faults = 0;
    std::uint32_t step_echo = 0;  // low 24 bits of the step answered
    std::uint16_t compute_time_us = 0;
};
// Boot-up announcement: a controller that starts sends one STATUS with
// ST_Mode idle and ST_StepEcho 0xFFFFFF (the DBC's value "boot") before it
// answers anything. A lockstep bench can then tell a restarted controller,
// which has lost its state, from a slow one. A run never sends idle SYNCs,
// so no answer inside a run has this form.
inline constexpr std::uint32_t kStepEchoBoot = 0xFFFFFFu;
constexpr bool is_boot_announcement(const Status& s) noexcept {
    return s.mode == Mode::kIdle && s.step_echo == kStepEchoBoot;
}
struct DobEstimate {
    double d_Nm[3] = {0, 0, 0};
};
struct AutotuneReport {
    AutotuneState state = AutotuneState::kRunning;
    double Kp = 0;        // dimensionless, eq. (21)
    double delay_s = 0;   // eq. (22)
    double period_s = 0;  // 2 pi / w1
};

// The alive counter all frames of step k carry.
constexpr std::uint8_t counter_for_step(std::uint32_t step) noexcept { return static_cast<std::uint8_t>(step & 0x0Fu); }

// One decoded protocol frame, read once: which message it is, its alive
// counter, and its fields by name. `msg` says which member of the union is
// the live one (kCtrlMotorsA to kCtrlMotorsD all use `motors`).
struct Message {
    Msg msg;
    std::uint8_t counter;
    union {
        BenchSync sync;
        Attitude attitude;
        Rates rates;
        Setpoint setpoint;
        RateSetpoint rate_setpoint;
        Motors motors;
        Status status;
        DobEstimate dob;
        AutotuneReport autotune;
    };
    Message() noexcept : msg(Msg::kBenchSync), counter(0), sync() {}
};

// Decodes any protocol frame into its typed fields (ID, length, CRC,
// reserved bits and ranges checked as by the generic decode).
CodecStatus decode(const Frame& frame, Message& out) noexcept;

// Typed encoders (all-or-nothing, as the generic encode). Every one comes
// from one field table in codec.cpp.
CodecStatus encode(const BenchSync& v, Frame& out) noexcept;  // counter from step_index
CodecStatus encode(const Attitude& v, std::uint8_t counter, Frame& out) noexcept;
CodecStatus encode(const Rates& v, std::uint8_t counter, Frame& out) noexcept;
CodecStatus encode(const Setpoint& v, std::uint8_t counter, Frame& out) noexcept;
// frame: 0 (A, motors 1-3) to 3 (D, motors 10-12).
CodecStatus encode_motors(const Motors& v, int frame, std::uint8_t counter, Frame& out) noexcept;
CodecStatus encode(const Status& v, std::uint8_t counter, Frame& out) noexcept;
// The boot-up announcement (kStepEchoBoot, mode idle, counter 0).
CodecStatus encode_boot_announcement(Frame& out) noexcept;
CodecStatus encode(const DobEstimate& v, std::uint8_t counter, Frame& out) noexcept;
CodecStatus encode(const RateSetpoint& v, std::uint8_t counter, Frame& out) noexcept;
CodecStatus encode(const AutotuneReport& v, std::uint8_t counter, Frame& out) noexcept;

// Typed decoders of one expected message: kWrongMessage when the frame is
// another protocol message.
CodecStatus decode(const Frame& f, BenchSync& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, Attitude& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, Rates& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, Setpoint& v, std::uint8_t& counter) noexcept;
CodecStatus decode_motors(const Frame& f, Motors& v, int& frame, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, Status& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, DobEstimate& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, RateSetpoint& v, std::uint8_t& counter) noexcept;
CodecStatus decode(const Frame& f, AutotuneReport& v, std::uint8_t& counter) noexcept;

}  // namespace hilbench::can
