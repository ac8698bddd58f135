#include "balloon/physics/simulation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "physics/forces.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"
#include "physics/simulation_internal.hpp"

namespace balloon {

using detail::chunk_range;
using detail::num;

Simulation::Impl::Impl(EnvelopeModel envelope, Gas gas, Environment environment,
                       SimulationOptions options, const Eigen::Vector3d& position)
    : env_(std::move(envelope)), gas_(gas), envr_(std::move(environment)), opt_(options) {
  if (!(opt_.dt > 0) || !std::isfinite(opt_.dt))
    throw InvalidInput("dt must be a positive number of seconds, got " + num(opt_.dt));
  if (opt_.substeps < 1) throw InvalidInput("substeps must be at least 1, got " + std::to_string(opt_.substeps));
  if (!(opt_.pop_stretch > 1.0))
    throw InvalidInput("pop_stretch must exceed 1 (it is the L/L0 at which the rubber tears), got " + num(opt_.pop_stretch));
  if (opt_.edge_damping < 0 || opt_.air_damping < 0) throw InvalidInput("damping must not be negative");
  if (opt_.inflow < 0) throw InvalidInput("inflow must not be negative, got " + num(opt_.inflow));
  if (opt_.inflow > 0 && gas_.law == Gas::Law::Adiabatic)
    throw InvalidInput("an inflow needs an isothermal gas (the adiabatic law holds for a fixed amount)");
  if (!(gas_.moles > 0)) throw InvalidInput("the envelope holds no gas (moles must be positive)");
  if (!(envr_.gust_period >= 0) || !std::isfinite(envr_.gust_period) || !envr_.gust.allFinite())
    throw InvalidInput("the gust must be finite with a period >= 0 s, got " + num(envr_.gust_period));
  if (opt_.threads < 0) throw InvalidInput("threads must be 0 (automatic) or a positive count, got " + std::to_string(opt_.threads));
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads_ = opt_.threads > 0 ? opt_.threads : (env_.rest.num_edges() >= 20000 ? hardware : 1);
  threads_ = std::min(threads_, kChunks);
  X_ = env_.rest.V();
  X_.rowwise() += (position - vertex_centroid(X_)).transpose();
  Vel_ = Vertices::Zero(X_.rows(), 3);
  for (int c = 0; c < kChunks; ++c) {
    chunk_force_[c].setZero(X_.rows(), 3);
    chunk_grad_[c].setZero(X_.rows(), 3);
  }
  chunks_dirty_ = false;
  drag_ = make_sphere_area();
}

Simulation::Simulation(EnvelopeModel envelope, Gas gas, Environment environment, SimulationOptions options,
                       const Eigen::Vector3d& position)
    : impl_(std::make_unique<Impl>(std::move(envelope), gas, std::move(environment), options, position)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

// The public interface forwards to the state behind it.
void Simulation::set_drag_area(std::unique_ptr<DragAreaMethod> method) { impl_->set_drag_area(std::move(method)); }
void Simulation::step() { impl_->step(); }
double Simulation::stability_limit() const { return impl_->stability_limit(); }
Diagnostics Simulation::diagnostics() const { return impl_->diagnostics(); }
double Simulation::time() const { return impl_->time_; }
long Simulation::steps() const { return impl_->steps_; }
const Vertices& Simulation::positions() const { return impl_->X_; }
const Vertices& Simulation::velocities() const { return impl_->Vel_; }
const EnvelopeModel& Simulation::envelope() const { return impl_->env_; }
const Gas& Simulation::gas() const { return impl_->gas_; }
const SimulationOptions& Simulation::options() const { return impl_->opt_; }
bool Simulation::popped() const { return impl_->pop_.has_value(); }
const std::optional<PopEvent>& Simulation::pop_event() const { return impl_->pop_; }
std::string Simulation::drag_method() const { return impl_->drag_method(); }
long Simulation::drag_requests() const { return impl_->drag_ ? impl_->drag_->requests() : 0; }
long Simulation::drag_evaluations() const { return impl_->drag_ ? impl_->drag_->evaluations() : 0; }
int Simulation::implicit_newton_iterations() const { return impl_->newton_iterations_; }
int Simulation::implicit_cg_iterations() const { return impl_->cg_iterations_; }
long Simulation::backward_euler_steps() const { return impl_->implicit_ ? impl_->implicit_->backward_euler : 0; }
long Simulation::implicit_halved_steps() const { return impl_->halved_steps_; }
void Simulation::set_state(const Vertices& X, const Vertices& Vel) { impl_->set_state(X, Vel); }
void Simulation::set_colliders(Colliders colliders) { impl_->set_colliders(std::move(colliders)); }
const ContactReport& Simulation::contact_report() const { return impl_->contact_report_; }
const Colliders& Simulation::colliders() const { return impl_->colliders_; }

void Simulation::set_contact_neighbours(std::vector<const Simulation*> others) {
  impl_->set_contact_neighbours(std::move(others));
}

void Simulation::Impl::contact_scale() {
  const ContactOptions& o = colliders_.options;
  const Vertices& R = env_.rest.V();
  const double diagonal = (R.colwise().maxCoeff() - R.colwise().minCoeff()).norm();
  contact_report_.distance = o.distance > 0 ? o.distance : 1e-3 * diagonal;
  // κ: a tenth of the vertices carry the larger of the weight and the buoyancy at d̂/2
  // (b′(d̂/2) = −1.19 d̂), unless given; the weight at standard gravity at least, so that a
  // scene without gravity still gets a barrier that stops a collision in a few steps
  const double weight = (env_.total_mass + gas_.mass()) * std::max(envr_.gravity.norm(), kStandardGravity);
  const double lift = envr_.buoyancy ? envr_.ambient.at(mass_centroid(X_).z()).density *
                                           enclosed_volume(X_, env_.rest.F()) * envr_.gravity.norm()
                                     : 0.0;
  const double load = std::max({weight, lift, 1e-12});
  contact_report_.stiffness =
      o.stiffness > 0 ? o.stiffness : 10.0 * load / (static_cast<double>(X_.rows()) * 1.19 * contact_report_.distance);
}

std::vector<std::string> Simulation::Impl::surface_names() const {
  std::vector<std::string> names;
  for (std::size_t m = 0; m < collider_meshes_.size(); ++m)
    names.push_back("collider " + std::to_string(colliders_.planes.size() + m) + " ('" + colliders_.meshes[m].name + "')");
  for (std::size_t b = 0; b < neighbours_.size(); ++b) names.push_back("another body (neighbour " + std::to_string(b) + ")");
  return names;
}

void Simulation::Impl::prepare_mesh_contact(detail::MeshContact& mc) {
  std::vector<detail::ContactSurface> surfaces;
  for (std::size_t m = 0; m < collider_meshes_.size(); ++m) {
    detail::ContactSurface s;
    s.V = &collider_meshes_[m].V();
    s.F = &collider_meshes_[m].F();
    s.E = &collider_meshes_[m].edges();
    s.friction = colliders_.meshes[m].friction;
    s.collider = static_cast<int>(colliders_.planes.size() + m);
    surfaces.push_back(s);
  }
  for (const Simulation* other : neighbours_) {
    detail::ContactSurface s;
    s.V = &other->positions();
    s.F = &other->envelope().rest.F();
    s.E = &other->envelope().rest.edges();
    s.friction = colliders_.options.body_friction;
    surfaces.push_back(s);
  }
  const bool self = colliders_.options.self && contact_on() && !joint_;  // joint: the world's
  mc.set_envelope(env_.rest.F(), env_.rest.edges(), env_.rest.V(), self, colliders_.options.body_friction);
  mc.set_surfaces(std::move(surfaces));
}

void Simulation::Impl::set_contact_neighbours(std::vector<const Simulation*> others) {
  if (!others.empty() && !is_implicit(opt_.integrator))
    throw InvalidInput("contact between bodies needs an implicit integrator: " + integrator_name(opt_.integrator) +
                       " has no line search to keep a step from crossing a surface; set solver.integrator to "
                       "implicit_euler (or bdf2), or contact.bodies to false");
  for (const Simulation* o : others)
    if (o == nullptr || o->impl_.get() == this) throw InvalidInput("set_contact_neighbours: a neighbour is null or the body itself");
  neighbours_ = std::move(others);
  if (contact_report_.distance <= 0 && contact_on()) contact_scale();
  if (!neighbours_.empty()) {
    if (!implicit_) implicit_ = std::make_unique<detail::ImplicitWorkspace>();
    detail::MeshContact& mc = implicit_->world.mesh_contact();
    prepare_mesh_contact(mc);
    mc.check_clear(X_, surface_names());
  }
}

void Simulation::Impl::set_colliders(Colliders colliders) {
  validate_colliders(colliders);
  ContactReport report;
  std::vector<TriMesh> meshes;
  if (!colliders.empty()) {
    if (!is_implicit(opt_.integrator))
      throw InvalidInput("colliders need an implicit integrator: " + integrator_name(opt_.integrator) +
                         " has no line search to keep a step from crossing a surface; set solver.integrator to "
                         "implicit_euler (or bdf2)");
    report.force.assign(colliders.size(), Eigen::Vector3d::Zero());
    for (std::size_t c = 0; c < colliders.planes.size(); ++c) {
      const PlaneCollider& p = colliders.planes[c];
      for (Eigen::Index i = 0; i < X_.rows(); ++i) {
        const double d = p.normal.dot(X_.row(i).transpose() - p.point);
        if (!(d > 0))
          throw InvalidInput("the envelope starts on the wrong side of collider " + std::to_string(c) +
                             (p.name.empty() ? "" : " ('" + p.name + "')") + ": vertex " + std::to_string(i) +
                             " is " + num(-d) + " m behind the plane; move the envelope's position or the plane");
        report.min_distance = std::min(report.min_distance, d);
      }
    }
    for (const MeshCollider& m : colliders.meshes) meshes.emplace_back(m.V, m.F);
  }
  colliders_ = std::move(colliders);
  collider_meshes_ = std::move(meshes);
  contact_report_ = std::move(report);
  if (contact_on()) contact_scale();
  if (!collider_meshes_.empty()) {
    if (!implicit_) implicit_ = std::make_unique<detail::ImplicitWorkspace>();
    detail::MeshContact& mc = implicit_->world.mesh_contact();
    prepare_mesh_contact(mc);
    mc.check_clear(X_, surface_names());
  }
}
void Simulation::set_moles(double moles) { impl_->set_moles(moles); }

void Simulation::Impl::set_drag_area(std::unique_ptr<DragAreaMethod> method) { drag_ = std::move(method); }
std::string Simulation::Impl::drag_method() const { return drag_ ? drag_->name() : "none"; }

void Simulation::Impl::set_state(const Vertices& X, const Vertices& Vel) {
  if (X.rows() != X_.rows() || Vel.rows() != X_.rows())
    throw InvalidInput("set_state: expected " + std::to_string(X_.rows()) + " vertices");
  X_ = X;
  Vel_ = Vel;
  have_acceleration_ = false;
  ++steps_state_;
  if (implicit_) implicit_->scale_step = -1;
}

void Simulation::Impl::set_moles(double moles) {
  if (!std::isfinite(moles) || !(moles > 0))
    throw InvalidInput("set_moles: the amount of gas must be a positive number of moles, got " + num(moles));
  if (popped()) throw InvalidInput("set_moles: the envelope has popped, its gas is gone");
  gas_.moles = moles;
  have_acceleration_ = false;  // Verlet's cached acceleration held the old pressure
}

bool Simulation::threads_available() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

Eigen::Vector3d Simulation::Impl::mass_centroid(const Vertices& X) const {
  return (X.transpose() * env_.weight);
}

double Simulation::Impl::force_scale(const Vertices& X) const {
  const TriMesh& m = env_.rest;
  Eigen::VectorXd sum = elastic_force_sums(env_, X);
  if (!popped()) {
    Vertices GV;
    volume_gradient(m.F(), X, GV);
    const double gauge = std::abs(gas_.pressure(enclosed_volume(X, m.F())) - ambient_pressure());
    sum += gauge * GV.rowwise().norm();
  }
  return sum.maxCoeff();
}

double Simulation::Impl::ambient_pressure() const {
  return envr_.ambient.at(mass_centroid(X_).z()).pressure;
}

Eigen::Vector3d Simulation::Impl::gravity_buoyancy(double air_density, double V) const {
  // (M + m_gas) g − ρ_air V g
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  Eigen::Vector3d f = (env_.total_mass + gas_mass) * envr_.gravity;
  if (envr_.buoyancy && !popped()) f -= air_density * V * envr_.gravity;  // Archimedes
  return f;
}

Eigen::Vector3d Simulation::Impl::whole_force(const Vertices& X, const Eigen::Vector3d& centroid,
                                        const Eigen::Vector3d& velocity, double V) {
  // F = (M + m_gas) g − ρ_air V g + ½ ρ_air C_d A⊥ |u| (−u), u = v − wind: on the whole balloon.
  const AirState air = envr_.ambient.at(centroid.z());
  Eigen::Vector3d whole = gravity_buoyancy(air.density, V);
  const Eigen::Vector3d u = velocity - envr_.wind_at(time_);
  if (envr_.drag_coefficient > 0 && u.squaredNorm() > 0 && drag_) {
    last_drag_area_ = drag_->area(X, env_.rest.F(), u.normalized(), V);
    whole += drag_force(envr_.drag_coefficient, air.density, u, last_drag_area_);
  }
  return whole;
}

void Simulation::Impl::update_vertex_masses() {
  const Eigen::Index n = X_.rows();
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  if (gas_mass != inv_mass_gas_ || inv_mass_.size() != n) {
    inv_mass_.resize(n);
    vertex_mass_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      vertex_mass_(i) = env_.mass(i) + gas_mass * env_.weight(i);
      inv_mass_(i) = 1.0 / vertex_mass_(i);
    }
    inv_mass_gas_ = gas_mass;
  }
}

void Simulation::Impl::substep(double h) {
  if (is_implicit(opt_.integrator)) {
    implicit_substep(h, 0);
    return;
  }
  // The explicit integrators take the gas at the start of the step, and add the inflow after
  // the move.
  update_vertex_masses();
  fused_substep(h);
  if (opt_.inflow > 0 && !popped()) gas_.moles += opt_.inflow * h;
  time_ += h;
  check_state(h, fused_finite_, fused_volume_, fused_internal_);
}

double Simulation::Impl::implicit_inflow(double h) {
  // Backward Euler and BDF2 take the gas at the end of the step (pressure and mass): the inflow
  // goes in first.
  const double n0 = gas_.moles;
  if (opt_.inflow > 0 && !popped()) gas_.moles += opt_.inflow * h;
  update_vertex_masses();
  return n0;
}

void Simulation::Impl::implicit_commit(double h) {
  ++steps_state_;  // X_ moved
  implicit_->volume_state = steps_state_;
  if (opt_.integrator == Integrator::Bdf2) implicit_->history_state = steps_state_;
  time_ += h;
  check_state(h, implicit_->finite, implicit_->volume, implicit_->internal);
}

void Simulation::Impl::implicit_substep(double h, int halvings) {
  const double n0 = implicit_inflow(h);
  std::string failure;
  if (!implicit_step(h, &failure)) {
    // A step whose Newton solve fails (a slack envelope snapping taut, a foil unfolding: the
    // start x̃ lies too far from the minimiser) is taken as two steps of h/2, each of which may
    // halve again. The state is still x_n, so only the inflow is undone. (BDF2 restarts with a
    // backward Euler step after it: its history holds another h.)
    gas_.moles = n0;
    if (halvings >= kMaxHalvings)
      diverge(h, failure + ", with the step halved " + std::to_string(halvings) + " times");
    ++halved_steps_;
    implicit_substep(h / 2, halvings + 1);
    implicit_substep(h / 2, halvings + 1);
    return;
  }
  implicit_commit(h);
}

Simulation::Impl::SubstepStart Simulation::Impl::begin_substep() {
  if (!is_implicit(opt_.integrator)) {
    std::swap(lengths_, lengths_prev_);  // the fused pass saves X and V itself
  } else {
    X_prev_ = X_;
    V_prev_ = Vel_;
    lengths_prev_ = lengths_;
  }
  return {time_, gas_.moles, steps_state_};
}

void Simulation::Impl::roll_back(const SubstepStart& start) {
  // SolverDiverged, or any other error mid-substep (the air model's range, the drag area):
  // leave the last good state in place, so no NaN and no half-updated state reaches an output.
  // (The fused pass writes its new state into X_prev_, V_prev_ and swaps; before the swap,
  // X_ and Vel_ are still the good state.)
  if (is_implicit(opt_.integrator) || steps_state_ != start.state) {
    X_ = X_prev_;
    Vel_ = V_prev_;
  }
  ++steps_state_;
  have_acceleration_ = false;
  if (implicit_) implicit_->scale_step = -1;
  time_ = start.time;
  gas_.moles = start.moles;
  lengths_ = lengths_prev_;
}

bool Simulation::Impl::check_pop() {
  // Popping: the most stretched edge (springs) or triangle (membranes) past pop_stretch, from
  // the substep's own pass over the edges or faces.
  if (popped()) return false;
  const bool membrane = env_.membrane.has_value();
  const double stretch = membrane ? membrane_survey_.max_stretch : survey_.max_stretch;
  if (!(stretch > opt_.pop_stretch)) return false;
  PopEvent ev;
  ev.time = time_;
  if (membrane) {
    ev.triangle = membrane_survey_.max_stretch_face;
    const Faces& F = env_.rest.F();
    ev.position = ((X_.row(F(ev.triangle, 0)) + X_.row(F(ev.triangle, 1)) + X_.row(F(ev.triangle, 2))) / 3.0)
                      .transpose();
  } else {
    ev.edge = survey_.max_stretch_edge;
    const Edges& E = env_.rest.edges();
    ev.position = 0.5 * (X_.row(E(ev.edge, 0)) + X_.row(E(ev.edge, 1))).transpose();
  }
  ev.stretch = stretch;
  ev.strain = stretch - 1.0;
  pop_ = ev;
  have_acceleration_ = false;
  return true;
}

void Simulation::Impl::step() {
  const double h = opt_.dt / opt_.substeps;
  for (int s = 0; s < opt_.substeps; ++s) {
    const SubstepStart start = begin_substep();
    try {
      substep(h);
      // The air must be defined where the step ended (OutOfModelRange otherwise), so that the
      // state left behind, after a return or a throw, always has its diagnostics.
      if (envr_.ambient.model != Ambient::Model::Constant) (void)ambient_pressure();
    } catch (...) {
      roll_back(start);
      throw;
    }
    if (check_pop()) {  // the step ends at the pop
      ++steps_;
      return;
    }
  }
  ++steps_;
}

void Simulation::Impl::check_state(double h, bool finite, double V, double internal) {
  // `internal` is the kinetic energy of the motion relative to the centroid. Numerical
  // instability shows as this energy multiplying step after step (by (hω)² per step beyond the
  // limit), or growing past any physical budget: the most the gas ever held (max p V = n R T for
  // an isothermal gas) plus the springs' initial energy.
  if (!finite) diverge(h, "a coordinate or velocity became non-finite");
  // A membrane past Gent's limit (or with a collapsed triangle) has no finite energy and no
  // finite forces, while its positions still are: say so before the checks below look at them.
  if (env_.membrane && !std::isfinite(membrane_survey_.energy))
    diverge(h, env_.membrane->law == MembraneLaw::Gent
                   ? "a membrane triangle reached Gent's limit (I1 - 3 = jm: the rubber cannot stretch further, its "
                     "energy is infinite there; raise material.jm or fill less if the balloon should get there)"
                   : "a membrane triangle collapsed (zero area: its energy is infinite)");
  // An explicit step beyond the stability limit in which an edge's length jumps by a tenth of
  // its rest length is unstable: that is how a blow-up looks long before it overflows, and it must
  // not be mistaken for a pop. (Fast physical motion, such as the recoil after a pop, is left
  // alone below the limit and with implicit Euler and BDF2, which have no such step limit: their
  // springs, gas, damping and drag are implicit, only gravity and buoyancy are explicit.)
  if (!is_implicit(opt_.integrator) && survey_.max_jump > 0.1 && h > stability_limit())
    diverge(h, "edge " + std::to_string(survey_.max_jump_edge) + " changed length by " + num(survey_.max_jump) +
                   " of its rest length in one substep (more than 0.1), with the step beyond "
                   "the stability limit");
  if (!(V > 0)) diverge(h, "the enclosed volume inverted (" + num(V) + " m^3)");
  if (!popped()) budget_ = std::max(budget_, gas_.pressure(V) * V);
  if (budget_ == 0.0) budget_ = survey_.spring_energy + membrane_survey_.energy + 1e-9;
  const bool multiplying = internal > 2.0 * last_internal_ && internal > 1e-6 * budget_;
  growth_run_ = multiplying ? growth_run_ + 1 : 0;
  last_internal_ = internal;
  if (growth_run_ >= 4)
    diverge(h, "the kinetic energy of the envelope's internal motion more than doubled in each of 4 substeps (now " +
                   num(internal) + " J)");
  if (internal > 10.0 * budget_)
    diverge(h, "the kinetic energy of the envelope's internal motion grew to " + num(internal) +
                   " J, ten times more than the gas ever stored (" + num(budget_) + " J)");
}

void Simulation::Impl::diverge(double h, const std::string& why) {
  double limit = 0;
  try {
    limit = stability_limit();
  } catch (...) {
  }
  std::string msg = integrator_name(opt_.integrator) + " diverged at t = " + num(time_) + " s (step " +
                    std::to_string(steps_) + "): " + why + ". Step h = " + num(h) + " s (dt " +
                    num(opt_.dt) + " s / " + std::to_string(opt_.substeps) + " substeps)";
  if (limit > 0) msg += "; the stability limit 2/omega_max of the stiffest mode is " + num(limit) + " s";
  if (is_implicit(opt_.integrator))
    msg += ". Use a smaller dt, more substeps, or more damping";
  else if (limit > 0 && h > limit)
    msg += ". Use h below the limit (dt " + num(0.8 * limit * opt_.substeps) + " s or substeps " +
           std::to_string(static_cast<int>(std::ceil(opt_.dt / (0.8 * limit)))) +
           "), or integrator implicit_euler";
  else if (opt_.integrator == Integrator::ExplicitEuler)
    msg += ". Explicit Euler gains energy at every dt: add damping, or use symplectic_euler or implicit_euler";
  else
    msg += ". Use a smaller dt, more damping, or integrator implicit_euler";
  throw SolverDiverged(msg);
}

double Simulation::Impl::stability_limit() const {
  // Power iteration for the largest eigenvalue of M^-1/2 K M^-1/2 (K: PSD stiffness of springs
  // and gas at the current state).
  Potential U(env_, popped() ? nullptr : &gas_, ambient_pressure());
  U.linearize(X_);
  const Eigen::Index n = X_.rows();
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s(i) = 1.0 / std::sqrt(env_.mass(i) + gas_mass * env_.weight(i));
  std::mt19937 rng(12345);
  std::normal_distribution<double> n01;
  Vertices q(n, 3), Kq(n, 3);
  for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = n01(rng);
  double lambda = 0;
  for (int it = 0; it < 100; ++it) {
    q /= std::sqrt((q.array() * q.array()).sum());
    Vertices p = s.asDiagonal() * q;
    U.hessian_times(p, Kq, /*psd=*/true);
    Vertices y = s.asDiagonal() * Kq;
    const double next = (y.array() * q.array()).sum();
    if (!std::isfinite(next)) return 0.0;  // a stiffness that is not finite (past Gent's limit): no estimate
    q = y;
    if (it > 10 && std::abs(next - lambda) <= 1e-4 * next) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  return lambda > 0 ? 2.0 / std::sqrt(lambda) : 0.0;
}

Diagnostics Simulation::Impl::diagnostics() const {
  Diagnostics d;
  d.time = time_;
  const MeshMeasures m = measure(X_, env_.rest.F());
  d.volume = m.volume;
  d.area = m.area;
  const double p_amb = ambient_pressure();
  d.pressure = popped() ? p_amb : gas_.pressure(m.volume);
  d.gauge = d.pressure - p_amb;
  d.moles = popped() ? 0.0 : gas_.moles;
  d.max_strain = max_elastic_stretch(env_, X_, env_.membrane ? &d.max_strain_triangle : &d.max_strain_edge) - 1.0;
  d.centroid = mass_centroid(X_);
  d.velocity = Vel_.transpose() * env_.weight;
  d.drag_area = last_drag_area_;
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  for (Eigen::Index i = 0; i < X_.rows(); ++i) {
    const double mi = env_.mass(i) + gas_mass * env_.weight(i);
    d.kinetic += 0.5 * mi * Vel_.row(i).squaredNorm();
    d.momentum += mi * Vel_.row(i).transpose();
    d.gravity_energy -= mi * envr_.gravity.dot(X_.row(i).transpose());
  }
  Potential U(env_, popped() ? nullptr : &gas_, p_amb);
  d.potential = U.energy(X_);
  if (!colliders_.planes.empty()) {
    // κ Σ b(d) over the vertices within d̂ of a plane (the meshes' share is left out here)
    for (const PlaneCollider& p : colliders_.planes)
      for (Eigen::Index i = 0; i < X_.rows(); ++i)
        d.contact_energy += contact_report_.stiffness *
                            detail::plane_barrier(p.normal.dot(X_.row(i).transpose() - p.point), contact_report_.distance);
  }
  if (!rig_.empty()) {
    // ½ m |v|² − m g·x of every particle, ½ k (ℓ − L)² of every stretched segment
    const Eigen::Index nv = X_.rows();
    for (Eigen::Index p = 0; p < P_.rows(); ++p)
      d.rig_energy += 0.5 * rig_.mass(p) * PV_.row(p).squaredNorm() - rig_.mass(p) * envr_.gravity.dot(P_.row(p).transpose());
    auto at = [&](int id) -> Eigen::Vector3d {
      if (id < 0) return rig_.anchors.row(-1 - id).transpose();
      return id < nv ? Eigen::Vector3d(X_.row(id).transpose()) : Eigen::Vector3d(P_.row(id - nv).transpose());
    };
    for (const detail::StringSegment& sg : rig_.segments) {
      const double l = (at(sg.b) - at(sg.a)).norm();
      if (l > sg.rest) d.rig_energy += 0.5 * sg.stiffness * (l - sg.rest) * (l - sg.rest);
    }
  }
  d.energy = d.kinetic + d.potential + d.gravity_energy + d.contact_energy + d.rig_energy;
  return d;
}

}  // namespace balloon
