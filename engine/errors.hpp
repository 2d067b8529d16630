// Error types shared by the engine and its callers.
#pragma once

#include <stdexcept>
#include <string>

namespace attain {

// Bad input from a user (spec, command line, data): the message names the
// offending key or value. The CLI turns it into a non-zero exit.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace attain

namespace attain {

// A computation that could not produce a result (an integration that blew up):
// inside a sweep this becomes a task's status, at the CLI a non-zero exit.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A sweep or multi-start run that stopped early because its caller asked it to
// (its journal can no longer be written): the work done so far is in the journal.
class RunStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace attain
