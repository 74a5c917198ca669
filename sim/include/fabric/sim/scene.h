// SceneSpec: the editable description of a simulation, compiled once into an immutable Model.
// It holds plain values only; parsing JSON scene files is the job of fabric::scene.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabric/sim/contact.h"
#include "fabric/sim/material.h"
#include "fabric/sim/mesh.h"

namespace fabric::sim {

enum class LinearSolverType {
  kPcg,      // filtered preconditioned conjugate gradient (Baraff-Witkin), the real-time path
  kCholmod,  // sparse Cholesky of the same filtered system: the reference for solver error
};
const char* ToString(LinearSolverType type);
Result<LinearSolverType> LinearSolverFromString(const std::string& name);

// The PCG's preconditioner.
enum class PreconditionerType {
  // symmetric block SOR of the filtered system, applied with Eisenstat's trick so that an
  // iteration costs about one matrix-vector product, like block Jacobi, but converges in
  // fewer iterations; on two threads each sweeps one half of the cloth (Model::split)
  kSsor,
  kBlockJacobi,  // the inverse 3x3 diagonal blocks (Baraff & Witkin)
};
const char* ToString(PreconditionerType type);
Result<PreconditionerType> PreconditionerFromString(const std::string& name);

struct SolverOptions {
  double tolerance = 1e-6;  // relative: stop when r'Pr <= tolerance² b'Pb, with b the filtered
                            // right-hand side (the residual of a zero guess, Baraff & Witkin)
  // absolute floor, m/s: also stop once r'Pr <= M v², the energy norm of a velocity error of
  // this size over the whole cloth (mass M). Near rest b is tiny and a purely relative test
  // would chase nanometre motions; 1e-6 m/s moves a vertex 1 nm per millisecond step.
  double velocity_tolerance = 1e-6;
  int max_iterations = 100;
  bool warm_start = true;  // start PCG from the previous step's velocity change
  int threads = 1;  // 1, or 2: the PCG's loops split over a persistent second thread
  LinearSolverType linear_solver = LinearSolverType::kPcg;
  PreconditionerType preconditioner = PreconditionerType::kSsor;
  // relaxation factor of the SSOR preconditioner, 0 < ω < 2; 0 (the default): by the mesh's
  // size, DefaultSsorOmega(vertices), which Compile puts in the model
  double ssor_omega = 0.0;
  // The energy guard of the step (step.h): a step whose total energy grows by more than the
  // constraints' work and a small budget is corrected and reported as kEnergyGrowth.
  bool energy_guard = true;
  // PCG iterations the guard may add, beyond max_iterations, to an unconverged step whose
  // energy grew (0: none, go straight to damping).
  int rescue_iterations = 1000;
  // Contacts that would pull the cloth towards the finger harder than they pressed on it (or
  // than it takes to stop the vertex against the finger) are let go within the step and the
  // step is solved again (contact.h). Off: they are let go only for the next step.
  bool release_pulling_contacts = true;
  // The SSOR sweeps in single precision where that is as accurate (PairedSweeps in model.h): a
  // solve on one thread at a tolerance of at least kSinglePrecisionTolerance, on a mesh whose
  // numbering pairs its vertices. The right-hand side, the residual of the start and the
  // solution are double either way.
  bool single_precision_sweeps = true;

  bool IsValid(std::string* error) const;
};

// The SSOR relaxation factor that needs the fewest PCG iterations on a mesh of this many
// vertices. The optimum grows with the mesh (SSOR's, as SOR's, tends to 2 as the grid is
// refined): on the figure-8 scene it was 1.2 at 16², 1.3 at 32² (also at a 2 ms step), 1.6 at
// 64² and 1.8 at 128² (bench/README.md), and between those sizes this interpolates linearly
// in log(sqrt(vertices)), keeping the end values outside them.
double DefaultSsorOmega(int vertices) noexcept;

// The tightest PCG tolerance at which SolverOptions::single_precision_sweeps applies: a float's
// 24 bits keep the preconditioned residual's recurrence within a few 1e-7 of the initial residual
// over the iterations a real-time solve takes, a thousandth of this tolerance.
inline constexpr double kSinglePrecisionTolerance = 1e-4;

struct SceneSpec {
  TriangleMesh mesh;
  Material material;
  std::vector<int> pinned;  // vertex indices held at their rest position, sorted, unique
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // m/s²
  double dt = 1e-3;                                            // s
  SolverOptions solver;
  std::vector<FingerSpec> fingers;  // zero, one or two fingertips

  bool IsValid(std::string* error) const;  // checks everything but the mesh (ValidateMesh)
};

// Adds the vertices along the given edges of the spec's grid mesh to spec.pinned, which stays
// sorted and free of repeats (corners belong to two edges). A non-grid mesh has no edges.
void PinGridEdges(SceneSpec& spec, std::initializer_list<GridEdge> edges);

}  // namespace fabric::sim
