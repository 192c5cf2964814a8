#include "hilbench/can_protocol/codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "hilbench/can_protocol/crc8.hpp"

namespace hilbench::can {

const char* to_string(CodecStatus s) noexcept {
    switch (s) {
        case CodecStatus::kOk: return "ok";
        case CodecStatus::kNotOurFrame: return "not our frame";
        case CodecStatus::kWrongLength: return "wrong length";
        case CodecStatus::kBadCrc: return "bad CRC";
        case CodecStatus::kCounterRepeat: return "counter repeat";
        case CodecStatus::kCounterJump: return "counter jump";
        case CodecStatus::kValueOutOfRange: return "value out of range";
        case CodecStatus::kReservedBitsSet: return "reserved bits set";
        case CodecStatus::kNonFinite: return "non-finite value";
        case CodecStatus::kWrongMessage: return "wrong message";
        case CodecStatus::kTimeout: return "timeout";
    }
    return "unknown";
}

namespace {

// The payload as one little-endian word. On a little-endian machine (the
// bench's x86-64, the flight board's Cortex-M) that is one 8-byte copy; the
// loops are the portable definition.
std::uint64_t load_le(const std::uint8_t* b) {
    std::uint64_t w = 0;
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(&w, b, sizeof w);
        return w;
    }
    for (int i = 7; i >= 0; --i) {
        w = (w << 8) | b[i];
    }
    return w;
}

void store_le(std::uint64_t w, std::uint8_t* b) {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(b, &w, sizeof w);
        return;
    }
    for (int i = 0; i < 8; ++i) {
        b[i] = static_cast<std::uint8_t>(w >> (8 * i));
    }
}

std::int64_t extract(std::uint64_t w, const SignalDef& s) {
    const std::uint64_t u = (w & s.mask) >> s.start_bit;
    if (s.is_signed && s.length < 64 && (u & (1ull << (s.length - 1))) != 0) {
        return static_cast<std::int64_t>(u | ~((1ull << s.length) - 1));  // sign-extend
    }
    return static_cast<std::int64_t>(u);
}

}  // namespace

std::uint8_t e2e_crc(const MessageDef& def, const std::uint8_t* payload8) noexcept {
    // CRC over (data ID low, data ID high, bytes 1..7): the data ID's part
    // is the table's e2e_crc_seed.
    const std::uint8_t c = crc8_j1850_update(def.e2e_crc_seed, payload8 + 1, 7);
    return static_cast<std::uint8_t>(c ^ kCrc8J1850XorOut);
}

CodecStatus encode(const MessageDef& def, const double* values, std::size_t value_count, std::uint8_t counter,
                   Frame& out) noexcept {
    const std::size_t n_app = def.signal_count - 2u;
    if (value_count != n_app || values == nullptr) {
        return CodecStatus::kWrongMessage;
    }
    std::int64_t raws[kMaxAppSignals] = {};
    // Validate everything before touching `out` (all-or-nothing).
    for (std::size_t i = 0; i < n_app; ++i) {
        const SignalDef& s = def.signals[i + 2];
        const double v = values[i];
        if (s.has_none && std::isnan(v)) {
            raws[i] = static_cast<std::int64_t>(s.mask >> s.start_bit);  // every bit set: no value
            continue;
        }
        if (!std::isfinite(v)) {
            return CodecStatus::kNonFinite;
        }
        const double scaled = (v - s.offset) / s.factor;
        if (!(scaled > -9.2e18 && scaled < 9.2e18)) {
            return CodecStatus::kValueOutOfRange;
        }
        const std::int64_t r = detail::round_half_away(scaled);
        if (r < s.raw_min || r > s.raw_max) {
            return CodecStatus::kValueOutOfRange;
        }
        raws[i] = r;
    }
    std::uint64_t w = static_cast<std::uint64_t>(counter & 0x0Fu) << def.signals[1].start_bit;
    for (std::size_t i = 0; i < n_app; ++i) {
        const SignalDef& s = def.signals[i + 2];
        w |= (static_cast<std::uint64_t>(raws[i]) << s.start_bit) & s.mask;
    }
    Frame f;
    f.id = def.id;
    f.extended = false;
    f.fd = false;
    f.len = def.dlc;
    store_le(w, f.data.data());
    f.data[0] = e2e_crc(def, f.data.data());
    out = f;
    return CodecStatus::kOk;
}

