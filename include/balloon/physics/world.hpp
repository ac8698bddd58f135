#pragma once
/// \file world.hpp
/// Several bodies stepping together, with gas connections between them.
///
/// Each body is a Simulation of its own (envelope, gas, integrator); they share the step dt and
/// the surroundings. A connection between bodies a and b carries gas from the higher to the lower
/// absolute pressure at G (p_a − p_b) mol/s (G: conductance, mol/(s·Pa)), isothermally: a mole
/// that enters a body takes that body's temperature. The exchange is explicit (operator
/// splitting): every body takes its step with its moles fixed, then the gas moves, with the
/// volumes of the step's end. Each transfer leaves one body and enters the other, so the total is
/// conserved to rounding. At fixed volumes the exchange relaxes p_a − p_b at the rate
/// G (RT/V_a + RT/V_b), which explicit Euler follows stably only for G dt (RT/V_a + RT/V_b) < 2;
/// the exchange is therefore split into as many substeps as keep that number at most 1 for the
/// sum over all open connections (no overshoot), and a step that would need more than
/// kMaxExchangeSubsteps is refused (SolverDiverged, with what to change).
/// A body that pops loses its gas: its connections carry nothing afterwards.
/// With enable_body_contact(), bodies touch: every step solves all bodies together, one implicit
/// step over all their unknowns, with barrier contact between every two envelopes (contact.hpp)
/// whose force acts on both, equal and opposite; the collision check of the line search covers
/// every pair, so no step crosses another body and a collision shares momentum as bodies do.
/// Without it they pass through each other.
/// Strings between two bodies (set_body_tethers: a balloon tied to another, a chain of balloons)
/// are solved the same way: the bodies and the strings' joints in one implicit step, so a
/// string pulls both ends with the inertia of both (tether.hpp's model of a string).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "balloon/physics/simulation.hpp"
#include "balloon/physics/tether.hpp"

namespace balloon {

namespace detail {
class JointStep;
}

/// A gas connection (a tube, a valve) between two bodies of a World.
struct GasConnection {
  int a = 0, b = 1;           ///< indices of the two bodies (distinct)
  double conductance = 0.0;   ///< G, mol/(s·Pa): flow G (p_a − p_b) from a to b
  double open_at = 0.0;       ///< s: the connection carries gas from this time on (a valve)
};

/// A string between two bodies of a World: from an envelope vertex of body `a` to one of body
/// `b`, modelled as Tether is (tether.hpp): `segments` tension-only springs of length L/n and
/// stiffness n k, the string's mass on its n − 1 joints (one segment when massless), gravity on
/// the joints, no drag.
struct BodyTether {
  std::string name;
  int a = 0, vertex_a = 0;  ///< the first body and its envelope vertex
  int b = 1, vertex_b = 0;  ///< the second body (≠ a) and its envelope vertex
  int payload = -1;         ///< ≥ 0: the string ends at the world's payload (b, vertex_b unused)
  double length = 1.0;      ///< rest length L, m (> 0)
  double mass = 0.0;        ///< kg (≥ 0; > 0 needs segments ≥ 2)
  int segments = 1;         ///< n ≥ 1
  double stiffness = 1000.0;  ///< k of the whole string, N/m (> 0)
};

class World {
 public:
  /// Most exchange substeps in one step before the step is refused.
  static constexpr int kMaxExchangeSubsteps = 100000;

