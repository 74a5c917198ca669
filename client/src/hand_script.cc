#include "fabric/client/hand_script.h"

#include <cmath>
#include <numbers>

namespace fabric::client {

namespace {

constexpr std::array<const char*, 5> kScriptNames = {"press", "stroke-warp", "stroke-weft", "pinch",
                                                     "circle"};

// smooth 0 -> 1 over [0, 1] (cosine), and its derivative
double Ease(double s) {
  return s <= 0 ? 0.0 : s >= 1 ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * s);
}
double EaseRate(double s) {
  return s <= 0 || s >= 1 ? 0.0 : 0.5 * std::numbers::pi * std::sin(std::numbers::pi * s);
}

}  // namespace

const char* ToString(Script script) { return kScriptNames[static_cast<int>(script)]; }

Result<Script> ScriptFromString(const std::string& name) {
  for (std::size_t i = 0; i < kScriptNames.size(); ++i) {
    if (name == kScriptNames[i]) return static_cast<Script>(i);
  }
  return Error{"unknown script '" + name +
               "' (expected press, stroke-warp, stroke-weft, pinch or circle)"};
}

std::vector<std::string> ScriptNames() { return {kScriptNames.begin(), kScriptNames.end()}; }

std::array<FingerTarget, kNumFingers> ScriptTarget(Script script, const ScriptOptions& o,
                                                   double t) {
  std::array<FingerTarget, kNumFingers> f;
  const double r = o.finger_radius;
  const double top = r + 0.015;       // centre height with the sphere 15 mm clear of the origin
  const double bottom = r - o.depth;  // sphere surface `depth` below it
  const double w = 2.0 * std::numbers::pi * 0.5;  // 0.5 Hz for strokes and circles
  // descend over the first second, then hold the depth
  const double down = Ease(t), down_rate = EaseRate(t);
  FingerTarget& index = f[0];
  index.tracked = true;
  index.position = o.origin + Eigen::Vector3d(0, 0, top + (bottom - top) * down);
  index.velocity = Eigen::Vector3d(0, 0, (bottom - top) * down_rate);
  // the thumb rests 10 cm above unless it pinches (reported as untracked)
  f[1].position = o.origin + Eigen::Vector3d(0.0, 0.0, 0.1);
  switch (script) {
    case Script::kPress: {
      // 2 s cycles: down in 0.7 s, hold 0.3 s, up in 0.7 s, rest 0.3 s
      const double c = std::fmod(t, 2.0);
      const double s = c < 1.0 ? c / 0.7 : 1.0 - (c - 1.0) / 0.7;
      const double rate = c < 1.0 ? EaseRate(s) / 0.7 : -EaseRate(s) / 0.7;
      index.position.z() = o.origin.z() + top + (bottom - top) * Ease(s);
      index.velocity.z() = (bottom - top) * rate;
      break;
    }
    case Script::kStrokeWarp:
    case Script::kStrokeWeft: {
      const int axis = script == Script::kStrokeWarp ? 0 : 1;
      if (t > 1.0) {
        index.position[axis] += o.travel * std::sin(w * (t - 1.0));
        index.velocity[axis] = o.travel * w * std::cos(w * (t - 1.0));
      }
      break;
    }
    case Script::kCircle: {
      if (t > 1.0) {
        // start on the circle's centre line and ease the radius in over a second
        const double a = Ease(t - 1.0), rad = o.travel * a;
        index.position.x() += rad * std::sin(w * (t - 1.0));
        index.position.y() += rad * (1.0 - std::cos(w * (t - 1.0)));
        index.velocity.x() = rad * w * std::cos(w * (t - 1.0)) +
                             o.travel * EaseRate(t - 1.0) * std::sin(w * (t - 1.0));
        index.velocity.y() = rad * w * std::sin(w * (t - 1.0)) +
                             o.travel * EaseRate(t - 1.0) * (1.0 - std::cos(w * (t - 1.0)));
      }
      break;
    }
    case Script::kPinch: {
      // 4 s cycles: close in 1 s, lift 2 cm in 1 s, lower in 1 s, open in 1 s
      const double c = std::fmod(t, 4.0);
      const double gap = r - 0.5 * o.depth;  // centre offset from the cloth: squeezes depth/2 each
      const double open = top;
      const double close = c < 1.0 ? Ease(c) : c < 3.0 ? 1.0 : 1.0 - Ease(c - 3.0);
      const double close_rate = c < 1.0 ? EaseRate(c) : c < 3.0 ? 0.0 : -EaseRate(c - 3.0);
      const double lift = c < 1.0   ? 0.0
                          : c < 2.0 ? Ease(c - 1.0)
                          : c < 3.0 ? 1.0 - Ease(c - 2.0)
                                    : 0.0;
      const double lift_rate = c < 1.0   ? 0.0
                               : c < 2.0 ? EaseRate(c - 1.0)
                               : c < 3.0 ? -EaseRate(c - 2.0)
                                         : 0.0;
      const double offset = open + (gap - open) * close;
      const double offset_rate = (gap - open) * close_rate;
      const double z = 0.02 * lift, z_rate = 0.02 * lift_rate;
      index.position = o.origin + Eigen::Vector3d(0, 0, z + offset);
      index.velocity = Eigen::Vector3d(0, 0, z_rate + offset_rate);
      f[1].tracked = true;
      f[1].position = o.origin + Eigen::Vector3d(0, 0, z - offset);
      f[1].velocity = Eigen::Vector3d(0, 0, z_rate - offset_rate);
      break;
    }
  }
  return f;
}

bool HandOptions::IsValid(std::string* error) const {
  if (!(mass > 0 && stiffness > 0 && damping >= 0 && std::isfinite(mass + stiffness + damping))) {
    if (error) *error = "hand mass and stiffness must be positive, damping non-negative";
    return false;
  }
  return true;
}

void HandModel::Reset(const Eigen::Vector3d& position) noexcept {
  x_ = position;
  v_.setZero();
}

void HandModel::Advance(const FingerTarget& target, const Eigen::Vector3d& device_force,
                        double h) noexcept {
  const Eigen::Vector3d a = (options_.stiffness * (target.position - x_) +
                             options_.damping * (target.velocity - v_) + device_force) /
                            options_.mass;
  v_ += h * a;
  x_ += h * v_;
}

}  // namespace fabric::client
