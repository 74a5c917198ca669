// Tactile rendering: the contact forces under a fingertip become levels of the 5 x 6 solenoid
// array under the pad (the paper's array: 2.4 mm actuators, at most 73 mN each).
//
// In the fingertip frame (origin at the sphere centre, n the pad's outward normal, u the array's
// column axis, v = n x u its row axis) each contact point is projected on the pad plane and its
// pressing force -f·n (solenoids push along the normal; shear is not rendered) is shared
// bilinearly among the four nearest actuators. Bilinear sharing keeps both the sum and the
// centre of pressure exactly, for contacts inside the array's footprint; a contact outside it is
// moved to the nearest edge (the sum is kept, its centre clipped). The frame is then scaled so
// that it sums to the finger's pressing force from the solver (which splits a vertex touched
// by both fingers correctly, where per-vertex reactions would count it twice), and each
// actuator saturates at its maximum.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "fabric/client/protocol.h"

namespace fabric::client {

struct TactileOptions {
  double pitch = 2.5e-3;              // centre-to-centre actuator spacing, m (rows and columns)
  double actuator_diameter = 2.4e-3;  // m; the pitch cannot be smaller
  double max_force = 0.073;           // N per actuator at full level

  bool IsValid(std::string* error) const;
};

// Orientation of a fingertip pad in the world (the scene frame).
struct PadFrame {
  Eigen::Vector3d normal = Eigen::Vector3d(0.0, 0.0, -1.0);      // outward, unit
  Eigen::Vector3d column_axis = Eigen::Vector3d(1.0, 0.0, 0.0);  // unit, orthogonal to normal

  bool IsValid(std::string* error) const;
};

struct TactileFrame {
  std::array<double, kTactileCells> force{};  // N per actuator, row-major (5 x 6)
  bool saturated = false;                     // at least one actuator clipped at max_force
  double pressing_force = 0.0;                // what the frame had to render, N (before clipping)
};

// Renders one finger. `contacts` are vertex indices into `x` (positions, 3 nv, m) and
// `reaction` (constraint force on the cloth, 3 nv, N); `finger_force` is the total force the
// cloth exerts on the finger. Allocates nothing.
void RenderTactile(const TactileOptions& options, const PadFrame& pad,
                   const Eigen::Vector3d& center, const Eigen::Vector3d& finger_force,
                   std::span<const int> contacts, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& reaction, TactileFrame& out) noexcept;

// Pad-plane coordinates (along u, along v), m, of actuator (row, col).
Eigen::Vector2d ActuatorPosition(const TactileOptions& options, int row, int col) noexcept;

// Centre of pressure of a frame in pad-plane coordinates, m; zero for an empty frame.
Eigen::Vector2d PressureCentre(const TactileOptions& options, const TactileFrame& frame) noexcept;

// 8-bit levels for the wire: round(255 * force / max_force), saturating.
std::array<std::uint8_t, kTactileCells> ToLevels(const TactileOptions& options,
                                                 const TactileFrame& frame) noexcept;

}  // namespace fabric::client
