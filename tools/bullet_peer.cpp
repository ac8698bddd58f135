// The peer in the same run: Bullet's soft body (btSoftBody with pressure kPR, float build from
// Debian's libbullet-dev) on the same icosphere as balloon, against balloon's own integrators.
//
//   build/balloon_bullet_peer [LEVEL]      (default 5)
//
// For dt = 1/240, 1/60, 1/30 s: Bullet's cost per step and per simulated second, and its volume
// after 1 s against the volume the gas law gives (balloon's static solver for the same fill);
// then balloon's symplectic Euler (at 0.5 × its stability limit) and implicit Euler (at the same
// dt) on the same mesh, in the same process. Medians of repeated timing blocks.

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
#include <memory>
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

struct BulletRun {
  double ms_per_step = 0;
  double volume = 0;
};

BulletRun run_bullet(const TriMesh& mesh, double dt, double pv, double mass) {
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDefaultSoftBodySolver soft_solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config, &soft_solver);
  world.setGravity(btVector3(0, 0, 0));
  btSoftBodyWorldInfo& info = world.getWorldInfo();
  info.m_gravity.setValue(0, 0, 0);
  info.m_sparsesdf.Initialize();
  std::vector<btScalar> v(static_cast<size_t>(mesh.num_vertices()) * 3);
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) v[static_cast<size_t>(3 * i + k)] = static_cast<btScalar>(mesh.V()(i, k));
  std::vector<int> t(static_cast<size_t>(mesh.num_faces()) * 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) t[static_cast<size_t>(3 * f + k)] = mesh.F()(f, k);
  btSoftBody* body = btSoftBodyHelpers::CreateFromTriMesh(info, v.data(), t.data(), mesh.num_faces(), false);
  // Bullet's defaults (linear stiffness 1, one position iteration), with its pressure term set like
  // the isothermal gas: kPR = p0 V0 (Bullet applies kPR / V as pressure, with no ambient air).
  body->m_cfg.kPR = static_cast<btScalar>(pv);
  body->m_cfg.kDP = 0.005f;
  body->setTotalMass(static_cast<btScalar>(mass), true);
  world.addSoftBody(body);
  const int steps = static_cast<int>(1.0 / dt + 0.5);
  std::vector<double> block;
  const int per_block = std::max(1, steps / 10);
  for (int s = 0; s < steps;) {
    const int n = std::min(per_block, steps - s);
    const auto t0 = Clock::now();
    for (int k = 0; k < n; ++k) world.stepSimulation(static_cast<btScalar>(dt), 0, static_cast<btScalar>(dt));
    block.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / n);
    s += n;
  }
  Vertices X(mesh.num_vertices(), 3);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const btVector3& x = body->m_nodes[i].m_x;
    X.row(i) << x.x(), x.y(), x.z();
  }
  BulletRun r;
  r.ms_per_step = median(block);
  r.volume = enclosed_volume(X, mesh.F());
  world.removeSoftBody(body);
  delete body;
  return r;
}

double balloon_ms_per_step(Simulation& sim, int steps) {
  std::vector<double> block;
  for (int b = 0; b < 7; ++b) {
    const auto t0 = Clock::now();
    for (int k = 0; k < steps; ++k) sim.step();
    block.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / steps);
  }
  return median(block);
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
  Simulation probe(env, gas, e, o);
  probe.set_state(eq.X, Vertices::Zero(eq.X.rows(), 3));
  o.dt = 0.5 * probe.stability_limit();
  Simulation sym(env, gas, e, o);
  sym.set_state(eq.X * 1.01, Vertices::Zero(eq.X.rows(), 3));  // breathing, as in bench step
  const double sym_ms = balloon_ms_per_step(sym, 100);
  std::printf("%-34s %10.3g %14.3f %18.1f %16.6f\n", "balloon symplectic Euler, 1 thread", o.dt, sym_ms, sym_ms / o.dt,
              sym.diagnostics().volume / eq.volume);
  SimulationOptions o2 = o;
  o2.threads = 2;
  Simulation sym2(env, gas, e, o2);
  sym2.set_state(eq.X * 1.01, Vertices::Zero(eq.X.rows(), 3));
  const double sym2_ms = balloon_ms_per_step(sym2, 100);
  std::printf("%-34s %10.3g %14.3f %18.1f %16.6f\n", "balloon symplectic Euler, 2 threads", o2.dt, sym2_ms, sym2_ms / o2.dt,
              sym2.diagnostics().volume / eq.volume);
  // Implicit Euler, damped, settled for 2 s first: its volume error at equilibrium.
  {
    SimulationOptions s2 = o;
    s2.integrator = Integrator::ImplicitEuler;
    s2.dt = 1.0 / 240;
    s2.edge_damping = 0.02;
    Simulation settle(env, gas, e, s2);
    settle.set_state(eq.X * 1.01, Vertices::Zero(eq.X.rows(), 3));
    for (int k = 0; k < 480; ++k) settle.step();
    std::printf("%-34s %10.5f %14s %18s %16.8f\n", "balloon implicit Euler, 2 s settled", s2.dt, "", "",
                settle.diagnostics().volume / eq.volume);
  }
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 1.0 / 240;
  Simulation imp(env, gas, e, o);
  imp.set_state(eq.X * 1.01, Vertices::Zero(eq.X.rows(), 3));
  const double imp_ms = balloon_ms_per_step(imp, 3);
  std::printf("%-34s %10.5f %14.3f %18.1f %16.6f\n", "balloon implicit Euler", o.dt, imp_ms, imp_ms / o.dt,
              imp.diagnostics().volume / eq.volume);
  std::printf("\nratios in this run (dt 1/240; Bullet bounded / Bullet with kPR = p0V0):\n");
  std::printf("  Bullet step / balloon symplectic step, 1 thread:  %.2f / %.2f\n", bounded_ms[0] / sym_ms, bullet_ms[0] / sym_ms);
  std::printf("  Bullet step / balloon symplectic step, 2 threads: %.2f / %.2f (2-thread speed-up %.2f)\n", bounded_ms[0] / sym2_ms,
              bullet_ms[0] / sym2_ms, sym_ms / sym2_ms);
  std::printf("  balloon implicit Euler / Bullet, per simulated second: %.2f / %.2f\n", imp_ms / bounded_ms[0], imp_ms / bullet_ms[0]);
  return 0;
}
