// State: everything that changes from step to step, allocated once by MakeState.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "fabric/sim/contact.h"
#include "fabric/sim/model.h"

namespace fabric::sim {

class CholmodSolver;  // reference direct solver, only created when the scene asks for it
namespace internal {
class WorkerPair;  // the second thread of a two-thread solve
}

// Per-vertex constraint filter of Baraff & Witkin (1998): the directions in which the velocity
// change is prescribed (by z) instead of solved for.
enum class FilterKind : std::uint8_t {
  kFree = 0,    // S = I
  kOneAxis = 1,  // S = I - p p'
  kTwoAxes = 2,  // S = I - p p' - q q'
  kFixed = 3,    // S = 0
};

enum class StepStatus {
  kOk = 0,
  kNotConverged,  // PCG hit its iteration cap; the step was still taken
  kIndefinite,    // the system matrix was not positive definite: step rejected
  kNonFinite,     // a non-finite number appeared: step rejected, state left as before
  kDiverged,      // the solve asked for a velocity change beyond 1000 m/s: step rejected
  // The energy guard (step.h) found the step's total energy growing beyond the constraints'
  // work and its budget, and corrected it: the step was taken, after a longer PCG solve or
  // with the free velocities damped so that the growth stays within the budget.
  kEnergyGrowth,
};
const char* ToString(StepStatus status);
// True for the statuses whose step was not taken.
inline bool Rejected(StepStatus s) {
  return s == StepStatus::kIndefinite || s == StepStatus::kNonFinite || s == StepStatus::kDiverged;
}

enum class ContactMode : std::uint8_t { kNone = 0, kSlide = 1, kStick = 2 };
enum class ContactKind : std::uint8_t {
  kSingle = 0,  // one finger: the tangent plane is free
  kPinch = 1,   // both fingers with nearly opposite normals: the plane between them is free
  kWedge = 2,   // both fingers: only the line both tangent planes leave is free
};

// Contact of one vertex, kept from step to step for friction and release.
struct VertexContact {
  std::uint8_t mask = 0;  // bit k set: touching finger k
  ContactMode mode = ContactMode::kNone;
  ContactKind kind = ContactKind::kSingle;
  Eigen::Vector3d normal[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // outward, per finger
  double normal_force = 0.0;  // compressive normal reaction of the last step, N (both faces of a pinch)
  Eigen::Vector3d slip = Eigen::Vector3d::Zero();  // tangential velocity relative to the finger, m/s
  // A contact caught before it touches (a fast finger reaching the vertex within the step,
  // contact.cc): its normal is the one of the sphere at the end of the step, and the step gives
  // the vertex the normal velocity (m/s) that puts it on that sphere.
  bool ahead = false;
  double ahead_speed = 0.0;
};

// A 3-vector and a 3x3 matrix padded to four rows, the fourth always zero: the layout of the
// membrane blocks and the SSOR's operands (sim/src/packed.h works on them in AVX registers)
using Packed3 = Eigen::Vector4d;
using PackedBlock = Eigen::Matrix<double, 4, 3>;

struct SolveStats {
  int iterations = 0;
  double initial_residual = 0.0;  // sqrt(b' P b), the reference of the relative tolerance
  double final_residual = 0.0;    // sqrt(r' P r)
  double start_residual = 0.0;    // sqrt(r' P r) at the warm start, before the first iteration
  int solves = 0;                 // PCG solves of the step (a released contact solves again)
  bool plane = false;             // the start was the plane's (State::start_in_plane; last solve)
  // the warm start's residual was longer than a tenth of the zero guess's (sim/src/pcg_start.h)
  bool poor_start = false;
  bool converged = false;
  bool indefinite = false;  // a negative curvature (or NaN) showed A is not positive definite
};

// What the energy guard of the step (step.h) did so far.
struct EnergyGuardStats {
  long fired = 0;    // steps whose energy grew beyond the budget (reported as kEnergyGrowth)
  long rescued = 0;  // of which the longer PCG solve removed the growth
  long damped = 0;   // of which the free velocities had to be damped
  long released_contacts = 0;  // contacts let go within a step because they pulled (contact.h)
  double budget = 0.0;  // J: growth beyond the constraints' work tolerated in any window of steps
  double ledger = 0.0;  // J: growth not yet paid back by dissipation, in [-budget, budget]
  double last_excess = 0.0;  // J: E1 - E0 - W of the last step, before any correction
  double unresolved = 0.0;   // J: growth that even full damping could not remove (summed)
};

// The wall time of one step's phases (State::time_phases; for benchmarks, µs):
//   update: the contacts found and the forces, rotations and stiffness blocks at the step's start;
//   pcg:    the linear solves (the preconditioner and the PCG, or CHOLMOD), a second solve for a
//           contact let go of included;
//   rest:   the rest (the right-hand side's parts, the filter, the reactions, the energy guard
//           and any rescue solve of its, the contacts' end, the new positions and velocities).
struct StepPhases {
  double update_us = 0.0, pcg_us = 0.0, rest_us = 0.0;
};

struct State {
  double time = 0.0;  // s
  long steps = 0;

  Eigen::VectorXd x;   // positions, m            (3 nv)
  Eigen::VectorXd v;   // velocities, m/s          (3 nv)
  Eigen::VectorXd dv;  // last velocity change (the warm start of the next solve)   (3 nv)
  Eigen::VectorXd dv_before;  // the velocity change of the step before (for the warm start)

