#pragma once
/// \file simulation.hpp
/// The dynamic simulation: state, forces, integrators, inflow, popping, divergence detection.

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/physics/atmosphere.hpp"
#include "balloon/physics/contact.hpp"
#include "balloon/physics/drag.hpp"
#include "balloon/physics/envelope.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/tether.hpp"

namespace balloon {

enum class Integrator {
  ExplicitEuler,    ///< x += h v, v += h a(x, v)   (gains energy at every dt: the note's method)
  SymplecticEuler,  ///< v += h a(x, v), x += h v   (stable for h < 2/ω_max)
  VelocityVerlet,   ///< half kick, drift, half kick (second order)
  ImplicitEuler,    ///< backward Euler: minimises the incremental potential with Newton–CG
  /// BDF2 on the same minimiser: x_{n+1} = x_b + ĥ v_{n+1}, v_{n+1} = v_b + ĥ a_{n+1}, with
  /// ĥ = 2h/3, x_b = (4x_n − x_{n−1})/3, v_b = (4v_n − v_{n−1})/3 (second order, L-stable).
  /// Its first step, and the first after a pop or set_state, is one backward Euler step.
  Bdf2,
};

/// True for the integrators that minimise an incremental potential (implicit_euler, bdf2).
inline bool is_implicit(Integrator integrator) {
  return integrator == Integrator::ImplicitEuler || integrator == Integrator::Bdf2;
}

/// "explicit_euler", "symplectic_euler", "velocity_verlet", "implicit_euler", "bdf2".
inline std::string integrator_name(Integrator integrator) {
  switch (integrator) {
    case Integrator::ExplicitEuler: return "explicit_euler";
    case Integrator::SymplecticEuler: return "symplectic_euler";
    case Integrator::VelocityVerlet: return "velocity_verlet";
    case Integrator::ImplicitEuler: return "implicit_euler";
    case Integrator::Bdf2: return "bdf2";
  }
  return "unknown";
}

/// Parses those names; throws InvalidInput naming the choices otherwise.
inline Integrator parse_integrator(const std::string& name) {
  for (Integrator i : {Integrator::ExplicitEuler, Integrator::SymplecticEuler,
                       Integrator::VelocityVerlet, Integrator::ImplicitEuler, Integrator::Bdf2})
    if (integrator_name(i) == name) return i;
  throw InvalidInput("unknown integrator '" + name +
                     "': use explicit_euler, symplectic_euler, velocity_verlet, implicit_euler or bdf2");
}

/// Everything that acts on the envelope besides its own springs and gas.
struct Environment {
  Eigen::Vector3d gravity{0.0, 0.0, -kStandardGravity};  ///< m/s²
  Ambient ambient;                                        ///< air pressure and density
  bool buoyancy = true;                                   ///< ρ_air g V, spread over vertices by mass
  double drag_coefficient = 0.47;                         ///< C_d (sphere ≈ 0.47)
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();         ///< m/s
  /// Gusts: the wind at time t is wind + gust sin(2π t / gust_period) (gust_period 0: steady).
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();  ///< m/s
  double gust_period = 0.0;                        ///< s (≥ 0)
  /// The wind at time t, m/s.
  Eigen::Vector3d wind_at(double t) const {
    if (!(gust_period > 0)) return wind;
    return wind + gust * std::sin(2.0 * 3.14159265358979323846 * t / gust_period);
  }
};

struct SimulationOptions {
  Integrator integrator = Integrator::SymplecticEuler;
  double dt = 1e-4;              ///< time step, s (one step may hold several substeps)
  int substeps = 1;              ///< substeps per step: the integrator advances dt / substeps
  double edge_damping = 0.0;     ///< c_e, N s/m: −c_e ((v_i − v_j)·ê) ê along every edge
  double air_damping = 0.0;      ///< c_air, 1/s: −c_air m_i v_i on every vertex
  double pop_stretch = 2.0;      ///< the envelope pops when some L/L0 exceeds this (> 1)
  double inflow = 0.0;           ///< gas added, mol/s (isothermal gas only)
  /// Newton tolerance of the implicit step, relative to the largest force on a vertex.
  double implicit_tolerance = 1e-9;
  /// Threads for the integrators' passes over edges, faces and vertices (the explicit steps, and
  /// implicit steps' gradient and Hessian products): 0 picks all
  /// hardware threads (at most 2) for meshes of 20000 edges or more, one thread below. The work
  /// is split into the same two halves whatever the count, so results do not depend on it.
  int threads = 0;
};

/// The pop: when, where, how stretched. A spring envelope pops at an edge, a membrane at a
/// triangle (the other index is −1).
struct PopEvent {
  double time = 0;
  int edge = -1;
  int triangle = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< midpoint of the edge, or the triangle's centroid, m
  double stretch = 0;  ///< L/L0 of the edge, or the triangle's largest principal stretch
  double strain = 0;   ///< stretch − 1
};

/// What one state looks like, for the time series and the summary.
struct Diagnostics {
  double time = 0;
  double volume = 0, area = 0;
  double pressure = 0, gauge = 0;  ///< absolute and p − p_ambient, Pa
  double moles = 0;
  double max_strain = 0;           ///< max (L − L0)/L0, or a membrane's largest principal stretch − 1
  int max_strain_edge = -1;        ///< where (springs)
  int max_strain_triangle = -1;    ///< where (membranes)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mass-weighted, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< mass-weighted, m/s
  double drag_area = 0;            ///< A⊥ last used, m²
  double kinetic = 0, potential = 0, gravity_energy = 0, energy = 0;  ///< J
  double contact_energy = 0;  ///< the contact barrier's κ Σ b(d), J (in `energy`; 0 without colliders)
  /// The rig's kinetic, gravity and string energy (payloads, string joints), J (in `energy`).
  double rig_energy = 0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  ///< Σ m_i v_i (envelope + gas), kg m/s
};

class Simulation {
 public:
  /// Takes the envelope at its rest shape, at rest, translated so its vertex centroid is at
  /// `position` (world frame, z = altitude above sea level for the standard atmosphere).
  /// Throws InvalidInput for non-physical options (dt ≤ 0, substeps < 1, pop_stretch ≤ 1,
  /// negative damping, inflow with an adiabatic gas). The envelope's rubber may be springs or a
  /// hyperelastic membrane (envelope.hpp): every integrator runs both, through one kernel each.
  Simulation(EnvelopeModel envelope, Gas gas, Environment environment, SimulationOptions options,
             const Eigen::Vector3d& position = Eigen::Vector3d::Zero());
  ~Simulation();
  /// Moves keep the state (behind a pointer): a moved-from Simulation may only be destroyed or
  /// assigned to.
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Replaces the drag-area method (default: equal-volume sphere).
  void set_drag_area(std::unique_ptr<DragAreaMethod> method);

