#include "fabric/sim/bending.h"

#include <cmath>
#include <map>
#include <vector>

namespace fabric::sim {
namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Triplet = Eigen::Triplet<double>;

// rest coordinates of a triangle's corner k in its material frame
Eigen::Vector2d Corner(const MembraneElement& e, int k) {
  return k == 0 ? Eigen::Vector2d::Zero() : (k == 1 ? e.p1 : e.p2);
}

}  // namespace

CurvatureOperators MakeCurvatureOperators(const Model& model) {
  const int nv = model.num_vertices;

  // which operators are valid where: a free edge kills the boundary flux of D_11 only when it
  // runs along the warp, of D_22 only along the weft, and of D_12 never
  std::map<std::pair<int, int>, std::pair<int, int>> edge_owner;  // edge -> (count, triangle*3+k)
  for (int t = 0; t < model.num_triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      int a = model.triangles[t][k], b = model.triangles[t][(k + 1) % 3];
      auto& entry = edge_owner[{std::min(a, b), std::max(a, b)}];
      ++entry.first;
      entry.second = 3 * t + k;
    }
  }
  std::vector<char> valid11(nv, 1), valid22(nv, 1), valid12(nv, 1);
  for (const auto& [edge, owner] : edge_owner) {
    if (owner.first != 1) continue;  // interior edge
    const MembraneElement& e = model.elements[owner.second / 3];
    const int k = owner.second % 3;
    const Eigen::Vector2d d = Corner(e, (k + 1) % 3) - Corner(e, k);
    const bool along_warp = std::abs(d.y()) <= 1e-9 * d.norm();
    const bool along_weft = std::abs(d.x()) <= 1e-9 * d.norm();
    for (int v : {edge.first, edge.second}) {
      valid12[v] = 0;
      if (!along_warp) valid11[v] = 0;
      if (!along_weft) valid22[v] = 0;
    }
  }

  // directional Laplacians L_ab = Σ_T A ∇_a N_i ∇_b N_j, scaled per row by 1 / A_v
  std::vector<Triplet> t11, t22, t12;
  for (const MembraneElement& e : model.elements) {
    const Eigen::Vector2d g1 = e.dm_inv.row(0).transpose();
    const Eigen::Vector2d g2 = e.dm_inv.row(1).transpose();
    const Eigen::Vector2d g[3] = {-(g1 + g2), g1, g2};
    for (int a = 0; a < 3; ++a) {
      const int i = e.v[a];
      const double s = e.area / model.vertex_area[i];
      for (int b = 0; b < 3; ++b) {
        const int j = e.v[b];
        if (valid11[i]) t11.emplace_back(i, j, s * g[a].x() * g[b].x());
        if (valid22[i]) t22.emplace_back(i, j, s * g[a].y() * g[b].y());
        if (valid12[i]) t12.emplace_back(i, j, 0.5 * s * (g[a].x() * g[b].y() + g[a].y() * g[b].x()));
      }
    }
  }
  CurvatureOperators ops;
  ops.d11.resize(nv, nv);
  ops.d22.resize(nv, nv);
  ops.d12.resize(nv, nv);
  ops.d11.setFromTriplets(t11.begin(), t11.end());
  ops.d22.setFromTriplets(t22.begin(), t22.end());
  ops.d12.setFromTriplets(t12.begin(), t12.end());
  return ops;
}

SpMat BendingHessian(const Model& model, const CurvatureOperators& ops, const BendingRigidity& b) {
  const int nv = model.num_vertices;
  Eigen::VectorXd area(nv);
  for (int i = 0; i < nv; ++i) area[i] = model.vertex_area[i];
  const double b12 = std::sqrt(b.warp * b.weft);
  // K_b = Σ_ab w_ab D_ab' diag(A) D_ab
  auto term = [&](const SpMat& d, double w) -> SpMat {
    SpMat weighted = (w * area).asDiagonal() * d;
    return SpMat(d.transpose() * weighted);
  };
  SpMat k = term(ops.d11, b.warp);
  k += term(ops.d22, b.weft);
  if (b12 > 0.0) k += term(ops.d12, 2.0 * b12);
  k.makeCompressed();
  return k;
}

}  // namespace fabric::sim
