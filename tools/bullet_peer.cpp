// The peer in the same run: Bullet's soft body (btSoftBody with pressure kPR, float build from
// Debian's libbullet-dev) on the same icosphere as balloon, against balloon's own integrators.
//
//   build/balloon_bullet_peer [LEVEL]      (default 5)
//
// 1. Bullet alone at dt = 1/240, 1/60, 1/30 s: its cost per step and per simulated second, and
//    its volume after 1 s against the volume the gas law gives (balloon's static solver).
// 2. The step cost of Bullet (bounded, dt 1/240) against balloon's symplectic Euler (0.5 × its
//    stability limit) on 1 and 2 threads, timed in turns so that the machine's load reaches all
//    of them alike: the ratios are from the same minutes.
// 3. One simulated second at dt 1/240 of Bullet against implicit Euler at its default Newton
//    tolerance and at 1e-6, in turns of 0.1 s, from the same start (1.01 × the static shape);
//    the median of three repeats, the volumes, and how far apart the two tolerances end.
// 4. Implicit Euler, damped, after 2 s: its volume against the static solver's.

#include <btBulletDynamicsCommon.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <BulletSoftBody/btDefaultSoftBodySolver.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/simulation.hpp"

using namespace balloon;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// One Bullet soft body on the icosphere in its own world (gravity off), stepped on demand.
class BulletBody {
 public:
  BulletBody(const TriMesh& mesh, double pv, double mass)
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_, &soft_solver_) {
    world_.setGravity(btVector3(0, 0, 0));
    btSoftBodyWorldInfo& info = world_.getWorldInfo();
    info.m_gravity.setValue(0, 0, 0);
    info.m_sparsesdf.Initialize();
    std::vector<btScalar> v(static_cast<size_t>(mesh.num_vertices()) * 3);
    for (int i = 0; i < mesh.num_vertices(); ++i)
      for (int k = 0; k < 3; ++k) v[static_cast<size_t>(3 * i + k)] = static_cast<btScalar>(mesh.V()(i, k));
    std::vector<int> t(static_cast<size_t>(mesh.num_faces()) * 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) t[static_cast<size_t>(3 * f + k)] = mesh.F()(f, k);
    body_ = btSoftBodyHelpers::CreateFromTriMesh(info, v.data(), t.data(), mesh.num_faces(), false);
    // Bullet's defaults (linear stiffness 1, one position iteration), with its pressure term set
    // like the isothermal gas: kPR = p0 V0 (Bullet applies kPR / V as pressure, with no ambient air).
    body_->m_cfg.kPR = static_cast<btScalar>(pv);
    body_->m_cfg.kDP = 0.005f;
    body_->setTotalMass(static_cast<btScalar>(mass), true);
    world_.addSoftBody(body_);
    F_ = mesh.F();
  }
  ~BulletBody() {
    world_.removeSoftBody(body_);
    delete body_;
  }
  BulletBody(const BulletBody&) = delete;
  BulletBody& operator=(const BulletBody&) = delete;
  void step(double dt) { world_.stepSimulation(static_cast<btScalar>(dt), 0, static_cast<btScalar>(dt)); }
  double volume() const {
    Vertices X(body_->m_nodes.size(), 3);
    for (int i = 0; i < body_->m_nodes.size(); ++i) {
      const btVector3& x = body_->m_nodes[i].m_x;
      X.row(i) << x.x(), x.y(), x.z();
    }
    return enclosed_volume(X, F_);
  }

 private:
  btSoftBodyRigidBodyCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDefaultSoftBodySolver soft_solver_;
  btSoftRigidDynamicsWorld world_;
  btSoftBody* body_ = nullptr;
  Faces F_;
};

struct BulletRun {
  double ms_per_step = 0;
  double volume = 0;
};

/// One simulated second of Bullet alone: its median cost per step (blocks of a tenth of a
/// second) and its volume at the end.
BulletRun run_bullet(const TriMesh& mesh, double dt, double pv, double mass) {
  BulletBody body(mesh, pv, mass);
  const int steps = static_cast<int>(1.0 / dt + 0.5);
  std::vector<double> block;
  const int per_block = std::max(1, steps / 10);
  for (int s = 0; s < steps;) {
    const int n = std::min(per_block, steps - s);
    const auto t0 = Clock::now();
    for (int k = 0; k < n; ++k) body.step(dt);
    block.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / n);
    s += n;
  }
  return {median(block), body.volume()};
}

/// Something timed in turns with others: a name, steps per turn, and one step.
struct Contender {
  std::string name;
  int steps_per_turn;
  std::function<void()> step;
};