CodecStatus decode(const Frame& frame, Decoded& out) noexcept {
    const MessageDef* def = find_message(frame.id, frame.extended);
    if (def == nullptr) {
        return CodecStatus::kNotOurFrame;
    }
    if (frame.fd || frame.len != def->dlc) {
        return CodecStatus::kWrongLength;
    }
    const std::uint8_t* b = frame.data.data();
    if (e2e_crc(*def, b) != b[0]) {
        return CodecStatus::kBadCrc;
    }
    const std::uint64_t w = load_le(b);
    if ((w & ~def->defined_bits) != 0) {
        return CodecStatus::kReservedBitsSet;
    }
    Decoded d;
    d.def = def;
    d.counter = static_cast<std::uint8_t>(extract(w, def->signals[1]));
    d.value_count = static_cast<std::uint8_t>(def->signal_count - 2);
    for (std::uint8_t i = 0; i < d.value_count; ++i) {
        const SignalDef& s = def->signals[i + 2];
        const std::int64_t r = extract(w, s);
        if (s.has_none && !s.is_signed && static_cast<std::uint64_t>(r) == (s.mask >> s.start_bit)) {
            d.values[i] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        if (r < s.raw_min || r > s.raw_max) {
            return CodecStatus::kValueOutOfRange;
        }
        d.values[i] = static_cast<double>(r) * s.factor + s.offset;
    }
    out = d;
    return CodecStatus::kOk;
}

// ---- typed views ------------------------------------------------------------
// One table: for each typed struct, its message and how its fields map to
// the message's application signals, in DBC order. encode/decode below are
// written once over it.
namespace {

template <class T>
struct Fields;

template <>
struct Fields<BenchSync> {
    static constexpr std::size_t n = 3;
    static void get(const BenchSync& v, double* o) {
        o[0] = static_cast<double>(static_cast<std::uint8_t>(v.mode));
        o[1] = static_cast<double>(v.step_index);
        o[2] = v.throttle;
    }
    static void set(BenchSync& v, const double* i) {
        v.mode = static_cast<Mode>(static_cast<std::uint8_t>(i[0]));
        v.step_index = static_cast<std::uint32_t>(i[1]);
        v.throttle = i[2];
    }
};
template <>
struct Fields<Attitude> {
    static constexpr std::size_t n = 3;
    static void get(const Attitude& v, double* o) {
        o[0] = v.roll_rad;
        o[1] = v.pitch_rad;
        o[2] = v.yaw_rad;
    }
    static void set(Attitude& v, const double* i) { v = Attitude{i[0], i[1], i[2]}; }
};
template <>
struct Fields<Rates> {
    static constexpr std::size_t n = 3;
    static void get(const Rates& v, double* o) {
        o[0] = v.p_radps;
        o[1] = v.q_radps;
        o[2] = v.r_radps;
    }
    static void set(Rates& v, const double* i) { v = Rates{i[0], i[1], i[2]}; }
};
template <>
struct Fields<Setpoint> {
    static constexpr std::size_t n = 3;
    static void get(const Setpoint& v, double* o) {
        o[0] = v.roll_ref_rad;
        o[1] = v.pitch_ref_rad;
        o[2] = v.yaw_rate_ref_radps;
    }
    static void set(Setpoint& v, const double* i) { v = Setpoint{i[0], i[1], i[2]}; }
};
template <>
struct Fields<RateSetpoint> {
    static constexpr std::size_t n = 3;
    static void get(const RateSetpoint& v, double* o) {
        o[0] = v.p_ref_radps;
        o[1] = v.q_ref_radps;
        o[2] = v.r_ref_radps;
    }
    static void set(RateSetpoint& v, const double* i) { v = RateSetpoint{i[0], i[1], i[2]}; }
};
template <>
struct Fields<Motors> {
    static constexpr std::size_t n = 3;
    static void get(const Motors& v, double* o) {
        for (std::size_t k = 0; k < 3; ++k) o[k] = v.cmd[k];
    }
    static void set(Motors& v, const double* i) {
        for (std::size_t k = 0; k < 3; ++k) v.cmd[k] = i[k];
    }
};
template <>
struct Fields<Status> {
    static constexpr std::size_t n = 4;
    static void get(const Status& v, double* o) {
        o[0] = static_cast<double>(static_cast<std::uint8_t>(v.mode));
        o[1] = static_cast<double>(v.faults);
        o[2] = static_cast<double>(v.step_echo & 0xFFFFFFu);
        o[3] = static_cast<double>(v.compute_time_us);
    }
    static void set(Status& v, const double* i) {
        v.mode = static_cast<Mode>(static_cast<std::uint8_t>(i[0]));
        v.faults = static_cast<std::uint8_t>(i[1]);
        v.step_echo = static_cast<std::uint32_t>(i[2]);
        v.compute_time_us = static_cast<std::uint16_t>(i[3]);
    }
};
template <>
struct Fields<DobEstimate> {
    static constexpr std::size_t n = 3;
    static void get(const DobEstimate& v, double* o) {
        for (std::size_t k = 0; k < 3; ++k) o[k] = v.d_Nm[k];
    }
    static void set(DobEstimate& v, const double* i) {
        for (std::size_t k = 0; k < 3; ++k) v.d_Nm[k] = i[k];
    }
};
template <>
struct Fields<AutotuneReport> {
    static constexpr std::size_t n = 4;
    static void get(const AutotuneReport& v, double* o) {
        o[0] = static_cast<double>(static_cast<std::uint8_t>(v.state));
        o[1] = v.Kp;
        o[2] = v.delay_s;
        o[3] = v.period_s;
    }
    static void set(AutotuneReport& v, const double* i) {
        v.state = static_cast<AutotuneState>(static_cast<std::uint8_t>(i[0]));
        v.Kp = i[1];
        v.delay_s = i[2];
        v.period_s = i[3];
    }
};

template <class T>
CodecStatus encode_typed(Msg m, const T& v, std::uint8_t counter, Frame& out) {
    double vals[kMaxAppSignals] = {};
    Fields<T>::get(v, vals);
    return encode(message(m), vals, Fields<T>::n, counter, out);
}

// Decodes a frame that must be one of the messages [first, last] (MOTORS_A
// and MOTORS_B share a struct); `which` says which one it was.
template <class T>
CodecStatus decode_typed(const Frame& f, Msg first, Msg last, T& v, std::uint8_t& counter, Msg* which = nullptr) {
    Decoded d;
    const CodecStatus st = decode(f, d);
    if (st != CodecStatus::kOk) {
        return st;
    }
    for (auto k = static_cast<std::uint8_t>(first); k <= static_cast<std::uint8_t>(last); ++k) {
        if (d.def == &message(static_cast<Msg>(k))) {
            Fields<T>::set(v, d.values);
            counter = d.counter;
            if (which != nullptr) *which = static_cast<Msg>(k);
            return CodecStatus::kOk;
        }
    }
    return CodecStatus::kWrongMessage;
}

template <class T>
CodecStatus decode_typed(const Frame& f, Msg m, T& v, std::uint8_t& counter) {
    return decode_typed(f, m, m, v, counter);
}

}  // namespace

CodecStatus decode(const Frame& frame, Message& out) noexcept {
    Decoded d;
    const CodecStatus st = decode(frame, d);
    if (st != CodecStatus::kOk) {
        return st;
    }
    Message m;
    m.counter = d.counter;
    m.msg = static_cast<Msg>(d.def - messages());
    switch (m.msg) {
        case Msg::kBenchSync: Fields<BenchSync>::set(m.sync, d.values); break;
        case Msg::kBenchAttitude: m.attitude = Attitude{}; Fields<Attitude>::set(m.attitude, d.values); break;
        case Msg::kBenchRates: m.rates = Rates{}; Fields<Rates>::set(m.rates, d.values); break;
        case Msg::kBenchSetpoint: m.setpoint = Setpoint{}; Fields<Setpoint>::set(m.setpoint, d.values); break;
        case Msg::kBenchRateSetpoint:
            m.rate_setpoint = RateSetpoint{};
            Fields<RateSetpoint>::set(m.rate_setpoint, d.values);
            break;
        case Msg::kCtrlMotorsA:
        case Msg::kCtrlMotorsB:
        case Msg::kCtrlMotorsC:
        case Msg::kCtrlMotorsD: m.motors = Motors{}; Fields<Motors>::set(m.motors, d.values); break;
        case Msg::kCtrlStatus: m.status = Status{}; Fields<Status>::set(m.status, d.values); break;
        case Msg::kCtrlDob: m.dob = DobEstimate{}; Fields<DobEstimate>::set(m.dob, d.values); break;
        case Msg::kCtrlAutotune: m.autotune = AutotuneReport{}; Fields<AutotuneReport>::set(m.autotune, d.values); break;
    }
    out = m;
    return CodecStatus::kOk;
}

CodecStatus encode(const BenchSync& v, Frame& out) noexcept {
    return encode_typed(Msg::kBenchSync, v, counter_for_step(v.step_index), out);
}
CodecStatus encode(const Attitude& v, std::uint8_t c, Frame& out) noexcept { return encode_typed(Msg::kBenchAttitude, v, c, out); }
CodecStatus encode(const Rates& v, std::uint8_t c, Frame& out) noexcept { return encode_typed(Msg::kBenchRates, v, c, out); }
CodecStatus encode(const Setpoint& v, std::uint8_t c, Frame& out) noexcept { return encode_typed(Msg::kBenchSetpoint, v, c, out); }
CodecStatus encode(const RateSetpoint& v, std::uint8_t c, Frame& out) noexcept {
    return encode_typed(Msg::kBenchRateSetpoint, v, c, out);
}
CodecStatus encode_motors(const Motors& v, int frame, std::uint8_t c, Frame& out) noexcept {
    if (frame < 0 || frame >= kMaxMotorFrames) return CodecStatus::kWrongMessage;
    return encode_typed(motor_message(frame), v, c, out);
}
CodecStatus encode(const Status& v, std::uint8_t c, Frame& out) noexcept { return encode_typed(Msg::kCtrlStatus, v, c, out); }
CodecStatus encode(const DobEstimate& v, std::uint8_t c, Frame& out) noexcept { return encode_typed(Msg::kCtrlDob, v, c, out); }
CodecStatus encode(const AutotuneReport& v, std::uint8_t c, Frame& out) noexcept {
    return encode_typed(Msg::kCtrlAutotune, v, c, out);
}

CodecStatus decode(const Frame& f, BenchSync& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kBenchSync, v, c); }
CodecStatus decode(const Frame& f, Attitude& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kBenchAttitude, v, c); }
CodecStatus decode(const Frame& f, Rates& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kBenchRates, v, c); }
CodecStatus decode(const Frame& f, Setpoint& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kBenchSetpoint, v, c); }
CodecStatus decode(const Frame& f, RateSetpoint& v, std::uint8_t& c) noexcept {
    return decode_typed(f, Msg::kBenchRateSetpoint, v, c);
}
CodecStatus decode_motors(const Frame& f, Motors& v, int& frame, std::uint8_t& c) noexcept {
    Decoded d;
    const CodecStatus st = decode(f, d);
    if (st != CodecStatus::kOk) return st;
    const int g = motor_frame_of(static_cast<Msg>(d.def - messages()));
    if (g < 0) return CodecStatus::kWrongMessage;
    Fields<Motors>::set(v, d.values);
    c = d.counter;
    frame = g;
    return CodecStatus::kOk;
}
CodecStatus decode(const Frame& f, Status& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kCtrlStatus, v, c); }
CodecStatus decode(const Frame& f, DobEstimate& v, std::uint8_t& c) noexcept { return decode_typed(f, Msg::kCtrlDob, v, c); }
CodecStatus decode(const Frame& f, AutotuneReport& v, std::uint8_t& c) noexcept {
    return decode_typed(f, Msg::kCtrlAutotune, v, c);
}

CodecStatus encode_boot_announcement(Frame& out) noexcept {
    Status s;
    s.mode = Mode::kIdle;
    s.step_echo = kStepEchoBoot;
    return encode(s, 0, out);
}

}  // namespace hilbench::can
