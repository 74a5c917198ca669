// A complete KES-F record for tests. The numbers are test inputs chosen to satisfy the
// tensile identity WT = LT · Fm · EMT / 2, not a real fabric's measurement.
#pragma once

#include "fabric/catalog/fabric.h"

namespace fabric::catalog::testing {

inline FabricSpec CompleteKesFabric() {
  FabricSpec s;
  s.name = "test plain weave";
  s.composition = "100% cotton";
  s.weave = "plain";
  s.supplier = "test supplier";
  s.tags = {"test"};
  s.measurement = MeasurementKind::kKesF;
  s.verification = "designer-upload";
  auto set = [&](KesQuantity q, double warp, double weft) {
    s.kes[q].warp = warp;
    s.kes[q].weft = weft;
    s.kes[q].origin = Origin::kDesignerEntered;
  };
  auto one = [&](KesQuantity q, double v) {
    s.kes[q].value = v;
    s.kes[q].origin = Origin::kDesignerEntered;
  };
  set(KesQuantity::kLT, 0.6, 0.7);
  set(KesQuantity::kEMT, 4.0, 8.0);
  set(KesQuantity::kWT, 0.6 * 500 * 0.04 / 2, 0.7 * 500 * 0.08 / 2);  // 6, 14 gf·cm/cm²
  set(KesQuantity::kRT, 60.0, 55.0);
  set(KesQuantity::kG, 0.8, 0.9);
  set(KesQuantity::k2HG, 0.5, 0.6);
  set(KesQuantity::k2HG5, 1.5, 1.7);
  set(KesQuantity::kB, 0.10, 0.08);
  set(KesQuantity::k2HB, 0.05, 0.04);
  one(KesQuantity::kLC, 0.3);
  one(KesQuantity::kWC, 0.15);
  one(KesQuantity::kRC, 45.0);
  set(KesQuantity::kMIU, 0.2, 0.21);
  set(KesQuantity::kMMD, 0.02, 0.025);
  set(KesQuantity::kSMD, 3.0, 4.0);
  one(KesQuantity::kT, 0.5);
  one(KesQuantity::kW, 15.0);
  return s;
}

}  // namespace fabric::catalog::testing
