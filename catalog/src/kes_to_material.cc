#include "fabric/catalog/kes_to_material.h"

#include <cmath>
#include <sstream>

#include "fabric/catalog/berkeley_material.h"

namespace fabric::catalog {
namespace {

using namespace kes_units;

// "kes.EMT.warp" for messages
std::string Field(KesQuantity q, Direction d) {
  return std::string("kes.") + Info(q).key + "." + ToString(d);
}

// records a missing input and returns nullopt, so each formula reads as one expression
class Inputs {
 public:
  Inputs(const KesSet& kes, std::vector<std::string>& missing) : kes_(kes), missing_(missing) {}

  // the reading, or nothing (and a note of what is missing for `target`)
  std::optional<double> Get(KesQuantity q, Direction d, const std::string& target) {
    const KesValue& kv = kes_[q];
    if (auto v = kv.at(d)) return v;
    std::string why = Field(q, d) + ", which the record does not give";
    if (d != Direction::kValue && kv.value) {
      why += " (the source gives one undirected value, not assigned to a direction)";
    }
    missing_.push_back(target + ": needs " + why);
    return std::nullopt;
  }

 private:
  const KesSet& kes_;
  std::vector<std::string>& missing_;
};

std::optional<double> Mean(std::optional<double> a, std::optional<double> b) {
  if (!a || !b) return std::nullopt;
  return 0.5 * (*a + *b);
}

std::optional<double> TensileStiffness(Inputs& in, Direction d, TensileModel model,
                                       const std::string& target) {
  auto emt = in.Get(KesQuantity::kEMT, d, target);
  if (model == TensileModel::kSecant) {
    if (!emt) return std::nullopt;
    return kTensileFmGfPerCm * kGfPerCmToNPerM / (*emt * kPercentToFraction);
  }
  auto wt = in.Get(KesQuantity::kWT, d, target);
  if (!emt || !wt) return std::nullopt;
  const double strain = *emt * kPercentToFraction;
  return 2.0 * (*wt * kGfCmPerCm2ToJPerM2) / (strain * strain);
}

// equivalent viscous relaxation time of a rectangular hysteresis loop (see the header)
double RelaxationTime(double loop_width, double stiffness, double amplitude, double hz) {
  const double omega = 2.0 * kPi * hz;
  return 2.0 * loop_width / (kPi * omega * stiffness * amplitude);
}

}  // namespace

const char* ToString(TensileModel model) {
  return model == TensileModel::kSecant ? "secant" : "energy-equivalent";
}

bool MappingOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(poisson) && poisson >= 0.0 && poisson < 1.0)) {
    if (error) *error = "mapping poisson must lie in [0, 1)";
    return false;
  }
  if (!(std::isfinite(damping_reference_hz) && damping_reference_hz > 0.0)) {
    if (error) *error = "mapping damping_reference_hz must be positive";
    return false;
  }
  return true;
}

MaterialMapping KesToMaterial(const KesSet& kes, const MappingOptions& options) {
  MaterialMapping m;
  m.method = "kes-f";
  m.poisson = options.poisson;
  Inputs in(kes, m.unavailable);
  using Q = KesQuantity;
  using D = Direction;

  // areal density
  if (auto w = in.Get(Q::kW, D::kValue, "density")) m.density = *w * kMgPerCm2ToKgPerM2;

  // membrane
  m.stretch_warp = TensileStiffness(in, D::kWarp, options.tensile, "stretch.warp");
  m.stretch_weft = TensileStiffness(in, D::kWeft, options.tensile, "stretch.weft");
  auto g = Mean(in.Get(Q::kG, D::kWarp, "stretch.shear"), in.Get(Q::kG, D::kWeft, "stretch.shear"));
  if (g) m.stretch_shear = *g * kGfPerCmDegToNPerMRad;

  // bending
  auto b_warp = in.Get(Q::kB, D::kWarp, "bend.warp");
  auto b_weft = in.Get(Q::kB, D::kWeft, "bend.weft");
  if (b_warp && b_weft) m.bend = sim::BendingRigidity{*b_warp * kGfCm2PerCmToNm, *b_weft * kGfCm2PerCmToNm};

  // damping from the hysteresis widths
  if (options.damping) {
    auto hb = Mean(in.Get(Q::k2HB, D::kWarp, "damping.bend"), in.Get(Q::k2HB, D::kWeft, "damping.bend"));
    if (hb && m.bend) {
      const double b_mean = 0.5 * (m.bend->warp + m.bend->weft);
      m.damping_bend = RelaxationTime(*hb * kGfCmPerCmToN, b_mean, kBendingSweepPerM,
                                      options.damping_reference_hz);
    } else if (hb) {
      m.unavailable.push_back("damping.bend: needs bend (B warp and weft)");
    }
    auto hg = Mean(in.Get(Q::k2HG, D::kWarp, "damping.stretch"), in.Get(Q::k2HG, D::kWeft, "damping.stretch"));
    if (hg && m.stretch_shear) {
      m.damping_stretch = RelaxationTime(*hg * kGfPerCmToNPerM, *m.stretch_shear, kShearSweepRad,
                                         options.damping_reference_hz);
    } else if (hg) {
      m.unavailable.push_back("damping.stretch: needs stretch.shear (G warp and weft)");
    }
  } else {
    m.damping_stretch = 0.0;
    m.damping_bend = 0.0;
  }

  std::ostringstream f;
  f << "tensile stiffness " << ToString(options.tensile) << " (Fm = 500 gf/cm)";
  m.choices.push_back(f.str());
  m.choices.push_back("poisson nu12 = " + std::to_string(options.poisson) +
                      " (KES does not measure it; a stated default)");
  m.choices.push_back(options.damping
                          ? "damping: equivalent viscous relaxation times of the 2HB and 2HG "
                            "hysteresis loops at " + std::to_string(options.damping_reference_hz) + " Hz"
                          : "damping: off");

  if (!m.unavailable.empty()) return m;
  sim::Material mat;
  mat.density = *m.density;
  mat.stretch = {*m.stretch_warp, *m.stretch_weft, *m.stretch_shear, options.poisson};
  mat.bend = m.bend;
  mat.damping = {*m.damping_stretch, *m.damping_bend};
  std::string error;
  if (!mat.IsValid(&error)) {
    m.unavailable.push_back("material: " + error);
    return m;
  }
  m.material = mat;
  return m;
}

MaterialMapping MapToMaterial(const FabricSpec& spec, const MappingOptions& options) {
  if (spec.measurement == MeasurementKind::kOtherInstrument && spec.berkeley) {
    return BerkeleyToMaterial(*spec.berkeley);
  }
  return KesToMaterial(spec.kes, options);
}

}  // namespace fabric::catalog
