#include "io/store/identify_journal.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "attain_version.hpp"
#include "io/store/journal_file.hpp"
#include "io/store/swmr_rows.hpp"

namespace attain::store {

using namespace swmr;

namespace {
constexpr std::size_t kStatusWidth = 512;
}

IdentifyJournal::IdentifyJournal(const std::string& path, const IdentifyJournalHeader& header,
                                 const std::vector<StartResult>& initial) {
  const auto q = static_cast<hsize_t>(header.num_parameters);
  auto setup = [&](hid_t f) {
    string_attribute(f, "kind", "identify_journal");
    string_attribute(f, "attain_version", ATTAIN_VERSION);
    string_attribute(f, "spec", header.spec_text);
    string_attribute(f, "model", header.model);
    string_attribute(f, "method", header.method);
    int_attribute(f, "num_parameters", header.num_parameters);
    const int no_start = -1;
    create_rows(f, "start_id", H5T_NATIVE_INT, 1, &no_start);
    for (const char* name : {"failed", "stop_reason", "iterations", "evaluations"})
      create_rows(f, name, H5T_NATIVE_INT, 1, nullptr);
    for (const char* name : {"cost", "wall_seconds", "cpu_seconds"}) create_rows(f, name, H5T_NATIVE_DOUBLE, 1, nullptr);
    create_rows(f, "alpha0", H5T_NATIVE_DOUBLE, q, nullptr);
    create_rows(f, "alpha", H5T_NATIVE_DOUBLE, q, nullptr);
    const hid_t st = fixed_string(kStatusWidth);
    create_rows(f, "status", st, 1, nullptr);
    H5Tclose(st);
  };
  auto write_data = [q](hid_t f, const StartResult& r, hsize_t row) {
    auto put_int = [&](const char* name, int v) { append_row(f, name, H5T_NATIVE_INT, row, 1, &v); };
    auto put_double = [&](const char* name, double v) { append_row(f, name, H5T_NATIVE_DOUBLE, row, 1, &v); };
    put_int("failed", r.failed ? 1 : 0);
    put_int("stop_reason", static_cast<int>(r.reason));
    put_int("iterations", r.iterations);
    put_int("evaluations", r.evaluations);
    put_double("cost", r.cost);
    put_double("wall_seconds", r.wall_seconds);
    put_double("cpu_seconds", r.cpu_seconds);
    std::vector<double> a0(q, std::nan("")), a(q, std::nan(""));
    if (r.alpha0.size() == q) a0 = r.alpha0;
    if (r.alpha.size() == q) a = r.alpha;
    append_row(f, "alpha0", H5T_NATIVE_DOUBLE, row, q, a0.data());
    append_row(f, "alpha", H5T_NATIVE_DOUBLE, row, q, a.data());
    std::vector<char> status(kStatusWidth, '\0');
    std::strncpy(status.data(), r.status.c_str(), kStatusWidth - 1);
    const hid_t st = fixed_string(kStatusWidth);
    append_row(f, "status", st, row, 1, status.data());
    H5Tclose(st);
  };
  file_ = std::make_unique<JournalFile<StartResult>>(path, "start_id", setup, write_data,
                                                     [](const StartResult& r) { return r.id; }, initial);
}

IdentifyJournal::~IdentifyJournal() = default;

void IdentifyJournal::append(const StartResult& r) { file_->append(r); }

void IdentifyJournal::close() { file_->close(); }

bool IdentifyJournal::failed() const noexcept { return file_->failed(); }

IdentifyJournal::Contents IdentifyJournal::read(const std::string& path) {
  return read_journal(path, "identify_journal", "identification journal", [&](hid_t f) {
    Contents c;
    c.header.spec_text = read_string_attribute(f, "spec");
    c.header.model = read_string_attribute(f, "model");
    c.header.method = read_string_attribute(f, "method");
    c.header.num_parameters = static_cast<int>(read_int_attribute(f, "num_parameters"));
    const auto q = static_cast<hsize_t>(c.header.num_parameters);
    hsize_t rows = rows_of(f, "start_id");
    for (const char* name : {"failed", "stop_reason", "iterations", "evaluations", "cost", "wall_seconds",
                             "cpu_seconds", "alpha0", "alpha", "status"})
      rows = std::min(rows, rows_of(f, name));
    auto ints = [&](const char* name) { return read_all<int>(f, name, H5T_NATIVE_INT, rows, 1); };
    auto dbls = [&](const char* name, hsize_t w) { return read_all<double>(f, name, H5T_NATIVE_DOUBLE, rows, w); };
    const auto id = ints("start_id"), failed = ints("failed"), reason = ints("stop_reason"),
               iterations = ints("iterations"), evaluations = ints("evaluations");
    const auto cost = dbls("cost", 1), wall = dbls("wall_seconds", 1), cpu = dbls("cpu_seconds", 1),
               a0 = dbls("alpha0", q), a = dbls("alpha", q);
    const auto status = read_strings(f, "status", kStatusWidth, rows);
    for (hsize_t i = 0; i < rows; ++i) {
      if (id[i] < 0) break;  // a row whose writing was cut short
      StartResult r;
      r.id = id[i];
      r.failed = failed[i] != 0;
      r.reason = static_cast<StopReason>(reason[i]);
      r.iterations = iterations[i];
      r.evaluations = evaluations[i];
      r.cost = cost[i];
      r.wall_seconds = wall[i];
      r.cpu_seconds = cpu[i];
      r.alpha0.assign(a0.begin() + static_cast<std::ptrdiff_t>(i * q), a0.begin() + static_cast<std::ptrdiff_t>((i + 1) * q));
      r.alpha.assign(a.begin() + static_cast<std::ptrdiff_t>(i * q), a.begin() + static_cast<std::ptrdiff_t>((i + 1) * q));
      if (r.failed && std::isnan(r.alpha[0])) r.alpha.clear();
      r.status = std::string(status.data() + i * kStatusWidth);
      c.starts.push_back(std::move(r));
    }
    return c;
  });
}

}  // namespace attain::store
