#pragma once
/// \file mesh_contact.hpp
/// Internal: barrier contact of an envelope with triangle meshes that stand still during its
/// step (mesh colliders, the other bodies of a world as they stand) and with itself, for the
/// implicit step (world_objective.hpp). Per pair of primitives within d̂:
///   point–triangle   κ b(d),        d the distance of the point to the triangle
///   edge–edge        κ m(c) b(d),   m IPC's mollifier of c = |e_a × e_b|² (nearly parallel edges)
/// with b(d) = −(d − d̂)² ln(d/d̂) (barrier.hpp) on the unsquared distance, derivatives from the
/// squared distance's (contact_primitives.hpp): ∇d = ∇s/(2d), ∇²d = ∇²s/(2d) − ∇s ∇sᵀ/(4d³);
/// each pair's 12×12 Hessian projected to positive semi-definite over the envelope's unknowns.
/// Lagged friction per pair (IPC): λ = κ |b′(d)| at the step's start, the closest points' weights
/// c_k and normal n there, the relative slip u = Σ c_k (x_k − x_from,k), D = μ λ f₀(|(I − n nᵀ)
/// u|). The pairs come from an Embree broad phase (broad_phase.hpp) over the sweep of every Newton
/// step (boxes grown by d̂/2, so every pair that can come within d̂ along it), and the line
/// search starts from the smallest additive-CCD time of impact over them (no pair closer than a
/// tenth of its distance at the step's start of the sweep). Pairs are not deduplicated by their
/// closest feature (a point near a mesh vertex is pushed by each of its triangles): the barrier
/// is stiffer there, the guarantee the same.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"
#include "geometry/broad_phase.hpp"
#include "physics/contact_primitives.hpp"

namespace balloon::detail {

/// A mesh that stands still during the step.
struct ContactSurface {
  const Vertices* V = nullptr;  ///< #V by 3
  const Faces* F = nullptr;     ///< #F by 3
  const Edges* E = nullptr;     ///< #E by 2
  double friction = 0.0;        ///< μ
  int collider = -1;            ///< index into the report's forces, or −1 (another body)
};

class MeshContact {
 public:
  /// The envelope's topology and rest positions (#V by 3, for the mollifier's thresholds);
  /// `self`: contact of the envelope with itself, with friction `self_friction`.
  void set_envelope(const Faces& F, const Edges& E, const Vertices& rest, bool self,
                    double self_friction);
  /// For several bodies as one envelope (a world solving its bodies together, joint_step.hpp):
  /// per envelope vertex its body, per body whether the pairs within it count (its self
  /// contact), and whether the pairs between bodies do.
  void set_bodies(std::vector<int> body_of_vertex, std::vector<char> self_of_body, bool between);
  /// Lowers min[b] to the smallest distance of a pair within d̂ at X that body b takes part in
  /// (after set_bodies; min has one entry per body).
  void body_distances(const Vertices& X, std::vector<double>& min) const;
  /// The surfaces for the next steps (the pointed-to arrays must stay in place while used).
  void set_surfaces(std::vector<ContactSurface> surfaces);
  bool active() const { return self_ || !surfaces_.empty(); }

  /// Starts a step: the pairs within reach at x_n (the envelope's #V rows first; more rows are
  /// ignored) and their lagged friction, with slip measured from x_from.
  void begin_step(const Vertices& x_n, const Vertices& x_from, double d_hat, double kappa,
                  double eps);
  /// The pairs along X → X + P and the largest α ≤ 1 no pair's CCD forbids.
  double max_step(const Vertices& X, const Vertices& P);
  /// The barrier's (and with `friction`, friction's) share of the objective at X, its gradient
  /// added to G when not null; +∞ when some pair is at distance 0.
  double terms(const Vertices& X, Vertices* G, bool friction) const;
  /// Caches each close pair's projected Hessian at X and adds its diagonal 3×3 blocks to
  /// `blocks` (#V by 9), recording the vertices touched in `touched`.
  void linearize(const Vertices& X,
                 Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks,
                 std::vector<char>& touched);
  /// out += H P over the cached pairs.
  void hessian_times(const Vertices& P, Vertices& out) const;
  /// Adds each collider's force on the envelope at X (−∇ of its pairs' terms) to `force`
  /// (indexed by ContactSurface::collider) and lowers `min_distance` to the smallest distance
  /// of a pair within d̂.
  void report(const Vertices& X, std::vector<Eigen::Vector3d>& force, double& min_distance) const;

