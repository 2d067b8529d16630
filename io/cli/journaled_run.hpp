// A run whose every finished row goes to the journal and the progress line, and
// which a journal that can no longer be written (a full disk) stops early: the
// sweep and the identification commands share it.
#pragma once

#include <cmath>

#include "engine/errors.hpp"
#include "io/cli/progress.hpp"

namespace attain::cli {

// run(sink, stop) calls the engine with that sink and stop request; value_of(row)
// is what the progress line shows (the row's φ or cost). Closes the journal; when
// the journal stopped the run, what is thrown is the journal's write error.
template <class Journal, class ValueOf, class Run>
auto run_journaled(Journal& journal, ProgressLine& progress, ValueOf value_of, Run run) {
  auto result = [&] {
    try {
      return run(
          [&](const auto& row) {
            journal.append(row);
            progress.task_done(row.failed ? std::nan("") : value_of(row));
          },
          [&journal] { return journal.failed(); });
    } catch (const RunStopped&) {
      progress.finish();
      journal.close();  // throws the write error that stopped the run
      throw;
    }
  }();
  journal.close();
  return result;
}

}  // namespace attain::cli
