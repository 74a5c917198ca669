// The eight-lane membrane kernels (two batches at once, AVX-512) against the four-lane ones:
// the same results bit for bit, which the step relies on (a triangle's rotation is the same
// whichever loop computed it). Where the target or the processor has no AVX-512 there is
// nothing to compare.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "membrane_lanes.h"
#include "membrane_lanes8.h"

namespace fabric::sim::internal {
namespace {

#if FABRIC_LANES8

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

TEST(MembraneLanes8, TwoBatchesAtOnceGiveTheFourLaneResultsBitForBit) {
  if (!Lanes8Available()) GTEST_SKIP() << "this processor has no AVX-512: the step runs the four-lane kernels only";
  std::mt19937 rng(7);
  Eigen::Matrix3d c;
  c << 520.0, 150.0, 3.0, 150.0, 410.0, -2.0, 3.0, -2.0, 41.0;
  const Elasticity elasticity = ElasticityOf(c);
  int compared = 0;
  for (int round = 0; round < 200; ++round) {
    const ElementLanes e[2] = {RandomElements(rng), RandomElements(rng)};
    const CornerLanes corners[2] = {RandomCorners(rng, false), RandomCorners(rng, round % 2 == 1)};
    PolarLanes p[2];
    PolarPair(e, corners, p);
    const RotationLanes r[2] = {p[0].r, p[1].r};
    ForceLanes f[2];
    ForcesPair(e, r, corners, elasticity, true, f);
    V4 energy[2];
    EnergiesPair(e, r, corners, elasticity, energy);
    for (int m = 0; m < 2; ++m) {
      const PolarLanes p4 = Polar(e[m], corners[m]);
      ASSERT_TRUE(SameBits(p4.r.a, p[m].r.a) && SameBits(p4.r.b, p[m].r.b)) << "round " << round << " batch " << m;
      ASSERT_TRUE(SameBits(p4.scale, p[m].scale) && SameBits(p4.normal_norm, p[m].normal_norm) &&
                  SameBits(p4.l1_squared, p[m].l1_squared) && SameBits(p4.r_squared, p[m].r_squared));
      ForceLanes f4;
      Forces(e[m], r[m], corners[m], c, true, f4);
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(SameBits(f4.f[k], f[m].f[k])) << "round " << round << " corner " << k;
      ASSERT_TRUE(SameBits(f4.g00, f[m].g00) && SameBits(f4.g01, f[m].g01) && SameBits(f4.g02, f[m].g02) &&
                  SameBits(f4.g11, f[m].g11) && SameBits(f4.g12, f[m].g12) && SameBits(f4.g22, f[m].g22));
      ASSERT_TRUE(SameBits(Energies(e[m], r[m], corners[m], c), energy[m])) << "round " << round;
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
