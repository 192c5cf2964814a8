// Fixed-length vector operations for CVODE's serial N_Vector.
//
// The body state CVODE integrates has 6 entries (plant.hpp, kBodyStates).
// At that length the serial N_Vector's operations cost far more than their
// arithmetic: callgrind counted about 250 instructions for one
// N_VLinearSum_Serial call (case dispatch, then a loop with run-time alias
// checks for vectorisation), and CVODE makes about 130 of them per 8 ms
// control period in the closed loop (docs/performance.md). These versions
// have the length as a template constant, so each loop is unrolled into a
// few loads, multiplies and stores.
//
// They compute exactly what the serial operations compute, element by
// element in the same order and with the same special cases (a == 1,
// a == -1, a == b, ...), so results are bit-identical: the test
// FixedNVector.* compares every operation with the serial one, and the
// bench's signals.csv is byte-identical either way (docs/performance.md).
//
// Only the operation table changes: the vector stays a serial N_Vector
// (N_VGetArrayPointer works, SUNDIALS owns the memory), and CVODE's internal
// vectors, being clones, inherit the table.
#pragma once

#include <nvector/nvector_serial.h>

namespace hilbench::plant::detail {

// The lengths there are fixed-length operations for.
constexpr sunindextype kFixedNVectorLength = 6;

// Replaces the operations CVODE (Adams, fixed-point iteration, root finding,
// fused vector operations) calls per step with fixed-length versions.
// False, and v unchanged, if v is not a serial vector of a supported length.
bool use_fixed_length_ops(N_Vector v);

}  // namespace hilbench::plant::detail