  /// Advances one step (dt, in `substeps` substeps). Stops early at a pop. Throws SolverDiverged
  /// (time, integrator, dt, stability limit 2/ω_max, what to change) when the state becomes
  /// non-finite, the volume inverts, an explicit step beyond the stability limit moves an edge
  /// by more than 0.1 L0, or the internal kinetic energy explodes. Throws OutOfModelRange when the
  /// envelope's centroid leaves the range of the standard atmosphere (e.g. falls below -5 km).
  /// After any throw the state is left as it was before the failing substep (no NaN, and its
  /// air is defined, so diagnostics() works).
  void step();

  /// Estimated stability limit 2/ω_max of explicit integrators at the current state (power
  /// iteration on M⁻¹ K with K the stiffness of springs and gas), s.
  double stability_limit() const;

  Diagnostics diagnostics() const;
  double time() const;   ///< s
  long steps() const;
  const Vertices& positions() const;   ///< #V by 3, m
  const Vertices& velocities() const;  ///< #V by 3, m/s
  const EnvelopeModel& envelope() const;
  const Gas& gas() const;
  const SimulationOptions& options() const;
  bool popped() const;
  const std::optional<PopEvent>& pop_event() const;
  std::string drag_method() const;
  long drag_requests() const;     ///< times the integrator asked for A⊥
  long drag_evaluations() const;  ///< times it was really computed
  int implicit_newton_iterations() const;  ///< Newton iterations of every implicit step so far
  int implicit_cg_iterations() const;      ///< CG products of every implicit step so far
  /// Implicit steps taken as one backward Euler step: every implicit_euler step; with bdf2 its
  /// first step and each restart (after a pop, set_state, or a failed substep).
  long backward_euler_steps() const;
  /// Implicit substeps whose Newton solve failed and that were taken as two of half the length
  /// instead, counting each failure (a step of h whose halves fail again counts 3); down to
  /// h/16: beyond that the step throws SolverDiverged.
  long implicit_halved_steps() const;

