#include "report/exact_format.hpp"

#include "hilbench/common/decimal.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <system_error>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hilbench::bench {
namespace {

__extension__ typedef unsigned __int128 u128;  // GCC and Clang on 64-bit targets

constexpr std::uint64_t kPow10[20] = {1ull,
                                      10ull,
                                      100ull,
                                      1000ull,
                                      10000ull,
                                      100000ull,
                                      1000000ull,
                                      10000000ull,
                                      100000000ull,
                                      1000000000ull,
                                      10000000000ull,
                                      100000000000ull,
                                      1000000000000ull,
                                      10000000000000ull,
                                      100000000000000ull,
                                      1000000000000000ull,
                                      10000000000000000ull,
                                      100000000000000000ull,
                                      1000000000000000000ull,
                                      10000000000000000000ull};

// round(a * 10^k), ties to even, exactly; a > 0 normal with a binary
// exponent below 0 (a < 2^52), 0 <= k <= 19. False outside that, or when
// the result does not fit in 64 bits.
bool scaled_round(double a, int k, std::uint64_t& q) {
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int biased = static_cast<int>((bits >> 52) & 0x7FF);
    if (biased == 0 || biased == 0x7FF) return false;  // zero, subnormal, inf, nan
    const std::uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
    const int shift = 1075 - biased;  // a = m * 2^-shift
    if (shift <= 0 || shift >= 127 || k < 0 || k > 19) return false;
    const u128 num = static_cast<u128>(m) * kPow10[k];  // < 2^53 * 10^19 < 2^117
    const u128 one = static_cast<u128>(1) << shift;
    u128 whole = num >> shift;
    const u128 rest = num & (one - 1);
    const u128 half = one >> 1;
    if (rest > half || (rest == half && (whole & 1) != 0)) ++whole;
    if (whole > static_cast<u128>(UINT64_MAX)) return false;
    q = static_cast<std::uint64_t>(whole);
    return true;
}

// 10^k, exact, 0 <= k <= 30: a table, not a loop of k multiplications at
// every call (scaled_round_wide runs for a tenth of a 1 kHz log's numbers).
constexpr std::array<u128, 31> kPow10Wide = [] {
    std::array<u128, 31> t{};
    u128 p = 1;
    for (auto& e : t) {
        e = p;
        p *= 10;
    }
    return t;
}();

// scaled_round for the small numbers of %g's exponent form (1e-22 <= a <
// 1e-4: 10^k up to 10^30, beyond 64 bits): the product m * 10^k, up to 2^153,
// is kept as hi * 2^64 + lo, and a's binary exponent puts the point at
// 2^shift with 64 <= shift <= 127, so the remainder fits in 128 bits. False
// outside that.
bool scaled_round_wide(double a, int k, std::uint64_t& q) {
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int biased = static_cast<int>((bits >> 52) & 0x7FF);
    if (biased == 0 || biased == 0x7FF || k < 0 || k > 30) return false;
    const int shift = 1075 - biased;  // a = m * 2^-shift
    if (shift < 64 || shift > 127) return false;
    const std::uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
    const u128 p = kPow10Wide[static_cast<std::size_t>(k)];
    const u128 low = static_cast<u128>(m) * static_cast<std::uint64_t>(p);                // < 2^117
    const u128 hi = static_cast<u128>(m) * static_cast<std::uint64_t>(p >> 64) + (low >> 64);  // < 2^90
    const auto lo = static_cast<std::uint64_t>(low);
    const int up = shift - 64;  // the point's place in hi
    u128 whole = hi >> up;
    const u128 rest = ((hi & ((static_cast<u128>(1) << up) - 1)) << 64) | lo;  // < 2^shift
    const u128 half = static_cast<u128>(1) << (shift - 1);
    if (rest > half || (rest == half && (whole & 1) != 0)) ++whole;
    if (whole > static_cast<u128>(UINT64_MAX)) return false;
    q = static_cast<std::uint64_t>(whole);
    return true;
}

// q's nine digits (10^8 <= q < 10^9) written two at a time with constant
// divisors (not q split at a variable power of ten, then trimmed a division
// at a time): the keeper formats about 40 000 of these per 10 s of flight.
// Returns how many are significant once trailing zeros go.
[[gnu::always_inline]] inline int nine_digits(std::uint64_t q, char* d) {
    const auto q32 = static_cast<std::uint32_t>(q);
    const std::uint32_t lead = q32 / 100000000u;
    const std::uint32_t rest = q32 - lead * 100000000u;
    const std::uint32_t hi = rest / 10000u, lo = rest % 10000u;
    d[0] = static_cast<char>('0' + lead);
    std::memcpy(d + 1, decimal::kPairs + 2 * (hi / 100u), 2);
    std::memcpy(d + 3, decimal::kPairs + 2 * (hi % 100u), 2);
    std::memcpy(d + 5, decimal::kPairs + 2 * (lo / 100u), 2);
    std::memcpy(d + 7, decimal::kPairs + 2 * (lo % 100u), 2);
    int n = 9;
    while (n > 1 && d[n - 1] == '0') --n;
    return n;
}

// 10^e as the nearest double, -23 <= e <= 9.
constexpr double kPow10Double[] = {1e-23, 1e-22, 1e-21, 1e-20, 1e-19, 1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13,
                                   1e-12, 1e-11, 1e-10, 1e-9,  1e-8,  1e-7,  1e-6,  1e-5,  1e-4,  1e-3,  1e-2,
                                   1e-1,  1e0,   1e1,   1e2,   1e3,   1e4,   1e5,   1e6,   1e7,   1e8,   1e9};

// floor(log10(a)), nearly always: from a's binary exponent (1233 / 4096 is
// log10(2) to 4 digits), which gives it or one less, then one comparison
// with the next power of ten. Near a power of ten the double comparison can
// still be one off, and rounding to nine digits can carry into the next
// decade: format_g9 corrects the guess from the digits, but with the
// comparison it rarely has to (a second scaled_round was half the values).
int decimal_exponent_guess(double a) {
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int e2 = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
    int x = (e2 * 1233) >> 12;  // arithmetic shift (C++20): floor for negative e2 too
    if (x >= -23 && x <= 8 && a >= kPow10Double[x + 1 + 23]) ++x;
    return x;
}

constexpr long kFastRoom = 24;  // sign, 9 digits, point, up to 12 decimals

// std::to_chars itself, for what the fast paths do not take.
char* fallback(char* p, char* end, double v, std::chars_format format, int precision) {
    const auto r = std::to_chars(p, end, v, format, precision);
    return r.ec == std::errc{} ? r.ptr : end;
}

// X = floor(log10(a)) of a rounded to nine digits, lo <= X <= hi, and
// q = round(a * 10^(8 - X)), 10^8 <= q < 10^9: X guessed from a's binary
// exponent, then corrected by q itself. False when X leaves [lo, hi] or
// `round` cannot take the scale.
template <class Round>
bool nine_digit_q(double a, int lo, int hi, Round round, int& x, std::uint64_t& q) {
    x = std::clamp(decimal_exponent_guess(a), lo, hi);
    for (int tries = 0; tries < 3; ++tries) {
        if (x < lo || x > hi || !round(a, 8 - x, q)) return false;
        if (q >= kPow10[9]) {
            ++x;
        } else if (q < kPow10[8]) {
            --x;
        } else {
            return true;
        }
    }
    return false;
}

// %.9g's exponent form for 1e-22 <= a < 1e-4 ("d.dddddddde-XX", trailing
// zeros removed): a tenth of a 1 kHz log's numbers, which std::to_chars
// took at about 600 instructions each. nullptr when a value rounds out of
// the form (up to 1e-4) or scaled_round_wide cannot take it.
char* small_g9(char* p, double v, double a) {
    int x = 0;
    std::uint64_t q = 0;
    if (!nine_digit_q(a, -22, -5, scaled_round_wide, x, q)) return nullptr;
    char d[9];
    const int n = nine_digits(q, d);
    if (v < 0) *p++ = '-';
    *p++ = d[0];
    if (n > 1) {
        *p++ = '.';
        std::memcpy(p, d + 1, static_cast<std::size_t>(n - 1));
        p += n - 1;
    }
    *p++ = 'e';
    *p++ = '-';
    std::memcpy(p, decimal::kPairs + 2 * (-x), 2);  // 5 <= -x <= 22: always two digits
    return p + 2;
}

}  // namespace

