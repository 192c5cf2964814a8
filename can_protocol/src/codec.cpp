#include "hilbench/can_protocol/codec.hpp"

#include <cmath>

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

std::uint64_t load_le(const std::uint8_t* b) {
    std::uint64_t w = 0;
    for (int i = 7; i >= 0; --i) {
        w = (w << 8) | b[i];
    }
    return w;
}

void store_le(std::uint64_t w, std::uint8_t* b) {
    for (int i = 0; i < 8; ++i) {
        b[i] = static_cast<std::uint8_t>(w >> (8 * i));
    }
}

std::uint64_t field_mask(const SignalDef& s) {
    return (s.length >= 64 ? ~0ull : ((1ull << s.length) - 1)) << s.start_bit;
}

// Raw integer limits equivalent to the physical [min, max]; the small slack
// absorbs the binary representation of decimal factors (e.g. 0.0001).
std::int64_t raw_min(const SignalDef& s) {
    return static_cast<std::int64_t>(std::ceil((s.min - s.offset) / s.factor - 1e-9));
}
std::int64_t raw_max(const SignalDef& s) {
    return static_cast<std::int64_t>(std::floor((s.max - s.offset) / s.factor + 1e-9));
}

std::int64_t extract(std::uint64_t w, const SignalDef& s) {
    const std::uint64_t u = (w >> s.start_bit) & ((s.length >= 64) ? ~0ull : ((1ull << s.length) - 1));
    if (s.is_signed && s.length < 64 && (u & (1ull << (s.length - 1))) != 0) {
        return static_cast<std::int64_t>(u | ~((1ull << s.length) - 1));  // sign-extend
    }
    return static_cast<std::int64_t>(u);
}

std::uint64_t defined_bits(const MessageDef& def) {
    std::uint64_t m = 0;
    for (std::uint8_t i = 0; i < def.signal_count; ++i) {
        m |= field_mask(def.signals[i]);
    }
    return m;
}

}  // namespace

std::uint8_t e2e_crc(const MessageDef& def, const std::uint8_t* payload8) noexcept {
    const std::uint8_t id[2] = {static_cast<std::uint8_t>(def.data_id & 0xFFu),
                                static_cast<std::uint8_t>(def.data_id >> 8)};
    std::uint8_t c = crc8_j1850_update(kCrc8J1850Init, id, 2);
    c = crc8_j1850_update(c, payload8 + 1, 7);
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
        if (!std::isfinite(v)) {
            return CodecStatus::kNonFinite;
        }
        const double scaled = (v - s.offset) / s.factor;
        if (!(scaled > -9.2e18 && scaled < 9.2e18)) {
            return CodecStatus::kValueOutOfRange;
        }
        const std::int64_t r = std::llround(scaled);
        if (r < raw_min(s) || r > raw_max(s)) {
            return CodecStatus::kValueOutOfRange;
        }
        raws[i] = r;
    }
    std::uint64_t w = static_cast<std::uint64_t>(counter & 0x0Fu) << def.signals[1].start_bit;
    for (std::size_t i = 0; i < n_app; ++i) {
        const SignalDef& s = def.signals[i + 2];
        w |= (static_cast<std::uint64_t>(raws[i]) << s.start_bit) & field_mask(s);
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
    if ((w & ~defined_bits(*def)) != 0) {
        return CodecStatus::kReservedBitsSet;
    }
    Decoded d;
    d.def = def;
    d.counter = static_cast<std::uint8_t>(extract(w, def->signals[1]));
    d.value_count = static_cast<std::uint8_t>(def->signal_count - 2);
    for (std::uint8_t i = 0; i < d.value_count; ++i) {
        const SignalDef& s = def->signals[i + 2];
        const std::int64_t r = extract(w, s);
        if (r < raw_min(s) || r > raw_max(s)) {
            return CodecStatus::kValueOutOfRange;
        }
        d.values[i] = static_cast<double>(r) * s.factor + s.offset;
    }
    out = d;
    return CodecStatus::kOk;
}

// ---- typed views ------------------------------------------------------------
namespace {

CodecStatus decode_as(const Frame& f, Msg expected, Decoded& d) {
    const CodecStatus st = decode(f, d);
    if (st != CodecStatus::kOk) {
        return st;
    }
    return d.def == &message(expected) ? CodecStatus::kOk : CodecStatus::kWrongMessage;
}

std::uint8_t mode_value(Mode m) { return static_cast<std::uint8_t>(m); }

}  // namespace

