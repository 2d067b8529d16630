// The journaled command, once for every run kind (sweep, parameter sweep,
// identification, profile): refuse or resume what an earlier run left, hold the
// output's lock, journal every finished task with a progress line, spread the
// rounds over MPI ranks when there are any (attain-mpi), and make the results file
// appear whole at the end. A command reads its spec, builds its kind's journal
// header and schema, hands the runner its engine call and writes its file.
#pragma once

#include <atomic>
#include <chrono>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/interrupt.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/progress.hpp"
#include "io/cli/quiet_stdout.hpp"
#include "io/cli/run_options.hpp"
#include "io/mpi/mpi_coordinator.hpp"
#include "io/store/h5.hpp"
#include "io/store/journal.hpp"
#include "io/store/output_file.hpp"
#include "io/store/seal.hpp"
#include "io/store/results_file.hpp"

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
        throw InputError("cannot resume '" + output +
                         "': it is not a complete attain results file "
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
  // What the resume starts from, so that a user knows how much was kept.
  std::cerr << "attain: resuming '" << output << "' from its journal: " << previous.rows.size()
            << " finished task(s) taken as they are, the rest solved now\n";
  return previous;
}

// What a run stopped by a signal says, once: the signal, what the journal holds and
// the command that continues it; across ranks also which ranks have died (a rank's
// death reaches rank 0 as mpirun's SIGTERM, a second before its SIGKILL, so this is
// said as soon as the stop is seen, before the work under way is waited for).
class InterruptReport {
 public:
  InterruptReport(const std::string& journal_path, int ranks) : journal_path_(journal_path), ranks_(ranks) {}
  // rows_held: the journal's rows now; ranks_gone (said before the run has wound
  // down, so the rows are a floor): Transport::ranks_gone.
  void say(std::size_t rows_held, const std::string& ranks_gone = "") {
    if (said_.exchange(true)) return;
    const int signal = interrupt_signal();
    const bool early = !ranks_gone.empty();  // from the coordinator, before the run wound down
    std::cerr << "attain: stopped by " << signal_name(signal);
    if (ranks_ > 1 && early)
      std::cerr << " (how mpirun stops every rank when one of them dies or the job is cancelled): " << ranks_gone;
    std::cerr << "; the journal '" << journal_path_ << "' holds " << (early ? "at least " : "") << rows_held
              << " finished task(s) (those under way are solved again); continue with: " << resume_command_line(ranks_)
              << std::endl;
  }

 private:
  std::string journal_path_;
  int ranks_;
  std::atomic<bool> said_{false};
};

// run(sink, stop) calls the engine with that sink and stop request; value_of(row)
// is what the progress line shows (the row's φ or cost). Closes the journal; when
// the journal stopped the run, what is thrown is the journal's write error.
template <class Journal, class ValueOf, class Run>
auto run_journaled(Journal& journal, ProgressLine& progress, ValueOf value_of, Run run, InterruptReport& report) {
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
        report.say(journal.rows());
        throw ExitCode{128 + signal};
      }
      throw;
    }
  }();
  journal.close();
  return result;
}

// The Server of a kind that runs in one process only (its runner makes no RankedRun).
struct OneProcessOnly {};

// What the runner needs of a run kind: its journal's header, its row schema, how its
// journal is read back, and what the progress line shows.
template <class Row>
struct JournaledKind {
  store::JournalHeader header;
  store::Schema<Row> schema;
  typename store::Journal<Row>::Contents (*read_journal)(const std::string& path) = nullptr;
  std::string progress_label;  // "best phi"
};

// One journaled run of a kind whose rows are Row; Server solves its tasks on another
// rank (TauTaskServer, StartServer, PointTaskServer; OneProcessOnly for none).
//   JournaledCommand<StartResult, StartServer> run(options, kind, config, threads);
//   if (run.nothing_to_do()) return;
//   const auto outcome = run.solve(expected, value_of, task_count, engine_call);
//   ... stamp run.info(), write run.temporary_path() ...
//   run.commit();
//   run.print(summary);
template <class Row, class Server>
class JournaledCommand {
 public:
  using Contents = typename store::Journal<Row>::Contents;

