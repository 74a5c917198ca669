#include "fabric/catalog/berkeley_material.h"

#include <cmath>

namespace fabric::catalog {

MaterialMapping BerkeleyToMaterial(const BerkeleyMeasurement& measurement) {
  MaterialMapping m;
  m.method = "wang2011-berkeley";
  if (std::isfinite(measurement.density_kg_m2) && measurement.density_kg_m2 > 0.0) {
    m.density = measurement.density_kg_m2;  // already kg/m², see the header
  } else {
    m.unavailable.push_back("density: the Berkeley 'density' field is missing or not positive");
  }
  for (const char* field : {"stretch.warp", "stretch.weft", "stretch.shear", "bend"}) {
    m.unavailable.push_back(std::string(field) + ": " + kBerkeleyUnverified);
  }
  m.choices.push_back("density taken as ARCSim's areal density in kg/m^2");
  return m;
}

}  // namespace fabric::catalog
