#pragma once
/// \file membrane.hpp
/// Hyperelastic membranes: the constant-strain triangle element kernel (issue 13's "one place
/// for a material"). Each rest triangle's deformation gradient F (3 by 2, in the triangle's own
/// rest frame) gives the in-plane right Cauchy–Green tensor C = FᵀF; the membrane is
/// incompressible and in plane stress, λ3² = 1 / det C, so
///   I1 = tr C + 1 / det C,   I2 = det C + tr C / det C,
/// and the element's energy is H0 A0 W(I1, I2) with H0 the rest thickness and A0 the rest area.
/// The kernel returns the energy, its gradient in the three corners and its Hessian, the latter
/// with the negative eigenvalues of its 6 by 6 block in F clamped to zero (a positive
/// semi-definite block for Newton; a compressed, wrinkling membrane then has no stiffness
/// against compression instead of a negative one).
///
/// This kernel is the one place a membrane law lives: the static solver's potential, the
/// implicit objective and the explicit integrators' fused pass all call membrane_element
/// (through the integrators' face pass). Past Gent's limit, or on a collapsed triangle, the element's energy
/// is +inf and its gradient is not finite: Newton's line search backs off from such a point and
/// an explicit step that reaches it stops as diverged.

#include <Eigen/Core>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

enum class MembraneLaw {
  NeoHookean,    ///< W = μ/2 (I1 − 3)
  MooneyRivlin,  ///< W = c1 (I1 − 3) + c2 (I2 − 3)
  Gent,  ///< W = −(μ Jm / 2) ln(1 − (I1 − 3) / Jm): stiffens without bound as I1 − 3 → Jm
};

struct MembraneMaterial {
  MembraneLaw law = MembraneLaw::NeoHookean;
  double shear_modulus = 3.0e5;  ///< μ, Pa (neo-Hookean, Gent)
  double c1 = 1.5e5, c2 = 0.0;   ///< Pa (Mooney–Rivlin; μ = 2 (c1 + c2) at small strain)
  double jm = 30.0;              ///< Gent's limit on I1 − 3
  double thickness = 2.0e-4;     ///< H0, m
};

/// "neo_hookean", "mooney_rivlin", "gent": the scene's material.model names.
const char* membrane_law_name(MembraneLaw law);

/// The `latex` preset: Gent, fitted to Treloar's (1944) equibiaxial data for natural rubber by
/// least squares on relative residuals (tools/treloar: μ = 401.2 kPa, Jm = 172.7, RMS residual
/// 5.0%), thickness 0.2 mm.
MembraneMaterial latex_membrane();

/// W and its first and second derivatives in (I1, I2), J/m³.
struct StrainEnergy {
  double W = 0, W1 = 0, W2 = 0, W11 = 0, W12 = 0, W22 = 0;
};

/// Throws InvalidInput naming the parameter for a non-physical material (μ ≤ 0, Jm ≤ 0,
/// c1 + c2 ≤ 0, c1 < 0 or c2 < 0, thickness ≤ 0, or a non-finite value).
void check_membrane_material(const MembraneMaterial& material);

/// W(I1, I2) of the material (precondition: check_membrane_material passed). At or past Gent's
/// limit (I1 − 3 ≥ Jm) W and its derivatives are +inf.
StrainEnergy strain_energy(const MembraneMaterial& material, double I1, double I2);

/// The equibiaxial stretch at which Gent's W reaches its limit, 2λ² + λ⁻⁴ − 3 = Jm (+inf for
/// the other laws): no balloon of the material inflates past it.
double gent_limit_stretch(const MembraneMaterial& material);

/// What a triangle keeps from its rest shape: B = Dm⁻¹ (2 by 2; Dm holds the rest edges
/// x1 − x0, x2 − x0 in an orthonormal basis of the rest plane) and the rest area.
struct MembraneRest {
  Eigen::Matrix2d B = Eigen::Matrix2d::Identity();
  double area = 0;
};

/// The rest data of the triangle (x0, x1, x2). Throws InvalidInput for a degenerate triangle.
MembraneRest membrane_rest(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                           const Eigen::Vector3d& x2);

/// Corner positions of one triangle: columns x0, x1, x2.
using TriangleCorners = Eigen::Matrix3d;
/// Gradient in the corners, (x0, x1, x2) stacked: 9.
using TriangleGradient = Eigen::Matrix<double, 9, 1>;
/// Hessian in the corners, 9 by 9, same order.
using TriangleHessian = Eigen::Matrix<double, 9, 9>;

/// Energy H0 A0 W of the triangle at `x` (J); when given, its gradient and its Hessian (the
/// projected, positive semi-definite one when `project`, else the exact one), and its largest
/// principal stretch λ1. A collapsed triangle (det C ≤ 0) or one past Gent's limit has energy
/// +inf and a non-finite gradient and Hessian.
double membrane_element(const MembraneMaterial& material, const MembraneRest& rest,
                        const TriangleCorners& x, TriangleGradient* gradient = nullptr,
                        TriangleHessian* hessian = nullptr, bool project = true,
                        double* largest_stretch = nullptr);

/// The corners of face f of X (#V by 3) as a TriangleCorners.
TriangleCorners face_corners(const Vertices& X, const Faces& F, Eigen::Index f);

/// Σ_f H0 A0 W over the faces F (#F by 3) of X (#V by 3), `rest` holding the faces' rest data
/// (#F). When given, adds the gradient to G (#V by 3, sized by the caller) and the magnitude of
/// each corner force to `force_sums` (#V): the elastic force scale of a tolerance.
double membrane_energy(const MembraneMaterial& material, const std::vector<MembraneRest>& rest, const Faces& F,
                       const Vertices& X, Vertices* G = nullptr, Eigen::VectorXd* force_sums = nullptr);

/// The principal in-plane stretches λ1 ≥ λ2 of the triangle at `x` (square roots of C's
/// eigenvalues): what popping watches for membranes.
Eigen::Vector2d principal_stretches(const MembraneRest& rest, const TriangleCorners& x);

/// The largest principal stretch over all faces of X, and (if not null) the face.
double max_principal_stretch(const std::vector<MembraneRest>& rest, const Faces& F, const Vertices& X,
                             int* face = nullptr);

/// The equibiaxial law of a thin sphere of rest radius R0 stretched by λ, from the material's
/// W alone: Δp = H0 W'(λ) / (R0 λ²) with W(λ) = W(I1 = 2λ² + λ⁻⁴, I2 = λ⁴ + 2λ⁻²), Pa.
double sphere_gauge(const MembraneMaterial& material, double rest_radius, double stretch);

}  // namespace balloon
