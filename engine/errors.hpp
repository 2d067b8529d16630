// Error types shared by the engine and its callers, and the assertion macro for
// the engine's own invariants. The CLI maps each to its exit code (io/cli/commands.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace attain {

// Bad input from a user (spec, command line, data). `field` names the offending
// option as the spec spells it ("sweep.tau_min", "solver.max_iterations") when it
// is one; the spec readers turn it into the file, line and key. what() is
// "field: message", or the message alone when there is no field.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message), detail_(message) {}
  InputError(std::string field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(std::move(field)), detail_(message) {}

  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }

 private:
  std::string field_;
  std::string detail_;
};

// A computation that could not produce a result (an integration that blew up):
// inside a sweep this becomes a task's status, at the CLI a non-zero exit.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be created, written, moved or read back (a full disk, a folder
// that vanished, HDF5 refusing a write): the CLI exits with its I/O code.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A sweep or multi-start run that stopped early because its caller asked it to
// (its journal can no longer be written): the work done so far is in the journal.
class RunStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A broken invariant of attain itself: a bug, never the user's input. Thrown by
// ATTAIN_ASSERT; the CLI exits with its own code and asks for a report.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] inline void assertion_failed(const char* condition, const char* file, int line,
                                          const std::string& message) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": " + condition + " does not hold" +
                      (message.empty() ? "" : ": " + message));
}
}  // namespace detail

}  // namespace attain

// Checks an invariant of the code (not of user input, which gets an InputError)
// in every build type: the checks are cheap and kept out of inner loops.
#define ATTAIN_ASSERT(condition, message)                                                            \
  do {                                                                                               \
    if (!(condition)) ::attain::detail::assertion_failed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
