// The co-rotational membrane triangle, value, force and stiffness (Etzmuss et al. 2003).
// With R the rotation of the polar decomposition of the deformation gradient F (3x2), the
// local displacements are u_k = R'(x_k - x_0) - p_k and
//   E = ½ u' K u,   f = -R̄ K u,   ∂f/∂x ≈ -R̄ K R̄'   (R̄ = diag(R, R, R), R frozen).
// For an isotropic C, f is the exact gradient of E with R(x); for an orthotropic C it is the
// gradient with R frozen, the standard co-rotational approximation.
#pragma once

#include <Eigen/Core>

#include "fabric/sim/model.h"

namespace fabric::sim {

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix32d = Eigen::Matrix<double, 3, 2>;

// Builds the rest data of a triangle (no slots). Fails on a degenerate triangle.
Result<MembraneElement> MakeMembraneElement(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1,
                                            const Eigen::Vector3d& X2, const Eigen::Vector3d& warp);

// K = A B' C B, the triangle's local 2D stiffness (6x6, N/m) for the elasticity C (Voigt, N/m).
// Computed when asked, not stored: the step's scatter keeps the blocks it needs
// (TriangleLanes::Scatter), and the element stays small.
Eigen::Matrix<double, 6, 6> ElementStiffness(const MembraneElement& e, const Eigen::Matrix3d& elasticity) noexcept;

// Rotation of the polar decomposition F = R S (R 3x2 with orthonormal columns). For a
// collapsed triangle it returns `fallback`.
Matrix32d PolarRotation(const MembraneElement& e, const Eigen::Vector3d& x0,
                        const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                        const Matrix32d& fallback) noexcept;

// x is the triangle's positions stacked (x0, x1, x2).
double MembraneEnergy(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                      const Eigen::Matrix3d& elasticity) noexcept;
Vector9d MembraneForce(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                       const Eigen::Matrix3d& elasticity) noexcept;
Matrix9d MembraneHessian(const MembraneElement& e, const Matrix32d& R,
                         const Eigen::Matrix3d& elasticity) noexcept;  // R̄ K R̄'

// The initial-stress (geometric) stiffness that the frozen rotation leaves out: a stretched
// membrane resists being pushed sideways, like a taut string (T / l). With the co-rotated
// stress σ = C ε (2x2) clamped to its tensile part σ⁺ (cloth buckles rather than resisting
// compression, and a negative term would make A indefinite), the block of vertices (a, b) is
//   K_g,ab = A (g_a' σ⁺ g_b) I3,   g the rest shape-function gradients.
// It is symmetric positive semi-definite and sums to zero over a row (translation invariant).
// Returns the 3x3 matrix of the scalars A g_a' σ⁺ g_b.
Eigen::Matrix3d MembraneGeometricStiffness(const MembraneElement& e, const Matrix32d& R,
                                           const Vector9d& x,
                                           const Eigen::Matrix3d& elasticity) noexcept;

// MembraneForce and (when `geometric` is given) MembraneGeometricStiffness in one pass, as the
// step needs them: the co-rotated strain ε = B u is formed once and gives both the stress
// σ = C ε, the force f = -R̄ A B' σ (the same as -R̄ K u) and the geometric term.
void MembraneForceAndGeometric(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                               const Eigen::Matrix3d& elasticity, Vector9d& force,
                               Eigen::Matrix3d* geometric) noexcept;

}  // namespace fabric::sim
