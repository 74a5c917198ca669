// Fingertip spheres against the cloth: reactions, balance, pinch friction, double contacts,
// restitution.
#include "fabric/sim/contact.h"

#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

FingerSpec Finger(const std::string& name, const Eigen::Vector3d& at, double mu = 0.0) {
  FingerSpec f;
  f.name = name;
  f.radius = 0.008;
  f.path = {{0.0, at}};
  f.friction_static = mu;
  f.friction_kinetic = mu;
  return f;
}

// a 20 x 20 cm cloth pinned on all four edges (it sags about 5 mm), a fingertip pressed to
// `depth` below z = 0
struct PressResult {
  Eigen::Vector3d finger, pins, weight;
  int contacts;
};

PressResult Press(double depth) {
  auto spec = testing::GridScene(0.2, 0.2, 41, 41, testing::ClothMaterial(true));
  PinGridEdges(spec, {GridEdge::kXMinus, GridEdge::kXPlus, GridEdge::kYMinus, GridEdge::kYPlus});
  spec.dt = 0.005;
  spec.material.damping.stretch = 0.01;
  spec.solver.tolerance = 1e-9;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 3000;
  FingerSpec f = Finger("index", {0.1, 0.1, 0.02});
  f.path = {{0.0, {0.1, 0.1, 0.012}}, {0.2, {0.1, 0.1, 0.008 - depth}}};
  spec.fingers = {f};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  int calm = 0;
  for (int k = 0; k < 20000 && calm < 20; ++k) {
    SetFingersFromPaths(m, s);
    Step(m, s);
    calm = (s.time > 0.2 && MaxSpeed(s) < 1e-7) ? calm + 1 : 0;
  }
  EXPECT_GE(calm, 20) << "depth " << depth << " did not come to rest";
  PressResult r{s.fingers[0].force, Eigen::Vector3d::Zero(), m.total_mass() * m.gravity,
                static_cast<int>(s.fingers[0].contacts.size())};
  for (int i : m.pinned) r.pins += s.reaction.segment<3>(3 * i);
  return r;
}

TEST(Contact, PressedSphereFeelsAReactionThatGrowsWithDepthAndBalancesThePins) {
  double previous = 0.0;
  for (double depth : {0.008, 0.012, 0.016}) {
    const PressResult r = Press(depth);
    const double imbalance = (r.pins + r.weight - r.finger).norm() / r.finger.norm();
    std::printf("press depth %.0f mm: finger force %.5f N up, %d contacts, balance error %.2e\n", 1e3 * depth,
                r.finger.z(), r.contacts, imbalance);
    EXPECT_GT(r.finger.z(), previous);  // the cloth pushes the finger up, more the deeper
    // the row-alternating triangulation is not mirror symmetric vertex by vertex
    EXPECT_LT(std::hypot(r.finger.x(), r.finger.y()), 1e-2 * r.finger.z());
    EXPECT_LT(imbalance, 5e-3);
    EXPECT_GT(r.contacts, 0);
    previous = r.finger.z();
  }
}

TEST(Contact, ClothRestingOnASphereLoadsItWithItsWeight) {
  // a small free cloth draped on a fixed sphere, no pins: the sphere carries all the weight
  auto spec = testing::GridScene(0.03, 0.03, 13, 13, testing::ClothMaterial(true));
  spec.dt = 0.005;
  spec.material.damping = {0.02, 0.05};
  spec.solver.tolerance = 1e-9;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 3000;
  FingerSpec f = Finger("index", {0.015, 0.015, -0.0079}, 1.0);
  f.radius = 0.008;
  spec.fingers = {f};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  ASSERT_TRUE(testing::RunToRest(m, s, 1e-7, 20000));
  const Eigen::Vector3d weight = m.total_mass() * m.gravity;
  EXPECT_LT((weight - s.fingers[0].force).norm(), 5e-3 * weight.norm())
      << "finger " << s.fingers[0].force.transpose() << " weight " << weight.transpose();
}

