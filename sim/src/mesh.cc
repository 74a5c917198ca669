#include "fabric/sim/mesh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace fabric::sim {
namespace {

std::string Str(const std::ostringstream& s) { return s.str(); }

// normalised triangle quality 4 sqrt(3) A / (a² + b² + c²): 1 for equilateral, 0 for flat
double Quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double sum = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return sum > 0.0 ? 4.0 * std::sqrt(3.0) * area / sum : 0.0;
}

// Slivers below this quality are rejected. A sliver's stiffness grows as 1 / quality² next to
// its neighbours', and the PCG needs about 1 / quality iterations more: in fabric-bench
// stability (16², 20 cm, PCG capped at 100 iterations, as a real-time budget does), a column of
// slivers 1e-6 m and 3e-6 m wide (quality 1.3e-4 and 3.9e-4) ran at the cap in almost every step
// and blew up (the energy guard now catches that, at up to ten times the cost per step), one
// 1e-5 m wide (1.3e-3) stayed stable. Such triangles (aspect ratios beyond about 1000) are a
// modelling error; the mesh is refused with its triangle named rather than simulated badly.
constexpr double kMinQuality = 1e-3;

}  // namespace

Result<TriangleMesh> MakeGrid(double size_x, double size_y, int nx, int ny) {
  if (!(std::isfinite(size_x) && std::isfinite(size_y) && size_x > 0.0 && size_y > 0.0)) {
    return Error{"mesh.grid.size must be two positive lengths in metres"};
  }
  if (nx < 2 || ny < 2 || nx > 4096 || ny > 4096) {
    return Error{"mesh.grid.resolution must be two vertex counts between 2 and 4096"};
  }
  TriangleMesh mesh;
  mesh.grid_nx = nx;
  mesh.grid_ny = ny;
  mesh.positions.reserve(static_cast<size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      mesh.positions.emplace_back(size_x * i / (nx - 1), size_y * j / (ny - 1), 0.0);
    }
  }
  // the diagonal alternates from row to row (a herringbone): half the cells use each diagonal,
  // every interior vertex has valence 6, and the directional second-derivative operators of
  // the bending model are exact on quadratic fields (a chequerboard "union jack" pattern makes
  // the mixed one alternate between 0 and twice its value)
  mesh.triangles.reserve(2 * static_cast<size_t>(nx - 1) * (ny - 1));
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = i + nx * j, b = a + 1, c = a + 1 + nx, d = a + nx;
      if (j % 2 == 0) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  }
  return mesh;
}

Result<TriangleMesh> ParseObj(const std::string& text, const Eigen::Vector3d& warp) {
  TriangleMesh mesh;
  mesh.warp = warp;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      Eigen::Vector3d p;
      if (!(ls >> p.x() >> p.y() >> p.z())) {
        std::ostringstream s;
        s << "OBJ line " << line_number << ": a vertex needs three numbers";
        return Error{Str(s)};
      }
      mesh.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<int> face;
      std::string item;
      while (ls >> item) {
        // "v", "v/vt", "v//vn" or "v/vt/vn"; negative indices count from the end
        char* end = nullptr;
        const long index = std::strtol(item.c_str(), &end, 10);
        if (end == item.c_str() || (*end != '\0' && *end != '/') || index == 0) {
          std::ostringstream s;
          s << "OBJ line " << line_number << ": bad face index '" << item << "'";
          return Error{Str(s)};
        }
        const long n = static_cast<long>(mesh.positions.size());
        const long zero_based = index > 0 ? index - 1 : n + index;
        if (zero_based < 0 || zero_based >= n) {
          std::ostringstream s;
          s << "OBJ line " << line_number << ": face index " << index
            << " refers to a vertex that does not exist (" << n << " so far)";
          return Error{Str(s)};
        }
        face.push_back(static_cast<int>(zero_based));
      }
      if (face.size() < 3) {
        std::ostringstream s;
        s << "OBJ line " << line_number << ": a face needs at least three vertices";
        return Error{Str(s)};
      }
      for (size_t k = 1; k + 1 < face.size(); ++k) {
        mesh.triangles.push_back({face[0], face[k], face[k + 1]});
      }
    }
    // other records (vt, vn, o, g, s, usemtl, mtllib, l) carry nothing the solver uses
  }
  return mesh;
}

Result<TriangleMesh> LoadObj(const std::string& path, const Eigen::Vector3d& warp) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Error{"cannot read OBJ file '" + path + "'"};
  std::ostringstream content;
  content << file.rdbuf();
  Result<TriangleMesh> mesh = ParseObj(content.str(), warp);
  if (!mesh) return Error{path + ": " + mesh.error()};
  return mesh;
}

