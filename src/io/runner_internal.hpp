#pragma once
/// \file runner_internal.hpp
/// Internal to the runner's translation units (runner.cpp: one body and the summary;
/// world_runner.cpp: several bodies).

#include <exception>
#include <string>

#include "balloon/io/runner.hpp"

namespace balloon {
namespace detail {

/// summary.json's text for a run (with `bodies` when the run had several).
std::string summary_json(const RunSummary& summary);

/// summary.json's "pop" of a run as JSON text: its time, edge, triangle, position, stretch and
/// strain (what the Python module's pop_event is, parsed).
std::string pop_event_json(const PopEvent& pop);

/// Records a run that stopped after its start on `e` (anything but SolverDiverged): status
/// "failed", the message with where it stopped (`time`, `steps` of `total_steps`) and, for an
/// OutOfModelRange, what to do (`fix`). Returns whether writing an output was what failed.
/// Adds a body's contact report to the summary (the collider forces summed over bodies, the
/// smallest distance): nothing without colliders.
void add_contact(RunSummary& summary, const Simulation& sim);
bool record_failure(RunSummary& summary, const std::exception& e, double time, long steps, long total_steps,
                    const char* fix);

/// run_scene for a scene with bodies.
RunSummary run_bodies(const Scene& scene, const RunOptions& options);

}  // namespace detail
}  // namespace balloon