// a 4 x 4 cm cloth hanging in the z = 0 plane (gravity -y), pinched at its top centre between
// an index above and a thumb below
double PinchDrop(double mu) {
  auto spec = testing::GridScene(0.04, 0.04, 9, 9, testing::ClothMaterial(true));
  spec.gravity = {0.0, -9.81, 0.0};
  spec.dt = 0.002;
  const double r = 0.008, overlap = 0.0005;
  FingerSpec index = Finger("index", {0.02, 0.035, r - overlap / 2}, mu);
  FingerSpec thumb = Finger("thumb", {0.02, 0.035, -(r - overlap / 2)}, mu);
  index.grip = thumb.grip = 1.0;
  spec.fingers = {index, thumb};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  int pinched_steps = 0;
  for (int k = 0; k < 250; ++k) {
    Step(m, s);
    if (s.fingers[0].num_pinched > 0) ++pinched_steps;
  }
  EXPECT_GT(pinched_steps, 0);
  if (mu > 0.0) {
    // the squeezed cloth pushes the index up (+z) and the thumb down, by the grip each, and
    // they share its weight
    EXPECT_NEAR(s.fingers[0].force.z(), 1.0, 1e-6);
    EXPECT_NEAR(s.fingers[1].force.z(), -1.0, 1e-6);
    const double weight = m.total_mass() * 9.81;
    EXPECT_NEAR(s.fingers[0].force.y() + s.fingers[1].force.y(), -weight, 1e-3 * weight);
  }
  const int top = 4 + 9 * 7;
  return m.rest_positions[top].y() - s.x[3 * top + 1];
}

TEST(Contact, PinchHoldsTheClothWithFrictionAndLetsItSlipWithout) {
  const double held = PinchDrop(0.5), slipped = PinchDrop(0.0);
  std::printf("pinch: the pinched vertex dropped %.3f mm with friction, %.1f mm without\n", 1e3 * held, 1e3 * slipped);
  EXPECT_LT(held, 1e-3);
  EXPECT_GT(slipped, 0.1);  // 0.5 s of free fall is 1.2 m
}

TEST(Contact, DoubleContactsStayOnTheLineBothTangentPlanesLeave) {
  // a free patch (no gravity) thrown past two overlapping fingertips whose lens holds its
  // centre vertex: normals about 100 degrees apart, a wedge
  auto spec = testing::GridScene(0.02, 0.02, 5, 5, testing::ClothMaterial(true));
  spec.gravity.setZero();
  spec.fingers = {Finger("index", {0.005, 0.01, 0.004}), Finger("thumb", {0.015, 0.01, 0.004})};
  // the patch is thrown away from the fingers, so the lens vertices, moved 2-4 mm onto the
  // spheres at once, are held back by them: the solve pulls on them, and the step would let
  // them go at once (solver.release_pulling_contacts); this test is about the two-axis filter
  spec.solver.release_pulling_contacts = false;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int i = 0; i < m.num_vertices; ++i) s.v.segment<3>(3 * i) = Eigen::Vector3d(0.1, 0.2, -0.3);
  int wedges = 0;
  for (int k = 0; k < 20; ++k) {
    Step(m, s);
    for (int i : s.contact_vertices) {
      const VertexContact& c = s.contact[i];
      if (c.kind != ContactKind::kWedge) continue;
      ++wedges;
      // the vertex started the step on both spheres and moved only along their common line
      const Eigen::Vector3d start = s.x.segment<3>(3 * i) - m.dt * s.v.segment<3>(3 * i);
      for (int f = 0; f < 2; ++f) {
        EXPECT_NEAR(s.v.segment<3>(3 * i).dot(c.normal[f]), 0.0, 1e-9) << "vertex " << i << " finger " << f;
        EXPECT_NEAR((start - s.fingers[f].center).norm(), m.fingers[f].radius, 1e-9);
      }
    }
  }
  EXPECT_GT(wedges, 0);
}

double ReboundSpeed(double restitution) {
  // a free cloth patch falling at 0.5 m/s onto a fixed sphere, no gravity
  auto spec = testing::GridScene(0.02, 0.02, 5, 5, testing::ClothMaterial(false));
  spec.gravity.setZero();
  FingerSpec f = Finger("index", {0.01, 0.01, -0.0085});
  f.restitution = restitution;
  spec.fingers = {f};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int i = 0; i < m.num_vertices; ++i) s.v[3 * i + 2] = -0.5;
  for (int k = 0; k < 20; ++k) {
    Step(m, s);
    if (!s.fingers[0].contacts.empty()) {
      const int i = s.fingers[0].contacts[0];
      return s.v.segment<3>(3 * i).dot(s.contact[i].normal[0]);
    }
  }
  ADD_FAILURE() << "no contact";
  return 0.0;
}

TEST(Contact, RestitutionZeroStopsTheApproachAndOneReversesIt) {
  EXPECT_NEAR(ReboundSpeed(0.0), 0.0, 1e-9);
  EXPECT_NEAR(ReboundSpeed(1.0), 0.5, 1e-6);
  EXPECT_NEAR(ReboundSpeed(0.5), 0.25, 1e-6);
}

struct Stroke {
  double drag;    // mean force on the finger along the stroke, N
  double normal;  // mean force on the finger along z, N
};