  // On a worker rank: serves rank 0 until it says stop. Otherwise takes the output's
  // lock, reads what an earlier run left (refusing what it may not continue) and
  // makes sure the output can be written, before anything is computed.
  template <class Config>
  JournaledCommand(const RunOptions& options, JournaledKind<Row> kind, const Config& config, int threads)
      : options_(options), kind_(std::move(kind)) {
    if constexpr (!std::is_same_v<Server, OneProcessOnly>) {
      if (mpi::RankedRun<Row, Server>::serve_if_worker(kind_.schema, config, threads)) {
        nothing_to_do_ = true;
        return;
      }
      make_ranks_ = [this, &config, threads] {
        ranks_ = std::make_unique<mpi::RankedRun<Row, Server>>(kind_.schema, config, threads);
      };
    }
    lock_.emplace(options_.output);  // one run per output at a time
    auto previous =
        previous_run<Row>(options_.output, options_.resume, options_.overwrite, kind_.header, kind_.read_journal);
    if (!previous) {
      nothing_to_do_ = true;
      return;
    }
    previous_ = std::move(*previous);
    out_.emplace(options_.output, options_.overwrite || options_.resume);  // refuse before computing
  }

  // A worker rank that has served, or an output that is complete (--resume).
  [[nodiscard]] bool nothing_to_do() const { return nothing_to_do_; }

  // Runs engine(sink, &previous rows, stop, remote) with the journal and the progress
  // line as its sink; remote is null in one process. expected_tasks: the progress
  // line's estimate; value_of(row): the value it shows; task_count(outcome): the run's
  // task ids, for the ranks' provenance.
  template <class ValueOf, class TaskCount, class Engine>
  auto solve(std::int64_t expected_tasks, ValueOf value_of, TaskCount task_count, Engine engine) {
    ATTAIN_ASSERT(!nothing_to_do_ && !journal_, "a journaled command solves once");
    quiet_.emplace();
    journal_ = std::make_unique<store::Journal<Row>>(journal_path(), kind_.header, kind_.schema, previous_.rows);
    const std::int64_t left =
        std::min<std::int64_t>(expected_tasks, INT32_MAX) - static_cast<std::int64_t>(previous_.rows.size());
    ProgressLine progress(static_cast<int>(left), kind_.progress_label, options_.progress);
    if (make_ranks_) make_ranks_();
    InterruptReport report(journal_path(), mpi::Session::active() ? mpi::Session::size() : 1);
    campaign::RemoteSolver<Row>* remote = nullptr;
    if constexpr (!std::is_same_v<Server, OneProcessOnly>) {
      remote = ranks_->remote();
      ranks_->set_on_stop([&](const std::string& ranks_gone) {
        if (interrupt_signal() != 0)
          report.say(journal_->rows_flushed(), ranks_gone);  // flushed: mpirun's SIGKILL may come
      });
    }
    auto outcome = run_journaled(
        *journal_, progress, value_of,
        [&](const auto& sink, const auto& stop) { return engine(sink, &previous_.rows, stop, remote); }, report);
    if constexpr (!std::is_same_v<Server, OneProcessOnly>)
      ranks_->record(info_, static_cast<std::size_t>(task_count(outcome)));
    progress.finish();
    return outcome;
  }

  // The run's provenance: the ranks are filled in by solve(); stamp() the rest.
  [[nodiscard]] store::RunInfo& info() { return info_; }
  void stamp(int threads, std::chrono::steady_clock::time_point start, std::chrono::steady_clock::time_point end) {
    info_.command = command_line();
    info_.created_utc = store::utc_now_iso8601();
    info_.threads = threads;
    info_.wall_seconds = std::chrono::duration<double>(end - start).count();
  }

  // Where the results file is written until commit().
  [[nodiscard]] const std::string& temporary_path() const { return out_->temporary_path(); }

  // Seals the written file and renames it onto the output; removes the journal.
  void commit() {
    out_->commit();
    std::error_code ec;
    std::filesystem::remove(journal_path(), ec);
  }

  // The summary on standard output, which the Fortran optimiser's stray prints do not reach.
  void print(const std::string& summary) const { quiet_->print(summary); }

 private:
  [[nodiscard]] std::string journal_path() const { return options_.output + ".partial"; }

  const RunOptions& options_;
  JournaledKind<Row> kind_;
  bool nothing_to_do_ = false;
  std::optional<store::OutputLock> lock_;
  Contents previous_;
  std::optional<store::OutputFile> out_;
  std::optional<QuietFortranStdout> quiet_;
  std::unique_ptr<store::Journal<Row>> journal_;
  std::function<void()> make_ranks_;
  std::conditional_t<std::is_same_v<Server, OneProcessOnly>, std::nullptr_t,
                     std::unique_ptr<mpi::RankedRun<Row, Server>>>
      ranks_{};
  store::RunInfo info_;
};

}  // namespace attain::cli
