#pragma once
/// \file errors.hpp
/// The typed error hierarchy of balloon. Every public function documents which of these it throws;
/// none of them logs and returns false.

#include <stdexcept>
#include <string>

namespace balloon {

/// Base of every error balloon throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// The caller's input (a mesh, a scene, an argument) breaks a documented precondition.
/// The message names the input, the defect and the fix.
class InvalidInput : public Error {
 public:
  explicit InvalidInput(const std::string& what) : Error(what) {}
};

/// A value lies outside the range in which a model is defined (e.g. an altitude outside the
/// standard atmosphere's -5 km to 86 km). The message names the model, its range and the value.
/// It is an InvalidInput when the caller passes that value in (a scene that starts outside the
/// range is bad input, exit 2); a simulation that moves out of the range during a run throws it
/// from Simulation::step, and run_scene reports that run as "failed" (exit 4), keeping its outputs.
class OutOfModelRange : public InvalidInput {
 public:
  explicit OutOfModelRange(const std::string& what) : InvalidInput(what) {}
};

/// A file could not be read or written (missing, unreadable, malformed, disk full).
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(what) {}
};

/// A simulation or solve became numerically unstable or failed to converge (non-finite state,
/// exploding energy, inverted volume, no convergence). The message says what to change.
class SolverDiverged : public Error {
 public:
  explicit SolverDiverged(const std::string& what) : Error(what) {}
};

}  // namespace balloon