Status ValidateMesh(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.positions.size());
  if (nv < 3 || mesh.triangles.empty()) return Error{"the mesh has no triangles"};
  if (!mesh.warp.allFinite() || mesh.warp.norm() < 1e-12) {
    return Error{"the warp direction must be a finite non-zero vector"};
  }
  Eigen::Vector3d lo = mesh.positions[0], hi = mesh.positions[0];
  for (int i = 0; i < nv; ++i) {
    if (!mesh.positions[i].allFinite()) {
      return Error{"vertex " + std::to_string(i) + " has a non-finite coordinate"};
    }
    lo = lo.cwiseMin(mesh.positions[i]);
    hi = hi.cwiseMax(mesh.positions[i]);
  }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0.0)) return Error{"all vertices coincide"};

  // duplicate vertices: equal after quantisation to 1e-9 of the mesh size
  std::map<std::tuple<long long, long long, long long>, int> seen;
  const double q = 1e-9 * diagonal;
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d p = (mesh.positions[i] - lo) / q;
    const auto key = std::make_tuple(std::llround(p.x()), std::llround(p.y()), std::llround(p.z()));
    auto [it, inserted] = seen.emplace(key, i);
    if (!inserted) {
      return Error{"vertices " + std::to_string(it->second) + " and " + std::to_string(i) +
                   " are duplicates (same position)"};
    }
  }

  std::vector<int> use(nv, 0);
  // each edge carries at most one triangle in each direction: a repeat means a flipped
  // neighbour or a third triangle on the edge (non-manifold)
  std::map<std::pair<int, int>, int> directed;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const std::string name = "triangle " + std::to_string(t);
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nv) return Error{name + " has a vertex index out of range"};
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      return Error{name + " repeats a vertex"};
    }
    const Eigen::Vector3d& a = mesh.positions[tri[0]];
    const Eigen::Vector3d& b = mesh.positions[tri[1]];
    const Eigen::Vector3d& c = mesh.positions[tri[2]];
    const double quality = Quality(a, b, c);
    if (quality < kMinQuality) {
      std::ostringstream s;
      s << name << " is degenerate (zero area or a sliver, quality " << quality << ")";
      return Error{s.str()};
    }
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    if ((mesh.warp.normalized() - mesh.warp.normalized().dot(n) * n).norm() < 1e-6) {
      return Error{name + " is perpendicular to the warp direction, which has no projection on it"};
    }
    for (int k = 0; k < 3; ++k) {
      ++use[tri[k]];
      const int from = tri[k], to = tri[(k + 1) % 3];
      if (++directed[{from, to}] > 1) {
        return Error{"edge " + std::to_string(from) + "-" + std::to_string(to) +
                     " is used twice in the same direction (inverted triangle or non-manifold edge) at " +
                     name};
      }
    }
  }
  for (int i = 0; i < nv; ++i) {
    if (use[i] == 0) return Error{"vertex " + std::to_string(i) + " belongs to no triangle"};
  }
  return Status::Ok();
}

Result<GridEdge> GridEdgeFromString(const std::string& name) {
  if (name == "x-") return GridEdge::kXMinus;
  if (name == "x+") return GridEdge::kXPlus;
  if (name == "y-") return GridEdge::kYMinus;
  if (name == "y+") return GridEdge::kYPlus;
  return Error{"unknown grid edge '" + name + "' (expected x-, x+, y- or y+)"};
}

const char* ToString(GridEdge edge) {
  switch (edge) {
    case GridEdge::kXMinus: return "x-";
    case GridEdge::kXPlus: return "x+";
    case GridEdge::kYMinus: return "y-";
    case GridEdge::kYPlus: return "y+";
  }
  return "?";
}

std::vector<int> GridEdgeVertices(const TriangleMesh& mesh, GridEdge edge) {
  const int nx = mesh.grid_nx, ny = mesh.grid_ny;
  std::vector<int> out;
  if (nx == 0 || ny == 0) return out;
  switch (edge) {
    case GridEdge::kXMinus: for (int j = 0; j < ny; ++j) out.push_back(nx * j); break;
    case GridEdge::kXPlus: for (int j = 0; j < ny; ++j) out.push_back(nx - 1 + nx * j); break;
    case GridEdge::kYMinus: for (int i = 0; i < nx; ++i) out.push_back(i); break;
    case GridEdge::kYPlus: for (int i = 0; i < nx; ++i) out.push_back(i + nx * (ny - 1)); break;
  }
  return out;
}

}  // namespace fabric::sim
