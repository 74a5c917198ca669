// The membrane kernels' results that the step takes as the same to the bit: the forces from the
// stress the energy guard keeps and those from the positions, and the eight-lane kernels (two
// batches at once, AVX-512; where the target or the processor has none, there is nothing to
// compare) against the four-lane ones (a triangle's rotation is the same whichever loop
// computed it).
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "membrane_lanes.h"
#include "membrane_lanes8.h"

namespace fabric::sim::internal {
namespace {

V4 Random4(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return V4{u(rng), u(rng), u(rng), u(rng)};
}
Lanes3 Random3(std::mt19937& rng, double scale) {
  return {Random4(rng, scale), Random4(rng, scale), Random4(rng, scale)};
}

ElementLanes RandomElements(std::mt19937& rng) {
  return {Random4(rng, 200.0), Random4(rng, 200.0), Random4(rng, 200.0), Random4(rng, 200.0), Random4(rng, 0.01),
          Random4(rng, 0.01),  Random4(rng, 0.01),  Random4(rng, 0.01),  Random4(rng, 1e-4)};
}

// corners of a cell-sized triangle; in batch 1 lane 2 collapses to a point and lane 3 to a line
CornerLanes RandomCorners(std::mt19937& rng, bool degenerate) {
  CornerLanes c{Random3(rng, 0.01), Random3(rng, 0.01), Random3(rng, 0.01)};
  if (degenerate) {
    for (Lanes3* x : {&c.x1, &c.x2}) x->x[2] = c.x0.x[2], x->y[2] = c.x0.y[2], x->z[2] = c.x0.z[2];
    c.x2.x[3] = 2.0 * c.x1.x[3] - c.x0.x[3], c.x2.y[3] = 2.0 * c.x1.y[3] - c.x0.y[3];
    c.x2.z[3] = 2.0 * c.x1.z[3] - c.x0.z[3];
  }
  return c;
}

bool SameBits(const V4& a, const V4& b) { return std::memcmp(&a, &b, sizeof(V4)) == 0; }
bool SameBits(const Lanes3& a, const Lanes3& b) {
  return SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z);
}
bool SameBits(const ForceLanes& a, const ForceLanes& b) {
  for (int k = 0; k < 3; ++k) {
    if (!SameBits(a.f[k], b.f[k])) return false;
  }
  return SameBits(a.g00, b.g00) && SameBits(a.g01, b.g01) && SameBits(a.g02, b.g02) && SameBits(a.g11, b.g11) &&
         SameBits(a.g12, b.g12) && SameBits(a.g22, b.g22);
}

Eigen::Matrix3d Elasticity3() {
  Eigen::Matrix3d c;
  c << 520.0, 150.0, 3.0, 150.0, 410.0, -2.0, 3.0, -2.0, 41.0;
  return c;
}

TEST(MembraneLanes, ForcesFromTheKeptStressAreTheForcesFromThePositions) {
  std::mt19937 rng(11);
  const Eigen::Matrix3d c = Elasticity3();
  for (int round = 0; round < 200; ++round) {
    const ElementLanes e = RandomElements(rng);
    const CornerLanes corners = RandomCorners(rng, round % 2 == 1);
    const RotationLanes r = Polar(e, corners).r;
    double stress[kStressDoubles];
    ASSERT_TRUE(SameBits(EnergiesAndStress(e, r, corners, ElasticityOf(c), stress), Energies(e, r, corners, c)));
    ForceLanes from_positions, from_stress;
    Forces(e, r, corners, c, true, from_positions);
    ForcesFromStress(e, r, stress, true, from_stress);
    ASSERT_TRUE(SameBits(from_positions, from_stress)) << "round " << round;
  }
}

#if FABRIC_LANES8

TEST(MembraneLanes8, TwoBatchesAtOnceGiveTheFourLaneResultsBitForBit) {
  if (!Lanes8Available()) GTEST_SKIP() << "this processor has no AVX-512: the step runs the four-lane kernels only";
  std::mt19937 rng(7);
  const Eigen::Matrix3d c = Elasticity3();
  const Elasticity elasticity = ElasticityOf(c);
  int compared = 0;
  for (int round = 0; round < 200; ++round) {
    const ElementLanes e[2] = {RandomElements(rng), RandomElements(rng)};
    const CornerLanes corners[2] = {RandomCorners(rng, false), RandomCorners(rng, round % 2 == 1)};
    PolarLanes p[2];
    PolarPair8(e, corners, p);
    const RotationLanes r[2] = {p[0].r, p[1].r};
    ForceLanes f[2];
    ForcesPair8(e, r, corners, elasticity, true, f);
    V4 energy[2];
    double stress[2][kStressDoubles];
    EnergiesAndStressPair8(e, r, corners, elasticity, energy, {stress[0], stress[1]});
    ForceLanes from_stress[2];
    ForcesFromStressPair8(e, r, {stress[0], stress[1]}, true, from_stress);
    for (int m = 0; m < 2; ++m) {
      const PolarLanes p4 = Polar(e[m], corners[m]);
      ASSERT_TRUE(SameBits(p4.r.a, p[m].r.a) && SameBits(p4.r.b, p[m].r.b)) << "round " << round << " batch " << m;
      ASSERT_TRUE(SameBits(p4.scale, p[m].scale) && SameBits(p4.normal_norm, p[m].normal_norm) &&
                  SameBits(p4.l1_squared, p[m].l1_squared) && SameBits(p4.r_squared, p[m].r_squared));
      ForceLanes f4;
      Forces(e[m], r[m], corners[m], c, true, f4);
      ASSERT_TRUE(SameBits(f4, f[m])) << "round " << round;
      double stress4[kStressDoubles];
      const V4 energy4 = EnergiesAndStress(e[m], r[m], corners[m], elasticity, stress4);
      ASSERT_TRUE(SameBits(energy4, energy[m]) && SameBits(Energies(e[m], r[m], corners[m], c), energy4))
          << "round " << round;
      ASSERT_EQ(std::memcmp(stress4, stress[m], sizeof stress4), 0) << "round " << round;
      // the forces from the stress the energies kept are the forces from the positions
      ForceLanes f4_from_stress;
      ForcesFromStress(e[m], r[m], stress4, true, f4_from_stress);
      ASSERT_TRUE(SameBits(f4, f4_from_stress) && SameBits(f4, from_stress[m])) << "round " << round;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
}

#else

TEST(MembraneLanes8, TwoBatchesAtOnceGiveTheFourLaneResultsBitForBit) {
  GTEST_SKIP() << "built without AVX-512: the step runs the four-lane kernels only";
}

#endif

}  // namespace
}  // namespace fabric::sim::internal
