#include "hilbench/controller_binding/params.hpp"

#include <cstring>

namespace hilbench::binding {
namespace {

using controller::Scalar;

// Every field of a BindingConfig, in image order; one list serves the writer
// and the reader, so they cannot disagree.
template <class V>
void visit(BindingConfig& c, V& v) {
    v.u8(c.kind);
    auto common = [&v](controller::CommonConfig& k) {
        v.f(k.dt_s);
        v.f(k.attitude_ref_limit_rad);
        v.f(k.rate_ref_limit_radps);
        v.f(k.model.Ixx_kgm2);
        v.f(k.model.Iyy_kgm2);
        v.f(k.model.Izz_kgm2);
        v.f(k.model.mixer.arm_length_m);
        v.f(k.model.mixer.yaw_moment_arm_m);
        v.f(k.model.mixer.thrust_per_esc_N);
        v.f(k.model.mixer.u_max_N);
        v.f(k.model.mixer.esc_min);
        v.f(k.model.mixer.esc_max);
        // The airframe (PX4's CA_ROTOR_COUNT, CA_ROTORn_PX/PY/KM): every
        // slot is written, so the image's length does not depend on it.
        v.u8(k.model.mixer.allocation);
        v.rotors(k.model.mixer.rotor_count);
        for (auto& r : k.model.mixer.rotor) {
            v.f(r.x_m);
            v.f(r.y_m);
            v.f(r.yaw_per_thrust_m);
        }
    };
    auto pid = [&v](controller::PidGains& g) {
        v.f(g.Kc);
        v.f(g.tauI_s);
        v.f(g.tauD_s);
        v.f(g.deriv_filter_N);
        v.f(g.out_min);
        v.f(g.out_max);
    };
    auto smc = [&v](controller::SmcDobGains& g) {
        v.f(g.K1);
        v.f(g.K2);
        v.f(g.boundary_layer);
        v.u8(g.variant);
    };
    common(c.smc.common);
    smc(c.smc.roll);
    smc(c.smc.pitch);
    smc(c.smc.yaw);
    pid(c.smc.outer);
    common(c.pid.common);
    pid(c.pid.inner);
    pid(c.pid.yaw);
    pid(c.pid.outer);
    v.u16(c.failsafe.hold_periods);
    v.f(c.failsafe.max_abs_angle_rad);
    v.f(c.failsafe.max_abs_rate_radps);
    v.f(c.failsafe.idle_esc);
    v.i16(c.stale_periods);
}

void put_u32(std::uint8_t* p, std::uint32_t x) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(x >> (8 * i));
}
std::uint32_t get_u32(const std::uint8_t* p) {
    std::uint32_t x = 0;
    for (int i = 0; i < 4; ++i) x |= std::uint32_t(p[i]) << (8 * i);
    return x;
}

struct Sizer {
    std::size_t n = 0;
    template <class E> void u8(E&) { n += 1; }
    void rotors(int&) { n += 1; }
    void u16(std::uint16_t&) { n += 2; }
    void i16(int&) { n += 2; }
    void f(Scalar&) { n += 4; }
};

struct Writer {
    std::uint8_t* p;
    template <class E> void u8(E& e) { *p++ = static_cast<std::uint8_t>(e); }
    void rotors(int& n) { *p++ = static_cast<std::uint8_t>(n); }
    void u16(std::uint16_t& x) {
        p[0] = static_cast<std::uint8_t>(x);
        p[1] = static_cast<std::uint8_t>(x >> 8);
        p += 2;
    }
    void i16(int& x) {
        std::uint16_t u = static_cast<std::uint16_t>(x);
        u16(u);
    }
    void f(Scalar& x) {
        const float v = static_cast<float>(x);
        std::uint32_t u = 0;
        std::memcpy(&u, &v, 4);
        put_u32(p, u);
        p += 4;
    }
};

struct Reader {
    const std::uint8_t* p;
    bool ok = true;
    void u8(ControllerKind& k) {
        ok = ok && *p <= 1;
        k = static_cast<ControllerKind>(*p++);
    }
    void u8(controller::DobVariant& d) {
        ok = ok && *p <= 1;
        d = static_cast<controller::DobVariant>(*p++);
    }
    void u8(controller::Allocation& a) {
        ok = ok && *p <= 1;
        a = static_cast<controller::Allocation>(*p++);
    }
    void rotors(int& n) {
        ok = ok && *p >= controller::kMinMotors && *p <= controller::kMaxMotors;
        n = *p++;
    }
    void u16(std::uint16_t& x) {
        x = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
        p += 2;
    }
    void i16(int& x) {
        std::uint16_t u = 0;
        u16(u);
        ok = ok && u >= 1 && u <= 1000;  // the gains loader's range
        x = u;
    }
    void f(Scalar& x) {
        const std::uint32_t u = get_u32(p);
        p += 4;
        float v = 0;
        std::memcpy(&v, &u, 4);
        ok = ok && controller::is_finite(Scalar(v));
        x = Scalar(v);
    }
};

std::size_t payload_size() {
    BindingConfig c;
    Sizer s;
    visit(c, s);
    return s.n;
}

constexpr std::size_t kHeader = 8;

}  // namespace