/// Times the contenders in turns, `turns` rounds of each one's steps_per_turn steps, so that a
/// change in the machine's load reaches all of them alike. Returns each one's median ms per
/// step over the turns, and adds each one's total ms to `total_ms`.
std::vector<double> in_turns(std::vector<Contender>& cs, int turns, std::vector<double>& total_ms) {
  std::vector<std::vector<double>> t(cs.size());
  total_ms.resize(cs.size(), 0.0);
  for (int b = 0; b < turns; ++b)
    for (size_t c = 0; c < cs.size(); ++c) {
      const auto t0 = Clock::now();
      for (int k = 0; k < cs[c].steps_per_turn; ++k) cs[c].step();
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      t[c].push_back(ms / cs[c].steps_per_turn);
      total_ms[c] += ms;
    }
  std::vector<double> med;
  for (auto& v : t) med.push_back(median(v));
  return med;
}

}  // namespace

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 5;
  const double ambient = 101325.0, mass = 0.004;
  const TriMesh mesh = icosphere(level, 0.15);
  Material mat;
  mat.k = 300;
  const EnvelopeModel env = make_envelope(mesh, mass, mat);
  Gas gas;
  gas.moles = 2.0 * ambient * env.rest_volume / (kGasConstant * gas.temperature);
  const double p0v0 = gas.pressure(env.rest_volume) * env.rest_volume;
  const EquilibriumResult eq = solve_equilibrium(env, gas, ambient);
  std::printf("icosphere level %d (%d vertices), 4 g, fill 2 x ambient (p0 V0 = %.4g J); static volume %.5g m^3 (lambda %.4f)\n\n",
              level, mesh.num_vertices(), p0v0, eq.volume, eq.stretch);
  std::printf("Bullet alone, one simulated second each (medians of tenths of a second):\n");
  std::printf("%-34s %10s %14s %18s %16s\n", "", "dt (s)", "ms per step", "ms per sim. second", "volume / static");
  std::vector<double> bullet_ms;
  for (double dt : {1.0 / 240, 1.0 / 60, 1.0 / 30}) {
    const BulletRun b = run_bullet(mesh, dt, p0v0, mass);
    bullet_ms.push_back(b.ms_per_step);
    std::printf("%-34s %10.5f %14.3f %18.1f %16.3g\n", "Bullet btSoftBody (float, kPR=p0V0)", dt, b.ms_per_step, b.ms_per_step / dt,
                b.volume / eq.volume);
  }
  // Bullet's step costs more once its envelope runs away (its bounding-volume trees are rebuilt
  // around ever larger boxes). With kPR = 0 the body stays bounded at its rest shape: that is
  // Bullet's cost on a sane state, and the ratios below use it. (kPR = gauge x static volume,
  // tried too, still runs away: the pressure impulse on a 0.4 mg node outruns one link iteration.)
  std::vector<double> bounded_ms;
  for (double dt : {1.0 / 240, 1.0 / 60, 1.0 / 30}) {
    const BulletRun b = run_bullet(mesh, dt, 0.0, mass);
    bounded_ms.push_back(b.ms_per_step);
    std::printf("%-34s %10.5f %14.3f %18.1f %16.3g\n", "Bullet btSoftBody (kPR=0, bounded)", dt, b.ms_per_step, b.ms_per_step / dt,
                b.volume / eq.volume);
  }
  Environment e;
  e.gravity.setZero();
  e.buoyancy = false;
  e.drag_coefficient = 0;
  SimulationOptions o;
  o.edge_damping = 0.0005;
  o.integrator = Integrator::SymplecticEuler;
  o.threads = 1;  // explicitly: the automatic choice is two threads at this many edges
  Simulation probe(env, gas, e, o);
  probe.set_state(eq.X, Vertices::Zero(eq.X.rows(), 3));
  o.dt = 0.5 * probe.stability_limit();
  const Vertices start = eq.X * 1.01;  // breathing, as in bench step
  const Vertices rest = Vertices::Zero(eq.X.rows(), 3);
  const double bullet_dt = 1.0 / 240;

  // Step costs, in turns: Bullet (bounded) at dt 1/240 against symplectic Euler on 1 and 2 threads.
  std::printf("\nstep cost, in 10 turns (medians of the turns)\n");
  std::printf("%-34s %10s %14s %18s\n", "", "dt (s)", "ms per step", "ms per sim. second");
  {
    BulletBody bullet(mesh, 0.0, mass);
    Simulation sym(env, gas, e, o);
    sym.set_state(start, rest);
    SimulationOptions o2 = o;
    o2.threads = 2;
    Simulation sym2(env, gas, e, o2);
    sym2.set_state(start, rest);
    std::vector<Contender> cs = {{"Bullet btSoftBody (kPR=0, bounded)", 24, [&] { bullet.step(bullet_dt); }},
                                 {"balloon symplectic Euler, 1 thread", 100, [&] { sym.step(); }},
                                 {"balloon symplectic Euler, 2 threads", 100, [&] { sym2.step(); }}};
    std::vector<double> total;
    const std::vector<double> ms = in_turns(cs, 10, total);
    const double dts[3] = {bullet_dt, o.dt, o2.dt};
    for (size_t c = 0; c < cs.size(); ++c)
      std::printf("%-34s %10.3g %14.3f %18.1f\n", cs[c].name.c_str(), dts[c], ms[c], ms[c] / dts[c]);
    std::printf("  Bullet step / balloon symplectic step, 1 thread:  %.2f\n", ms[0] / ms[1]);
    std::printf("  Bullet step / balloon symplectic step, 2 threads: %.2f (2-thread speed-up %.2f)\n", ms[0] / ms[2], ms[1] / ms[2]);
  }

  // One simulated second at dt 1/240, in turns of 0.1 s: Bullet (bounded) against implicit Euler
  // at its default Newton tolerance and at 1e-6 (the loosest that model selection uses), each
  // from the same start; three repeats from fresh states, the median of the totals.
  const double tolerances[2] = {SimulationOptions().implicit_tolerance, 1e-6};
  std::printf("\none simulated second at dt 1/240 from 1.01 x the static shape, in 10 turns of 0.1 s; median of 3 repeats\n");
  std::printf("%-44s %18s %16s\n", "", "ms per sim. second", "volume / static");
  std::vector<std::vector<double>> seconds(3);
  std::vector<double> volume(3, 0.0);
  Vertices X_loose, X_default;
  for (int rep = 0; rep < 3; ++rep) {
    BulletBody bullet(mesh, 0.0, mass);
    std::vector<std::unique_ptr<Simulation>> imp;
    for (double tol : tolerances) {
      SimulationOptions oi = o;
      oi.integrator = Integrator::ImplicitEuler;
      oi.dt = bullet_dt;
      oi.implicit_tolerance = tol;
      imp.push_back(std::make_unique<Simulation>(env, gas, e, oi));
      imp.back()->set_state(start, rest);
    }
    std::vector<Contender> cs = {{"Bullet btSoftBody (kPR=0, bounded)", 24, [&] { bullet.step(bullet_dt); }},
                                 {"balloon implicit Euler, tolerance 1e-9", 24, [&] { imp[0]->step(); }},
                                 {"balloon implicit Euler, tolerance 1e-6", 24, [&] { imp[1]->step(); }}};
    std::vector<double> total;
    in_turns(cs, 10, total);
    for (size_t c = 0; c < 3; ++c) seconds[c].push_back(total[c]);
    if (rep == 0) {
      volume = {bullet.volume() / eq.volume, imp[0]->diagnostics().volume / eq.volume, imp[1]->diagnostics().volume / eq.volume};
      X_default = imp[0]->positions();
      X_loose = imp[1]->positions();
    }
  }
  const char* names[3] = {"Bullet btSoftBody (kPR=0, bounded)", "balloon implicit Euler, tolerance 1e-9", "balloon implicit Euler, tolerance 1e-6"};
  double second_ms[3];
  for (int c = 0; c < 3; ++c) {
    second_ms[c] = median(seconds[c]);
    std::printf("%-44s %18.1f %16.6f\n", names[c], second_ms[c], volume[c]);
  }
  std::printf("  balloon implicit Euler / Bullet, per simulated second: %.2f (tolerance 1e-9), %.2f (1e-6)\n",
              second_ms[1] / second_ms[0], second_ms[2] / second_ms[0]);
  std::printf("  tolerance 1e-6 against 1e-9 after 1 s: vertices at most %.3g m apart (%.2g of the radius)\n",
              (X_loose - X_default).rowwise().norm().maxCoeff(), (X_loose - X_default).rowwise().norm().maxCoeff() / 0.15);

  // Implicit Euler, damped, settled for 2 s: its volume error at equilibrium.
  for (double tol : tolerances) {
    SimulationOptions s2 = o;
    s2.integrator = Integrator::ImplicitEuler;
    s2.dt = bullet_dt;
    s2.edge_damping = 0.02;
    s2.implicit_tolerance = tol;
    Simulation settle(env, gas, e, s2);
    settle.set_state(start, rest);
    for (int k = 0; k < 480; ++k) settle.step();
    std::printf("%-34s %10.5f %16.8f (tolerance %.0e)\n", "balloon implicit Euler, 2 s settled", s2.dt,
                settle.diagnostics().volume / eq.volume, tol);
  }
  return 0;
}
