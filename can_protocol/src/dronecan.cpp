#include "hilbench/can_protocol/dronecan.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace hilbench::can::dronecan {
namespace {

// ---- bits ------------------------------------------------------------------

// Writes and reads a payload's bit stream, most significant bit first. Past
// the end a writer stops (and says so), a reader reads zeros (and says so).
class BitWriter {
public:
    BitWriter(std::uint8_t* out, std::size_t cap) : out_(out), cap_bits_(cap * 8) { std::memset(out, 0, cap); }
    // The low `bits` bits of v, as canardEncodeScalar lays them out:
    // little-endian bytes, the last partial byte's bits from its top.
    void put(std::uint64_t v, unsigned bits) {
        std::uint8_t b[8];
        for (unsigned i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(v >> (8 * i));
        if (bits % 8 != 0) b[bits / 8] = static_cast<std::uint8_t>(b[bits / 8] << (8 - bits % 8));
        for (unsigned i = 0; i < bits; ++i) bit((b[i / 8] >> (7 - i % 8)) & 1U);
    }
    [[nodiscard]] bool ok() const { return ok_; }
    [[nodiscard]] std::size_t bytes() const { return (pos_ + 7) / 8; }

private:
    void bit(unsigned one) {
        if (pos_ >= cap_bits_) {
            ok_ = false;
            return;
        }
        if (one != 0) out_[pos_ / 8] = static_cast<std::uint8_t>(out_[pos_ / 8] | (0x80U >> (pos_ % 8)));
        ++pos_;
    }
    std::uint8_t* out_;
    std::size_t cap_bits_, pos_ = 0;
    bool ok_ = true;
};

class BitReader {
public:
    BitReader(const std::uint8_t* in, std::size_t n) : in_(in), n_bits_(n * 8) {}
    std::uint64_t get(unsigned bits) {
        std::uint8_t b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        for (unsigned i = 0; i < bits; ++i) {
            if (bit() != 0) b[i / 8] = static_cast<std::uint8_t>(b[i / 8] | (0x80U >> (i % 8)));
        }
        if (bits % 8 != 0) b[bits / 8] = static_cast<std::uint8_t>(b[bits / 8] >> (8 - bits % 8));
        std::uint64_t v = 0;
        for (unsigned i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[i]) << (8 * i);
        return v;
    }
    std::int64_t get_signed(unsigned bits) {
        const std::uint64_t u = get(bits);
        const std::uint64_t sign = 1ULL << (bits - 1);
        return static_cast<std::int64_t>((u ^ sign) - sign);
    }
    [[nodiscard]] bool ok() const { return ok_; }
    [[nodiscard]] std::size_t bits_left() const { return pos_ < n_bits_ ? n_bits_ - pos_ : 0; }

private:
    unsigned bit() {
        if (pos_ >= n_bits_) {
            ok_ = false;
            return 0;
        }
        const unsigned v = (in_[pos_ / 8] >> (7 - pos_ % 8)) & 1U;
        ++pos_;
        return v;
    }
    const std::uint8_t* in_;
    std::size_t n_bits_, pos_ = 0;
    bool ok_ = true;
};

template <class T>
T saturate(std::int64_t v, std::int64_t lo, std::int64_t hi) {
    return static_cast<T>(v < lo ? lo : v > hi ? hi : v);
}

std::uint32_t f32_bits(float v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, 4);
    return u;
}
float bits_f32(std::uint32_t u) {
    float v = 0;
    std::memcpy(&v, &u, 4);
    return v;
}

// One field list per data type drives both directions: Io is the writer
// or the reader, and each call says a field's DSDL type.
struct Out {
    BitWriter& w;
    // bits < 64: every field the data types have.
    template <class T>
    void u(const T& value, unsigned bits) {
        const auto v = static_cast<std::uint64_t>(value);
        const std::uint64_t max = (1ULL << bits) - 1;
        w.put(v > max ? max : v, bits);
    }
    template <class T>
    void s(const T& value, unsigned bits) {
        const std::int64_t hi = (std::int64_t{1} << (bits - 1)) - 1, lo = -(std::int64_t{1} << (bits - 1));
        w.put(static_cast<std::uint64_t>(saturate<std::int64_t>(static_cast<std::int64_t>(value), lo, hi)), bits);
    }
    void f16(float v) { w.put(float_to_half(v), 16); }
    void f32(float v) { w.put(f32_bits(v), 32); }
};
struct In {
    BitReader& r;
    template <class T>
    void u(T& v, unsigned bits) {
        v = static_cast<T>(r.get(bits));
    }
    template <class T>
    void s(T& v, unsigned bits) {
        v = static_cast<T>(r.get_signed(bits));
    }
    void f16(float& v) { v = half_to_float(static_cast<std::uint16_t>(r.get(16))); }
    void f32(float& v) { v = bits_f32(static_cast<std::uint32_t>(r.get(32))); }
};

// A dynamic array of float16: with a length prefix of len_bits, or as the
// tail array (len_bits 0: no prefix, as many as the payload holds).
template <std::size_t N>
bool f16_array(Out& o, const std::array<float, N>& a, std::uint8_t n, unsigned len_bits) {
    const std::size_t k = n < N ? n : N;
    if (len_bits > 0) o.u(k, len_bits);
    for (std::size_t i = 0; i < k; ++i) o.f16(a[i]);
    return true;
}
template <std::size_t N>
bool f16_array(In& in, std::array<float, N>& a, std::uint8_t& n, unsigned len_bits) {
    std::size_t k = 0;
    if (len_bits > 0) {
        in.u(k, len_bits);
        if (k > N) return false;
    } else {
        k = in.r.bits_left() / 16;
        if (k > N) return false;
    }
    n = static_cast<std::uint8_t>(k);
    for (std::size_t i = 0; i < k; ++i) in.f16(a[i]);
    return true;
}

template <class M, class Fields>
Status encode_with(const M& m, std::uint8_t* out, std::size_t cap, std::size_t& n, Fields fields) {
    BitWriter w(out, cap);
    Out o{w};
    fields(o, m);
    n = w.ok() ? w.bytes() : 0;
    return w.ok() ? Status::kOk : Status::kNoRoom;
}

template <class M, class Fields>
Status decode_with(const std::uint8_t* in, std::size_t n, M& m, Fields fields) {
    BitReader r(in, n);
    In i{r};
    m = M{};
    const bool fits = fields(i, m);
    if (!r.ok()) return Status::kBadPayload;
    return fits ? Status::kOk : Status::kOverlong;
}

}  // namespace