const char* params_status_name(ParamsStatus s) noexcept {
    switch (s) {
        case ParamsStatus::kOk: return "ok";
        case ParamsStatus::kTooSmall: return "image too small";
        case ParamsStatus::kBadMagic: return "no parameter image (bad magic)";
        case ParamsStatus::kBadVersion: return "parameter image of another version";
        case ParamsStatus::kBadLength: return "parameter payload of the wrong length";
        case ParamsStatus::kBadCrc: return "parameter image CRC mismatch";
        case ParamsStatus::kBadValue: return "parameter value out of range";
    }
    return "unknown";
}

std::uint32_t crc32_ieee(const std::uint8_t* p, std::size_t n) noexcept {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= p[i];
        for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

std::size_t write_params(const BindingConfig& c, std::uint8_t* out, std::size_t cap) noexcept {
    const std::size_t payload = payload_size();
    const std::size_t total = kHeader + payload + 4;
    if (cap < total) return 0;
    put_u32(out, kParamsMagic);
    out[4] = static_cast<std::uint8_t>(kParamsVersion);
    out[5] = static_cast<std::uint8_t>(kParamsVersion >> 8);
    out[6] = static_cast<std::uint8_t>(payload);
    out[7] = static_cast<std::uint8_t>(payload >> 8);
    BindingConfig copy = c;  // visit() takes non-const references for the reader's sake
    Writer w{out + kHeader};
    visit(copy, w);
    put_u32(out + kHeader + payload, crc32_ieee(out, kHeader + payload));
    return total;
}

ParamsStatus read_params(const std::uint8_t* in, std::size_t size, BindingConfig& c) noexcept {
    if (size < kHeader) return ParamsStatus::kTooSmall;
    if (get_u32(in) != kParamsMagic) return ParamsStatus::kBadMagic;
    if ((in[4] | (in[5] << 8)) != kParamsVersion) return ParamsStatus::kBadVersion;
    const std::size_t payload = static_cast<std::size_t>(in[6] | (in[7] << 8));
    if (payload != payload_size()) return ParamsStatus::kBadLength;
    if (size < kHeader + payload + 4) return ParamsStatus::kTooSmall;
    if (crc32_ieee(in, kHeader + payload) != get_u32(in + kHeader + payload)) return ParamsStatus::kBadCrc;
    BindingConfig r;
    Reader rd{in + kHeader};
    visit(r, rd);
    if (!rd.ok) return ParamsStatus::kBadValue;
    c = r;
    return ParamsStatus::kOk;
}

}  // namespace hilbench::binding
