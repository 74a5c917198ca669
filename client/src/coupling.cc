#include "fabric/client/coupling.h"

#include <cmath>
#include <sstream>

namespace fabric::client {

double CouplingOptions::PassivityMargin() const {
  return device_damping - (stiffness * period / 2.0 + std::fabs(damping));
}

bool CouplingOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(stiffness)) return fail("coupling stiffness must be positive and finite (N/m)");
  if (!(std::isfinite(damping) && damping >= 0.0)) {
    return fail("coupling damping must be finite and non-negative (N s/m)");
  }
  if (!positive(proxy_mass)) return fail("proxy mass must be positive and finite (kg)");
  if (!positive(device_damping)) return fail("device damping must be positive and finite (N s/m)");
  if (!positive(period)) return fail("period must be positive and finite (s)");
  if (PassivityMargin() <= 0.0) {
    const double k_max = 2.0 * (device_damping - std::fabs(damping)) / period;
    std::ostringstream s;
    s << "virtual coupling is not passive: b_device = " << device_damping
      << " N s/m must exceed k T / 2 + |b| = " << stiffness << " * " << period << " / 2 + "
      << std::fabs(damping) << " = " << stiffness * period / 2.0 + std::fabs(damping)
      << " N s/m (Colgate & Schenkel); with this damping k must stay below "
      << (k_max > 0.0 ? k_max : 0.0) << " N/m";
    return fail(s.str());
  }
  return true;
}

void VirtualCoupling::Reset(const Eigen::Vector3d& position,
                            const Eigen::Vector3d& velocity) noexcept {
  position_ = position;
  velocity_ = velocity;
}

Eigen::Vector3d VirtualCoupling::Advance(const Eigen::Vector3d& device_position,
                                         const Eigen::Vector3d& device_velocity,
                                         const Eigen::Vector3d& cloth_force, double h) noexcept {
  const double k = options_.stiffness, b = options_.damping;
  const double m = options_.proxy_mass;
  // implicit Euler in the coupling: m (v' - v) = h [k (x_d - x - h v') + b (v_d - v') + F_cloth]
  const Eigen::Vector3d impulse =
      m * velocity_ + h * (k * (device_position - position_) + b * device_velocity + cloth_force);
  velocity_ = impulse / (m + h * b + h * h * k);
  position_ += h * velocity_;
  return DeviceForce(device_position, device_velocity);
}

Eigen::Vector3d VirtualCoupling::DeviceForce(
    const Eigen::Vector3d& device_position, const Eigen::Vector3d& device_velocity) const noexcept {
  // the device feels the coupling pulling it towards the proxy
  return options_.stiffness * (position_ - device_position) +
         options_.damping * (velocity_ - device_velocity);
}

void VirtualCoupling::Displace(const Eigen::Vector3d& shift,
                               const Eigen::Vector3d& velocity_change) noexcept {
  position_ += shift;
  velocity_ += velocity_change;
}

}  // namespace fabric::client
