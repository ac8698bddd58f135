#include "balloon/physics/world.hpp"

#include "physics/joint_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/atmosphere.hpp"

namespace balloon {
namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

std::string name_of(const GasConnection& c, std::size_t i) {
  return "connection " + std::to_string(i) + " (bodies " + std::to_string(c.a) + " and " + std::to_string(c.b) + ")";
}

}  // namespace

World::World(std::vector<Simulation> bodies, std::vector<GasConnection> connections)
    : bodies_(std::move(bodies)), connections_(std::move(connections)), transfer_(connections_.size(), 0.0) {
  if (bodies_.empty()) throw InvalidInput("a world needs at least one body");
  const double dt = bodies_.front().options().dt;
  time_ = bodies_.front().time();
  steps_ = bodies_.front().steps();
  for (std::size_t i = 1; i < bodies_.size(); ++i)
    if (bodies_[i].options().dt != dt || bodies_[i].options().substeps != bodies_.front().options().substeps)
      throw InvalidInput("body " + std::to_string(i) + " steps with dt " + num(bodies_[i].options().dt) + " s in " +
                         std::to_string(bodies_[i].options().substeps) + " substeps, body 0 with " + num(dt) + " s in " +
                         std::to_string(bodies_.front().options().substeps) +
                         ": the bodies of a world share one dt and substep count");
  const int n = static_cast<int>(bodies_.size());
  for (std::size_t i = 0; i < connections_.size(); ++i) {
    const GasConnection& c = connections_[i];
    const std::string what = "connection " + std::to_string(i);
    if (c.a < 0 || c.a >= n || c.b < 0 || c.b >= n)
      throw InvalidInput(what + " joins bodies " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                         ", but the bodies are numbered 0.." + std::to_string(n - 1));
    if (c.a == c.b) throw InvalidInput(what + " joins body " + std::to_string(c.a) + " to itself: join two different bodies");
    if (!std::isfinite(c.conductance) || !(c.conductance > 0))
      throw InvalidInput(what + ": the conductance must be a positive number of mol/(s Pa), got " + num(c.conductance));
    if (!std::isfinite(c.open_at) || !(c.open_at >= 0))
      throw InvalidInput(what + ": open_at must be a time >= 0 s, got " + num(c.open_at));
    for (int k : {c.a, c.b})
      if (bodies_[static_cast<std::size_t>(k)].gas().law != Gas::Law::Isothermal)
        throw InvalidInput(what + " joins body " + std::to_string(k) +
                           ", whose gas is adiabatic: the exchange is isothermal, so connected bodies need the "
                           "isothermal law");
  }
}