CodecStatus encode(const BenchSync& v, Frame& out) noexcept {
    const double vals[] = {static_cast<double>(mode_value(v.mode)), static_cast<double>(v.step_index), v.throttle};
    return encode(message(Msg::kBenchSync), vals, 3, counter_for_step(v.step_index), out);
}
CodecStatus encode(const Attitude& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {v.roll_rad, v.pitch_rad, v.yaw_rad};
    return encode(message(Msg::kBenchAttitude), vals, 3, counter, out);
}
CodecStatus encode(const Rates& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {v.p_radps, v.q_radps, v.r_radps};
    return encode(message(Msg::kBenchRates), vals, 3, counter, out);
}
CodecStatus encode(const Setpoint& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {v.roll_ref_rad, v.pitch_ref_rad, v.yaw_rate_ref_radps};
    return encode(message(Msg::kBenchSetpoint), vals, 3, counter, out);
}
CodecStatus encode_motors(const Motors& v, bool second_half, std::uint8_t counter, Frame& out) noexcept {
    return encode(message(second_half ? Msg::kCtrlMotorsB : Msg::kCtrlMotorsA), v.cmd, 3, counter, out);
}
CodecStatus encode(const Status& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {static_cast<double>(mode_value(v.mode)), static_cast<double>(v.faults),
                           static_cast<double>(v.step_echo & 0xFFFFFFu), static_cast<double>(v.compute_time_us)};
    return encode(message(Msg::kCtrlStatus), vals, 4, counter, out);
}
CodecStatus encode(const DobEstimate& v, std::uint8_t counter, Frame& out) noexcept {
    return encode(message(Msg::kCtrlDob), v.d_Nm, 3, counter, out);
}

CodecStatus encode(const RateSetpoint& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {v.p_ref_radps, v.q_ref_radps, v.r_ref_radps};
    return encode(message(Msg::kBenchRateSetpoint), vals, 3, counter, out);
}
CodecStatus encode(const AutotuneReport& v, std::uint8_t counter, Frame& out) noexcept {
    const double vals[] = {static_cast<double>(static_cast<std::uint8_t>(v.state)), v.Kp, v.delay_s, v.period_s};
    return encode(message(Msg::kCtrlAutotune), vals, 4, counter, out);
}

CodecStatus decode(const Frame& f, RateSetpoint& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kBenchRateSetpoint, d);
    if (st == CodecStatus::kOk) {
        v = RateSetpoint{d.values[0], d.values[1], d.values[2]};
        counter = d.counter;
    }
    return st;
}
CodecStatus decode(const Frame& f, AutotuneReport& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kCtrlAutotune, d);
    if (st == CodecStatus::kOk) {
        v.state = static_cast<AutotuneState>(static_cast<std::uint8_t>(d.values[0]));
        v.Kp = d.values[1];
        v.delay_s = d.values[2];
        v.period_s = d.values[3];
        counter = d.counter;
    }
    return st;
}

CodecStatus decode(const Frame& f, BenchSync& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kBenchSync, d);
    if (st == CodecStatus::kOk) {
        v.mode = static_cast<Mode>(static_cast<std::uint8_t>(d.values[0]));
        v.step_index = static_cast<std::uint32_t>(d.values[1]);
        v.throttle = d.values[2];
        counter = d.counter;
    }
    return st;
}
CodecStatus decode(const Frame& f, Attitude& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kBenchAttitude, d);
    if (st == CodecStatus::kOk) {
        v = Attitude{d.values[0], d.values[1], d.values[2]};
        counter = d.counter;
    }
    return st;
}
CodecStatus decode(const Frame& f, Rates& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kBenchRates, d);
    if (st == CodecStatus::kOk) {
        v = Rates{d.values[0], d.values[1], d.values[2]};
        counter = d.counter;
    }
    return st;
}
CodecStatus decode(const Frame& f, Setpoint& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kBenchSetpoint, d);
    if (st == CodecStatus::kOk) {
        v = Setpoint{d.values[0], d.values[1], d.values[2]};
        counter = d.counter;
    }
    return st;
}
CodecStatus decode_motors(const Frame& f, Motors& v, bool& second_half, std::uint8_t& counter) noexcept {
    Decoded d;
    CodecStatus st = decode(f, d);
    if (st != CodecStatus::kOk) {
        return st;
    }
    if (d.def != &message(Msg::kCtrlMotorsA) && d.def != &message(Msg::kCtrlMotorsB)) {
        return CodecStatus::kWrongMessage;
    }
    second_half = d.def == &message(Msg::kCtrlMotorsB);
    for (int i = 0; i < 3; ++i) {
        v.cmd[i] = d.values[i];
    }
    counter = d.counter;
    return CodecStatus::kOk;
}
CodecStatus decode(const Frame& f, Status& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kCtrlStatus, d);
    if (st == CodecStatus::kOk) {
        v.mode = static_cast<Mode>(static_cast<std::uint8_t>(d.values[0]));
        v.faults = static_cast<std::uint8_t>(d.values[1]);
        v.step_echo = static_cast<std::uint32_t>(d.values[2]);
        v.compute_time_us = static_cast<std::uint16_t>(d.values[3]);
        counter = d.counter;
    }
    return st;
}
CodecStatus decode(const Frame& f, DobEstimate& v, std::uint8_t& counter) noexcept {
    Decoded d;
    const CodecStatus st = decode_as(f, Msg::kCtrlDob, d);
    if (st == CodecStatus::kOk) {
        for (int i = 0; i < 3; ++i) {
            v.d_Nm[i] = d.values[i];
        }
        counter = d.counter;
    }
    return st;
}

}  // namespace hilbench::can
