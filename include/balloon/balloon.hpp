#pragma once
/// \file balloon.hpp
/// Everything public in balloon, in one include: geometry (meshes, validation, measures,
/// silhouettes), physics (materials, gas, atmosphere, drag, simulation, equilibrium, worlds) and io
/// (import, export, scenes, runs, model selection, pictures). Needs Eigen and the standard library
/// only. Link balloon::balloon (CMake) or `pkg-config --libs balloon`.

#include "balloon/version.hpp"
#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/reference_measures.hpp"
#include "balloon/geometry/reference_validation.hpp"
#include "balloon/geometry/repair.hpp"
#include "balloon/geometry/silhouette.hpp"
#include "balloon/geometry/sphere_meshes.hpp"
#include "balloon/geometry/subdivide.hpp"
#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/geometry/weld.hpp"
#include "balloon/physics/atmosphere.hpp"
#include "balloon/physics/drag.hpp"
#include "balloon/physics/envelope.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/membrane.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/physics/world.hpp"
#include "balloon/io/check_report.hpp"
#include "balloon/io/equilibrium_report.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/model_selection.hpp"
#include "balloon/io/render.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