// ---- float16 ---------------------------------------------------------------

std::uint16_t float_to_half(float v) {
    const std::uint32_t x = f32_bits(v);
    const auto sign = static_cast<std::uint16_t>((x >> 16) & 0x8000U);
    if (std::isnan(v)) return static_cast<std::uint16_t>(sign | 0x7E00U);
    if (std::isinf(v)) return static_cast<std::uint16_t>(sign | 0x7C00U);
    const float a = std::fabs(v);
    if (a >= 65504.0F) return static_cast<std::uint16_t>(sign | 0x7BFFU);  // saturated
    if (a < 6.103515625e-05F) {
        // Subnormal half: a multiple of 2^-24, rounded to nearest even.
        const float q = a * 16777216.0F;
        auto m = static_cast<std::uint32_t>(q);
        const float rem = q - static_cast<float>(m);
        if (rem > 0.5F || (rem == 0.5F && (m & 1U) != 0)) ++m;
        return static_cast<std::uint16_t>(sign | m);
    }
    const std::uint32_t e = ((x >> 23) & 0xFFU) - 127U + 15U;
    std::uint32_t mant = x & 0x7FFFFFU;
    std::uint32_t h = (e << 10) | (mant >> 13);
    const std::uint32_t rest = mant & 0x1FFFU;
    if (rest > 0x1000U || (rest == 0x1000U && (h & 1U) != 0)) ++h;  // a carry into the exponent is right
    if (h >= 0x7C00U) h = 0x7BFFU;
    return static_cast<std::uint16_t>(sign | h);
}

