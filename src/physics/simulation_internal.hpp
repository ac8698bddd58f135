#pragma once
/// \file simulation_internal.hpp
/// Internal to the Simulation's translation units (simulation.cpp: state, steps, checks;
/// explicit_step.cpp: the fused explicit integrators; implicit_step.cpp: backward Euler and BDF2).

#include <cstdio>
#include <string>
#include <utility>

#include "balloon/physics/simulation.hpp"
#include "physics/membrane_pass.hpp"
#include "physics/forces.hpp"
#include "physics/world_objective.hpp"
#include "physics/implicit_objective.hpp"

namespace balloon {
namespace detail {

inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

/// The c-th of `chunks` equal ranges of [0, n).
inline std::pair<Eigen::Index, Eigen::Index> chunk_range(Eigen::Index n, int c, int chunks) {
  return {n * c / chunks, n * (c + 1) / chunks};
}

}  // namespace detail

namespace detail {

/// What implicit_prepare() leaves for the solve and implicit_finish().
struct ImplicitPrep {
  bool bdf2 = false, keep_history = false, contact = false, rigged = false, world = false;
  double h = 0, hh = 0;  // the step, and BDF2's 2h/3 (h for backward Euler)
  Eigen::Vector3d f_ext_n = Eigen::Vector3d::Zero();  // gravity and buoyancy at x_n
  double kd_n = 0, p_n = 0;                           // the drag's k_d and the air's pressure at x_n
  const Vertices* x_from = nullptr;  // what velocities are measured from (x_n or x_b; with a rig
                                     // its rows follow the envelope's)
  NewtonOptions newton;              // the tolerance of this step
};

/// What the implicit step keeps between steps: the objective's caches and Newton's buffers.
struct ImplicitWorkspace {
  ImplicitPrep prep;
  ImplicitObjective objective;
  WorldObjective world{objective};  // used only with colliders or a rig
  Vertices xn_ext, X_ext;            // with a rig: x_n and Newton's unknowns, envelope then particles
  NewtonWorkspace newton;
  Vertices x_tilde, X, start_shift;
  // the last step's check: volume at X_ (valid while steps_state_ == volume_state), finiteness,
  // kinetic energy relative to the centroid
  double volume = 0, internal = 0;
  long volume_state = -1;
  bool finite = true;
  double scale = 0;      // force_scale() at the last refresh
  long substeps = 0;     // implicit substeps taken
  long scale_step = -1;  // the substep it was computed at (-1: refresh at the next one)
  bool scale_popped = false;
  double floor = -1;  // k L0 of the stiffest spring
  // bdf2: the state before the last step and what it held for the step (x_{n-1}, v_{n-1}, the
  // external force, the drag's k_d and the ambient pressure at x_{n-1}), valid for the next
  // step while steps_state_ == history_state, the substep is history_h and the pop state the same
  Vertices x_prev, v_prev, x_b, v_b;
  Eigen::Vector3d f_prev = Eigen::Vector3d::Zero();
  double kd_prev = 0, p_prev = 0, history_h = 0;
  long history_state = -1;
  bool history_popped = false;
  long backward_euler = 0;  // steps taken as backward Euler
};

}  // namespace detail

/// The simulation's state and passes behind Simulation's public interface (see simulation.hpp
/// for what each public member does).
class Simulation::Impl {
 public:
  Impl(EnvelopeModel envelope, Gas gas, Environment environment, SimulationOptions options,
       const Eigen::Vector3d& position);
  void set_drag_area(std::unique_ptr<DragAreaMethod> method);
  void step();
  double stability_limit() const;
  Diagnostics diagnostics() const;
  std::string drag_method() const;
  void set_state(const Vertices& X, const Vertices& Vel);
  void set_moles(double moles);
  bool popped() const { return pop_.has_value(); }

  void substep(double h);
  /// step() in parts, for a world that steps its bodies together: begin_substep saves the
  /// state, roll_back restores it after a throw, check_pop records a pop at the substep's end
  /// (true when the envelope popped in it).
  struct SubstepStart {
    double time = 0, moles = 0;
    long state = 0;
  };
  SubstepStart begin_substep();
  void roll_back(const SubstepStart& start);
  bool check_pop();
  void fused_substep(double h);                     // explicit, symplectic, Verlet
  void fused_evaluate(const double* before, double* lengths);  // edge + face passes at X_, Vel_
  void fused_prime();                               // vertex sums + evaluation at the current state
  void check_state(double h, bool finite, double V, double internal);
  Eigen::Vector3d whole_force(const Vertices& X, const Eigen::Vector3d& centroid, const Eigen::Vector3d& velocity,
                              double volume);  // gravity, buoyancy, drag on the whole balloon, N
  Eigen::Vector3d gravity_buoyancy(double air_density, double volume) const;  // N
  /// One backward Euler or BDF2 step of h. Returns false, with X_, Vel_ and the BDF2 history
  /// untouched and the reason in `failure`, when its Newton solve does not converge.
  bool implicit_step(double h, std::string* failure);
  /// implicit_step in parts, for a world that solves its bodies together (joint_step.hpp):
  /// prepare sets up the step of h (x̃, the objective, Newton's start in implicit_unknowns(),
  /// the tolerance in implicit_->prep); finish takes the converged implicit_unknowns() as the
  /// new state; abandon forgets the linearisation of a solve that failed (the state is still
  /// x_n). The objective is implicit_objective(): the world's wrapper when `world`.
  void implicit_prepare(double h);
  void implicit_finish();
  void implicit_abandon();
  Vertices& implicit_unknowns();
  const Vertices& implicit_start() const;
  Objective& implicit_objective();
  /// Solved together with the other bodies of a world (World::enable_body_contact): their
  /// contact (and the self contact) is the world's, not the body's mesh contact.
  bool joint_ = false;
  /// implicit_step, with the inflow and the vertex masses before it and the check after it; a
  /// step whose Newton solve fails is taken as two of h/2 instead, down to h / 2^kMaxHalvings.
  void implicit_substep(double h, int halvings);
  /// implicit_substep's parts around the solve: the inflow and the vertex masses (returns the
  /// moles before the inflow, to undo it), and the commit after a converged step with its check.
  double implicit_inflow(double h);
  void implicit_commit(double h);
  static constexpr int kMaxHalvings = 4;
  long halved_steps_ = 0;  // implicit substeps retried as two halves (every failure counts)
  void update_vertex_masses();
  [[noreturn]] void diverge(double h, const std::string& why);
  double ambient_pressure() const;
  double force_scale(const Vertices& X) const;  // largest Σ |force magnitudes| on a vertex
  Eigen::Vector3d mass_centroid(const Vertices& X) const;

