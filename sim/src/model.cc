#include "fabric/sim/model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fabric/sim/bending.h"
#include "fabric/sim/membrane.h"
#include "paired_sweeps.h"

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
  for (int i = 0; i < n; ++i) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m, i); it; ++it) {
      if (it.value() == 0.0) continue;
      out.col.push_back(static_cast<int>(it.col()));
      out.value.push_back(it.value());
      if (it.col() == i) out.diag[i] = it.value();
    }
    out.row_start[i + 1] = static_cast<int>(out.col.size());
  }
  return out;
}

// K_b(i, j), 0 where the row has no such entry
double BendingEntry(const ScalarCsr& k, int i, int j) {
  const auto begin = k.col.begin() + k.row_start[i], end = k.col.begin() + k.row_start[i + 1];
  const auto it = std::lower_bound(begin, end, j);
  return it != end && *it == j ? k.value[it - k.col.begin()] : 0.0;
}

// The slot of (i, j) in row i of the forward stream
int ForwardSlot(const SweepStream& forward, int i, int j) {
  const SweepRow& r = forward.rows[i];
  for (int k = r.block_begin; k < r.block_end; ++k) {
    if (forward.block_col[k] == 4 * j) return k;
  }
  return -1;  // not reached: the pattern is symmetric, so (j, i) of a backward (i, j) is forward
}

// The rank of each vertex in the forward sweep: part 0 (its chain A ascending, its chain B
// descending, then its band in ThreadSplit::band_step's direction), part 1 the same, then the
// separator ascending. Rows of
// different parts or chains share no block, so only the order within a chain, and of a band
// after its chains and the separator after everything, is ever compared.
std::vector<int> ForwardRanks(int nv, const ThreadSplit& split) {
  std::vector<int> order;
  order.reserve(nv);
  for (int p = 0; p < 2; ++p) {
    const auto [begin, end] = split.Part(p, nv);
    for (int v = begin; v < split.chain_a_end[p]; ++v) order.push_back(v);
    for (int v = end - 1; v >= split.chain_b_begin[p]; --v) order.push_back(v);
    if (split.band_step[p] > 0) {
      for (int v = split.chain_a_end[p]; v < split.chain_b_begin[p]; ++v) order.push_back(v);
    } else {
      for (int v = split.chain_b_begin[p] - 1; v >= split.chain_a_end[p]; --v) order.push_back(v);
    }
  }
  for (int v = split.part0_end; v < split.part1_begin; ++v) order.push_back(v);
  std::vector<int> rank(nv);
  for (int r = 0; r < nv; ++r) rank[order[r]] = r;
  return rank;
}

// ThreadSplit::forward and backward: every off-diagonal entry (i, j) of A's pattern (membrane
// blocks, bending entries) goes to row i of the forward stream when the forward sweep visits j
// before i, else to row i of the backward stream; the rows in the order their sweep visits
// them
void MakeSweepStreams(const Model& m, ThreadSplit& split) {
  const int nv = m.num_vertices;
  const bool bending = !m.bending.row_start.empty();
  const BlockPattern& p = m.pattern;
  const std::vector<int> rank = ForwardRanks(nv, split);
  std::vector<int> order(nv);  // the forward sweep's visiting order
  for (int v = 0; v < nv; ++v) order[rank[v]] = v;
  // a row's entries in the order its sweep computed their columns, the latest last: the sum
  // over them then waits on the row just computed only at its end
  auto by_visit = [&](std::vector<std::pair<int, int>>& entries, bool forward) {
    std::sort(entries.begin(), entries.end(), [&](const auto& a, const auto& b) {
      return forward ? rank[a.first] < rank[b.first] : rank[a.first] > rank[b.first];
    });
  };
  std::vector<std::pair<int, int>> blocks, bends;  // (column, slot)
  auto fill = [&](SweepStream& stream, bool forward) {
    stream = SweepStream{};
    stream.rows.assign(nv, SweepRow{});
    for (int r = 0; r < nv; ++r) {
      const int i = order[forward ? r : nv - 1 - r];
      auto wanted = [&](int j) { return j != i && (rank[j] < rank[i]) == forward; };
      blocks.clear();
      bends.clear();
      for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
        if (wanted(p.col[k])) blocks.emplace_back(p.col[k], k);
      }
      for (int k = bending ? m.bending.row_start[i] : 0, end = bending ? m.bending.row_start[i + 1] : 0; k < end; ++k) {
        const int j = m.bending.col[k];
        if (wanted(j) && FindSlot(p, i, j) < 0) bends.emplace_back(j, k);
      }
      by_visit(blocks, forward);
      by_visit(bends, forward);
      SweepRow& row = stream.rows[i];
      row.block_begin = static_cast<int>(stream.block_col.size());
      for (const auto& [j, k] : blocks) {
        stream.block_col.push_back(4 * j);
        if (forward) {
          stream.block_source.push_back(p.block[k]);
          stream.block_bending.push_back(bending ? BendingEntry(m.bending, i, j) : 0.0);
        } else {
          stream.block_mirror.push_back(ForwardSlot(split.forward, j, i));
        }
      }
      row.block_end = static_cast<int>(stream.block_col.size());
      row.bending_begin = static_cast<int>(stream.bending_col.size());
      for (const auto& [j, k] : bends) {
        stream.bending_col.push_back(4 * j);
        stream.bending_value.push_back(m.bending.value[k]);
      }
      row.bending_end = static_cast<int>(stream.bending_col.size());
    }
  };
  fill(split.forward, true);
  fill(split.backward, false);
}

