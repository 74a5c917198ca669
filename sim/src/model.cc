#include "fabric/sim/model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fabric/sim/bending.h"
#include "fabric/sim/membrane.h"

namespace fabric::sim {
namespace {

// mixed Voronoi areas of a triangle's vertices (Meyer, Desbrun, Schröder, Barr 2003)
std::array<double, 3> VoronoiAreas(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) {
  const Eigen::Vector3d p[3] = {a, b, c};
  const double area = 0.5 * (b - a).cross(c - a).norm();
  std::array<double, 3> out{};
  // an obtuse corner gets half the area, the others a quarter each
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
    if (u.dot(v) < 0.0) {
      for (int m = 0; m < 3; ++m) out[m] = (m == k) ? 0.5 * area : 0.25 * area;
      return out;
    }
  }
  auto cot = [&](int k) {  // cotangent of the angle at corner k
    const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
    return u.dot(v) / u.cross(v).norm();
  };
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    out[k] = 0.125 * ((p[j] - p[k]).squaredNorm() * cot(i) + (p[i] - p[k]).squaredNorm() * cot(j));
  }
  return out;
}

BlockPattern MakePattern(int nv, const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::vector<int>> neighbours(nv);
  for (int i = 0; i < nv; ++i) neighbours[i].push_back(i);
  for (const auto& t : triangles) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        if (a != b) neighbours[t[a]].push_back(t[b]);
      }
    }
  }
  BlockPattern p;
  p.row_start.assign(nv + 1, 0);
  p.diag.assign(nv, -1);
  for (int i = 0; i < nv; ++i) {
    auto& n = neighbours[i];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    p.row_start[i + 1] = p.row_start[i] + static_cast<int>(n.size());
    for (int j : n) {
      if (j == i) p.diag[i] = static_cast<int>(p.col.size());
      p.col.push_back(j);
    }
  }
  // upper slots own a stored block, in order; lower slots share their mirror's
  p.block.assign(p.col.size(), -1);
  for (int i = 0; i < nv; ++i) {
    for (int s = p.diag[i]; s < p.row_start[i + 1]; ++s) p.block[s] = p.num_stored++;
  }
  for (int i = 0; i < nv; ++i) {
    for (int s = p.row_start[i]; s < p.diag[i]; ++s) {
      const int j = p.col[s];
      const auto begin = p.col.begin() + p.row_start[j], end = p.col.begin() + p.row_start[j + 1];
      p.block[s] = p.block[std::lower_bound(begin, end, i) - p.col.begin()];
    }
  }
  return p;
}

int FindSlot(const BlockPattern& p, int row, int col) {
  const auto begin = p.col.begin() + p.row_start[row];
  const auto end = p.col.begin() + p.row_start[row + 1];
  const auto it = std::lower_bound(begin, end, col);
  return (it != end && *it == col) ? static_cast<int>(it - p.col.begin()) : -1;
}

ScalarCsr ToScalarCsr(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m) {
  ScalarCsr out;
  const int n = static_cast<int>(m.rows());
  out.row_start.assign(n + 1, 0);
  out.diag.assign(n, 0.0);
  out.lower_end.assign(n, 0);
  out.upper_begin.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m, i); it; ++it) {
      if (it.value() == 0.0) continue;
      const int slot = static_cast<int>(out.col.size());
      if (it.col() < i) out.lower_end[i] = slot + 1;
      if (it.col() <= i) out.upper_begin[i] = slot + 1;
      out.col.push_back(static_cast<int>(it.col()));
      out.value.push_back(it.value());
      if (it.col() == i) out.diag[i] = it.value();
    }
    out.row_start[i + 1] = static_cast<int>(out.col.size());
    // rows without lower (upper) entries: the parts start (end) at the row's start
    out.lower_end[i] = std::max(out.lower_end[i], out.row_start[i]);
    out.upper_begin[i] = std::max(out.upper_begin[i], out.row_start[i]);
  }
  return out;
}