float half_to_float(std::uint16_t h) {
    const std::uint32_t sign = (h & 0x8000U) << 16;
    const std::uint32_t e = (h >> 10) & 0x1FU, m = h & 0x3FFU;
    if (e == 0) {
        const float v = static_cast<float>(m) / 16777216.0F;
        return sign != 0 ? -v : v;
    }
    if (e == 31) return bits_f32(sign | 0x7F800000U | (m << 13));
    return bits_f32(sign | ((e - 15U + 127U) << 23) | (m << 13));
}

// ---- transport -------------------------------------------------------------

std::uint32_t message_can_id(const MessageId& m) {
    return (static_cast<std::uint32_t>(m.priority & 0x1FU) << 24) | (static_cast<std::uint32_t>(m.type_id) << 8) |
           (m.source & 0x7FU);
}

bool parse_message_id(const Frame& f, MessageId& m) {
    if (!f.extended || f.fd || (f.id & 0x80U) != 0) return false;
    m.priority = static_cast<std::uint8_t>((f.id >> 24) & 0x1FU);
    m.type_id = static_cast<std::uint16_t>((f.id >> 8) & 0xFFFFU);
    m.source = static_cast<std::uint8_t>(f.id & 0x7FU);
    return true;
}

std::uint32_t service_can_id(const ServiceId& s) {
    return (static_cast<std::uint32_t>(s.priority & 0x1FU) << 24) | (static_cast<std::uint32_t>(s.type_id) << 16) |
           (s.request ? 0x8000U : 0U) | (static_cast<std::uint32_t>(s.destination & 0x7FU) << 8) | 0x80U |
           (s.source & 0x7FU);
}

bool parse_service_id(const Frame& f, ServiceId& s) {
    if (!f.extended || f.fd || (f.id & 0x80U) == 0) return false;
    s.priority = static_cast<std::uint8_t>((f.id >> 24) & 0x1FU);
    s.type_id = static_cast<std::uint8_t>((f.id >> 16) & 0xFFU);
    s.request = (f.id & 0x8000U) != 0;
    s.destination = static_cast<std::uint8_t>((f.id >> 8) & 0x7FU);
    s.source = static_cast<std::uint8_t>(f.id & 0x7FU);
    return true;
}

std::uint16_t transfer_crc(std::uint64_t signature, const std::uint8_t* payload, std::size_t n) {
    std::uint16_t crc = 0xFFFFU;
    auto add = [&crc](std::uint8_t byte) {
        crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(byte) << 8));
        for (int i = 0; i < 8; ++i) {
            const auto shifted = static_cast<std::uint16_t>(crc << 1U);
            crc = (crc & 0x8000U) != 0 ? static_cast<std::uint16_t>(shifted ^ 0x1021U) : shifted;
        }
    };
    for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(signature >> (8 * i)));
    for (std::size_t i = 0; i < n; ++i) add(payload[i]);
    return crc;
}

namespace {

Status encode_frames(std::uint32_t can_id, std::uint64_t signature, std::uint8_t transfer_id, const std::uint8_t* payload,
                     std::size_t n, Frame* frames, std::size_t max_frames, std::size_t& n_frames) {
    n_frames = 0;
    if (n > kMaxPayload) return Status::kOverlong;
    const std::uint8_t tid = transfer_id & 0x1FU;
    if (n <= 7) {
        if (max_frames < 1) return Status::kNoRoom;
        Frame& f = frames[0];
        f = Frame{};
        f.id = can_id;
        f.extended = true;
        if (n > 0) std::memcpy(f.data.data(), payload, n);
        f.data[n] = static_cast<std::uint8_t>(0xC0U | tid);
        f.len = static_cast<std::uint8_t>(n + 1);
        n_frames = 1;
        return Status::kOk;
    }
    const std::size_t total = n + 2;  // the CRC first
    const std::size_t needed = (total + 6) / 7;
    if (needed > max_frames) return Status::kNoRoom;
    const std::uint16_t crc = transfer_crc(signature, payload, n);
    std::size_t off = 0;  // into the CRC-prefixed stream
    for (std::size_t k = 0; k < needed; ++k) {
        Frame& f = frames[k];
        f = Frame{};
        f.id = can_id;
        f.extended = true;
        const std::size_t chunk = total - off < 7 ? total - off : 7;
        for (std::size_t i = 0; i < chunk; ++i, ++off) {
            f.data[i] = off == 0 ? static_cast<std::uint8_t>(crc & 0xFFU)
                        : off == 1 ? static_cast<std::uint8_t>(crc >> 8)
                                   : payload[off - 2];
        }
        const bool start = k == 0, end = k + 1 == needed, toggle = (k % 2) == 1;
        f.data[chunk] = static_cast<std::uint8_t>((start ? 0x80U : 0U) | (end ? 0x40U : 0U) | (toggle ? 0x20U : 0U) | tid);
        f.len = static_cast<std::uint8_t>(chunk + 1);
    }
    n_frames = needed;
    return Status::kOk;
}

}  // namespace