  /// Gives the envelope colliders to touch (contact.hpp), replacing any before. With an empty
  /// set, contact is off. Throws InvalidInput for invalid colliders (validate_colliders), an
  /// explicit integrator (contact needs implicit_euler or bdf2), or a vertex that is not on a
  /// plane's free side.
  void set_colliders(Colliders colliders);
  /// What contact did so far (an empty force list without colliders).
  const ContactReport& contact_report() const;
  /// The colliders in use (set_colliders; empty without).
  const Colliders& colliders() const;
  /// Other bodies this one must not pass through (a World sets them): each implicit step treats
  /// their surfaces as they stand as obstacles, with the barrier of this body's colliders'
  /// options (set_colliders; the defaults without). They must outlive this Simulation's steps.
  /// Empty: none. Throws InvalidInput for an explicit integrator, or for a body that starts
  /// intersecting one of them.
  void set_contact_neighbours(std::vector<const Simulation*> others);
  /// Ties the envelope to anchors and payloads (tether.hpp), replacing any rigging before; the
  /// string joints start evenly spaced on the straight line between a tether's ends. Throws
  /// InvalidInput for a vertex or payload index out of range, a non-positive length, stiffness
  /// or payload mass, a negative string mass, drag coefficient or area, a string with mass and
  /// fewer than 2 segments, a payload no tether holds, or an integrator other than
  /// implicit_euler (the rig is solved with the envelope in its backward Euler step).
  void set_rigging(Rigging rigging);
  const Rigging& rigging() const;
  /// Each payload's position and velocity, m and m/s (Rigging::payloads order).
  std::vector<Eigen::Vector3d> payload_positions() const;
  std::vector<Eigen::Vector3d> payload_velocities() const;
  /// Each tether as a polyline: its envelope vertex, its joints, its end (anchor or payload), m.
  std::vector<Vertices> tether_polylines() const;
  /// The tension of each tether's first segment (at the envelope), N (0 when slack).
  std::vector<double> tether_tensions() const;
  /// True when the library was built with OpenMP, so `threads` > 1 really runs in parallel.
  static bool threads_available();

  /// Sets positions and velocities (e.g. to start from an equilibrium). #V by 3 each.
  void set_state(const Vertices& X, const Vertices& Vel);

  /// Sets the amount of gas n (mol, finite and > 0), e.g. when a connection moves gas between
  /// bodies (world.hpp). The next step takes it (its pressure and its mass). Throws InvalidInput
  /// otherwise, or after a pop (the gas is gone). bdf2 keeps its history across it: positions
  /// and velocities are still one trajectory, only the force changes (as with an inflow, or a
  /// gas connection moving gas at every step).
  void set_moles(double moles);

  /// The state, the caches and the integrators' passes (internal: defined in
  /// src/physics/simulation_internal.hpp).
  class Impl;

 private:
  friend class World;  // steps its bodies together when they touch (world.hpp)
  std::unique_ptr<Impl> impl_;
};

}  // namespace balloon
