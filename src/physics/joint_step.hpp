#pragma once
/// \file joint_step.hpp
/// Internal: the bodies of a World solved as one implicit step, so that they touch as bodies do
/// (World::enable_body_contact). The unknowns are every body's (its envelope, then its rig's
/// particles), all the envelopes' rows first:
///   [x_env,0; …; x_env,B−1; x_rig,0; …; x_rig,B−1]
/// and the objective is the sum of the bodies' own (each one's incremental potential with its
/// colliders and rig: world_objective.hpp) and of the barrier contact of the envelopes with one
/// another and with themselves, the envelopes taken as one mesh (mesh_contact.hpp, set_bodies).
/// A pair of two bodies has unknowns on both sides: its force acts on both, equal and opposite,
/// so where nothing else acts the step keeps the bodies' joint momentum (to the solve's
/// tolerance), as one body's step keeps its own. One Newton solve per substep; the line search
/// starts at the smallest of the bodies' and the joint contact's collision-free steps, and
/// Newton's start is pulled back along x_n → start where those checks ask. A solve that fails
/// is taken again as two halves by every body, down to h / 2^kMaxHalvings. The contact between
/// bodies takes the smallest of the bodies' d̂, the largest κ and the largest body_friction.
/// Bodies that cannot meet in a substep and are not tied take their own steps instead, as
/// alone (step()); bodies solved together take as many Newton iterations as the slowest needs.
/// Strings between bodies (World::set_body_tethers) join the solve: their joints are unknowns
/// after every body's rows, [ …; x_joint,0; …], with the terms of a body's own strings
/// (world_objective.hpp): 1/(2h²) m_p |x_p − x̃_p|², x̃_p = x_p,n + h v_p,n + h² g, and
/// ½ k_s (ℓ − L_s)² per stretched segment, whose ends are envelope rows or joints. Payloads held
/// by strings from several bodies are joints too (the first ones), with their drag
/// h (k_p/6) |u_p|³, u_p = (x_p − x_p,n)/h − wind, k_p = C_d ρ_air A.

#include <Eigen/Core>
#include <vector>

#include "balloon/physics/newton.hpp"
#include "balloon/physics/world.hpp"
#include "physics/mesh_contact.hpp"
#include "physics/simulation_internal.hpp"

namespace balloon::detail {

class JointStep final : public Objective {
 public:
  /// The bodies (at least two; all implicit, with one dt and one substep count, clear of one
  /// another: World checks), whether they touch one another, and the strings between them
  /// (checked: World::set_body_tethers; massive ones only on backward Euler bodies). Each
  /// body's self contact is taken here. The pointers must stay valid while this is used.
  JointStep(std::vector<Simulation::Impl*> bodies, bool touch, const std::vector<BodyTether>& ties,
            const std::vector<Payload>& payloads);
  /// The payloads' positions (or velocities), m (m/s).
  std::vector<Eigen::Vector3d> payload_positions(bool velocities) const;

  /// The strings between bodies as polylines (tether_polylines), m, and each one's tension at
  /// its first segment, N.
  std::vector<Vertices> tie_polylines() const;
  std::vector<double> tie_tensions() const;

  /// One step dt of every body: its substeps, each one joint solve. A body that pops in a
  /// substep records its pop there and goes on with the others. A throw (SolverDiverged, the
  /// air model's range) leaves every body as it was at the failing substep's start.
  void step();


  // The objective over the joint unknowns (#rows by 3).
  double value(const Vertices& X) override { return gradient(X, scratch_); }
  double gradient(const Vertices& X, Vertices& G) override;
  void linearize(const Vertices& X) override;
  void hessian_times(const Vertices& P, Vertices& out) override;
  /// Unused (the bodies precondition their own rows): ones.
  Eigen::VectorXd hessian_diagonal() override;
  bool has_preconditioner() const override { return true; }
  void precondition(const Vertices& r, Vertices& z) override;
  void negative_curvature() override;
  double max_step(const Vertices& X, const Vertices& P) override;

 private:
  void substep(double h, int halvings);
  /// Whether no two bodies can meet in a substep of h (their boxes at x_n, grown by the way
  /// they could go and by d̂, are apart).
  bool apart(double h) const;
  /// Every body's own substep of h, each as if alone; false (the bodies have moved: the caller
  /// rolls them back) when two bodies' swept boxes, grown by d̂, meet after it.
  bool alone_substep(double h);
  /// Body b's rows of the joint X into x (its envelope, then its particles), and back.
  void gather(const Vertices& X, std::size_t b, Vertices& x) const;
  void scatter(const Vertices& x, std::size_t b, Vertices& X) const;
  void scatter_add(const Vertices& x, std::size_t b, Vertices& X) const;
  /// The strings' share of the objective at X, their gradient added to G.
  double tie_terms(const Vertices& X, Vertices& G) const;
  /// A string node's row in the joint unknowns: an envelope vertex (body ≥ 0) or a joint.
  struct Node {
    int body = -1, index = 0;  // body −1: joint `index`
  };
  Eigen::Index row_of(const Node& n) const {
    return n.body >= 0 ? env_[static_cast<std::size_t>(n.body)] + n.index : joint_row_ + n.index;
  }
  Eigen::Vector3d node_position(const Node& n) const;

  std::vector<Simulation::Impl*> bodies_;
  std::vector<Objective*> objectives_;        // per body in this substep
  std::vector<Eigen::Index> env_, rig_, nv_, np_;  // per body: first rows and row counts
  Eigen::Index rows_ = 0, env_rows_ = 0;
  Faces F_;
  Edges E_;
  Vertices rest_;  // the envelopes as one mesh: rest positions (the mollifier's thresholds)
  MeshContact contact_;
  double d_hat_ = 0, kappa_ = 0, velocity_ = 1e-3;
  bool contact_on_ = false;  // the envelopes' contact (between bodies, or any body's self)
  // the strings between bodies: nodes per string, segments (ends as Nodes), the joints' masses,
  // positions and velocities (and both at the substep's start), x̃, gravity, h
  std::vector<BodyTether> ties_;
  std::vector<std::vector<Node>> tie_nodes_;
  struct TieSegment {
    Node a, b;
    double rest = 1.0, stiffness = 1.0;
  };
  std::vector<TieSegment> tie_segments_;
  std::vector<Payload> payloads_;
  Eigen::VectorXd joint_mass_, joint_cda_, joint_drag_;  // per joint: m, C_d A, k_p this step
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();
  Vertices joint_u_;  // per joint: u at the linearisation
  Vertices joint_x_, joint_v_, joint_x0_, joint_v0_, joint_tilde_;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  double h_ = 0;
  Eigen::Index joint_row_ = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> tie_blocks_, joint_inverse_;
  Vertices X_, start_, shift_, xn_env_, xfrom_env_, scratch_;
  std::vector<Vertices> x_, g_, p_, o_;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blocks_;
  std::vector<char> touched_;
  std::vector<double> distances_;
  NewtonWorkspace newton_;
};

}  // namespace balloon::detail
