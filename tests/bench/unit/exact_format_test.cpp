// signals.csv's number formatting (bench/src/exact_format.hpp) against
// std::to_chars, the definition it must reproduce byte for byte: random
// values over every decade a flight log holds and beyond (where it falls
// back), exact decimal ties (which must round to even), the edges of its
// fast path, and the special values.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "report/exact_format.hpp"

using hilbench::bench::format_fixed6;
using hilbench::bench::format_g9;

namespace {

// One number through a formatter under test, and through std::to_chars
// with the format it must reproduce (the buffer holds even %.6f of 1e308).
std::string ours(char* (*format)(char*, char*, double), double v) {
    char b[400];
    return {b, format(b, b + sizeof b, v)};
}
std::string ref(std::chars_format format, int precision, double v) {
    char b[400];
    return {b, std::to_chars(b, b + sizeof b, v, format, precision).ptr};
}
std::string ours_g9(double v) { return ours(format_g9, v); }
std::string ref_g9(double v) { return ref(std::chars_format::general, 9, v); }
std::string ours_f6(double v) { return ours(format_fixed6, v); }
std::string ref_f6(double v) { return ref(std::chars_format::fixed, 6, v); }

}  // namespace

TEST(ExactFormat, G9MatchesToCharsOnRandomValuesInEveryDecade) {
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> mant(1.0, 10.0);
    std::uniform_int_distribution<int> dec(-12, 12);
    int checked = 0;
    for (int i = 0; i < 200000; ++i) {
        const double v = (i % 2 ? -1 : 1) * mant(rng) * std::pow(10.0, dec(rng));
        ASSERT_EQ(ours_g9(v), ref_g9(v)) << "v = " << std::hexfloat << v;
        ++checked;
    }
    // Raw bit patterns: any double at all, most outside the fast path.
    std::uniform_int_distribution<std::uint64_t> bits;
    for (int i = 0; i < 50000; ++i) {
        const std::uint64_t b = bits(rng);
        double v;
        std::memcpy(&v, &b, sizeof v);
        if (std::isnan(v)) continue;
        ASSERT_EQ(ours_g9(v), ref_g9(v)) << "v = " << std::hexfloat << v;
    }
    EXPECT_EQ(checked, 200000);
}

// The exponent form's fast path (1e-22 <= |v| < 1e-4): random values in
// each of its decades and just outside, short numbers, and its edges.
TEST(ExactFormat, G9MatchesToCharsOnSmallNumbersInTheExponentForm) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> mant(1.0, 10.0);
    std::uniform_int_distribution<int> dec(-24, -4);
    for (int i = 0; i < 200000; ++i) {
        const double v = (i % 2 ? -1 : 1) * mant(rng) * std::pow(10.0, dec(rng));
        ASSERT_EQ(ours_g9(v), ref_g9(v)) << "v = " << std::hexfloat << v;
    }
    for (int k = 1; k < 10000; ++k) {
        for (int e = -26; e <= -8; ++e) {
            const double v = k * std::pow(10.0, e);
            ASSERT_EQ(ours_g9(v), ref_g9(v)) << "v = " << v;
        }
    }
    // The edges: 1e-4 (where a value may round up out of the form), 1e-22,
    // and values whose nine digits round up into the next decade.
    for (double v : {1e-4, 1e-22, 9.9999999995e-5, 9.99999999949e-5, 9.9999999995e-10, 1.00000000005e-12,
                     5e-324, 2.2250738585072014e-308, 1.5e-23, 2.5e-21}) {
        for (double w : {std::nextafter(v, 0.0), v, std::nextafter(v, 1.0)}) {
            EXPECT_EQ(ours_g9(w), ref_g9(w)) << std::hexfloat << w;
            EXPECT_EQ(ours_g9(-w), ref_g9(-w)) << std::hexfloat << -w;
        }
    }
    // Exact binary fractions with many digits: powers of two, whose decimal
    // expansions end in ...5 and make ties in the ninth digit rare but real.
    for (int e = -75; e <= -14; ++e) {
        const double v = std::ldexp(1.0, e);
        for (double w : {v, 3 * v, 5 * v, 7 * v}) EXPECT_EQ(ours_g9(w), ref_g9(w)) << std::hexfloat << w;
    }
}