char* format_g9(char* p, char* end, double v) {
    const double a = std::fabs(v);
    // Zero is a quarter of a flight log's numbers (the unused disturbance
    // and rate-reference columns); to_chars takes its general path for it.
    if (a == 0 && end - p >= 2) {
        if (std::signbit(v)) *p++ = '-';
        *p++ = '0';
        return p;
    }
    if (a >= 1e-22 && a < 1e-4 && end - p >= kFastRoom) {
        if (char* e = small_g9(p, v, a)) return e;
    }
    if (!(a >= 1e-4 && a < 1e9) || end - p < kFastRoom) return fallback(p, end, v, std::chars_format::general, 9);
    int x = 0;
    std::uint64_t q = 0;
    if (!nine_digit_q(a, -4, 8, scaled_round, x, q)) return fallback(p, end, v, std::chars_format::general, 9);
    // %g's style f with 8 - x decimals, trailing zeros removed.
    char d[9];
    const int n = nine_digits(q, d);  // significant digits left once trailing zeros go
    if (v < 0) *p++ = '-';
    if (x >= 0) {
        const int whole = x + 1;  // the integer part: q's first x + 1 digits
        std::memcpy(p, d, static_cast<std::size_t>(whole));
        p += whole;
        if (n > whole) {
            *p++ = '.';
            std::memcpy(p, d + whole, static_cast<std::size_t>(n - whole));
            p += n - whole;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (int z = 0; z < -x - 1; ++z) *p++ = '0';
        std::memcpy(p, d, static_cast<std::size_t>(n));
        p += n;
    }
    return p;
}

char* format_fixed6(char* p, char* end, double v) {
    const double a = std::fabs(v);
    std::uint64_t q = 0;
    if (!(a >= 1e-7 && a < 1e12) || end - p < kFastRoom || !scaled_round(a, 6, q)) {
        return fallback(p, end, v, std::chars_format::fixed, 6);
    }
    if (v < 0) *p++ = '-';
    const std::uint64_t whole = q / kPow10[6];
    p = decimal::put(p, whole);
    *p++ = '.';
    return decimal::put(p, q % kPow10[6], 6);
}

}  // namespace hilbench::bench
