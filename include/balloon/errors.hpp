#pragma once
/// \file errors.hpp
/// The typed error hierarchy of balloon. Every public function documents which of these it throws;
/// none of them logs and returns false.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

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

/// `bytes` as printable ASCII, for quoting input (file contents, tokens, JSON keys and values,
/// file names, third-party messages) in an error message: bytes 0x20..0x7e stay, except that a
/// backslash is doubled; tab, line feed and carriage return become `\t`, `\n`, `\r`; every other
/// byte (NUL, ESC and the other control characters, DEL, and every byte >= 0x80, so also UTF-8)
/// becomes `\xHH`. So a crafted file cannot put control sequences on a user's terminal. At most
/// `max_len` bytes of `bytes` are quoted; when there are more, "..." follows. Pure; never throws
/// anything but std::bad_alloc.
std::string printable(std::string_view bytes, std::size_t max_len = std::string_view::npos);

/// A whole message made safe for a terminal, for the last line of defence where messages are
/// printed (the `balloon` command): line feeds, printable ASCII (backslashes unchanged, so text that
/// printable() escaped stays as it is) and well-formed UTF-8 of printable characters stay; control
/// characters (C0 but the line feed, DEL, C1 such as U+009B) and malformed UTF-8 become `\xHH`.
std::string terminal_safe(std::string_view message);

}  // namespace balloon
