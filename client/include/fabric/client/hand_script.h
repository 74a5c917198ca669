// What the emulated hand does: scripted fingertip targets (the explorations of the paper) and
// the hand's own mass-spring-damper, so the force the host sends moves the fingertip back and
// the closed loop is exercised. Positions are in the device frame, which the scripts place so
// that `origin` is the touched point of the cloth's surface (heights are relative to it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "fabric/client/protocol.h"
#include "fabric/common/result.h"

namespace fabric::client {

enum class Script {
  kPress,       // index presses down and releases, 2 s cycles
  kStrokeWarp,  // index presses, then strokes back and forth along x (warp)
  kStrokeWeft,  // the same along y (weft)
  kPinch,       // index from above, thumb from below, squeeze, lift, release
  kCircle,      // index pressed, circling (the paper's psychometric exploration)
};
const char* ToString(Script script);
Result<Script> ScriptFromString(const std::string& name);
std::vector<std::string> ScriptNames();

struct ScriptOptions {
  // touched point of the cloth's surface, m: by default where the cloth of
  // examples/figure8-press.json (pinned at x- and y-) settles under gravity at (6, 6) cm
  Eigen::Vector3d origin = Eigen::Vector3d(0.06, 0.06, -0.008);
  double finger_radius = 0.008;  // m: the scripts keep the sphere clear of the cloth at the top
  double depth = 0.006;          // m: how far the sphere's surface goes below the origin
  double travel = 0.03;          // m: stroke amplitude, circle radius
};

struct FingerTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  bool tracked = false;
};

// The scripted target of both finger slots at time t (s).
std::array<FingerTarget, kNumFingers> ScriptTarget(Script script, const ScriptOptions& options,
                                                   double t);

// The hand's fingertip: m a = k (target - x) + b (v_target - v) + F_device, explicit in the
// device force (it arrives once per period), semi-implicit Euler in the rest.
struct HandOptions {
  double mass = 0.05;      // kg: fingertip, phalanx and exoskeleton link
  double stiffness = 300;  // N/m: the finger's muscular stiffness towards its intent
  double damping = 3.0;    // N·s/m
  bool IsValid(std::string* error) const;
};

class HandModel {
 public:
  explicit HandModel(const HandOptions& options) : options_(options) {}
  void Reset(const Eigen::Vector3d& position) noexcept;
  void Advance(const FingerTarget& target, const Eigen::Vector3d& device_force, double h) noexcept;
  const Eigen::Vector3d& position() const { return x_; }
  const Eigen::Vector3d& velocity() const { return v_; }

 private:
  HandOptions options_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
};

}  // namespace fabric::client