  std::unique_ptr<detail::ImplicitWorkspace> implicit_;  // the implicit step's caches and buffers
  void set_colliders(Colliders colliders);
  void set_rigging(Rigging rigging);
  Rigging rigging_;                // as given (empty: none)
  detail::StepRig rig_;            // its particles' masses, the segments and anchors; per step x̃, drag
  Vertices P_, PV_;                // the particles' positions and velocities (#P by 3): payloads, then joints
  std::vector<int> payload_row_;   // per payload its particle
  std::vector<std::vector<int>> tether_nodes_;  // per tether: vertex, joints (nv + p), end (nv + p or −1 − a)
  void set_contact_neighbours(std::vector<const Simulation*> others);
  /// d̂ and κ into contact_report_ (from the options, or the defaults) when contact is on.
  void contact_scale();
  /// Whether the implicit step takes contact: colliders, or neighbours.
  bool contact_on() const { return !colliders_.empty() || !neighbours_.empty() || joint_; }
  /// Hands the mesh contact its surfaces for the next step (mesh colliders, neighbours as they
  /// stand) and its envelope.
  void prepare_mesh_contact(detail::MeshContact& mc);
  std::vector<std::string> surface_names() const;  // the mesh contact's surfaces, for messages
  Colliders colliders_;            // empty: no contact with colliders (its options hold anyway)
  std::vector<TriMesh> collider_meshes_;  // the mesh colliders' topology
  std::vector<const Simulation*> neighbours_;  // other bodies not to pass through
  ContactReport contact_report_;   // d̂, κ, the last step's forces, the smallest distance
  EnvelopeModel env_;
  Gas gas_;
  Environment envr_;
  SimulationOptions opt_;
  Vertices X_, Vel_, A_;    // positions, velocities, cached acceleration (Verlet)
  bool have_acceleration_ = false;
  Eigen::VectorXd inv_mass_, vertex_mass_;  // 1 / (m_i + gas share), and m_i + gas share
  double time_ = 0;
  long steps_ = 0;
  std::optional<PopEvent> pop_;
  std::unique_ptr<DragAreaMethod> drag_;
  double last_drag_area_ = 0;
  int newton_iterations_ = 0, cg_iterations_ = 0;
  double budget_ = 0, last_internal_ = 0;  // divergence detection (check)
  Vertices X_prev_, V_prev_;  // the state before the substep (rollback), allocated once
  Eigen::VectorXd lengths_, lengths_prev_;                 // edge lengths at the last check (and before)
  EdgeSurvey survey_;
  MembraneSurvey membrane_survey_;  // with a membrane: its energy and largest principal stretch
  long steps_state_ = 0;          // counts changes of X_ (keys the fused evaluation)
  int growth_run_ = 0;
  // The explicit integrators' fused passes, in kChunks halves of edges, faces and vertices.
  static constexpr int kChunks = 2;
  int threads_ = 1;
  Vertices chunk_force_[kChunks], chunk_grad_[kChunks];  // per half: springs (or membrane) + damping, ∇V
  bool chunks_dirty_ = true;      // the chunk buffers hold data not consumed by a vertex pass
  long fused_state_ = -1;         // steps_state_ the fused evaluation below belongs to
  double fused_volume_ = 0;
  Eigen::Vector3d fused_ref_ = Eigen::Vector3d::Zero();       // vertex centroid of X_
  Eigen::Vector3d fused_centroid_ = Eigen::Vector3d::Zero();  // mass centroid of X_
  Eigen::Vector3d fused_velocity_ = Eigen::Vector3d::Zero();  // mass-weighted mean velocity
  double inv_mass_gas_ = -1;      // the gas mass inv_mass_ was computed for
  bool fused_finite_ = true;      // the last fused substep's state is finite
  double fused_internal_ = 0;     // its kinetic energy relative to the centroid, J
};

}  // namespace balloon
