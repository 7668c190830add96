// reactdem: error types. Numerics throw these; only src/app turns them into a message and an
// exit status. No error ever ends in a crash or a stack trace for bad input.
#pragma once
#include <stdexcept>
#include <string>

namespace rd {

/// Bad user input: a scenario file, a command-line override, a data file. The message names the
/// place (file:line:col or "--set KEY=VALUE"), the key path, what was expected and what was found.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A model or solver cannot go on (time step collapsed, a size limit reached, a conservation check
/// failed). The message names the setting that governs it.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Failure reading or writing a file (HDF5, CSV, JSON).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped early on request (SIGINT, SIGTERM, --time-limit) after writing its checkpoint;
/// the message says how to continue. Exit status 5.
class StopRequested : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rd