// The triangles split.triangles[begin, end) four at a time, appended to split.lanes; `reached`
// marks the stored blocks the lanes so far write
void AppendLanes(const Model& m, ThreadSplit& split, int begin, int end, std::vector<bool>& reached) {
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
      const Eigen::Matrix<double, 6, 6> stiffness = ElementStiffness(e, m.elasticity);
      int pair = 0;
      for (int a = 0; a < 3; ++a) {
        for (int c = a; c < 3; ++c, ++pair) {
          const bool transposed = e.v[a] > e.v[c];
          const auto k = stiffness.block<2, 2>(2 * (transposed ? c : a), 2 * (transposed ? a : c));
          double* d = b.scatter[lane].k[pair];
          d[0] = k(0, 0), d[1] = k(1, 0), d[2] = k(0, 1), d[3] = k(1, 1);
          const int slot = e.slot[3 * a + c];
          b.scatter[lane].slot[pair] = slot;
          if (lane < b.count && !reached[slot]) {
            reached[slot] = true;
            b.scatter[lane].first |= 1u << pair;
          }
        }
      }
    }
    split.lanes.push_back(b);
  }
}

void MakeLanes(const Model& m, ThreadSplit& split) {
  split.lanes.clear();
  std::vector<bool> reached(static_cast<size_t>(m.pattern.num_stored), false);
  AppendLanes(m, split, 0, split.triangles_part0_end, reached);
  split.lanes_part0_end = static_cast<int>(split.lanes.size());
  AppendLanes(m, split, split.triangles_part0_end, split.triangles_part1_end, reached);
  split.lanes_part1_end = static_cast<int>(split.lanes.size());
  AppendLanes(m, split, split.triangles_part1_end, m.num_triangles, reached);
}

// The band [a, b) of the vertex range [begin, end) that leaves [begin, a) and [b, end) about as
// many vertices, with no row of the first coupled to the second (reach[a]: one past the largest
// column of the rows below a); false where the narrowest such band is over an eighth of the
// range. For a grid numbered row by row it is the two or three rows the bending stencil reaches.
bool FindBand(const std::vector<int>& reach, int begin, int end, int& a, int& b, int width_ratio = 8) {
  a = begin + 1;
  while (a < end && a - begin < end - std::max(reach[a], a)) ++a;
  b = std::max(reach[a], a);
  return width_ratio * (b - a) <= end - begin && b < end;
}

// Each part one chain: the order of one thread (ThreadSplit::chain_a_end)
void KeepPartsWhole(ThreadSplit& split) {
  split.chain_a_end[0] = split.chain_b_begin[0] = split.part0_end;
  split.chain_a_end[1] = split.chain_b_begin[1] = split.part1_begin;
}

