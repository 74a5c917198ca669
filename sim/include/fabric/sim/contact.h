// Rigid fingertip spheres (index, thumb) in contact with the cloth's vertices (paper, section 4).
// A vertex inside a sphere is projected onto its surface and constrained through the PCG
// filter: sliding contacts in the tangent plane, sticking contacts (static friction) fully,
// a vertex touched by both spheres on the line both tangent planes leave. The force each
// sphere feels is the constraint reaction, not a penalty.
//
// Friction is Coulomb's: a sticking vertex moves with the finger until the tangential part of
// its reaction exceeds mu_s times the normal part; a sliding vertex feels a kinetic friction
// force mu_k times the last normal reaction against its slip, and sticks again once a step
// ends with its slip stopped or reversed. Between two fingers whose normals at a vertex are
// nearly opposite (a pinch of a cloth of zero thickness) the squeeze cannot follow from rigid
// kinematics, so the caller states it as FingerState::grip (the haptic loop takes it from the
// virtual coupling); it sets the friction bound of the pinched vertices and is what each
// finger feels pressing back.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fabric::sim {

struct Keyframe {
  double t = 0.0;           // s
  Eigen::Vector3d center;  // m
};

struct FingerSpec {
  std::string name;          // "index" or "thumb"
  double radius = 0.008;     // m
  std::vector<Keyframe> path;  // kinematic path, times increasing; may be empty when driven live
  double friction_static = 0.0;   // Coulomb coefficients (0: frictionless)
  double friction_kinetic = 0.0;
  double restitution = 0.0;       // normal coefficient of restitution, 0..1
  double grip = 0.0;              // squeeze of a pinch (N), when driven by a scene file

  bool IsValid(std::string* error) const;
};

// The centre on the path at time t: linear between keyframes, held outside them.
Eigen::Vector3d PathPosition(const FingerSpec& finger, double t);
Eigen::Vector3d PathVelocity(const FingerSpec& finger, double t);

// What changes per finger. The caller sets `center` and `velocity` before each Step (from the
// path, or from a haptic proxy); Step fills the rest.
struct FingerState {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // m, at the start of the step
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, over the step
  double grip = 0.0;  // squeeze (N) pressing this finger towards the other in a pinch
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // force the cloth exerts on the finger, N
  std::vector<int> contacts;  // vertices in contact this step (capacity nv, preallocated)
  int num_sticking = 0;       // of which held by static friction
  int num_pinched = 0;        // of which squeezed between both fingers
};

struct Model;
struct State;

// Sets each finger's centre (at the state's time) and velocity (over the next step) from its
// path. Fingers without a path are left as the caller set them.
void SetFingersFromPaths(const Model& model, State& state) noexcept;

}  // namespace fabric::sim