// Model::block_bending and Model::sweep_bending from Model::bending
void SplitBendingForSweeps(Model& m) {
  const ScalarCsr& k = m.bending;
  m.block_bending.assign(m.pattern.num_stored, 0.0);
  std::vector<Eigen::Triplet<double>> outside;  // the entries outside the membrane pattern
  for (int i = 0; i < m.num_vertices; ++i) {
    for (int s = k.row_start[i]; s < k.row_start[i + 1]; ++s) {
      const int j = k.col[s], slot = FindSlot(m.pattern, i, j);
      if (slot < 0) {
        outside.emplace_back(i, j, k.value[s]);
      } else if (i < j) {
        m.block_bending[m.pattern.block[slot]] = k.value[s];
      }
    }
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> rest(m.num_vertices, m.num_vertices);
  rest.setFromTriplets(outside.begin(), outside.end());
  m.sweep_bending = ToScalarCsr(rest);
}

// ThreadSplit::earlier and later from the parts: a row's lower part holds the columns below it,
// its upper part those above; part 0 runs ascending, part 1 descending, the separator last
void MakeSweepSlots(const Model& m, ThreadSplit& split) {
  const int nv = m.num_vertices;
  const bool bending = !m.sweep_bending.row_start.empty();
  split.earlier.assign(nv, SweepSlots{});
  split.later.assign(nv, SweepSlots{});
  for (int i = 0; i < nv; ++i) {
    const int m_begin = m.pattern.row_start[i], m_diag = m.pattern.diag[i], m_end = m.pattern.row_start[i + 1];
    const int b_begin = bending ? m.sweep_bending.row_start[i] : 0, b_end = bending ? m.sweep_bending.row_start[i + 1] : 0;
    const int b_lower = bending ? m.sweep_bending.lower_end[i] : 0, b_upper = bending ? m.sweep_bending.upper_begin[i] : 0;
    SweepSlots lower, upper;
    lower.transposed_begin = m_begin, lower.transposed_end = m_diag;
    lower.bending_begin[0] = b_begin, lower.bending_end[0] = b_lower;
    upper.plain_begin = m_diag + 1, upper.plain_end = m_end;
    upper.bending_begin[0] = b_upper, upper.bending_end[0] = b_end;
    if (i < split.part0_end) {
      split.earlier[i] = lower, split.later[i] = upper;
    } else if (i >= split.part1_begin) {
      split.earlier[i] = upper, split.later[i] = lower;
    } else {
      // a separator row: its columns in part 1 (from part1_begin on) were visited before it,
      // the separator rows above it come after it
      const int b = split.part1_begin;
      auto first_far = [b](const std::vector<int>& col, int begin, int end) {
        return static_cast<int>(std::lower_bound(col.begin() + begin, col.begin() + end, b) - col.begin());
      };
      const int m_far = first_far(m.pattern.col, m_diag + 1, m_end);
      const int b_far = bending ? first_far(m.sweep_bending.col, b_upper, b_end) : 0;
      SweepSlots before = lower, after;
      before.plain_begin = m_far, before.plain_end = m_end;
      before.bending_begin[1] = b_far, before.bending_end[1] = b_end;
      after.plain_begin = m_diag + 1, after.plain_end = m_far;
      after.bending_begin[0] = b_upper, after.bending_end[0] = b_far;
      split.earlier[i] = before, split.later[i] = after;
    }
  }
}

// The triangles split.triangles[begin, end) four at a time, appended to split.lanes
void AppendLanes(const Model& m, ThreadSplit& split, int begin, int end) {
  for (int first = begin; first < end; first += 4) {
    TriangleLanes b;
    b.count = std::min(4, end - first);
    for (int lane = 0; lane < 4; ++lane) {
      const int t = split.triangles[first + (lane < b.count ? lane : 0)];
      const MembraneElement& e = m.elements[t];
      b.t[lane] = t;
      for (int k = 0; k < 3; ++k) b.v[k][lane] = e.v[k];
      b.g1x[lane] = e.dm_inv(0, 0), b.g1y[lane] = e.dm_inv(0, 1);
      b.g2x[lane] = e.dm_inv(1, 0), b.g2y[lane] = e.dm_inv(1, 1);
      b.p1x[lane] = e.p1.x(), b.p1y[lane] = e.p1.y(), b.p2x[lane] = e.p2.x(), b.p2y[lane] = e.p2.y();
      b.area[lane] = e.area;
    }
    split.lanes.push_back(b);
  }
}

void MakeLanes(const Model& m, ThreadSplit& split) {
  split.lanes.clear();
  AppendLanes(m, split, 0, split.triangles_part0_end);
  split.lanes_part0_end = static_cast<int>(split.lanes.size());
  AppendLanes(m, split, split.triangles_part0_end, split.triangles_part1_end);
  split.lanes_part1_end = static_cast<int>(split.lanes.size());
  AppendLanes(m, split, split.triangles_part1_end, m.num_triangles);
}

// The split of the vertices and triangles (two threads run its parts at once; one thread
// interleaves the parts' sweeps, whatever solver.threads says). The separator is the index
// band [a, b) that leaves part 0 = [0, a) and part 1 = [b, nv) about as many vertices, with
// nothing below a coupled to anything from b on; for a grid numbered row by row it is the two
// or three rows the bending stencil reaches. A mesh numbered so that no narrow band exists (a
// separator over an eighth of the vertices), or a tiny one, keeps everything in part 0:
// correct, at the speed of one sweep chain.
ThreadSplit MakeThreadSplit(const Model& m) {
  const int nv = m.num_vertices;
  ThreadSplit split;
  split.part0_end = split.part1_begin = split.vertex_half = nv;
  for (int t = 0; t < m.num_triangles; ++t) split.triangles.push_back(t);
  split.triangles_part0_end = split.triangles_part1_end = m.num_triangles;
  split.blocks_part0_end = m.pattern.num_stored;
  if (nv < 16) {
    MakeSweepSlots(m, split);
    MakeLanes(m, split);
    return split;
  }

  // reach[a]: one past the largest column any row below a couples to
  std::vector<int> reach(nv + 1, 0);
  for (int i = 0; i < nv; ++i) {
    int far = m.pattern.col[m.pattern.row_start[i + 1] - 1];
    if (!m.bending.row_start.empty()) far = std::max(far, m.bending.col[m.bending.row_start[i + 1] - 1]);
    reach[i + 1] = std::max(reach[i], far + 1);
  }
  // the smallest a whose part 0 is at least part 1: a >= nv - max(reach[a], a)
  int a = 1;
  while (a < nv && a < nv - std::max(reach[a], a)) ++a;
  const int b = std::max(reach[a], a);
  if (8 * (b - a) <= nv && b < nv) {
    split.part0_end = a;
    split.part1_begin = b;
  }
  MakeSweepSlots(m, split);

  split.vertex_half = nv / 2;
  std::vector<int> part0, part1, straddling;
  for (int t = 0; t < m.num_triangles; ++t) {
    const auto& tri = m.triangles[t];
    const int lo = std::min({tri[0], tri[1], tri[2]}), hi = std::max({tri[0], tri[1], tri[2]});
    (hi < split.vertex_half ? part0 : lo >= split.vertex_half ? part1 : straddling).push_back(t);
  }
  split.triangles = part0;
  split.triangles.insert(split.triangles.end(), part1.begin(), part1.end());
  split.triangles.insert(split.triangles.end(), straddling.begin(), straddling.end());
  split.triangles_part0_end = static_cast<int>(part0.size());
  split.triangles_part1_end = static_cast<int>(part0.size() + part1.size());
  split.blocks_part0_end = m.pattern.block[m.pattern.diag[split.vertex_half]];
  MakeLanes(m, split);
  return split;
}

}  // namespace

