// `balloon render MESH --out picture.png`: a shaded picture, coloured by strain against a rest mesh.

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/render.hpp"
#include "balloon/io/rig_output.hpp"
#include "cli/commands.hpp"

namespace balloon::cli {
namespace {

struct RenderArgs {
  std::string mesh;
  std::string rest;
  double radius = 0.15;
  std::string out = "balloon.png";
  int width = 800, height = 600;
  std::vector<double> view;
  double strain_max = 0;
  std::string tethers;
  std::vector<std::string> planes, points;
};

/// Numbers separated by commas, exactly `count` of them; throws InvalidInput naming the option.
std::vector<double> numbers(const std::string& text, std::size_t count, const char* option, const char* form) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InvalidInput(std::string(option) + " takes " + form + ", got \"" + printable(text, 60) + "\"");
    }
  }
  if (out.size() != count) throw InvalidInput(std::string(option) + " takes " + form + ", got \"" + printable(text, 60) + "\"");
  return out;
}

/// A mesh as stored (frames keep their vertex order), or an icosphere. *file_strain: the file's
/// per-vertex `strain` (a VTU frame's point data), or left empty.
void load(const std::string& spec, double radius, Vertices& V, Faces& F, Eigen::VectorXd* file_strain = nullptr) {
  if (const int level = icosphere_spec_level(spec); level >= 0) {
    const TriMesh m = icosphere(level, radius);
    V = m.V();
    F = m.F();
    return;
  }
  ImportOptions o;
  o.weld = false;  // keep the file's vertex order so a frame matches its rest mesh
  o.self_intersections = false;
  PolygonSoup soup = read_mesh_file(spec);
  Eigen::VectorXd strain;
  if (const auto it = soup.point_data.find("strain"); it != soup.point_data.end() && it->second.cols() == 1)
    strain = it->second.col(0);
  const Eigen::Index stored = soup.V.rows();
  ImportResult r = import_soup(std::move(soup), spec, o);
  V = std::move(r.V);
  F = std::move(r.F);
  if (file_strain && strain.size() == stored && V.rows() == stored) *file_strain = strain;  // vertices kept as stored
}

int run_render(const RenderArgs& a) {
  Vertices V, F0V;
  Faces F, F0;
  Eigen::VectorXd file_strain;
  load(a.mesh, a.radius, V, F, &file_strain);
  RenderOptions o;
  o.width = a.width;
  o.height = a.height;
  o.strain_max = a.strain_max;
  if (!a.view.empty()) {
    if (a.view.size() != 3) throw InvalidInput("--view takes three numbers: x,y,z");
    o.view = Eigen::Vector3d(a.view[0], a.view[1], a.view[2]);
  }
  if (!a.tethers.empty()) o.lines = read_tethers_obj(a.tethers);
  for (const std::string& p : a.planes) {
    const std::vector<double> q = numbers(p, 6, "--plane", "a point and a normal, px,py,pz,nx,ny,nz");
    o.planes.emplace_back(Eigen::Vector3d(q[0], q[1], q[2]), Eigen::Vector3d(q[3], q[4], q[5]));
  }
  for (const std::string& p : a.points) {
    const std::vector<double> q = numbers(p, 3, "--point", "x,y,z");
    o.points.emplace_back(q[0], q[1], q[2]);
  }
  Eigen::VectorXd strain;
  if (!a.rest.empty()) {
    load(a.rest, a.radius, F0V, F0);
    if (F0.rows() != F.rows() || F0V.rows() != V.rows() || F0 != F)
      throw InvalidInput(printable(a.rest) + " has other faces than " + printable(a.mesh) + ": the rest mesh must be the one the frame was simulated from");
    const TriMesh rest(F0V, F0);
    strain = vertex_max_of_edges(rest, edge_strains(rest, V));
  } else if (file_strain.size() > 0) {
    strain = file_strain;  // a VTU frame carries its strain: colour by it
  }
  render_png(a.out, V, F, strain.size() > 0 ? &strain : nullptr, o);
  std::cout << "wrote " << printable(a.out) << " (" << a.width << " x " << a.height << ")";
  if (strain.size() > 0)
    std::cout << ", strain " << strain.minCoeff() << " .. " << strain.maxCoeff()
              << (a.rest.empty() ? " (the file's point data)" : "");
  std::cout << "\n";
  return kOk;
}

}  // namespace

void add_render_command(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Draw a PNG of an envelope, coloured by strain against its rest mesh");
  cmd->add_option("mesh", a->mesh,
                  "Mesh file (e.g. a frame_000123.ply, .vtu or .glb; any format balloon check reads) or icosphere:LEVEL")
      ->required();
  cmd->add_option("--rest", a->rest,
                  "Rest mesh (file or icosphere:LEVEL) to colour by edge strain; without it a .vtu frame is coloured "
                  "by its own strain point data");
  cmd->add_option("--radius", a->radius, "Radius of icosphere specs, m")->capture_default_str();
  cmd->add_option("--out", a->out, "PNG to write")->capture_default_str();
  cmd->add_option("--width", a->width, "Image width, pixels")->capture_default_str();
  cmd->add_option("--height", a->height, "Image height, pixels")->capture_default_str();
  cmd->add_option("--view", a->view, "View direction x,y,z (camera looks along it)")->delimiter(',');
  cmd->add_option("--strain-max", a->strain_max, "Strain at the top of the colour scale (default: the largest)");
  cmd->add_option("--tethers", a->tethers, "Strings to draw: a frame's frame_NNNNNN_tethers.obj (OBJ polylines)");
  cmd->add_option("--plane", a->planes, "A plane to draw as a chequered ground: px,py,pz,nx,ny,nz (repeatable)");
  cmd->add_option("--point", a->points, "A point to draw, e.g. a payload: x,y,z (repeatable)");
  cmd->callback([a, &run] { run = [a] { return run_render(*a); }; });
}

}  // namespace balloon::cli