Status encode_transfer(const MessageId& id, std::uint64_t signature, std::uint8_t transfer_id, const std::uint8_t* payload,
                       std::size_t n, Frame* frames, std::size_t max_frames, std::size_t& n_frames) {
    return encode_frames(message_can_id(id), signature, transfer_id, payload, n, frames, max_frames, n_frames);
}

Status encode_service_transfer(const ServiceId& id, std::uint64_t signature, std::uint8_t transfer_id,
                               const std::uint8_t* payload, std::size_t n, Frame* frames, std::size_t max_frames,
                               std::size_t& n_frames) {
    return encode_frames(service_can_id(id), signature, transfer_id, payload, n, frames, max_frames, n_frames);
}

Status Receiver::refuse(Status s) {
    active_ = false;
    ++errors_[static_cast<std::size_t>(s)];
    return s;
}

Status Receiver::ignore(Status s) {
    ++errors_[static_cast<std::size_t>(s)];
    return s;
}

bool Receiver::follows(const Frame& f, std::uint8_t& source) const {
    if (service_) {
        ServiceId s;
        if (!parse_service_id(f, s) || s.request || s.type_id != type_.id || s.destination != destination_) return false;
        source = s.source;
        return true;
    }
    MessageId m;
    if (!parse_message_id(f, m) || m.type_id != type_.id || m.source != source_) return false;
    source = m.source;
    return true;
}

Status Receiver::accept(const Frame& f) {
    std::uint8_t src = 0;
    if (!follows(f, src)) return Status::kNotOurs;
    if (f.len == 0) return refuse(Status::kEmptyFrame);
    // Another node's frame: only its start can begin a transfer.
    if (src != from_ && (f.data[f.len - 1] & 0x80U) == 0) return ignore(Status::kBadTransferId);
    from_ = src;
    const std::uint8_t tail = f.data[f.len - 1];
    const bool start = (tail & 0x80U) != 0, end = (tail & 0x40U) != 0, toggle = (tail & 0x20U) != 0;
    const auto tid = static_cast<std::uint8_t>(tail & 0x1FU);
    const std::size_t n = f.len - 1U;
    if (start) {
        // A new transfer replaces one left unfinished (its frames were lost).
        if (toggle) return refuse(Status::kBadToggle);
        if (end) {
            std::memcpy(buf_.data(), f.data.data(), n);
            size_ = n;
            tid_ = tid;
            active_ = false;
            return Status::kOk;
        }
        if (n < 2) return refuse(Status::kBadPayload);
        crc_ = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
        std::memcpy(buf_.data(), f.data.data() + 2, n - 2);
        size_ = n - 2;
        tid_ = tid;
        toggle_ = false;
        active_ = true;
        return Status::kInProgress;
    }
    if (!active_) return refuse(Status::kMissingStart);
    // A frame of another transfer, or one repeated (the toggle does not
    // alternate: a CAN controller retransmits a frame whose acknowledgement
    // it missed), is set aside and the transfer goes on, as the transport
    // specification has receivers do; a transfer whose frame was lost
    // never completes, and the next start replaces it.
    if (tid != tid_) return ignore(Status::kBadTransferId);
    if (toggle == toggle_) return ignore(Status::kBadToggle);
    if (size_ + n > buf_.size()) return refuse(Status::kOverlong);
    std::memcpy(buf_.data() + size_, f.data.data(), n);
    size_ += n;
    toggle_ = toggle;
    if (!end) return Status::kInProgress;
    active_ = false;
    if (transfer_crc(type_.signature, buf_.data(), size_) != crc_) return refuse(Status::kBadCrc);
    return Status::kOk;
}