// The split of the vertices and triangles (two threads run its parts at once; one thread
// interleaves the parts' sweeps). The separator is the band (FindBand) of all the vertices. A
// mesh numbered so that no narrow band exists, or a tiny one, keeps everything in part 0:
// correct, at the speed of one sweep chain. On two threads each part is cut by its own band
// where that is narrow (ThreadSplit::chain_a_end); so is each part for the paired sweeps on one
// thread (`paired`) up to kPairedCutVertices, with a band up to a quarter of its part, so that
// they have two chains of pairs to overlap. (On the figure-8 scene, alternated against the uncut
// order: at 32² 7.3 iterations a step against 7.1, and the step's median 2 % and its p99.9 9 %
// shorter; at 64² the same step; at 128² 32.6 iterations against 27.0 and the step 9 % longer.)
constexpr int kPairedCutVertices = 64 * 64;

ThreadSplit MakeThreadSplit(const Model& m, bool paired) {
  const int nv = m.num_vertices;
  ThreadSplit split;
  split.part0_end = split.part1_begin = split.vertex_half = nv;
  KeepPartsWhole(split);
  for (int t = 0; t < m.num_triangles; ++t) split.triangles.push_back(t);
  split.triangles_part0_end = split.triangles_part1_end = m.num_triangles;
  if (nv < 16) {
    MakeSweepStreams(m, split);
    MakeLanes(m, split);
    return split;
  }

  std::vector<int> reach(nv + 1, 0);
  for (int i = 0; i < nv; ++i) {
    int far = m.pattern.col[m.pattern.row_start[i + 1] - 1];
    if (!m.bending.row_start.empty()) far = std::max(far, m.bending.col[m.bending.row_start[i + 1] - 1]);
    reach[i + 1] = std::max(reach[i], far + 1);
  }
  int a = 0, b = 0;
  if (FindBand(reach, 0, nv, a, b)) {
    split.part0_end = a;
    split.part1_begin = b;
  }
  KeepPartsWhole(split);
  if (paired && nv <= kPairedCutVertices && split.part0_end < nv) {
    // part 1's band is the half turn of part 0's, so that its chains pair with part 0's
    // (MakePairedSweeps checks that the mesh has the same half turn)
    if (FindBand(reach, 0, split.part0_end, a, b, 4)) {
      split.chain_a_end[0] = a;
      split.chain_b_begin[0] = b;
      split.chain_a_end[1] = nv - b;
      split.chain_b_begin[1] = nv - a;
      split.band_step[1] = -1;
    }
  } else if (m.solver.threads == 2 && split.part0_end < nv) {
    for (int p = 0; p < 2; ++p) {
      const auto [begin, end] = split.Part(p, nv);
      if (FindBand(reach, begin, end, a, b)) {
        split.chain_a_end[p] = a;
        split.chain_b_begin[p] = b;
      }
    }
  }
  MakeSweepStreams(m, split);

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
  if (m.solver.ssor_omega == 0.0) m.solver.ssor_omega = DefaultSsorOmega(m.num_vertices);
  m.material = spec.material;
  m.elasticity = spec.material.ElasticityTensor();
  m.rest_positions = spec.mesh.positions;
  m.triangles = spec.mesh.triangles;
  m.grid_nx = spec.mesh.grid_nx;
  m.grid_ny = spec.mesh.grid_ny;

  // membrane elements and lumped areas
  m.vertex_area.assign(m.num_vertices, 0.0);
  m.elements.reserve(m.num_triangles);
  for (int t = 0; t < m.num_triangles; ++t) {
    const auto& tri = m.triangles[t];
    const auto& x0 = m.rest_positions[tri[0]];
    const auto& x1 = m.rest_positions[tri[1]];
    const auto& x2 = m.rest_positions[tri[2]];
    Result<MembraneElement> el = MakeMembraneElement(x0, x1, x2, spec.mesh.warp);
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
  }
  // the paired sweeps where the options ask for them and the split's rows pair up
  const bool paired = internal::WantsPairedSweeps(m);
  m.split = MakeThreadSplit(m, paired);
  if (paired && !internal::MakePairedSweeps(m, m.paired)) m.split = MakeThreadSplit(m, false);
  return m;
}

}  // namespace fabric::sim
