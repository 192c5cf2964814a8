#pragma once
// Unsigned decimals written two digits per division, for the hand-written
// log formatters that run for every line of every run: bus.log timestamps
// (can_protocol/src/candump_log.cpp) and signals.csv's numbers
// (bench/src/exact_format.cpp).
#include <cstdint>
#include <cstring>

namespace hilbench::decimal {

inline constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// v in decimal at p, zero-padded to at least min_width digits (20 digits at
// most are v's own); returns the end of what was written.
inline char* put(char* p, std::uint64_t v, int min_width = 1) {
    char tmp[20];
    int d = 20;
    while (v >= 100u) {
        d -= 2;
        std::memcpy(tmp + d, kPairs + 2 * (v % 100u), 2);
        v /= 100u;
    }
    if (v >= 10u) {
        d -= 2;
        std::memcpy(tmp + d, kPairs + 2 * v, 2);
    } else {
        tmp[--d] = static_cast<char>('0' + v);
    }
    for (int pad = min_width - (20 - d); pad > 0; --pad) *p++ = '0';
    std::memcpy(p, tmp + d, static_cast<std::size_t>(20 - d));
    return p + (20 - d);
}

// Exactly `digits` decimal digits of v (v < 10^digits, digits even),
// zero-padded, written a pair at a time from the right with constant
// divisors; returns the end. For fixed-width fields (bus.log's
// timestamps), where put's general loop cost about 100 instructions each.
template <class U>
inline char* put_fixed(char* p, U v, int digits) {
    for (int d = digits; d > 0; d -= 2) {
        std::memcpy(p + d - 2, kPairs + 2 * (v % 100u), 2);
        v /= 100u;
    }
    return p + digits;
}

}  // namespace hilbench::decimal
