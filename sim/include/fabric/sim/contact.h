// Rigid fingertip spheres (index, thumb) in contact with the cloth's vertices (paper, section 4).
// A vertex inside a sphere is projected onto its surface and constrained through the PCG
// filter: sliding contacts in the tangent plane, sticking contacts (static friction) fully,
// a vertex touched by both spheres on the line both tangent planes leave. The force each
// sphere feels is the constraint reaction, not a penalty.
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

  bool IsValid(std::string* error) const;
};

// The centre on the path at time t: linear between keyframes, held outside them.
Eigen::Vector3d PathPosition(const FingerSpec& finger, double t);
Eigen::Vector3d PathVelocity(const FingerSpec& finger, double t);

// What changes per finger. The caller sets `center` and `velocity` before each Step (from the
// path, or from a haptic proxy); Step fills the rest.
struct FingerState {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // force the cloth exerts on the finger, N
  std::vector<int> contacts;  // vertices in contact this step (capacity nv, preallocated)
  int num_sticking = 0;       // of which held by static friction
};

}  // namespace fabric::sim
