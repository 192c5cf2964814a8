// Decimal formatting of doubles for signals.csv, exactly as std::to_chars
// formats them (%.9g and %.6f semantics, correctly rounded, ties to even),
// at a fraction of the cost (to_chars with a precision went
// through a general multi-precision path, about 500 instructions a number,
// 31 numbers a row; docs/performance.md).
//
// The fast path covers the values a flight log holds (|v| from 1e-4 to
// below 1e9 for %.9g, below 2^52 for %.6f): v = m * 2^e with e < 0, so
// v * 10^k = m * 10^k / 2^-e, computed exactly in 128-bit integers and
// rounded half to even. Everything else (zero, tiny, huge, non-finite)
// goes to std::to_chars, so the output is std::to_chars's byte for byte;
// tests/bench/unit/exact_format_test.cpp checks that on random values and
// on exact ties.
#pragma once

namespace hilbench::bench {

// %.9g of v into [p, end); returns the end of what was written. The fast
// path needs 24 characters; like std::to_chars, a result that does not fit
// writes nothing and returns end.
char* format_g9(char* p, char* end, double v);
// %.6f of v into [p, end); as format_g9 (%.6f of 1e300 is 308 characters).
char* format_fixed6(char* p, char* end, double v);

}  // namespace hilbench::bench
