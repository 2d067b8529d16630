// The journal of a running sweep: OUT.h5.partial, an HDF5 file in SWMR mode to
// which every finished task is appended and flushed by one writer thread.
// A run killed at any moment (kill -9 included) leaves it readable with every
// task whose row was complete; `attain sweep --resume` reads it back. When the
// run completes, the sorted results file OUT.h5 replaces it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sweeps/time_sweep.hpp"

namespace attain::store {

template <class Row>
class JournalFile;

struct JournalHeader {
  std::string spec_text;
  std::string model;
  std::string strategy;
  std::string method;
  int full_intervals = 0;
  int num_states = 0;
  int num_controls = 0;
};

class SweepJournal {
 public:
  // Creates `path` (via a temporary name, so the path is always a valid journal)
  // and writes `initial` rows first (the tasks carried over by a resume).
  SweepJournal(const std::string& path, const JournalHeader& header,
               const std::vector<TauResult>& initial = {});
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  // Queues one row; the writer thread appends and flushes it, with whatever else
  // finished meanwhile, moments later. Never throws (it runs inside OpenMP regions).
  void append(const TauResult& r);
  // Whether a write has failed (the run may stop early); safe from any thread.
  [[nodiscard]] bool failed() const noexcept;
  // Writes what is queued and closes the file; rethrows a write error.
  void close();

  struct Contents {
    JournalHeader header;
    std::vector<TauResult> tasks;  // in the order they finished
  };
  // Reads a journal left by a finished or killed run; InputError when `path` is not one.
  static Contents read(const std::string& path);

 private:
  std::unique_ptr<JournalFile<TauResult>> file_;
};

}  // namespace attain::store
