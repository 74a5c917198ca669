#include "fabric/client/tactile.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace fabric::client {

bool TactileOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(std::isfinite(actuator_diameter) && actuator_diameter > 0.0)) {
    return fail("tactile actuator diameter must be positive (m)");
  }
  if (!(std::isfinite(pitch) && pitch >= actuator_diameter && pitch < 0.05)) {
    return fail("tactile pitch must be at least the actuator diameter (" +
                std::to_string(actuator_diameter * 1e3) + " mm) and below 50 mm");
  }
  if (!(std::isfinite(max_force) && max_force > 0.0)) {
    return fail("tactile max force must be positive (N)");
  }
  return true;
}

bool PadFrame::IsValid(std::string* error) const {
  const bool unit =
      std::fabs(normal.norm() - 1.0) < 1e-6 && std::fabs(column_axis.norm() - 1.0) < 1e-6;
  if (!normal.allFinite() || !column_axis.allFinite() || !unit ||
      std::fabs(normal.dot(column_axis)) > 1e-6) {
    if (error) *error = "pad frame: normal and column axis must be orthogonal unit vectors";
    return false;
  }
  return true;
}

Eigen::Vector2d ActuatorPosition(const TactileOptions& options, int row, int col) noexcept {
  return {(col - 0.5 * (kTactileCols - 1)) * options.pitch,
          (row - 0.5 * (kTactileRows - 1)) * options.pitch};
}

void RenderTactile(const TactileOptions& options, const PadFrame& pad,
                   const Eigen::Vector3d& center, const Eigen::Vector3d& finger_force,
                   std::span<const int> contacts, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& reaction, TactileFrame& out) noexcept {
  out.force.fill(0.0);
  out.saturated = false;
  const Eigen::Vector3d& n = pad.normal;
  const Eigen::Vector3d& u = pad.column_axis;
  const Eigen::Vector3d v = n.cross(u);
  // what the array must render: the finger's pressing force, never a pull
  const double target = std::max(0.0, -finger_force.dot(n));
  out.pressing_force = std::isfinite(target) ? target : 0.0;
  if (!(out.pressing_force > 0.0)) return;

  // splat each contact's pressing force on its four nearest actuators
  auto splat = [&](double s, double t, double f) {
    const double cx =
        std::clamp(s / options.pitch + 0.5 * (kTactileCols - 1), 0.0, kTactileCols - 1.0);
    const double cy =
        std::clamp(t / options.pitch + 0.5 * (kTactileRows - 1), 0.0, kTactileRows - 1.0);
    const int c0 = std::min(static_cast<int>(cx), kTactileCols - 2);
    const int r0 = std::min(static_cast<int>(cy), kTactileRows - 2);
    const double ax = cx - c0, ay = cy - r0;
    out.force[r0 * kTactileCols + c0] += f * (1 - ax) * (1 - ay);
    out.force[r0 * kTactileCols + c0 + 1] += f * ax * (1 - ay);
    out.force[(r0 + 1) * kTactileCols + c0] += f * (1 - ax) * ay;
    out.force[(r0 + 1) * kTactileCols + c0 + 1] += f * ax * ay;
  };
  double total = 0.0;
  for (int i : contacts) {
    if (i < 0 || 3 * static_cast<Eigen::Index>(i) + 2 >= x.size() ||
        3 * static_cast<Eigen::Index>(i) + 2 >= reaction.size()) {
      continue;
    }
    const Eigen::Vector3d d = x.segment<3>(3 * i) - center;
    // the reaction is the force on the cloth; the finger feels its opposite
    const double f = std::max(0.0, reaction.segment<3>(3 * i).dot(n));
    if (!std::isfinite(f) || !d.allFinite() || f == 0.0) continue;
    splat(d.dot(u), d.dot(v), f);
    total += f;
  }
  // no usable per-vertex data (e.g. only the total is known): press the pad's centre
  if (!(total > 0.0)) {
    out.force.fill(0.0);
    splat(0.0, 0.0, 1.0);
    total = 1.0;
  }
  // scale to the finger force, then saturate each actuator
  const double scale = out.pressing_force / total;
  for (double& f : out.force) {
    f *= scale;
    if (f > options.max_force) {
      f = options.max_force;
      out.saturated = true;
    }
  }
}

Eigen::Vector2d PressureCentre(const TactileOptions& options, const TactileFrame& frame) noexcept {
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  double sum = 0.0;
  for (int r = 0; r < kTactileRows; ++r) {
    for (int c = 0; c < kTactileCols; ++c) {
      const double f = frame.force[r * kTactileCols + c];
      moment += f * ActuatorPosition(options, r, c);
      sum += f;
    }
  }
  return sum > 0.0 ? Eigen::Vector2d(moment / sum) : Eigen::Vector2d::Zero();
}

std::array<std::uint8_t, kTactileCells> ToLevels(const TactileOptions& options,
                                                 const TactileFrame& frame) noexcept {
  std::array<std::uint8_t, kTactileCells> levels{};
  for (int i = 0; i < kTactileCells; ++i) {
    const double l = std::round(255.0 * frame.force[i] / options.max_force);
    levels[i] = static_cast<std::uint8_t>(std::clamp(std::isfinite(l) ? l : 0.0, 0.0, 255.0));
  }
  return levels;
}

}  // namespace fabric::client
