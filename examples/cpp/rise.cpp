// rise [SCENE.json [STEPS]]: runs a scene (default: the built-in party balloon) for STEPS steps
// through the C++ library and prints the state, one `key value` per line.
#include <balloon/balloon.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>

int main(int argc, char** argv) {
  try {
    const balloon::Scene scene = argc > 1 ? balloon::load_scene(argv[1]) : balloon::default_scene();
    const long steps = argc > 2 ? std::atol(argv[2]) : 100;
    balloon::Simulation sim = balloon::make_scene_simulation(scene);
    for (long i = 0; i < steps && !sim.popped(); ++i) sim.step();
    const balloon::Diagnostics d = sim.diagnostics();
    std::printf("version %s\nvertices %ld\nsteps %ld\n", BALLOON_VERSION_STRING,
                static_cast<long>(sim.positions().rows()), sim.steps());
    std::printf("t %.9g\nvolume %.9g\ngauge %.9g\ncz %.9g\npopped %d\n", d.time, d.volume, d.gauge,
                d.centroid.z(), sim.popped() ? 1 : 0);
    return 0;
  } catch (const balloon::Error& e) {  // InvalidInput, IoError, SolverDiverged, ...
    std::fprintf(stderr, "rise: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rise: %s\n", e.what());
    return 3;
  }
}