  /// Throws InvalidInput when, at X (#V by 3), a vertex of the envelope lies on a triangle of a
  /// surface, or an edge of one crosses a triangle of the other, naming names[s] for surface s.
  /// (The envelope against itself is not checked here: an imported envelope has passed CGAL's
  /// self-intersection test.) Brute force over the edge and face boxes.
  void check_clear(const Vertices& X, const std::vector<std::string>& names);

 private:
  struct Pair {
    bool edge_edge = false;
    int dof[4] = {-1, -1, -1, -1};    // envelope rows, or −1 (a fixed point)
    int fixed[4] = {-1, -1, -1, -1};  // where dof is −1: the surface's vertex (read through
                                      // its V, whose storage a body swaps every step)
    double eps_x = 0;                 // the mollifier's threshold (edge–edge)
    int surface = -1;                 // −1: self
  };
  struct Friction {
    Pair pair;
    double weight[4] = {0, 0, 0, 0};  // c_k
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double mu_lambda = 0;
  };
  /// The pairs of the surfaces (`surfaces`) or of the envelope with itself (`!surfaces`) whose
  /// boxes over the sweep X → Xend (Xend null: at X) grown by `inflation` overlap.
  void gather(const Vertices& X, const Vertices* Xend, double inflation, bool surfaces,
              std::vector<Pair>& out);
  /// Whether every vertex of Y (the envelope's rows) lies within `margin` of its segment
  /// [a_i, b_i]; with `relative`, all three taken relative to their own vertex means (the self
  /// pairs do not change under a common translation).
  bool within(const Vertices& Y, const Vertices& a, const Vertices& b, bool relative,
              double margin) const;
  /// Rebuilds a list when the sweep X → X + P (P null: the point X) leaves its margin, or (with
  /// `bodies_may_move`) when another body has moved more than the margin since it was made.
  void refresh(const Vertices& X, const Vertices* P, bool bodies_may_move);
  void add_pairs(const CandidatePairs& c, int surface, std::vector<Pair>& out) const;
  /// κ b (or κ m b) of a pair at X, with gradient and Hessian over its 12 coordinates when asked;
  /// d2 the squared distance. +∞ at d = 0, 0 beyond d̂.
  double pair_energy(const Pair& p, const Vertices& X, double& d2, Vector12d* g,
                     Matrix12d* H) const;
  void corners(const Pair& p, const Vertices& X, Eigen::Vector3d x[4]) const;
  double friction_term(const Friction& f, const Vertices& X, Eigen::Vector3d* force_dir) const;

  std::vector<int> body_;         // per envelope vertex its body (empty: one body)
  std::vector<char> body_self_;   // per body: its pairs within itself count
  bool between_ = true;           // the pairs between bodies count
  const Faces* F_ = nullptr;
  const Edges* E_ = nullptr;
  const Vertices* rest_ = nullptr;
  bool self_ = false;
  double self_friction_ = 0;
  std::vector<ContactSurface> surfaces_;
  std::vector<std::unique_ptr<BroadPhase>> broad_;  // per surface, then one for self
  std::unique_ptr<BroadPhase> self_broad_;
  double d_hat_ = 0, kappa_ = 0, eps_ = 0;
  const Vertices* x_from_ = nullptr;
  // Verlet lists: the pairs whose boxes over a reference sweep [a, b] grown by d̂/2 + margin_
  // overlap hold every pair that can come within d̂ while each vertex stays within margin_ of its
  // segment (for self pairs relative to the vertex mean); pairs_ is both lists together
  std::vector<Pair> surface_pairs_, self_pairs_, pairs_;
  Vertices surface_a_, surface_b_, self_a_, self_b_;
  std::vector<Vertices> surface_ref_;    // per surface: a body's positions when its list was made
  double margin_ = 0, base_margin_ = 0;  // for lists made from now on
  double surface_margin_ = 0, self_margin_ = 0;  // the margins the current lists were made with
  std::vector<Friction> friction_;
  std::vector<std::pair<int, Matrix12d>> hessians_;  // index into pairs_ (−1: the next friction
                                                     // entry) and its projected Hessian
  std::vector<Pair> friction_dofs_;                  // the friction entries' pairs, in order
  Vertices top_, end_;                               // the envelope's rows of X and X + P
  CandidatePairs cand_;
};

}  // namespace balloon::detail
