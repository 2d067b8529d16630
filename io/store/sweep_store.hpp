// The HDF5 layout of a sweep's results (docs/results.md).
#pragma once

#include <H5Cpp.h>

#include <functional>
#include <string>

#include "io/spec/sweep_spec.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"
#include "sweeps/time_sweep/polish.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::store {

struct RunInfo {
  std::string command;       // the full command line
  std::string created_utc;   // ISO 8601
  int threads = 1;
  double wall_seconds = 0.0;
  // A run across MPI ranks (ranks > 1): written as the root attributes mpi_ranks,
  // mpi_threads, mpi_hosts and the dataset /mpi/task_rank; absent otherwise.
  int ranks = 1;
  std::vector<int> rank_threads;
  std::vector<std::string> rank_hosts;
  std::vector<int> task_rank;  // by task id: the rank that solved it (-1: taken from the journal)
};

// What a sweep's file ends with, asked for once everything else is written, so that the
// caller can still be computing it meanwhile (the polish runs beside the writing):
// the provenance (the run's wall time counts the polish) and the polish, or null.
struct SweepFileEnd {
  RunInfo run;
  const PolishResult* polished = nullptr;  // τ* polished by switching times (/sweep/polished)
};

// optimal: at τ* (or τ0); below: at the unreached end of the final bracket (or null).
void write_sweep_file(const std::string& path, const spec::SweepSpec& spec, const SweepOutcome& outcome,
                      const OptimalTrajectory* optimal, const OptimalTrajectory* below,
                      const std::function<SweepFileEnd()>& end);

std::string utc_now_iso8601();

// Beside the provenance, the root attributes of every sweep's file: the controls'
// names, units and bounds, and the (base) problem's x0, target and weights.
void write_sweep_problem(H5::Group& root, const spec::SweepSpec& spec);
// The sweep's settings as attributes of g. points_name: "points" for a single
// sweep; a parameter sweep's "points" are its grid points, so it says "tau_points".
void write_sweep_settings(H5::Group& g, const TimeSweepConfig& c, const std::string& points_name);

// The root attributes every results file carries (docs/results.md, "provenance").
void write_provenance(H5::Group& root, const std::string& kind, const ModelInfo& info,
                      const std::string& spec_text, const std::string& spec_path, const RunInfo& run);

}  // namespace attain::store
