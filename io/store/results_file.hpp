// What every results file shares, whatever its kind: the spec's copy and the run's
// provenance (the root attributes), and how a file is opened and told apart before a
// kind's reader (io/store/kinds/) reads it (docs/results.md).
#pragma once

#include <H5Cpp.h>

#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/model/model_info.hpp"
#include "io/store/attribute_schema.hpp"
#include "io/store/seal.hpp"

namespace attain::store {

// What a results file keeps of the spec it was made from: where it was read and its text.
struct SpecCopy {
  std::string path;
  std::string text;
};

struct RunInfo {
  std::string command;      // the full command line
  std::string created_utc;  // ISO 8601
  int threads = 1;
  double wall_seconds = 0.0;
  // A run across MPI ranks (ranks > 1): written as the root attributes mpi_ranks,
  // mpi_threads, mpi_hosts and the dataset /mpi/task_rank; absent otherwise.
  int ranks = 1;
  std::vector<int> rank_threads;
  std::vector<std::string> rank_hosts;
  std::vector<int> task_rank;  // by task id: the rank that solved it (-1: taken from the journal)
};

std::string utc_now_iso8601();

// The root attributes every results file carries (docs/results.md, "provenance").
struct Provenance {
  std::string attain_version, kind, model, spec, spec_path, command, created_utc;
  int threads = 1;
  double wall_seconds = 0.0;
  int host_cores = 0;
  std::string time_unit;
  int mpi_ranks = 1;  // a run across MPI ranks (> 1) also has the three below
  std::vector<double> mpi_threads;
  std::vector<std::string> mpi_hosts;
  std::vector<std::string> state_names, state_units;
};
const AttributeSchema<Provenance>& provenance_schema();

// The provenance alone, of a results file of any kind.
Provenance read_provenance(const H5::H5File& f);
// The same of a file that must be of `kind` and hold `group`: InputError otherwise,
// naming the file, what it should have been (`what`: "a sweep's") and the command
// that makes one (`made_by`).
Provenance read_provenance(const H5::H5File& f, const std::string& kind, const std::string& group,
                           const std::string& what, const std::string& made_by);

// What a results file is, before it is read: its kind ("sweep", "identify", "profile",
// "parameter_sweep"; "" when HDF5 cannot open it as a complete file: why_not then
// says why — an interrupted run's journal opens only in SWMR-read mode) and its
// version. InputError for a file that is missing, not HDF5, or fails its seal.
struct ResultsFileProbe {
  std::string kind, attain_version, why_not;
  bool describes_columns = true;  // false: written before results files had `columns` (before 0.2)
};
ResultsFileProbe probe_results_file(const std::string& path, bool ignore_checksum);

// read(f) of the results file at `path`, once its seal is checked (seal.hpp: before
// HDF5 parses a byte of it) and it opens: InputError naming the file otherwise.
template <class Read>
auto read_results(const std::string& path, bool ignore_checksum, Read read) {
  H5::Exception::dontPrint();
  verify_results_file(path, ignore_checksum);
  H5::H5File f;
  try {
    f.openFile(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception&) {
    throw InputError("cannot open '" + path + "' as an attain results file");
  }
  try {
    return read(f);
  } catch (const H5::Exception& e) {  // a part the file's kind should have is not there
    throw InputError("'" + path + "' is not a complete attain results file (" + e.getDetailMsg() + ")");
  }
}

// Writes the provenance and the root's `attributes` table: the provenance's entries and
// `more` (what the kind writes in the root besides: a sweep's problem).
void write_provenance(H5::Group& root, const std::string& kind, const ModelInfo& info, const std::string& spec_text,
                      const std::string& spec_path, const RunInfo& run, const std::vector<ColumnEntry>& more = {});

}  // namespace attain::store
