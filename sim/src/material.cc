#include "fabric/sim/material.h"

#include <cmath>
#include <sstream>

namespace fabric::sim {
namespace {

bool Check(bool ok, std::string* error, const char* field, double value, const char* rule) {
  if (!ok && error) {
    std::ostringstream s;
    s << "material." << field << " = " << value << ": " << rule;
    *error = s.str();
  }
  return ok;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

bool Material::IsValid(std::string* error) const {
  if (!Check(Positive(density), error, "density", density, "must be a positive areal density (kg/m^2)") ||
      !Check(Positive(stretch.warp), error, "stretch.warp", stretch.warp, "must be a positive stiffness (N/m)") ||
      !Check(Positive(stretch.weft), error, "stretch.weft", stretch.weft, "must be a positive stiffness (N/m)") ||
      !Check(Positive(stretch.shear), error, "stretch.shear", stretch.shear, "must be a positive stiffness (N/m)") ||
      !Check(std::isfinite(stretch.poisson) && stretch.poisson >= 0.0, error, "stretch.poisson",
             stretch.poisson, "must be finite and non-negative")) {
    return false;
  }
  // positive definiteness of C needs nu12 nu21 < 1
  const double nu21 = stretch.poisson * stretch.weft / stretch.warp;
  if (!Check(stretch.poisson * nu21 < 0.999, error, "stretch.poisson", stretch.poisson,
             "makes the elasticity tensor singular (needs poisson^2 * weft / warp < 1)")) {
    return false;
  }
  if (bend && (!Check(NonNegative(bend->warp), error, "bend.warp", bend->warp,
                      "must be a non-negative rigidity (N*m)") ||
               !Check(NonNegative(bend->weft), error, "bend.weft", bend->weft,
                      "must be a non-negative rigidity (N*m)"))) {
    return false;
  }
  return Check(NonNegative(damping.stretch), error, "damping.stretch", damping.stretch,
               "must be a non-negative relaxation time (s)") &&
         Check(NonNegative(damping.bend), error, "damping.bend", damping.bend,
               "must be a non-negative relaxation time (s)");
}

Eigen::Matrix3d Material::ElasticityTensor() const {
  const double y1 = stretch.warp, y2 = stretch.weft, nu12 = stretch.poisson;
  const double nu21 = nu12 * y2 / y1;
  const double s = 1.0 / (1.0 - nu12 * nu21);
  Eigen::Matrix3d c;
  c << s * y1, s * nu21 * y1, 0.0,  //
      s * nu12 * y2, s * y2, 0.0,   //
      0.0, 0.0, stretch.shear;
  return c;
}

}  // namespace fabric::sim
