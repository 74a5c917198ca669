// KES-F values -> the solver's SI material. This file and kes_to_material.cc are the one place
// where KES units are converted; every constant below is unit-tested.
//
// Sources: the unit table and the orthotropic C of ../shared/reference/README.md (shipped as
// docs/kes-to-si.md); KES-F definitions after Kawabata, "The Standardization and Analysis of
// Hand Evaluation" (2nd ed., Textile Machinery Society of Japan, 1980).
//
// Formulas (warp = 1, weft = 2; εm = EMT / 100; Fm = 500 gf/cm = 490.33 N/m):
//   secant tensile stiffness           Y = Fm / εm                                  N/m
//   energy-equivalent tensile stiffness Y = 2 WT / εm²  (= LT Fm / εm)               N/m
//   in-plane shear stiffness           Gs = G · 0.980665 · 180/π  (small angles)     N/m/rad
//   bending rigidity                   B_SI = B · 9.80665e-5                         N·m
//   areal density                      ρ = W · 0.01                                  kg/m²
//   damping (relaxation time, s), equivalent viscous damping: the Kelvin-Voigt loss per cycle
//   π τ ω C a² equated with a rectangular hysteresis loop of width 2H over the amplitude a,
//   area 2H · 2a, gives τ = 2 · 2H / (π ω C a):
//     bend:    2H = 2HB (N), C = B (N·m), a = 2.5 cm⁻¹ (the KES-FB2 sweep), ω = 2π f_ref
//     stretch: 2H = 2HG (N/m), C = Gs (N/m), a = 8° (the KES-FB1 shear sweep), ω = 2π f_ref
//   (warp and weft averaged: the solver has one relaxation time per term).
//
// Modelling choices (documented defaults, not measurements; MappingOptions changes them):
//   - tensile stiffness: energy-equivalent, because fabric stiffens with strain and the
//     small-strain stiffness a fingertip feels is at or below the secant value; it uses the
//     whole measured curve (WT) rather than its end point. Still to be validated (drape).
//   - Poisson ratio ν12 = 0: KES does not measure it; zero adds no coupling we cannot source
//     and keeps C positive definite for any Y1/Y2.
//   - damping reference frequency f_ref = 1 Hz (a slow hand stroke).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fabric/catalog/fabric.h"
#include "fabric/sim/material.h"

namespace fabric::catalog {

namespace kes_units {
inline constexpr double kGravity = 9.80665;                      // m/s², standard gravity
inline constexpr double kGfToNewton = kGravity * 1e-3;           // 1 gf = 9.80665e-3 N
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGfPerCmToNPerM = kGfToNewton / 1e-2;    // 0.980665
inline constexpr double kGfCm2PerCmToNm = kGfToNewton * 1e-4 / 1e-2;  // B: 9.80665e-5 N·m
inline constexpr double kGfCmPerCmToN = kGfToNewton * 1e-2 / 1e-2;    // 2HB: 9.80665e-3 N
inline constexpr double kGfPerCmDegToNPerMRad = kGfPerCmToNPerM * 180.0 / kPi;  // G: 56.188
inline constexpr double kGfCmPerCm2ToJPerM2 = kGfToNewton * 1e-2 / 1e-4;  // WT, WC: 0.980665
inline constexpr double kGfPerCm2ToPa = kGfToNewton / 1e-4;              // 98.0665
inline constexpr double kMgPerCm2ToKgPerM2 = 1e-6 / 1e-4;                // W: 0.01
inline constexpr double kMmToM = 1e-3;                                   // T
inline constexpr double kPercentToFraction = 1e-2;                       // EMT, RT, RC
inline constexpr double kMicrometreToM = 1e-6;                           // SMD
inline constexpr double kTensileFmGfPerCm = 500.0;  // KES-FB1 standard maximum load
inline constexpr double kBendingSweepPerM = 250.0;  // KES-FB2 curvature sweep, 2.5 cm⁻¹
inline constexpr double kShearSweepRad = 8.0 * kPi / 180.0;  // KES-FB1 shear sweep, 8°
}  // namespace kes_units

enum class TensileModel { kSecant, kEnergyEquivalent };
const char* ToString(TensileModel model);

struct MappingOptions {
  TensileModel tensile = TensileModel::kEnergyEquivalent;
  double poisson = 0.0;          // ν12, see above
  bool damping = true;           // false: no viscosity terms (τ = 0)
  double damping_reference_hz = 1.0;

  bool IsValid(std::string* error) const;
};

// What could be computed. `material` is set only when every solver field has its inputs;
// otherwise `unavailable` names each missing field and what it needs, and the partial values
// say what the source does support.
struct MaterialMapping {
  std::optional<sim::Material> material;
  std::optional<double> density;                 // kg/m²
  std::optional<double> stretch_warp, stretch_weft, stretch_shear;  // N/m
  std::optional<sim::BendingRigidity> bend;      // N·m
  std::optional<double> damping_stretch, damping_bend;  // s
  double poisson = 0.0;
  std::vector<std::string> unavailable;  // "stretch.warp: needs kes.EMT.warp and kes.WT.warp"
  std::vector<std::string> choices;      // modelling choices that shaped the numbers
  std::string method;                    // "kes-f" or "wang2011-berkeley"
};

// The KES-F mapping above. Directional quantities need their warp and weft readings: an
// undirected value (a source without a warp/weft split) is not assigned to either direction.
MaterialMapping KesToMaterial(const KesSet& kes, const MappingOptions& options);

// Dispatches on the record's kind: KES-F and paper references through KesToMaterial, the
// Berkeley measurements through BerkeleyToMaterial (berkeley_material.h).
MaterialMapping MapToMaterial(const FabricSpec& spec, const MappingOptions& options);

}  // namespace fabric::catalog
