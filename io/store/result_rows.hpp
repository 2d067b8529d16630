// The two kinds of result row and everything made from their schemas: a
// sweep's terminal problem (TauResult) and an identification's start
// (StartResult). Their columns are listed once, here; docs/results.md describes
// them and every file carries them in its `columns` dataset.
#pragma once

#include <string>

#include "io/store/journal.hpp"
#include "io/store/row_schema.hpp"
#include "sweeps/identification/multistart.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::store {

// What a sweep row's widths are made of.
struct SweepDims {
  int num_states = 0;
  int num_controls = 0;
  int full_intervals = 0;  // every row's control is stored resampled to this N
};

Schema<TauResult> tau_result_schema(const SweepDims& dims);
Schema<StartResult> start_result_schema(int num_parameters);

using SweepJournal = Journal<TauResult>;
using IdentifyJournal = Journal<StartResult>;

JournalHeader sweep_journal_header(const std::string& spec_text, const std::string& model, const std::string& strategy,
                                   const std::string& method, const SweepDims& dims);
JournalHeader identify_journal_header(const std::string& spec_text, const std::string& model, const std::string& method,
                                      int num_parameters);

SweepJournal::Contents read_sweep_journal(const std::string& path);
IdentifyJournal::Contents read_identify_journal(const std::string& path);

}  // namespace attain::store