// ---- data types --------------------------------------------------------------

namespace {

template <class Io, class M>
bool raw_command_fields(Io& io, M& m) {
    if constexpr (std::is_same_v<Io, Out>) {
        for (std::size_t i = 0; i < m.n && i < m.cmd.size(); ++i) io.s(m.cmd[i], 14);
        return true;
    } else {
        const std::size_t k = io.r.bits_left() / 14;  // the tail array: as many as the payload holds
        if (k > m.cmd.size()) return false;
        m.n = static_cast<std::uint8_t>(k);
        for (std::size_t i = 0; i < k; ++i) io.s(m.cmd[i], 14);
        return true;
    }
}

template <class Io, class M>
bool esc_status_fields(Io& io, M& m) {
    io.u(m.error_count, 32);
    io.f16(m.voltage_V);
    io.f16(m.current_A);
    io.f16(m.temperature_K);
    io.s(m.rpm, 18);
    io.u(m.power_rating_pct, 7);
    io.u(m.esc_index, 5);
    return true;
}

template <class Io, class A>
void f32x3(Io& io, A& a) {
    for (auto& v : a) io.f32(v);
}
template <class Io, class A>
void f16x3(Io& io, A& a) {
    for (auto& v : a) io.f16(v);
}

template <class Io, class M>
bool raw_imu_fields(Io& io, M& m) {
    io.u(m.timestamp_us, 56);
    io.f32(m.integration_interval_s);
    f16x3(io, m.rate_gyro_latest_radps);
    f32x3(io, m.rate_gyro_integral_rad);
    f16x3(io, m.accelerometer_latest_mps2);
    f32x3(io, m.accelerometer_integral_mps);
    return f16_array(io, m.covariance, m.n_covariance, 0);
}

template <class Io, class M>
bool mag2_fields(Io& io, M& m) {
    io.u(m.sensor_id, 8);
    f16x3(io, m.field_ga);
    return f16_array(io, m.covariance, m.n_covariance, 0);
}

template <class Io, class M>
bool fix2_fields(Io& io, M& m) {
    io.u(m.timestamp_us, 56);
    io.u(m.gnss_timestamp_us, 56);
    io.u(m.gnss_time_standard, 3);
    std::uint16_t pad = 0;  // void13
    io.u(pad, 13);
    io.u(m.num_leap_seconds, 8);
    io.s(m.longitude_deg_1e8, 37);
    io.s(m.latitude_deg_1e8, 37);
    io.s(m.height_ellipsoid_mm, 27);
    io.s(m.height_msl_mm, 27);
    f32x3(io, m.ned_velocity_mps);
    io.u(m.sats_used, 6);
    io.u(m.status, 2);
    io.u(m.mode, 4);
    io.u(m.sub_mode, 6);
    if (!f16_array(io, m.covariance, m.n_covariance, 6)) return false;
    io.f16(m.pdop);
    return true;  // ecef_position_velocity[<=1]: the tail array, always empty here
}

template <class Io, class M>
bool static_pressure_fields(Io& io, M& m) {
    io.f32(m.pressure_Pa);
    io.f16(m.variance_Pa2);
    return true;
}

template <class Io, class M>
bool static_temperature_fields(Io& io, M& m) {
    io.f16(m.temperature_K);
    io.f16(m.variance_K2);
    return true;
}

template <class Io, class M>
bool arming_status_fields(Io& io, M& m) {
    io.u(m.status, 8);
    return true;
}

template <class Io, class M>
bool node_status_fields(Io& io, M& m) {
    io.u(m.uptime_s, 32);
    io.u(m.health, 2);
    io.u(m.mode, 3);
    io.u(m.sub_mode, 3);
    io.u(m.vendor_status, 16);
    return true;
}

// uavcan.protocol.GetNodeInfo response: NodeStatus, SoftwareVersion
// (uint8 major, minor, optional_field_flags; uint32 vcs_commit; uint64
// image_crc), HardwareVersion (uint8 major, minor; uint8[16] unique_id;
// uint8[<=255] certificate_of_authenticity, with its 8-bit length), then
// name as the tail array.
template <class Io, class M>
bool node_info_fields(Io& io, M& m) {
    node_status_fields(io, m.status);
    io.u(m.sw_major, 8);
    io.u(m.sw_minor, 8);
    io.u(m.sw_optional_field_flags, 8);
    io.u(m.sw_vcs_commit, 32);
    // 64 bits, written as two halves (the bit writer takes fewer than 64).
    if constexpr (std::is_same_v<Io, Out>) {
        io.u(static_cast<std::uint32_t>(m.sw_image_crc & 0xFFFFFFFFU), 32);
        io.u(static_cast<std::uint32_t>(m.sw_image_crc >> 32), 32);
    } else {
        std::uint32_t lo = 0, hi = 0;
        io.u(lo, 32);
        io.u(hi, 32);
        m.sw_image_crc = (static_cast<std::uint64_t>(hi) << 32) | lo;
    }
    io.u(m.hw_major, 8);
    io.u(m.hw_minor, 8);
    for (auto& b : m.hw_unique_id) io.u(b, 8);
    if constexpr (std::is_same_v<Io, Out>) {
        io.u(m.n_hw_certificate, 8);
        for (std::size_t i = 0; i < m.n_hw_certificate; ++i) io.u(m.hw_certificate[i], 8);
        const std::size_t k = m.n_name < m.name.size() ? m.n_name : m.name.size();
        for (std::size_t i = 0; i < k; ++i) io.u(static_cast<std::uint8_t>(m.name[i]), 8);
        return true;
    } else {
        io.u(m.n_hw_certificate, 8);
        for (std::size_t i = 0; i < m.n_hw_certificate; ++i) io.u(m.hw_certificate[i], 8);
        const std::size_t k = io.r.bits_left() / 8;
        if (k > m.name.size()) return false;
        m.n_name = static_cast<std::uint8_t>(k);
        for (std::size_t i = 0; i < k; ++i) {
            std::uint8_t c = 0;
            io.u(c, 8);
            m.name[i] = static_cast<char>(c);
        }
        return true;
    }
}

}  // namespace