double World::total_moles() const {
  double n = 0;
  for (const Simulation& s : bodies_)
    if (!s.popped()) n += s.gas().moles;
  return n;
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step() {
  const double t0 = time_;
  if (joint_)
    joint_->step();
  else
    for (Simulation& s : bodies_) s.step();
  const SimulationOptions& o = bodies_.front().options();
  const double h = o.dt / o.substeps;
  for (int k = 0; k < o.substeps; ++k) time_ += h;
  ++steps_;
  exchange(t0, o.dt);
}

void World::exchange(double t0, double dt) {
  std::fill(transfer_.begin(), transfer_.end(), 0.0);
  last_substeps_ = 0;
  // The open connections between bodies that still hold gas.
  std::vector<std::size_t> open;
  for (std::size_t c = 0; c < connections_.size(); ++c) {
    const GasConnection& g = connections_[c];
    if (t0 >= g.open_at && !bodies_[static_cast<std::size_t>(g.a)].popped() &&
        !bodies_[static_cast<std::size_t>(g.b)].popped())
      open.push_back(c);
  }
  if (open.empty()) return;
  // At the step's end volumes, p_i = K_i n_i with K_i = R T_i / V_i (isothermal).
  const std::size_t nb = bodies_.size();
  std::vector<double> K(nb, 0.0), moles(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i) {
    const Simulation& s = bodies_[i];
    if (s.popped()) continue;
    const double V = enclosed_volume(s.positions(), s.envelope().rest.F());
    K[i] = kGasConstant * s.gas().temperature / V;
    moles[i] = s.gas().moles;
  }
  // The exchange's largest rate: each connection contributes G (K_a + K_b) (exact for one; the
  // sum bounds the largest eigenvalue of several). One substep h per at most 1 / rate.
  double rate = 0;
  std::size_t worst = open.front();
  double worst_rate = -1;
  for (std::size_t c : open) {
    const GasConnection& g = connections_[c];
    const double r = g.conductance * (K[static_cast<std::size_t>(g.a)] + K[static_cast<std::size_t>(g.b)]);
    rate += r;
    if (r > worst_rate) {
      worst_rate = r;
      worst = c;
    }
  }
  max_number_ = std::max(max_number_, rate * dt);
  const double need = std::ceil(rate * dt);
  if (!(need <= kMaxExchangeSubsteps))
    throw SolverDiverged(
        "at t = " + num(time()) + " s the gas exchange would need " + num(need) + " substeps in one step (more than " +
        std::to_string(kMaxExchangeSubsteps) + "): G dt (RT/V_a + RT/V_b) summed over the open connections is " +
        num(rate * dt) + " (explicit exchange is stable below 2), " + name_of(connections_[worst], worst) + " the most, at " +
        num(worst_rate * dt) + ". Use a smaller conductance or a smaller solver.dt");
  const int m = std::max(1, static_cast<int>(need));
  const double h = dt / m;
  std::vector<double> flow(open.size());
  for (int k = 0; k < m; ++k) {
    // All flows from the substep's start values, then applied: each leaves a and enters b.
    for (std::size_t j = 0; j < open.size(); ++j) {
      const GasConnection& g = connections_[open[j]];
      const std::size_t a = static_cast<std::size_t>(g.a), b = static_cast<std::size_t>(g.b);
      flow[j] = g.conductance * h * (K[a] * moles[a] - K[b] * moles[b]);
    }
    for (std::size_t j = 0; j < open.size(); ++j) {
      const GasConnection& g = connections_[open[j]];
      moles[static_cast<std::size_t>(g.a)] -= flow[j];
      moles[static_cast<std::size_t>(g.b)] += flow[j];
      transfer_[open[j]] += flow[j];
    }
  }
  for (std::size_t i = 0; i < nb; ++i)
    if (!bodies_[i].popped() && moles[i] != bodies_[i].gas().moles) bodies_[i].set_moles(moles[i]);
  last_substeps_ = m;
  max_substeps_ = std::max(max_substeps_, m);
}

void World::enable_body_contact(bool joint) {
  if (!joint && !tethers_.empty())
    throw InvalidInput("bodies tied by strings are solved together: staggered body contact (contact.body_solve "
                       "\"staggered\") cannot take strings between bodies; use \"joint\"");
  // each body checks that it can take contact and starts clear of the others (as neighbours:
  // set_contact_neighbours), then leaves the contact with them to the joint step
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    std::vector<const Simulation*> others;
    for (std::size_t j = 0; j < bodies_.size(); ++j)
      if (j != i) others.push_back(&bodies_[j]);
    try {
      bodies_[i].set_contact_neighbours(std::move(others));
    } catch (const InvalidInput& e) {
      throw InvalidInput("body " + std::to_string(i) + ": " + e.what());
    }
    if (bodies_[i].options().substeps != bodies_.front().options().substeps)
      throw InvalidInput("body " + std::to_string(i) + " takes " + std::to_string(bodies_[i].options().substeps) +
                         " substeps and body 0 " + std::to_string(bodies_.front().options().substeps) +
                         ": bodies that touch are solved together and must share solver.substeps");
  }
  body_contact_ = true;
  staggered_ = !joint;
  rebuild_joint();
}

void World::rebuild_joint() {
  joint_.reset();
  for (Simulation& s : bodies_) s.impl_->joint_ = false;
  if ((bodies_.size() < 2 || !body_contact_ || staggered_) && tethers_.empty()) return;
  std::vector<Simulation::Impl*> impls;
  for (Simulation& s : bodies_) {
    Simulation::Impl& b = *s.impl_;
    b.neighbours_.clear();
    b.joint_ = true;
    if (b.contact_report_.distance <= 0) b.contact_scale();  // the self contact's d̂ and κ
    impls.push_back(&b);
  }
  joint_ = std::make_unique<detail::JointStep>(std::move(impls), body_contact_, tethers_, payloads_);
}