  /// Takes the bodies (at least one, all with the same dt) and their connections. Throws
  /// InvalidInput for an index out of range, a body connected to itself, G ≤ 0 or not finite,
  /// open_at < 0, a connection to a body whose gas is adiabatic (the exchange is isothermal), or
  /// bodies with different dt.
  World(std::vector<Simulation> bodies, std::vector<GasConnection> connections);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Advances every body by one step (Simulation::step, which may throw as documented there; the
  /// bodies before the failing one have then taken their step; with body contact all bodies
  /// step together, and a throw leaves them all at the failing substep's start), then moves the
  /// gas through the connections open at the step's start for dt. Throws SolverDiverged when
  /// the exchange would need more than kMaxExchangeSubsteps substeps.
  void step();
  /// Steps the bodies together from now on, touching (see above): each one's substeps are
  /// one joint implicit solve with the others; a body that pops goes on with the others. The
  /// contact between bodies takes the smallest d̂ of the bodies, the largest κ and
  /// body_friction, and each body's `self` option for its own pairs; each body's
  /// contact_report() then counts the pairs with the others in its min_distance. Throws
  /// InvalidInput for an explicit integrator, bodies with different substep counts, or bodies
  /// that start intersecting. Stepping one body on its own (body(i).step()) afterwards leaves
  /// the others out. `joint` false: staggered instead (ContactOptions::body_joint): each body's
  /// step treats the others as they stand as obstacles, one body after the other; refused
  /// (InvalidInput) with strings between bodies, which need the joint step.
  void enable_body_contact(bool joint = true);
  bool body_contact() const { return body_contact_; }
  /// Ties bodies together with strings (BodyTether), and to payloads held by strings from
  /// several bodies (tether.hpp's Payload: a point mass with gravity and its own drag), replacing
  /// any set before; the joints of a string with mass start evenly spaced on the straight line
  /// between its ends, and everything starts at rest. From then on every step solves all bodies,
  /// the strings and the payloads together (as with body contact, whose contact between bodies
  /// stays as enable_body_contact left it). Throws InvalidInput for a body, vertex or payload
  /// index out of range, a string from a body to itself, a non-positive length or stiffness, a
  /// negative mass, a string with mass and fewer than 2 segments, a payload with a mass ≤ 0, a
  /// negative drag coefficient or area or held by no string, or (with any string) a body of the
  /// world, tied or not, whose integrator is not implicit_euler or whose substeps differ from
  /// body 0's (every body is in the one solve).
  void set_body_tethers(std::vector<BodyTether> tethers, std::vector<Payload> payloads = {});
  const std::vector<BodyTether>& body_tethers() const { return tethers_; }
  const std::vector<Payload>& payloads() const { return payloads_; }
  /// The world's payloads' positions and velocities, m and m/s (payloads() order).
  std::vector<Eigen::Vector3d> payload_positions() const;
  std::vector<Eigen::Vector3d> payload_velocities() const;
  /// Each string between bodies as a polyline (body a's vertex, the joints, body b's vertex or
  /// the payload), m.
  std::vector<Vertices> body_tether_polylines() const;
  /// The tension of each string between bodies at its first segment (at body a), N (0 when slack).
  std::vector<double> body_tether_tensions() const;

  std::size_t size() const { return bodies_.size(); }
  const Simulation& body(std::size_t i) const { return bodies_.at(i); }
  Simulation& body(std::size_t i) { return bodies_.at(i); }
  const std::vector<GasConnection>& connections() const { return connections_; }
  /// The world's clock: steps × dt (summed as a body sums its substeps, so it equals a body's
  /// time until that body pops part-way through a step, which ends that body's step early).
  double time() const { return time_; }
  long steps() const { return steps_; }
  /// Moles in the bodies that have not popped, mol.
  double total_moles() const;
  /// Substeps the last exchange took (0 when no connection was open).
  int last_exchange_substeps() const { return last_substeps_; }
  /// Most substeps any exchange took so far.
  int max_exchange_substeps() const { return max_substeps_; }
  /// The largest G dt Σ (RT/V_a + RT/V_b) of an exchange so far (over the open connections, at
  /// fixed volumes): below about 0.1 the flow keeps its physical pace (tested: the e-folding
  /// time of two balloons' gap to 0.05%); above 1 each step moves at most the gas that evens the
  /// pressures at the step's fixed volumes, so the end state is right but the flow runs at the
  /// method's pace, several times slower (12x at 12 in the test).
  double max_exchange_number() const { return max_number_; }
  /// Moles moved from a to b through connection c in the last step (negative: from b to a).
  double last_transfer(std::size_t c) const { return transfer_.at(c); }

 private:
  void exchange(double t0, double dt);
  std::vector<Simulation> bodies_;
  std::vector<GasConnection> connections_;
  std::vector<double> transfer_;
  int last_substeps_ = 0, max_substeps_ = 0;
  double max_number_ = 0;
  double time_ = 0;
  long steps_ = 0;
  bool body_contact_ = false, staggered_ = false;
  std::vector<BodyTether> tethers_;
  std::vector<Payload> payloads_;
  void rebuild_joint();
  std::unique_ptr<detail::JointStep> joint_;  // with body contact or strings between bodies
};

}  // namespace balloon