#define HILBENCH_DRONECAN_TYPE(Type, fields_fn)                                                      \
    Status encode(const Type& m, std::uint8_t* out, std::size_t cap, std::size_t& n) {                         \
        return encode_with(m, out, cap, n, [](Out& o, const Type& x) { return fields_fn(o, x); });            \
    }                                                                                                \
    Status decode(const std::uint8_t* in, std::size_t n, Type& m) {                                 \
        return decode_with(in, n, m, [](In& i, Type& x) { return fields_fn(i, x); });               \
    }

HILBENCH_DRONECAN_TYPE(RawCommand, raw_command_fields)
HILBENCH_DRONECAN_TYPE(EscStatus, esc_status_fields)
HILBENCH_DRONECAN_TYPE(RawImu, raw_imu_fields)
HILBENCH_DRONECAN_TYPE(MagneticFieldStrength2, mag2_fields)
HILBENCH_DRONECAN_TYPE(StaticPressure, static_pressure_fields)
HILBENCH_DRONECAN_TYPE(StaticTemperature, static_temperature_fields)
HILBENCH_DRONECAN_TYPE(Fix2, fix2_fields)
HILBENCH_DRONECAN_TYPE(ArmingStatus, arming_status_fields)
HILBENCH_DRONECAN_TYPE(NodeStatus, node_status_fields)
HILBENCH_DRONECAN_TYPE(NodeInfo, node_info_fields)
#undef HILBENCH_DRONECAN_TYPE

}  // namespace hilbench::can::dronecan