std::vector<std::string> Components::Names() const {
  std::vector<std::string> names;
  if (membrane) names.push_back("membrane");
  if (bending) names.push_back("bending");
  if (membrane_damping) names.push_back("membrane_damping");
  if (bending_damping) names.push_back("bending_damping");
  if (gravity) names.push_back("gravity");
  if (pins) names.push_back("pins");
  if (fingers) names.push_back("fingers");
  return names;
}

Result<Model> Compile(const SceneSpec& spec) {
  std::string error;
  if (!spec.IsValid(&error)) return Error{error};
  if (Status s = ValidateMesh(spec.mesh); !s) return Error{"mesh: " + s.error()};

  Model m;
  m.num_vertices = static_cast<int>(spec.mesh.positions.size());
  m.num_triangles = static_cast<int>(spec.mesh.triangles.size());
  m.dt = spec.dt;
  m.gravity = spec.gravity;
  m.solver = spec.solver;
  m.material = spec.material;
  m.elasticity = spec.material.ElasticityTensor();
  m.rest_positions = spec.mesh.positions;
  m.triangles = spec.mesh.triangles;
  m.grid_nx = spec.mesh.grid_nx;
  m.grid_ny = spec.mesh.grid_ny;

  // membrane elements and lumped areas
  const Eigen::Matrix3d c = spec.material.ElasticityTensor();
  m.vertex_area.assign(m.num_vertices, 0.0);
  m.elements.reserve(m.num_triangles);
  for (int t = 0; t < m.num_triangles; ++t) {
    const auto& tri = m.triangles[t];
    const auto& x0 = m.rest_positions[tri[0]];
    const auto& x1 = m.rest_positions[tri[1]];
    const auto& x2 = m.rest_positions[tri[2]];
    Result<MembraneElement> el = MakeMembraneElement(x0, x1, x2, spec.mesh.warp, c);
    if (!el) return Error{"triangle " + std::to_string(t) + ": " + el.error()};
    el->v = tri;
    m.elements.push_back(std::move(el.value()));
    const auto areas = VoronoiAreas(x0, x1, x2);
    for (int k = 0; k < 3; ++k) m.vertex_area[tri[k]] += areas[k];
  }
  m.mass.resize(m.num_vertices);
  for (int i = 0; i < m.num_vertices; ++i) {
    m.mass[i] = spec.material.density * m.vertex_area[i];
    m.mass_sum += m.mass[i];
  }

  // sparsity pattern and each triangle's scatter slots
  m.pattern = MakePattern(m.num_vertices, m.triangles);
  for (auto& el : m.elements) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) el.slot[3 * a + b] = m.pattern.block[FindSlot(m.pattern, el.v[a], el.v[b])];
    }
  }

  // triangles around each vertex, and the shortest rest edge there
  m.vertex_triangle_start.assign(m.num_vertices + 1, 0);
  for (const auto& tri : m.triangles) {
    for (int v : tri) ++m.vertex_triangle_start[v + 1];
  }
  for (int i = 0; i < m.num_vertices; ++i) m.vertex_triangle_start[i + 1] += m.vertex_triangle_start[i];
  m.vertex_triangles.assign(m.vertex_triangle_start[m.num_vertices], 0);
  std::vector<int> fill(m.vertex_triangle_start.begin(), m.vertex_triangle_start.end() - 1);
  m.vertex_spacing.assign(m.num_vertices, std::numeric_limits<double>::infinity());
  for (int t = 0; t < m.num_triangles; ++t) {
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      m.vertex_triangles[fill[tri[k]]++] = t;
      const int a = tri[k], b = tri[(k + 1) % 3];
      const double l = (m.rest_positions[a] - m.rest_positions[b]).norm();
      m.vertex_spacing[a] = std::min(m.vertex_spacing[a], l);
      m.vertex_spacing[b] = std::min(m.vertex_spacing[b], l);
    }
  }

  m.pinned = spec.pinned;
  m.is_pinned.assign(m.num_vertices, 0);
  for (int i : m.pinned) m.is_pinned[i] = 1;

  m.components.membrane = true;
  m.components.membrane_damping = spec.material.damping.stretch > 0.0;
  m.components.gravity = spec.gravity.squaredNorm() > 0.0;
  m.components.pins = !m.pinned.empty();
  m.fingers = spec.fingers;
  m.components.fingers = !m.fingers.empty();
  if (spec.material.bend && (spec.material.bend->warp > 0.0 || spec.material.bend->weft > 0.0)) {
    m.components.bending = true;
    m.components.bending_damping = spec.material.damping.bend > 0.0;
    const CurvatureOperators ops = MakeCurvatureOperators(m);
    m.bending = ToScalarCsr(BendingHessian(m, ops, *spec.material.bend));
    SplitBendingForSweeps(m);
  }
  m.split = MakeThreadSplit(m);
  return m;
}

}  // namespace fabric::sim