Stroke StrokeDrag(double mu) {
  auto spec = testing::GridScene(0.2, 0.2, 32, 32, testing::ClothMaterial(true));
  PinGridEdges(spec, {GridEdge::kXMinus, GridEdge::kXPlus, GridEdge::kYMinus, GridEdge::kYPlus});
  FingerSpec f = Finger("index", {0.05, 0.1, 0.012}, mu);
  f.path = {{0.0, {0.05, 0.1, 0.012}}, {0.2, {0.05, 0.1, -0.006}}, {0.6, {0.15, 0.1, -0.006}}};
  spec.fingers = {f};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  double drag = 0.0, normal = 0.0;
  int samples = 0;
  for (int k = 0; k < 500; ++k) {
    SetFingersFromPaths(m, s);
    Step(m, s);
    if (s.time > 0.3 && s.time < 0.5) {
      drag += s.fingers[0].force.x();
      normal += s.fingers[0].force.z();
      ++samples;
    }
  }
  return {drag / samples, normal / samples};
}

TEST(Contact, FrictionDragsAgainstAStroke) {
  const Stroke with = StrokeDrag(0.5), without = StrokeDrag(0.0);
  std::printf("stroke along +x: mean force on the finger along x %.5f N with mu 0.5 (normal %.5f N), %.5f N without\n",
              with.drag, with.normal, without.drag);
  EXPECT_LT(with.drag, without.drag);  // the cloth pulls the finger back (-x), more with friction
  EXPECT_LT(with.drag, 0.0);
  // of the order of mu N: the added drag is not mu N exactly, since the dragged cloth tilts
  // under the finger (more of the normal reaction points backwards) and a sticking vertex
  // can hold up to mu_s N before it slips
  EXPECT_GT(without.drag - with.drag, 0.25 * 0.5 * with.normal);
  EXPECT_LT(without.drag - with.drag, 1.5 * 0.5 * with.normal);
}

// The filter passes and the reactions visit the pins and the contact vertices only
// (ForEachConstrained in sim/src/system.h): every step, no other vertex may have a filter other
// than free, and no pinned vertex may be in contact. A stroke over a pinned cloth and a pinch.
void ExpectOnlyPinsAndContactsConstrained(const Model& m, State& s, int steps) {
  int constrained_steps = 0;
  for (int k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, s);
    Step(m, s);
    std::vector<char> listed(static_cast<size_t>(m.num_vertices), 0);
    for (int i : s.contact_vertices) {
      EXPECT_FALSE(m.is_pinned[i]) << "pinned vertex " << i << " in contact, step " << k;
      listed[i] = 1;
    }
    for (int i = 0; i < m.num_vertices; ++i) {
      if (s.filter[i] == FilterKind::kFree) continue;
      EXPECT_TRUE(m.is_pinned[i] || listed[i]) << "vertex " << i << " constrained outside the lists, step " << k;
    }
    if (!s.contact_vertices.empty()) ++constrained_steps;
  }
  EXPECT_GT(constrained_steps, 0);  // the fingers did touch the cloth
}

TEST(Contact, OnlyPinsAndContactsLeaveTheFilterFree) {
  {
    auto spec = testing::GridScene(0.2, 0.2, 17, 17, testing::ClothMaterial(true));
    PinGridEdges(spec, {GridEdge::kXMinus, GridEdge::kYMinus});
    spec.dt = 0.001;
    FingerSpec f = Finger("index", {0.06, 0.06, 0.02}, 0.4);
    f.path = {{0.0, {0.06, 0.06, 0.02}}, {0.1, {0.06, 0.06, -0.01}}, {0.3, {0.14, 0.06, -0.01}}};
    spec.fingers = {f};
    const Model m = testing::CompileOrDie(spec);
    State s = MakeState(m);
    ExpectOnlyPinsAndContactsConstrained(m, s, 300);
  }
  {
    auto spec = testing::GridScene(0.04, 0.04, 9, 9, testing::ClothMaterial(true));
    PinGridEdges(spec, {GridEdge::kYPlus});
    spec.gravity = {0.0, -9.81, 0.0};
    spec.dt = 0.002;
    const double r = 0.008, overlap = 0.0005;
    FingerSpec index = Finger("index", {0.02, 0.02, r - overlap / 2}, 0.5);
    FingerSpec thumb = Finger("thumb", {0.02, 0.02, -(r - overlap / 2)}, 0.5);
    index.grip = thumb.grip = 1.0;
    spec.fingers = {index, thumb};
    const Model m = testing::CompileOrDie(spec);
    State s = MakeState(m);
    ExpectOnlyPinsAndContactsConstrained(m, s, 200);
  }
}

}  // namespace
}  // namespace fabric::sim
