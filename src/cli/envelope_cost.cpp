// `balloon bench envelopes`: the cost of a step on every mesh, in the same scene, against the
// icosphere's. Each mesh is scaled to the icosphere's volume (equal-volume radius 0.15 m) so the
// physics is the same and only the mesh differs.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/simulation.hpp"
#include "cli/study.hpp"

namespace balloon::cli {
namespace {

struct CostRow {
  std::string mesh;
  long vertices = 0;
  double newton = 0, cg = 0;  // per step
  double ms = 0;              // per step, median of the repeats (wall)
  double cpu_ms = 0;          // per step, median of the repeats (this thread's CPU time)
  bool diverged = false;
  std::string message;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// The first defect a refusal lists ("- 8 boundary edges: ..."), or its first line, cut to 100 characters.
std::string first_defect(const std::string& s) {
  std::size_t at = s.find("\n    - ");
  at = at == std::string::npos ? 0 : at + 7;
  std::string line = s.substr(at, s.find('\n', at) - at);
  return line.size() > 100 ? line.substr(0, 97) + "..." : line;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

Scene envelope_cost_scene(const std::string& mesh, const std::string& material) {
  Scene s = default_scene();
  if (material == "neo_hookean") {
    s = parse_scene(R"({"material": {"model": "neo_hookean", "shear_modulus": 4e5, "thickness": 2e-4,
                                      "edge_damping": 0.02}})",
                    "envelope cost scene");
  } else if (material != "springs") {
    throw InvalidInput("--material must be springs or neo_hookean, got \"" + printable(material, 40) + "\"");
  }
  s.name = "envelope cost: " + mesh;
  s.mesh = mesh;
  if (mesh.rfind("icosphere:", 0) != 0) {
    // The file's own size would change the physics (its volume, its stiffness against the gas):
    // scale it to the icosphere's volume.
    const TriMesh m = scene_mesh(s);
    const double V = enclosed_volume(m);
    const double r = std::cbrt(3.0 * V / (4.0 * M_PI));
    s.scale = 0.15 / r;
  }
  return s;
}

int study_envelope_cost(const EnvelopeCostArgs& a) {
  std::vector<std::string> meshes = a.meshes;
  const bool named = !meshes.empty();  // meshes named on the command line must be valid envelopes
  if (meshes.empty()) {
    meshes.push_back("icosphere:3");
    namespace fs = std::filesystem;
    std::vector<std::string> found;
    for (const std::string& dir : {a.meshes_dir, a.real_dir})
      if (!dir.empty() && fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir)) {
          const std::string ext = e.path().extension().string();
          if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") found.push_back(e.path().string());
        }
    std::sort(found.begin(), found.end());
    meshes.insert(meshes.end(), found.begin(), found.end());
  }
  std::printf("cost of a step in the default scene (%s, %s, dt %g s, %d steps from the start, inflow from slack),\n"
              "each mesh scaled to the volume of a sphere of radius 0.15 m; median of %d runs; per vertex and the\n"
              "ratio to the icosphere's from the CPU time of the (one) simulating thread, less noisy than wall time\n\n",
              a.material.c_str(), a.integrator.c_str(), a.dt, a.steps, a.repeats);
  std::printf("%-28s %8s %8s %8s %10s %10s %12s %8s\n", "mesh", "vertices", "newton", "cg", "wall ms", "cpu ms",
              "cpu us/vert", "ratio");
  std::vector<CostRow> rows;
  std::vector<std::string> skipped;
  double ico_per_vertex = 0;
  for (const std::string& mesh : meshes) {
    CostRow row;
    row.mesh = std::filesystem::path(mesh).filename().string();
    Scene s;
    try {
      s = envelope_cost_scene(mesh, a.material);
      s.solver.dt = a.dt;
      s.solver.integrator = parse_integrator(a.integrator);
      s.solver.threads = a.threads;
    } catch (const Error& e) {
      if (named) throw;
      skipped.push_back(row.mesh + ": " + first_defect(e.what()));  // the corpus holds broken meshes on purpose
      continue;
    }
    std::vector<double> times, cpu_times;
    for (int rep = 0; rep < a.repeats && !row.diverged; ++rep) {
      Simulation sim = make_scene_simulation(s);
      row.vertices = sim.positions().rows();
      const long newton0 = sim.implicit_newton_iterations(), cg0 = sim.implicit_cg_iterations();
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_seconds();
      int k = 0;
      try {
        for (; k < a.steps && !sim.popped(); ++k) {
          sim.step();
        }
      } catch (const Error& e) {
        row.diverged = true;
        row.message = e.what();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = thread_cpu_seconds() - c0;
      if (k == 0) break;
      times.push_back(1e3 * wall / k);
      cpu_times.push_back(1e3 * cpu / k);
      row.newton = double(sim.implicit_newton_iterations() - newton0) / k;
      row.cg = double(sim.implicit_cg_iterations() - cg0) / k;
    }
    if (times.empty()) continue;
    row.ms = median(times);
    row.cpu_ms = median(cpu_times);
    const double per_vertex = 1e3 * row.cpu_ms / double(row.vertices);
    if (mesh.rfind("icosphere:", 0) == 0 && ico_per_vertex == 0) ico_per_vertex = per_vertex;
    std::printf("%-28s %8ld %8.2f %8.1f %10.3f %10.3f %12.3f %8.2f%s\n", row.mesh.c_str(), row.vertices, row.newton,
                row.cg, row.ms, row.cpu_ms, per_vertex, ico_per_vertex > 0 ? per_vertex / ico_per_vertex : 0.0,
                row.diverged ? "  diverged" : "");
    std::fflush(stdout);
    rows.push_back(row);
  }
  if (!a.csv.empty()) {
    std::ofstream f(a.csv);
    f << "mesh,vertices,newton_per_step,cg_per_step,wall_ms_per_step,cpu_ms_per_step,cpu_us_per_vertex,"
         "ratio_to_icosphere,diverged\n";
    for (const CostRow& r : rows) {
      const double pv = 1e3 * r.cpu_ms / double(r.vertices);
      f << r.mesh << ',' << r.vertices << ',' << r.newton << ',' << r.cg << ',' << r.ms << ',' << r.cpu_ms << ','
        << pv << ','
        << (ico_per_vertex > 0 ? pv / ico_per_vertex : 0.0) << ',' << (r.diverged ? 1 : 0) << '\n';
    }
    if (!f) throw IoError(printable(a.csv) + ": cannot be written");
  }
  for (const CostRow& r : rows)
    if (r.diverged) std::printf("\n%s: %s\n", r.mesh.c_str(), r.message.c_str());
  if (!skipped.empty()) {
    std::printf("\nskipped (not valid envelopes):\n");
    for (const std::string& m : skipped) std::printf("  %s\n", m.c_str());
  }
  return 0;
}

}  // namespace balloon::cli