void World::set_body_tethers(std::vector<BodyTether> tethers, std::vector<Payload> payloads) {
  const int n = static_cast<int>(bodies_.size());
  if (staggered_ && !tethers.empty())
    throw InvalidInput("strings between bodies need the bodies solved together, and body contact is staggered "
                       "(contact.body_solve \"staggered\"): use \"joint\"");
  // strings between bodies make every body a part of one backward Euler solve
  if (!tethers.empty())
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const SimulationOptions& o = bodies_[i].options();
      if (o.integrator != Integrator::ImplicitEuler)
        throw InvalidInput("body " + std::to_string(i) + " takes " + integrator_name(o.integrator) +
                           ": with strings between bodies every body needs solver.integrator implicit_euler (they "
                           "are all solved in one backward Euler step)");
      if (o.substeps != bodies_.front().options().substeps)
        throw InvalidInput("body " + std::to_string(i) + " takes " + std::to_string(o.substeps) + " substeps and body 0 " +
                           std::to_string(bodies_.front().options().substeps) +
                           ": bodies tied together are solved together and must share solver.substeps");
    }
  for (std::size_t p = 0; p < payloads.size(); ++p) {
    const Payload& y = payloads[p];
    const std::string who = "the world's payload " + std::to_string(p) + (y.name.empty() ? "" : " ('" + y.name + "')");
    if (!(y.mass > 0) || !std::isfinite(y.mass))
      throw InvalidInput(who + ": mass must be a finite number of kg > 0, got " + detail::num(y.mass));
    if (!(y.drag_coefficient >= 0) || !std::isfinite(y.drag_coefficient))
      throw InvalidInput(who + ": cd must be finite and >= 0");
    if (!(y.area >= 0) || !std::isfinite(y.area)) throw InvalidInput(who + ": area must be a finite number of m^2 >= 0");
    if (!y.position.allFinite()) throw InvalidInput(who + ": position must be finite");
    const bool held = std::any_of(tethers.begin(), tethers.end(),
                                  [&](const BodyTether& t) { return t.payload == static_cast<int>(p); });
    if (!held) throw InvalidInput(who + ": no string holds it: tie it to a body with a BodyTether whose payload is " + std::to_string(p));
  }
  for (std::size_t t = 0; t < tethers.size(); ++t) {
    const BodyTether& th = tethers[t];
    const std::string who = "tether between bodies " + std::to_string(t) + (th.name.empty() ? "" : " ('" + th.name + "')");
    auto fail = [&](const std::string& why) { throw InvalidInput(who + ": " + why); };
    if (th.payload >= static_cast<int>(payloads.size()))
      fail("payload " + std::to_string(th.payload) + " does not exist (the world has " + std::to_string(payloads.size()) +
           " payloads)");
    std::vector<std::pair<int, int>> ends{{th.a, th.vertex_a}};
    if (th.payload < 0) ends.emplace_back(th.b, th.vertex_b);
    for (const auto& [body, vertex] : ends) {
      if (body < 0 || body >= n)
        fail("body " + std::to_string(body) + " does not exist (the world has " + std::to_string(n) +
             " bodies, numbered 0.." + std::to_string(n - 1) + ")");
      const Eigen::Index nv = bodies_[static_cast<std::size_t>(body)].positions().rows();
      if (vertex < 0 || vertex >= nv)
        fail("vertex " + std::to_string(vertex) + " is not a vertex of body " + std::to_string(body) + "'s envelope (0.." +
             std::to_string(nv - 1) + ")");
    }
    if (th.payload < 0 && th.a == th.b)
      fail("ties body " + std::to_string(th.a) + " to itself: a string between bodies joins two different bodies");
    if (!(th.length > 0) || !std::isfinite(th.length))
      fail("length must be a finite number of m > 0, got " + detail::num(th.length));
    if (!(th.stiffness > 0) || !std::isfinite(th.stiffness))
      fail("stiffness must be a finite number of N/m > 0, got " + detail::num(th.stiffness));
    if (!(th.mass >= 0) || !std::isfinite(th.mass))
      fail("mass must be a finite number of kg >= 0, got " + detail::num(th.mass));
    if (th.segments < 1) fail("segments must be at least 1, got " + std::to_string(th.segments));
    if (th.mass > 0 && th.segments < 2)
      fail("a string with mass needs segments >= 2 (its mass sits on the joints between segments)");
  }
  tethers_ = std::move(tethers);
  payloads_ = std::move(payloads);
  rebuild_joint();
}

std::vector<Eigen::Vector3d> World::payload_positions() const {
  return joint_ ? joint_->payload_positions(false) : std::vector<Eigen::Vector3d>{};
}

std::vector<Eigen::Vector3d> World::payload_velocities() const {
  return joint_ ? joint_->payload_positions(true) : std::vector<Eigen::Vector3d>{};
}

std::vector<Vertices> World::body_tether_polylines() const {
  return joint_ ? joint_->tie_polylines() : std::vector<Vertices>{};
}

std::vector<double> World::body_tether_tensions() const {
  return joint_ ? joint_->tie_tensions() : std::vector<double>{};
}

}  // namespace balloon
