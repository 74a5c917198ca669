// Cloth material in SI units. The catalogue maps Kawabata (KES-F) measurements onto these
// fields; nothing inside sim/ knows about KES units.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace fabric::sim {

// Orthotropic membrane, per unit width (plane stress of the sheet as a whole).
// Warp is material axis 1, weft axis 2 (Voigt order e11, e22, 2 e12).
struct MembraneStiffness {
  double warp = 0.0;     // Y1, tensile stiffness along the warp, N/m
  double weft = 0.0;     // Y2, tensile stiffness along the weft, N/m
  double shear = 0.0;    // Gs, in-plane shear stiffness, N/m (per radian of shear angle)
  double poisson = 0.0;  // nu12: weft contraction per warp extension; nu21 = nu12 Y2 / Y1
};

// Bending rigidity per unit width, N·m (= N·m²/m, the KES-FB2 "B" in SI).
struct BendingRigidity {
  double warp = 0.0;  // B1: resists curvature along the warp (bending about the weft axis)
  double weft = 0.0;  // B2: resists curvature along the weft
};

// Viscosity as relaxation times (s): the membrane viscosity tensor is stretch * C and the
// bending one bend * B, so a viscous stress is tau times the elastic stress of the strain
// rate (Kelvin-Voigt). Zero leaves the term out of the model.
struct Damping {
  double stretch = 0.0;  // s
  double bend = 0.0;     // s
};

struct Material {
  double density = 0.0;  // areal density, kg/m²
  MembraneStiffness stretch;
  std::optional<BendingRigidity> bend;  // absent: the model has no bending term
  Damping damping;

  // True when every value is finite and physical (positive density and stiffness, a
  // positive-definite elasticity tensor, non-negative rigidity and damping). On failure
  // `error` names the field and the value.
  bool IsValid(std::string* error) const;

  // The orthotropic plane-stress tensor C (N/m) in Voigt order (e11, e22, 2 e12):
  //   C = 1/(1 - nu12 nu21) [[Y1, nu21 Y1, 0], [nu12 Y2, Y2, 0], [0, 0, Gs (1 - nu12 nu21)]].
  Eigen::Matrix3d ElasticityTensor() const;
};

}  // namespace fabric::sim
