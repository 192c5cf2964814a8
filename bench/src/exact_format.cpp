#include "exact_format.hpp"

#include "hilbench/common/decimal.hpp"

#include <algorithm>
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

// floor(log10(a)) or one less, from a's binary exponent alone (1233 / 4096
// is log10(2) to 4 digits): format_g9 corrects the guess from the digits.
int decimal_exponent_guess(double a) {
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int e2 = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
    return (e2 * 1233) >> 12;  // arithmetic shift (C++20): floor for negative e2 too
}

constexpr long kFastRoom = 24;  // sign, 9 digits, point, up to 12 decimals

// std::to_chars itself, for what the fast paths do not take.
char* fallback(char* p, char* end, double v, std::chars_format format, int precision) {
    const auto r = std::to_chars(p, end, v, format, precision);
    return r.ec == std::errc{} ? r.ptr : end;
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
    if (!(a >= 1e-4 && a < 1e9) || end - p < kFastRoom) return fallback(p, end, v, std::chars_format::general, 9);
    // X = floor(log10(a)) of the value rounded to 9 digits: guessed from
    // a's binary exponent, then corrected by the integer result itself.
    int x = std::clamp(decimal_exponent_guess(a), -4, 8);
    std::uint64_t q = 0;
    for (int tries = 0;; ++tries) {
        if (tries == 3 || x < -4 || x > 8 || !scaled_round(a, 8 - x, q)) return fallback(p, end, v, std::chars_format::general, 9);
        if (q >= kPow10[9]) {
            ++x;
        } else if (q < kPow10[8]) {
            --x;
        } else {
            break;
        }
    }
    // %g's style f with 8 - x decimals, trailing zeros removed. q's nine
    // digits are written two at a time with constant divisors (not q split
    // at a variable power of ten, then trimmed a division at a time): the
    // keeper formats about 40 000 of these per 10 s of flight.
    const auto q32 = static_cast<std::uint32_t>(q);  // < 10^9
    const std::uint32_t lead = q32 / 100000000u;
    const std::uint32_t rest = q32 - lead * 100000000u;
    const std::uint32_t hi = rest / 10000u, lo = rest % 10000u;
    char d[9];
    d[0] = static_cast<char>('0' + lead);
    std::memcpy(d + 1, decimal::kPairs + 2 * (hi / 100u), 2);
    std::memcpy(d + 3, decimal::kPairs + 2 * (hi % 100u), 2);
    std::memcpy(d + 5, decimal::kPairs + 2 * (lo / 100u), 2);
    std::memcpy(d + 7, decimal::kPairs + 2 * (lo % 100u), 2);
    int n = 9;  // significant digits left once trailing zeros go
    while (n > 1 && d[n - 1] == '0') --n;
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
