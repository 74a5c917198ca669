// The membrane kernels of membrane_lanes.h on two batches of four triangles at once, in the
// eight lanes of an AVX-512 register: the same operations as the four-lane kernels (lane by
// lane, so the results are those bit for bit), at half the instructions. Built only where the
// target has AVX-512 (FABRIC_LANES8, set by sim/CMakeLists.txt); only membrane_lanes8.cc is
// compiled for it, and these functions take and return the four-lane structs, so no 512-bit
// value crosses into code built without it. membrane_lanes.h's pair functions call them where
// the processor running the program has AVX-512 too (Lanes8Available): valgrind's, for one,
// has not. Private to sim.
#pragma once

#include "lane_kernels.h"
#include "membrane_lanes.h"

namespace fabric::sim::internal {

// whether this build has the eight-lane kernels (only then are the functions below defined)
#if FABRIC_LANES8
constexpr bool kBuiltLanes8 = true;
#else
constexpr bool kBuiltLanes8 = false;
#endif

// whether they run here: built, and this processor has AVX-512 (asked once, when the program
// starts)
bool Lanes8Available() noexcept;

// The eight-lane bodies of membrane_lanes.h's pair functions (which call them where
// Lanes8Available()); PolarOf of batches 0 and 1
void PolarPair8(const ElementLanes (&e)[2], const CornerLanes (&c)[2], PolarLanes (&out)[2]) noexcept;

// ForcesOf of batches 0 and 1
void ForcesPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                const Elasticity& elasticity, bool geometric, ForceLanes (&out)[2]) noexcept;

// EnergiesAndStressOf of batches 0 and 1, their stress into stress[0] and stress[1]
// (kStressDoubles each)
void EnergiesAndStressPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                           const Elasticity& elasticity, V4 (&out)[2], double* const (&stress)[2]) noexcept;

// ForcesFromStressOf of batches 0 and 1 from their stored stress
void ForcesFromStressPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const double* const (&stress)[2],
                          bool geometric, ForceLanes (&out)[2]) noexcept;

}  // namespace fabric::sim::internal
