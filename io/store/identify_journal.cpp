#include "io/store/identify_journal.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "attain_version.hpp"
#include "io/store/swmr_rows.hpp"

namespace attain::store {

using namespace swmr;

namespace {
constexpr std::size_t kStatusWidth = 512;
}

IdentifyJournal::IdentifyJournal(const std::string& path, const IdentifyJournalHeader& header,
                                 const std::vector<StartResult>& initial)
    : header_(header) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string tmp = path + ".new";
  const hid_t fapl = latest_format_fapl();
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) throw std::runtime_error("cannot create the journal '" + tmp + "'");
  file_ = f;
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
  create_rows(f, "alpha0", H5T_NATIVE_DOUBLE, header.num_parameters, nullptr);
  create_rows(f, "alpha", H5T_NATIVE_DOUBLE, header.num_parameters, nullptr);
  const hid_t st = fixed_string(kStatusWidth);
  create_rows(f, "status", st, 1, nullptr);
  H5Tclose(st);
  check(H5Fstart_swmr_write(f), "starting SWMR mode");
  write_rows(initial);
  check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flushing the journal");
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot move the journal into place at '" + path + "'");
  writer_ = std::make_unique<BackgroundWriter<StartResult>>(
      [this](const std::vector<StartResult>& rows) { write_rows(rows); });
}

IdentifyJournal::~IdentifyJournal() {
  try {
    close();
  } catch (...) {
  }
}

void IdentifyJournal::close() {
  if (writer_) {
    auto writer = std::move(writer_);
    try {
      writer->stop();
    } catch (...) {
      H5Fclose(file_);
      file_ = -1;
      throw;
    }
  }
  if (file_ >= 0) {
    H5Fclose(file_);
    file_ = -1;
  }
}

void IdentifyJournal::append(const StartResult& r) {
  if (writer_) writer_->push(r);
}

void IdentifyJournal::write_rows(const std::vector<StartResult>& rows) {
  if (rows.empty()) return;
  for (std::size_t k = 0; k < rows.size(); ++k) write_data(rows[k], rows_ + k);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
  for (std::size_t k = 0; k < rows.size(); ++k)
    append_row(file_, "start_id", H5T_NATIVE_INT, rows_ + k, 1, &rows[k].id);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
  rows_ += rows.size();
}

void IdentifyJournal::write_data(const StartResult& r, unsigned long long row) {
  const hid_t f = file_;
  const auto q = static_cast<hsize_t>(header_.num_parameters);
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
}

IdentifyJournal::Contents IdentifyJournal::read(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = latest_format_fapl();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) throw InputError("'" + path + "' is not a readable attain identification journal");
  Contents c;
  try {
    if (read_string_attribute(f, "kind") != "identify_journal")
      throw InputError("'" + path + "' is not an attain identification journal");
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
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return c;
}

}  // namespace attain::store
