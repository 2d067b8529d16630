// What the sweep and the identification commands share around their run: the
// decision to start afresh, resume or refuse (an interrupted run's journal, a
// finished file), the journal and progress line every finished row goes to, and
// the early stop when the journal can no longer be written (a full disk).
#pragma once

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/interrupt.hpp"
#include "io/cli/progress.hpp"
#include "io/store/h5.hpp"
#include "io/store/journal.hpp"
#include "io/store/seal.hpp"

namespace attain::cli {

// The rows an interrupted run left for this one, or nullopt when there is nothing
// to do (the output is complete and --resume was asked). `read` reads the journal.
// Refuses (InputError) a journal without --resume or --overwrite, and a resume
// whose spec or settings differ from the journal's, naming the first difference.
template <class Row, class Read>
std::optional<typename store::Journal<Row>::Contents> previous_run(const std::string& output, bool resume,
                                                                   bool overwrite, const store::JournalHeader& now,
                                                                   Read read) {
  namespace fs = std::filesystem;
  const std::string journal_path = output + ".partial";
  std::error_code ec;
  typename store::Journal<Row>::Contents previous;
  if (!fs::exists(journal_path, ec)) {
    if (resume && fs::exists(output, ec)) {
      // Complete, but of this spec? A finished file of another one is not this run's result.
      std::string stored;
      store::verify_results_file(output);  // a damaged file is reported, not parsed
      try {
        H5::Exception::dontPrint();
        const H5::H5File f(output, H5F_ACC_RDONLY);
        stored = h5::read_string_attr(f.openGroup("/"), "spec");
      } catch (const H5::Exception&) {
        throw InputError("cannot resume '" + output + "': it is not a complete attain results file "
                         "(pass --overwrite to replace it)");
      }
      const std::string diff = first_difference(now.spec_text, stored);
      if (!diff.empty())
        throw InputError("cannot resume '" + output + "': it is complete, but made by another spec: " + diff +
                         " (pass --overwrite to replace it)");
      std::cout << "nothing to resume: '" << output << "' is complete\n";
      return std::nullopt;
    }
    if (resume) std::cerr << "attain: no interrupted run at '" << journal_path << "'; starting afresh\n";
    return previous;
  }
  if (!resume) {
    if (!overwrite)
      throw InputError("an interrupted run left '" + journal_path +
                       "': pass --resume to continue it, or --overwrite to start over");
    return previous;
  }
  try {
    previous = read(journal_path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // the file's own structure is damaged, not just rows
    throw InputError("cannot resume from '" + journal_path + "': it is damaged beyond its rows (" + e.what() +
                     "); pass --overwrite to start over");
  }
  if (!previous.unopenable_dataset.empty())
    std::cerr << "attain: the dataset '" << previous.unopenable_dataset << "' of '" << journal_path
              << "' cannot be opened (a kill caught it mid-update, or another attain wrote it): its "
              << previous.damaged_rows << " row(s) are solved again\n";
  else if (previous.damaged_rows > 0)
    std::cerr << "attain: " << previous.damaged_rows << " row(s) of '" << journal_path
              << "' could not be read (cut off or failing their checksum): they are solved again\n";
  if (previous.header.model != now.model)
    throw InputError("cannot resume '" + output + "': it was run with the model '" + previous.header.model +
                     "', this spec has '" + now.model + "'");
  const std::string diff = first_difference(now.spec_text, previous.header.spec_text);
  if (!diff.empty()) throw InputError("cannot resume '" + output + "' with a different spec: " + diff);
  std::string was, is;
  for (std::size_t k = 0; k < now.settings.size(); ++k) {
    const auto& [key, value] = now.settings[k];
    const std::string stored = k < previous.header.settings.size() ? previous.header.settings[k].second : "";
    was += (was.empty() ? "--" : " --") + key + " " + stored;
    is += (is.empty() ? "--" : " --") + key + " " + value;
  }
  if (was != is) throw InputError("cannot resume '" + output + "': it was run with " + was + ", not " + is);
  return previous;
}

// run(sink, stop) calls the engine with that sink and stop request; value_of(row)
// is what the progress line shows (the row's φ or cost). Closes the journal; when
// the journal stopped the run, what is thrown is the journal's write error.
template <class Journal, class ValueOf, class Run>
auto run_journaled(Journal& journal, ProgressLine& progress, ValueOf value_of, Run run) {
  // Only a journaled run stops cleanly on SIGINT/SIGTERM; every other command keeps
  // the default action (Ctrl-C ends it at once).
  install_interrupt_handlers();
  auto result = [&] {
    try {
      return run(
          [&](const auto& row) {
            journal.append(row);
            progress.task_done(row.status.failed() ? std::nan("") : value_of(row));
          },
          [&journal] { return journal.failed() || interrupt_signal() != 0; });
    } catch (const RunStopped&) {
      progress.finish();
      journal.close();  // throws the write error that stopped the run
      if (const int signal = interrupt_signal(); signal != 0) {
        std::cerr << "attain: stopped by " << signal_name(signal) << ": the finished tasks are in '"
                  << journal.path() << "'; continue with --resume\n";
        throw ExitCode{128 + signal};
      }
      throw;
    }
  }();
  journal.close();
  return result;
}

}  // namespace attain::cli
