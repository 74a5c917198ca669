// Quadratic orthotropic bending for initially flat cloth (after Bergou, Wardetzky, Harmon,
// Zorin, Grinspun 2006, "A quadratic bending model for inextensible surfaces", made
// orthotropic). The curvature of the position field along the material axes is measured per
// vertex by the discrete directional second-derivative operators D_ab = M_A⁻¹ L_ab, where
// L_ab = Σ_T A_T ∇_a N_i ∇_b N_j are the directional Laplacians of the linear triangles that
// the paper (Tripicchio et al. 2022, section 3) uses and M_A the lumped vertex areas:
//   E_b = ½ Σ_v A_v [ B1 |D_11 x|² + B2 |D_22 x|² + 2 B12 |D_12 x|² ],  B12 = sqrt(B1 B2).
// For a near-isometric bend of a flat sheet |D_aa x| is the normal curvature along axis a, so
// B1 and B2 are the physical rigidities (N·m) a KES-FB2 test measures; B12 is Huber's
// approximation of the twist rigidity with a bending Poisson ratio of 0. A vertex on a free
// edge keeps only the operators whose boundary flux vanishes there (D_11 on edges along the
// warp, D_22 on edges along the weft), which is the free edge's zero-moment condition.
// The energy is quadratic in x with a constant Hessian K_b, so it costs nothing to linearise.
#pragma once

#include <vector>

#include <Eigen/SparseCore>

#include "fabric/sim/model.h"

namespace fabric::sim {

struct CurvatureOperators {
  Eigen::SparseMatrix<double, Eigen::RowMajor> d11, d22, d12;  // (nv x nv), rows of
                                                               // invalid vertices are empty
};

CurvatureOperators MakeCurvatureOperators(const Model& model);

// K_b ⊗ I3 as the scalar matrix K_b (N/m), from operators and rigidities.
Eigen::SparseMatrix<double, Eigen::RowMajor> BendingHessian(const Model& model,
                                                            const CurvatureOperators& ops,
                                                            const BendingRigidity& b);

}  // namespace fabric::sim
