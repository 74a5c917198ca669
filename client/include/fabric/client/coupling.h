// Virtual coupling (Colgate, Stanley, Brown 1995; Adams & Hannaford 1999): a spring-damper
// between the device end-effector x_d and a proxy sphere x_s that the solver sees as the
// fingertip. It is the low-pass between the device and the simulation:
//
//   F_c = k (x_d - x_s) + b (v_d - v_s)      force the coupling exerts on the proxy
//   F_device = -F_c                          force sent to the device (clamped by OutputGuard)
//   m ẍ_s = F_c + F_cloth                    proxy dynamics, F_cloth from the solver's reaction
//
// The proxy step is implicit Euler in the coupling terms, so the proxy side is stable for any
// k, b, m. What can go unstable is the sampled device side: a spring rendered by a zero-order
// hold at period T is passive only if the device's own physical damping dominates,
//
//   b_device > k T / 2 + |b|            (Colgate & Schenkel 1997)
//
// which CouplingOptions::IsValid checks. At T = 1 ms and b_device = 0.5 N·s/m (default) the
// defaults k = 200 N/m, b = 0.2 N·s/m use 0.3 of the 0.5 available.
#pragma once

#include <Eigen/Core>
#include <string>

namespace fabric::client {

struct CouplingOptions {
  double stiffness = 200.0;     // k, N/m
  double damping = 0.2;         // b, N·s/m
  double proxy_mass = 0.002;    // m, kg: light, so free-space motion drags little (m a)
  double device_damping = 0.5;  // b_device, N·s/m: the device's physical damping (data sheet)
  double period = 1e-3;         // T, s: the haptic loop period

  // The passivity margin b_device - (k T / 2 + |b|), N·s/m; positive when passive.
  double PassivityMargin() const;
  // Every value finite and positive (b >= 0) and the passivity condition met; otherwise a
  // message naming the values and the largest stiffness that would be passive.
  bool IsValid(std::string* error) const;
};

class VirtualCoupling {
 public:
  explicit VirtualCoupling(const CouplingOptions& options) : options_(options) {}

  // Places the proxy at the device (no force), e.g. when the first device sample arrives.
  void Reset(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) noexcept;

  // Advances the proxy by `h` seconds (the period, or the real time since the last advance when
  // the loop fell behind) under the coupling and the cloth force it felt in the last step, then
  // returns the coupling force on the device (-F_c with the updated proxy state).
  Eigen::Vector3d Advance(const Eigen::Vector3d& device_position,
                          const Eigen::Vector3d& device_velocity,
                          const Eigen::Vector3d& cloth_force, double h) noexcept;

  // The coupling force on the device for the current proxy state.
  Eigen::Vector3d DeviceForce(const Eigen::Vector3d& device_position,
                              const Eigen::Vector3d& device_velocity) const noexcept;
  // Moves the proxy by `shift` and removes `velocity_change` (a constraint outside the
  // coupling: two fingertips cannot pass through each other).
  void Displace(const Eigen::Vector3d& shift, const Eigen::Vector3d& velocity_change) noexcept;

  const Eigen::Vector3d& proxy_position() const { return position_; }
  const Eigen::Vector3d& proxy_velocity() const { return velocity_; }

 private:
  CouplingOptions options_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace fabric::client
