#pragma once
/// \file world_objective.hpp
/// Internal: one body's implicit step with what its world adds, as a wrapper around
/// ImplicitObjective: barrier contact with plane colliders and lagged friction (contact.hpp),
/// and the rig (tether.hpp): payloads and string joints as extra unknowns, strings as
/// tension-only springs. The unknowns are the envelope's #V positions followed by the rig's #P
/// particles (#V + #P by 3); the envelope's terms come from the inner objective (which sees the
/// first #V rows), the rest are added here:
///   particles   1/(2h²) m_p |x_p − x̃_p|² + h (k_p/6) |u_p|³,  x̃_p = x_p,n + h v_p,n + h² g,
///               u_p = (x_p − x_p,n)/h − wind, k_p = C_d ρ_air A (the payload's drag)
///   strings     ½ k_s (ℓ − L_s)² for ℓ > L_s, per segment between two unknowns or an unknown and
///               a fixed anchor
///   contact     κ b(d) per envelope vertex within d̂ of a plane, and μ λ f₀(|u_T|) (barrier.hpp)
/// The preconditioner is the inner one on the envelope (with contact's and the strings'
/// diagonal blocks added) and 3×3 block Jacobi on the particles.
/// Built only for a body with colliders or a rig: a scene without them runs the inner objective
/// alone and pays nothing.

#include <Eigen/Core>
#include <Eigen/LU>
#include <utility>
#include <vector>

#include "balloon/physics/contact.hpp"
#include "balloon/physics/newton.hpp"
#include "physics/barrier.hpp"
#include "physics/implicit_objective.hpp"
#include "physics/mesh_contact.hpp"

namespace balloon::detail {

/// The Hessian of a tension-only spring ½ k (ℓ − L)² (ℓ > L) along d = x_b − x_a:
/// k ê êᵀ + k (1 − L/ℓ)(I − ê êᵀ); zero when slack. Positive semi-definite.
Eigen::Matrix<double, 3, 3, Eigen::RowMajor> string_block(const Eigen::Vector3d& d, double rest,
                                                          double k);

/// The tension of a string (its polyline: #points by 3, ends included; rest length L and
/// stiffness k of the whole string, so each of its n = #points − 1 segments has L/n and n k) in
/// its first segment: n k (ℓ − L/n) when stretched, else 0, N.
double first_segment_tension(const Vertices& line, double length, double stiffness);

/// One string segment: two ends, each an unknown's row (≥ 0) or a fixed anchor (−1 − a).
struct StringSegment {
  int a = 0, b = 0;
  double rest = 1.0;       ///< L_s, m
  double stiffness = 1.0;  ///< k_s, N/m
};

/// The rig for one step: the particles (#P) and the segments.
struct StepRig {
  Eigen::VectorXd mass;  ///< #P, kg
  Eigen::VectorXd drag;  ///< #P: k_p = C_d ρ_air A, kg/m (0: none)
  Vertices x_tilde;      ///< #P by 3
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
  std::vector<StringSegment> segments;
  Vertices anchors;  ///< #anchors by 3
  bool empty() const { return mass.size() == 0 && segments.empty(); }
};

class WorldObjective final : public Objective {
 public:
  explicit WorldObjective(ImplicitObjective& inner) : inner_(inner) {}

  /// Sets up the step over h (BDF2: 2h/3) for an envelope of `nv` vertices. `colliders` (with
  /// the d̂ and κ in use) may be null or empty; `rig` may be null or empty. x_n is the state the
  /// step starts from (#V + #P by 3: friction's normal forces and tangent planes are taken
  /// there), x_from the point slip and the particles' velocities are measured from (x_n, or
  /// BDF2's x_b). Everything passed must stay in place until the step is taken.
  void begin_step(Eigen::Index nv, const Colliders* colliders, double d_hat, double kappa,
                  const StepRig* rig, const Vertices& x_n, const Vertices& x_from, double h);
  /// The mesh contact (mesh colliders, other bodies, self), set up by the caller; taking part in
  /// the steps begun while it is active().
  MeshContact& mesh_contact() { return mesh_; }

  /// Adds diagonal 3×3 blocks of terms the caller adds to the objective (the contact between
  /// the bodies of a world solved together) to the preconditioner of the next linearize():
  /// blocks.row(first + i) for envelope vertex i where touched[first + i].
  void add_preconditioner_blocks(
      const Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks,
      Eigen::Index first, const std::vector<char>& touched);

  double value(const Vertices& X) override { return gradient(X, scratch_); }
  double gradient(const Vertices& X, Vertices& G) override;
  void linearize(const Vertices& X) override;
  void hessian_times(const Vertices& P, Vertices& out) override;
  Eigen::VectorXd hessian_diagonal() override { return inner_.hessian_diagonal(); }
  bool has_preconditioner() const override { return true; }
  void precondition(const Vertices& r, Vertices& z) override;
  void negative_curvature() override { inner_.negative_curvature(); }
  /// The largest α ≤ 1 with no envelope vertex closer to any plane along X + t P (t ≤ α) than
  /// a tenth of its distance at X (exact for a plane: the distance is linear in t); 0 if some
  /// vertex is not on the free side at X. 1 without colliders.
  double max_step(const Vertices& X, const Vertices& P) override;

  /// The barrier's energy κ Σ b(d) at X (a potential; friction's share of the objective is a
  /// dissipation potential, left out), J.
  double barrier_energy(const Vertices& X) const;
  /// At X: each collider's force on the envelope (barrier and friction, N; the planes, then the
  /// meshes), the smallest distance (contact.hpp's ContactReport) and the vertices within d̂ of
  /// a plane.
  void report(const Vertices& X, std::vector<Eigen::Vector3d>& force, double& min_distance,
              int& active) const;

 private:
  /// Adds the contact terms' gradient at X to G (when G is not null); returns their share of
  /// the objective (with friction's dissipation potential when `friction`).
  double contact_terms(const Vertices& X, Vertices* G, bool friction) const;
  /// The rig's share of the objective at X, its gradient added to G (rows #V.. and the
  /// envelope rows strings are tied to).
  double rig_terms(const Vertices& X, Vertices& G) const;
  Eigen::Vector3d end_position(const Vertices& X, int end) const;

  ImplicitObjective& inner_;
  MeshContact mesh_;
  bool meshes_ = false;  // mesh_ active in this step
  std::size_t all_colliders_ = 0;
  Eigen::Index nv_ = 0;
  const Colliders* colliders_ = nullptr;
  const StepRig* rig_ = nullptr;
  double d_hat_ = 0, kappa_ = 0, eps_ = 0, h_ = 0;
  const Vertices* x_from_ = nullptr;
  // lagged friction: a vertex, its plane, μ λ
  struct Friction {
    int vertex = 0, plane = 0;
    double mu_lambda = 0;
  };
  std::vector<Friction> friction_;
  // at the linearisation: per envelope vertex its contact and string diagonal block (row-major
  // 3x3) and which vertices have one; per segment its 3x3 block; per particle the inverse of
  // its diagonal block
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blocks_, segment_blocks_,
      particle_inverse_;
  std::vector<int> active_;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> precond_;  // blocks_ + strings' share
  std::vector<std::pair<int, Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>> precond_add_;
  Vertices drag_u_;                           // per particle: u at the linearisation
  Vertices scratch_, xin_, gin_, pin_, oin_;  // the envelope's rows, for the inner objective
};

}  // namespace balloon::detail
