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
/// With enable_body_contact(), bodies touch: each body's implicit step treats the others as they
/// stand as obstacles (barrier contact, contact.hpp), so bodies stepped one after the other never
/// cross (each step's collision check is against the others' current surfaces). Without it they
/// pass through each other.

#include <cstddef>
#include <vector>

#include "balloon/physics/simulation.hpp"

namespace balloon {

/// A gas connection (a tube, a valve) between two bodies of a World.
struct GasConnection {
  int a = 0, b = 1;           ///< indices of the two bodies (distinct)
  double conductance = 0.0;   ///< G, mol/(s·Pa): flow G (p_a − p_b) from a to b
  double open_at = 0.0;       ///< s: the connection carries gas from this time on (a valve)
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

  /// Advances every body by one step (Simulation::step, which may throw as documented there; the
  /// bodies before the failing one have then taken their step), then moves the gas through the
  /// connections open at the step's start for dt. Throws SolverDiverged when the exchange would
  /// need more than kMaxExchangeSubsteps substeps.
  void step();
  /// Makes every body an obstacle for every other (Simulation::set_contact_neighbours). Throws
  /// InvalidInput for an explicit integrator or bodies that start intersecting.
  void enable_body_contact();
  bool body_contact() const { return body_contact_; }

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
  bool body_contact_ = false;
};

}  // namespace balloon
