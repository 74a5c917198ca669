// The Berkeley garment library (Wang, O'Brien, Ramamoorthi, "Data-Driven Elastic Models for
// Cloth: Modeling and Measurement", ACM TOG 30(4):71, 2011) -> the solver material.
//
// These are real measurements, but not KES-F ones, and they are kept exactly as read. Their
// own conversion:
//   density: ARCSim's 'density' is mass per rest area in kg/m² (ARCSim Cloth::Material,
//            used as mass per area), so it is taken as is.
//   stretching (6 x 4) and bending (3 x 5): the shared reference notes that ARCSim's layout
//            and the units of these tables are not yet verified against the paper. They are
//            therefore NOT converted: stretch, shear and bend stay unavailable, with that
//            reason, until someone checks Wang et al. 2011 and writes the conversion here.
#pragma once

#include "fabric/catalog/fabric.h"
#include "fabric/catalog/kes_to_material.h"

namespace fabric::catalog {

inline constexpr const char* kBerkeleyUnverified =
    "the Wang 2011 (Berkeley garment library) stretching and bending tables are kept as read; "
    "their ARCSim layout and units are not verified against the paper, so they are not converted";

MaterialMapping BerkeleyToMaterial(const BerkeleyMeasurement& measurement);

}  // namespace fabric::catalog