TEST(ExactFormat, G9RoundsExactTiesToEvenAndCarriesIntoTheNextDecade) {
    // Exactly representable values half-way between two 9-digit results.
    for (double v : {100000000.5, 100000001.5, 123456788.5, 123456789.5, 0.5, 2.5, 1.25, 1.375, 0.0001220703125,
                     99999999.5, 999999999.5, 999999998.5, 9.9999999995, 0.99999999995}) {
        EXPECT_EQ(ours_g9(v), ref_g9(v)) << "v = " << v;
        EXPECT_EQ(ours_g9(-v), ref_g9(-v)) << "v = " << -v;
    }
    // The edges of the fast path and next to them.
    for (double v : {1e-4, 1e9, 9.99999999e8, 0.999999999, 9.999999995, 1e-5, 0.00009999999996}) {
        for (double w : {std::nextafter(v, 0.0), v, std::nextafter(v, 1e300)}) {
            EXPECT_EQ(ours_g9(w), ref_g9(w)) << std::hexfloat << w;
        }
    }
}

// Short numbers (a flight log's 0.5, 12.25, 0.0006, 455.172): the
// trailing zeros of the nine digits go, on both sides of the point.
TEST(ExactFormat, G9MatchesToCharsOnShortNumbersInEveryDecade) {
    int checked = 0;
    for (int k = 1; k < 10000; ++k) {
        for (int e = -8; e <= 9; ++e) {
            const double v = k * std::pow(10.0, e);
            ASSERT_EQ(ours_g9(v), ref_g9(v)) << "v = " << v;
            ASSERT_EQ(ours_g9(-v), ref_g9(-v)) << "v = " << -v;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 9999 * 18);
}

TEST(ExactFormat, SpecialValuesMatchToChars) {
    for (double v : {0.0, -0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), 1e300, -1e-300}) {
        EXPECT_EQ(ours_g9(v), ref_g9(v)) << v;
        EXPECT_EQ(ours_f6(v), ref_f6(v)) << v;
    }
    EXPECT_EQ(ours_g9(std::nan("")), ref_g9(std::nan("")));
}

TEST(ExactFormat, AResultThatDoesNotFitWritesNothingAndReturnsTheEnd) {
    char b[8];
    EXPECT_EQ(format_fixed6(b, b + sizeof b, 1e300), b + sizeof b);
    EXPECT_EQ(format_g9(b, b + 4, 123.456789), b + 4);  // "123.456789" needs 10
    char c[32];
    EXPECT_EQ(std::string(c, format_g9(c, c + sizeof c, 123.456789)), "123.456789");
}

TEST(ExactFormat, Fixed6MatchesToCharsOnRunTimesAndRandomValues) {
    // Every sample time of a day-long run at 125 Hz and 1 kHz, as the bench
    // computes them (t + dt), and random magnitudes.
    for (long k = 0; k < 200000; ++k) {
        const double t = static_cast<double>(k) * 0.008 + 0.008;
        ASSERT_EQ(ours_f6(t), ref_f6(t)) << t;
        const double u = static_cast<double>(k) * 0.001 + 0.001;
        ASSERT_EQ(ours_f6(u), ref_f6(u)) << u;
    }
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> mant(1.0, 10.0);
    std::uniform_int_distribution<int> dec(-9, 14);
    for (int i = 0; i < 100000; ++i) {
        const double v = (i % 3 == 0 ? -1 : 1) * mant(rng) * std::pow(10.0, dec(rng));
        ASSERT_EQ(ours_f6(v), ref_f6(v)) << std::hexfloat << v;
    }
    for (double v : {0.0000005, 0.0000015, 0.0000025, 2.5e-7, 1e-7, 86400.0000005}) {
        EXPECT_EQ(ours_f6(v), ref_f6(v)) << v;
    }
}
