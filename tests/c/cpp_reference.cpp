// The C API test's reference: the same scene run through the C++ API (balloon::Scene,
// make_scene_simulation, Simulation::step, diagnostics), with no code of the C interface.

#include <cstddef>
#include <exception>
#include <string>

#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/simulation.hpp"

extern "C" int reference_run(const char* scene_json, int steps, double* xyz, std::size_t capacity, double* out7) {
  try {
    balloon::Simulation sim = balloon::make_scene_simulation(balloon::parse_scene(scene_json, "reference"));
    for (int i = 0; i < steps && !sim.popped(); ++i) sim.step();
    const balloon::Vertices& X = sim.positions();
    if (capacity < static_cast<std::size_t>(X.size())) return 2;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = X(i, k);
    const balloon::Diagnostics d = sim.diagnostics();
    const double values[7] = {d.time, d.volume, d.area, d.gauge, d.max_strain, d.centroid.z(), d.energy};
    for (int k = 0; k < 7; ++k) out7[k] = values[k];
    return sim.popped() ? 1 : 0;
  } catch (const std::exception&) {
    return 3;
  }
}
