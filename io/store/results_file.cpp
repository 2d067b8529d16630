#include "io/store/results_file.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>

#include "attain_version.hpp"
#include "io/store/h5.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

const AttributeSchema<Provenance>& provenance_schema() {
  using P = Provenance;
  static const AttributeSchema<P> schema = {
      attr<P>("attain_version", "version and git commit, e.g. 0.2.0+git.1a2b3c4d5e6f", &P::attain_version),
      attr<P>("kind", "what the file holds: sweep, parameter_sweep, identify or profile", &P::kind),
      attr<P>("model", "the model's name", &P::model),
      attr<P>("spec", "the spec's full text", &P::spec),
      attr<P>("spec_path", "where the spec was read from", &P::spec_path),
      attr<P>("command", "the command line", &P::command),
      attr<P>("created_utc", "when the file was written (ISO 8601, UTC)", &P::created_utc),
      attr<P>("threads", "the run's threads (rank 0's, across MPI ranks)", &P::threads),
      attr<P>("wall_seconds", "the run's wall time", &P::wall_seconds),
      attr<P>("host_cores", "the cores of the machine that wrote the file", &P::host_cores),
      attr<P>("time_unit", "the model's unit of time", &P::time_unit),
      when(attr<P>("mpi_ranks", "MPI ranks of a run across ranks (absent for one process)", &P::mpi_ranks),
           [](const P& p) { return p.mpi_ranks > 1; }),
      when(attr<P>("mpi_threads", "each rank's threads (a run across ranks)", &P::mpi_threads),
           [](const P& p) { return p.mpi_ranks > 1; }),
      when(attr<P>("mpi_hosts", "each rank's host (a run across ranks)", &P::mpi_hosts),
           [](const P& p) { return p.mpi_ranks > 1; }),
      attr<P>("state_names", "the states' names", &P::state_names),
      attr<P>("state_units", "the states' units", &P::state_units),
  };
  return schema;
}

namespace {

// The provenance of a run (write_provenance adds /mpi/task_rank for a run across ranks).
Provenance provenance_of(const std::string& kind, const ModelInfo& info, const std::string& spec_text,
                         const std::string& spec_path, const RunInfo& run) {
  Provenance p;
  p.attain_version = ATTAIN_VERSION;
  p.kind = kind;
  p.model = info.name;
  p.spec = spec_text;
  p.spec_path = spec_path;
  p.command = run.command;
  p.created_utc = run.created_utc;
  p.threads = run.threads;
  p.wall_seconds = run.wall_seconds;
  p.host_cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  p.time_unit = info.time_unit;
  p.mpi_ranks = run.ranks;
  p.mpi_threads.assign(run.rank_threads.begin(), run.rank_threads.end());
  p.mpi_hosts = run.rank_hosts;
  for (const auto& s : info.states) p.state_names.push_back(s.name), p.state_units.push_back(s.unit);
  return p;
}

}  // namespace

void write_provenance(H5::Group& root, const std::string& kind, const ModelInfo& info, const std::string& spec_text,
                      const std::string& spec_path, const RunInfo& run, const std::vector<ColumnEntry>& more) {
  write_attributes(root, provenance_schema(), provenance_of(kind, info, spec_text, spec_path, run), false);
  if (run.ranks > 1) {
    H5::Group m = root.createGroup("mpi");
    h5::write(m, "task_rank", run.task_rank, {static_cast<hsize_t>(run.task_rank.size())});
  }
  std::vector<ColumnEntry> entries = attribute_entries(provenance_schema());
  entries.insert(entries.end(), more.begin(), more.end());
  write_attribute_entries(root, entries);
}

Provenance read_provenance(const H5::H5File& f) {
  Provenance p;
  read_attributes(f.openGroup("/"), provenance_schema(), p);
  return p;
}

Provenance read_provenance(const H5::H5File& f, const std::string& kind, const std::string& group,
                           const std::string& what, const std::string& made_by) {
  Provenance p = read_provenance(f);
  if (p.kind != kind || !f.nameExists(group))
    throw InputError("'" + f.getFileName() + "' is not " + what + " results file (kind '" + p.kind + "'; " + made_by +
                     " makes one)");
  return p;
}

ResultsFileProbe probe_results_file(const std::string& path, bool ignore_checksum) {
  H5::Exception::dontPrint();
  if (!std::filesystem::exists(path)) throw InputError("cannot read '" + path + "' (missing, unreadable or truncated)");
  verify_results_file(path, ignore_checksum);  // before HDF5 parses a byte of it
  try {
    if (!H5::H5File::isHdf5(path)) throw InputError("'" + path + "' is not an HDF5 file");
  } catch (const H5::Exception&) {
    throw InputError("cannot read '" + path + "' (missing, unreadable or truncated)");
  }
  ResultsFileProbe probe;
  try {
    const H5::H5File f(path, H5F_ACC_RDONLY);
    const Provenance p = read_provenance(f);
    probe.kind = p.kind;
    probe.attain_version = p.attain_version;
    const std::string group = p.kind == "sweep" ? "/sweep" : "/identify";
    if ((p.kind == "sweep" || p.kind == "identify") && f.nameExists(group))
      probe.describes_columns = !read_column_entries(f.openGroup(group)).empty();
  } catch (const H5::Exception& e) {
    probe.kind.clear();
    probe.why_not = e.getDetailMsg();
  }
  return probe;
}

}  // namespace attain::store
