#include "io/store/sweep_journal.hpp"
#include "io/store/journal_file.hpp"
#include "io/store/swmr_rows.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "attain_version.hpp"
#include "engine/errors.hpp"
#include "sweeps/starting_controls.hpp"

namespace attain::store {

namespace {

constexpr std::size_t kStatusWidth = kMaxStatusLength + 12;
constexpr std::size_t kStartWidth = 96;

}  // namespace

using namespace swmr;

SweepJournal::SweepJournal(const std::string& path, const JournalHeader& header,
                           const std::vector<TauResult>& initial) {
  const int n = header.num_states, m = header.num_controls, N = header.full_intervals;
  auto setup = [&](hid_t f) {
    string_attribute(f, "kind", "sweep_journal");
    string_attribute(f, "attain_version", ATTAIN_VERSION);
    string_attribute(f, "spec", header.spec_text);
    string_attribute(f, "model", header.model);
    string_attribute(f, "strategy", header.strategy);
    string_attribute(f, "method", header.method);
    int_attribute(f, "full_intervals", header.full_intervals);
    int_attribute(f, "num_states", header.num_states);
    int_attribute(f, "num_controls", header.num_controls);
    const int no_task = -1;
    create_rows(f, "task_id", H5T_NATIVE_INT, 1, &no_task);
    for (const char* name : {"round", "intervals", "reached", "failed", "stop_reason", "iterations", "evaluations"})
      create_rows(f, name, H5T_NATIVE_INT, 1, nullptr);
    for (const char* name : {"tau", "J", "phi", "wall_seconds", "cpu_seconds"})
      create_rows(f, name, H5T_NATIVE_DOUBLE, 1, nullptr);
    create_rows(f, "final_state", H5T_NATIVE_DOUBLE, n, nullptr);
    create_rows(f, "u", H5T_NATIVE_DOUBLE, static_cast<hsize_t>(N) * m, nullptr);
    const hid_t st = fixed_string(kStatusWidth), bs = fixed_string(kStartWidth);
    create_rows(f, "status", st, 1, nullptr);
    create_rows(f, "best_start", bs, 1, nullptr);
    H5Tclose(st);
    H5Tclose(bs);
  };
  auto write_data = [n, m, N](hid_t f, const TauResult& r, hsize_t row) {
    auto put_int = [&](const char* name, int v) { append_row(f, name, H5T_NATIVE_INT, row, 1, &v); };
    auto put_double = [&](const char* name, double v) { append_row(f, name, H5T_NATIVE_DOUBLE, row, 1, &v); };
    put_int("round", r.round);
    put_int("intervals", r.intervals);
    put_int("reached", r.reached ? 1 : 0);
    put_int("failed", r.failed ? 1 : 0);
    put_int("stop_reason", static_cast<int>(r.reason));
    put_int("iterations", r.iterations);
    put_int("evaluations", r.evaluations);
    put_double("tau", r.tau);
    put_double("J", r.J);
    put_double("phi", r.phi);
    put_double("wall_seconds", r.wall_seconds);
    put_double("cpu_seconds", r.cpu_seconds);
    std::vector<double> xf(n, std::nan(""));
    if (r.final_state.size() == static_cast<std::size_t>(n)) xf = r.final_state;
    append_row(f, "final_state", H5T_NATIVE_DOUBLE, row, n, xf.data());
    std::vector<double> u(static_cast<std::size_t>(N) * m, std::nan(""));
    if (!r.u.empty()) u = resample_control(r.u, r.intervals, N, m);
    append_row(f, "u", H5T_NATIVE_DOUBLE, row, static_cast<hsize_t>(N) * m, u.data());
    std::vector<char> status(kStatusWidth, '\0'), start(kStartWidth, '\0');
    std::strncpy(status.data(), r.status.c_str(), kStatusWidth - 1);
    std::strncpy(start.data(), r.best_start.c_str(), kStartWidth - 1);
    const hid_t st = fixed_string(kStatusWidth), bs = fixed_string(kStartWidth);
    append_row(f, "status", st, row, 1, status.data());
    append_row(f, "best_start", bs, row, 1, start.data());
    H5Tclose(st);
    H5Tclose(bs);
  };
  file_ = std::make_unique<JournalFile<TauResult>>(path, "task_id", setup, write_data,
                                                   [](const TauResult& r) { return r.id; }, initial);
}

SweepJournal::~SweepJournal() = default;

void SweepJournal::append(const TauResult& r) { file_->append(r); }

void SweepJournal::close() { file_->close(); }

bool SweepJournal::failed() const noexcept { return file_->failed(); }

SweepJournal::Contents SweepJournal::read(const std::string& path) {
  return read_journal(path, "sweep_journal", "sweep journal", [&](hid_t f) {
    Contents c;
    JournalHeader& h = c.header;
    h.spec_text = read_string_attribute(f, "spec");
    h.model = read_string_attribute(f, "model");
    h.strategy = read_string_attribute(f, "strategy");
    h.method = read_string_attribute(f, "method");
    h.full_intervals = static_cast<int>(read_int_attribute(f, "full_intervals"));
    h.num_states = static_cast<int>(read_int_attribute(f, "num_states"));
    h.num_controls = static_cast<int>(read_int_attribute(f, "num_controls"));
    const int n = h.num_states, m = h.num_controls, N = h.full_intervals;
    hsize_t rows = rows_of(f, "task_id");
    for (const char* name : {"round", "intervals", "reached", "failed", "stop_reason", "iterations",
                             "evaluations", "tau", "J", "phi", "wall_seconds", "cpu_seconds",
                             "final_state", "u", "status", "best_start"})
      rows = std::min(rows, rows_of(f, name));
    auto ints = [&](const char* name) { return read_all<int>(f, name, H5T_NATIVE_INT, rows, 1); };
    auto dbls = [&](const char* name, hsize_t w) { return read_all<double>(f, name, H5T_NATIVE_DOUBLE, rows, w); };
    const auto id = ints("task_id"), round = ints("round"), intervals = ints("intervals"),
               reached = ints("reached"), failed = ints("failed"), reason = ints("stop_reason"),
               iterations = ints("iterations"), evaluations = ints("evaluations");
    const auto tau = dbls("tau", 1), J = dbls("J", 1), phi = dbls("phi", 1), wall = dbls("wall_seconds", 1),
               cpu = dbls("cpu_seconds", 1), xf = dbls("final_state", n),
               u = dbls("u", static_cast<hsize_t>(N) * m);
    const auto status = read_strings(f, "status", kStatusWidth, rows);
    const auto start = read_strings(f, "best_start", kStartWidth, rows);
    for (hsize_t i = 0; i < rows; ++i) {
      if (id[i] < 0) break;  // a row whose writing was cut short
      TauResult r;
      r.id = id[i];
      r.round = round[i];
      r.intervals = intervals[i];
      r.reached = reached[i] != 0;
      r.failed = failed[i] != 0;
      r.reason = static_cast<StopReason>(reason[i]);
      r.iterations = iterations[i];
      r.evaluations = evaluations[i];
      r.tau = tau[i];
      r.J = J[i];
      r.phi = phi[i];
      r.wall_seconds = wall[i];
      r.cpu_seconds = cpu[i];
      r.status = std::string(status.data() + i * kStatusWidth);
      r.best_start = std::string(start.data() + i * kStartWidth);
      if (!r.failed) {
        r.final_state.assign(xf.begin() + static_cast<std::ptrdiff_t>(i * n),
                             xf.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
        const std::vector<double> full(u.begin() + static_cast<std::ptrdiff_t>(i * N * m),
                                       u.begin() + static_cast<std::ptrdiff_t>((i + 1) * N * m));
        r.u = resample_control(full, N, r.intervals, m);
      }
      c.tasks.push_back(std::move(r));
    }
    return c;
  });
}

}  // namespace attain::store