  // per-step scratch and results
  Eigen::VectorXd force;    // elastic, bending and gravitational force at the start of the step, N (3 nv)
  Eigen::VectorXd impulse;  // h (force + friction): b without its velocity terms, N·s       (3 nv)
  Eigen::VectorXd rhs;      // b of A dv = b, N·s                                          (3 nv)
  Eigen::VectorXd reaction;  // force each constraint exerts on the cloth, N (3 nv; 0 if free)
  std::vector<Eigen::Matrix<double, 3, 2>> rotation;  // per-triangle rotation R (3x2)  (nt)
  // membrane R K R' blocks, N/m, upper triangle, packed (rows 0-2; row 3 stays zero, for the
  // SSOR sweeps)   (model.pattern.num_stored)
  std::vector<PackedBlock> stiffness_blocks;
  double membrane_coeff = 0.0;  // h τ_m + h²: scale of the membrane blocks in A
  double bending_coeff = 0.0;   // h τ_b + h²: scale of K_b in A

  // constraint filter
  std::vector<FilterKind> filter;                   // (nv)
  std::vector<Eigen::Vector3d> filter_p, filter_q;  // constrained directions   (nv)
  Eigen::VectorXd z;  // prescribed velocity change in the constrained directions   (3 nv)

  // PCG vectors
  std::vector<Eigen::Matrix3d> precond;  // block Jacobi: inverse diagonal blocks   (nv)
  Eigen::VectorXd pcg_r, pcg_c, pcg_q, pcg_s;  // (3 nv)

  // The SSOR's operands, packed four doubles to a vertex (x, y, z, 0) so that a 3x3 block
  // times a vector is three SIMD multiply-adds on whole registers (SSOR only, else empty):
  // P_i = ω D̂_i⁻¹ S_i and G_i = ((2 - ω) / ω) S_i A_ii S_i per vertex, and the PCG's vectors
  std::vector<PackedBlock> ssor_precond, ssor_diag;  // (nv)
  // the off-diagonal blocks of A the sweeps read, A_ij = c_m K_ij + c_b K_b,ij I (the bending
  // entries inside the membrane pattern folded in), one per slot of the model's forward
  // SweepStream, each as its three rows (row r at data() + 4 r), made by BuildSsor
  std::vector<PackedBlock> sweep_blocks;
  std::vector<Packed3> ssor_r, ssor_p, ssor_u, ssor_t;  // (nv)
  // The paired sweeps' operands in floats (PairedSweeps in model.h; empty without them): the
  // blocks of its pair and then its single slots, P_i and G_i paired (24 floats a pair), made by
  // BuildSsor with the double ones, and the PCG's vectors in the paired layout (4 nv floats each)
  std::vector<float> paired_blocks, paired_precond, paired_diag;
  std::vector<float> paired_r, paired_p, paired_t, paired_u, paired_y, paired_src, paired_src2;

  // fingertips, one per model finger (all empty in a scene without fingers)
  std::vector<FingerState> fingers;
  std::vector<VertexContact> contact;  // (nv)
  std::vector<int> contact_vertices;   // vertices in contact this step (capacity nv)
  Eigen::VectorXd friction;            // kinetic friction on the cloth this step, N  (3 nv)

  SolveStats last_solve;
  // When set, Step reads the clock at its phases' ends (a few reads a step) into phases
  bool time_phases = false;
  StepPhases phases;
  // Whether this step's SSOR PCG starts from the best point of the plane of the last step's
  // change and the warm start (sim/src/pcg_start.h) or from the warm start itself. Step sets it
  // before the solve: the plane only after a step that took clearly more iterations than
  // typical_iterations, a running mean of the steps before, or whose warm start was poor.
  bool start_in_plane = false;
  double typical_iterations = 0.0;
  StepStatus last_status = StepStatus::kOk;
  long rejected_steps = 0;  // indefinite or non-finite solves, state left unchanged

  // energy guard (step.h): statistics, and what it keeps from step to step
  EnergyGuardStats guard;
  Eigen::VectorXd guard_x;  // positions the last step left, whose rotations state.rotation holds (3 nv)
  double guard_elastic = 0.0;  // membrane + bending energy at guard_x, J
  // K_b guard_x, N (the bending force there is its negative); during a step, K_b trial_x
  Eigen::VectorXd guard_bending;  // (3 nv)
  bool guard_valid = false;    // guard_x, guard_elastic, guard_bending, guard_stress and state.rotation belong together
  long guard_stamp = 0;        // step attempts, to visit each triangle (and vertex) once per attempt
  std::vector<long> triangle_stamp;  // (nt)
  std::vector<long> vertex_stamp;    // (nv)
  std::vector<Eigen::Matrix<double, 3, 2>> trial_rotation;  // rotations at the trial positions (nt)
  // the membrane stress (σ11, σ22, σ12) of each triangle batch lane at guard_x with state.rotation,
  // and at the trial positions (12 doubles a batch: sim/src/membrane_lanes.h, kStressDoubles)
  std::vector<double> guard_stress, trial_stress;
  Eigen::VectorXd trial_x, trial_v, trial_dv;  // the step before it is committed (3 nv)

  std::shared_ptr<CholmodSolver> cholmod;  // only for LinearSolverType::kCholmod
  // the PCG's second thread (solver.threads == 2). A copied State shares it: step copies one
  // at a time.
  std::shared_ptr<internal::WorkerPair> workers;

  State();
  ~State();
  State(State&&) noexcept;
  State& operator=(State&&) noexcept;
  State(const State&);
  State& operator=(const State&);
};

// The rest shape at rest: x = rest positions, v = 0, pins applied.
State MakeState(const Model& model);

}  // namespace fabric::sim
