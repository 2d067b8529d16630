// The journal of a running campaign: OUT.h5.partial, an HDF5 file in SWMR mode
// with one extendible dataset per column of the row schema, to which every
// finished task is appended and flushed by one writer thread. A run killed at any
// moment (kill -9 included) leaves it readable with every row whose id was
// written; `--resume` reads it back. When the run completes, the sorted results
// file OUT.h5 replaces it.
//
// The file is created under a temporary name, given its header, its columns and
// the rows carried over by a resume, and only then moved into place, so that the
// path always holds a valid journal.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "attain_version.hpp"
#include "io/store/background_writer.hpp"
#include "engine/errors.hpp"
#include "io/store/row_schema.hpp"
#include "io/store/seal.hpp"
#include "io/store/swmr_rows.hpp"

namespace attain::store {

// What a journal says of its run besides its rows.
struct JournalHeader {
  std::string kind;  // "sweep_journal" or "identify_journal"
  std::string spec_text;
  std::string model;
  std::vector<std::pair<std::string, std::string>> settings;  // command-line choices a resume must repeat
  std::vector<std::pair<std::string, long long>> sizes;       // what the columns' widths are made of
  // What the run was started from, as given (the spec, or a profile's identification
  // file): for the resume command `attain show` prints. Not compared on resume.
  std::string source = {};

  [[nodiscard]] long long size(const std::string& name) const {
    for (const auto& [k, v] : sizes)
      if (k == name) return v;
    return 0;
  }
};

template <class Row>
class Journal {
 public:
  Journal(const std::string& path, JournalHeader header, Schema<Row> schema, const std::vector<Row>& initial)
      : path_(path), header_(std::move(header)), schema_(std::move(schema)), held_(initial.size()) {
    using namespace swmr;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const std::string tmp = path + ".new";
    const hid_t fapl = latest_format_fapl();
    file_ = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file_ < 0) {
      const std::string cause = h5::system_cause();
      throw IoError("cannot create the journal '" + tmp + "'" + (cause.empty() ? "" : ": " + cause));
    }
    try {
      write_header();
      check(H5Fstart_swmr_write(file_), "starting SWMR mode");
      write_rows(initial);
      check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
      writer_ = std::make_unique<BackgroundWriter<Row>>([this](const std::vector<Row>& rows) { write_rows(rows); });
      if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw IoError("cannot move the journal into place at '" + path + "'");
    } catch (...) {
      writer_.reset();
      H5Fclose(file_);
      file_ = -1;
      std::remove(tmp.c_str());
      throw;
    }
  }
  ~Journal() {
    try {
      close();
    } catch (...) {
      // An explicit close() reports write errors; a destructor during unwinding stays quiet.
    }
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Queues a row for the writer thread, which appends and flushes it with whatever
  // else finished meanwhile. Never throws (it runs inside OpenMP regions).
  void append(const Row& row) noexcept {
    if (writer_) writer_->push(row);
    held_.fetch_add(1, std::memory_order_relaxed);
  }

  // The rows it holds: the initial ones and those appended since (queued or written).
  [[nodiscard]] std::size_t rows() const noexcept { return held_.load(std::memory_order_relaxed); }
  // The rows already in the file, flushed: what a kill now would leave. Any thread.
  [[nodiscard]] std::size_t rows_flushed() const noexcept { return flushed_.load(std::memory_order_acquire); }

  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  // Whether writing has failed (the run may stop early); close() then rethrows. Any thread.
  [[nodiscard]] bool failed() const noexcept { return writer_ && writer_->failed(); }

  // Writes what is queued and closes the file; rethrows a write error.
  void close() {
    std::unique_ptr<BackgroundWriter<Row>> writer = std::move(writer_);
    try {
      if (writer) writer->stop();
    } catch (...) {
      close_file();
      throw;
    }
    if (close_file() < 0) swmr::fail("closing the journal");
  }

  struct Contents {
    JournalHeader header;
    std::vector<Row> rows;  // in the order they finished
    // Rows written but unreadable (a chunk cut off or failing its checksum), and the
    // rows after the first of them: dropped, so that a resume solves them again.
    std::size_t damaged_rows = 0;
    // A dataset of the journal that cannot be opened at all (then no row is kept,
    // and damaged_rows counts the rows it listed).
    std::string unopenable_dataset;
  };

  // Reads a journal left by a finished or killed run. `expected` names its kind,
  // settings and sizes (their values are read from the file); schema_for makes the
  // schema from the sizes read. InputError when `path` is not such a journal.
  static Contents read(const std::string& path, const JournalHeader& expected, const std::string& what,
                       const std::function<Schema<Row>(const JournalHeader&)>& schema_for);

 private:
  void write_header() {
    using namespace swmr;
    string_attribute(file_, "kind", header_.kind);
    string_attribute(file_, "attain_version", ATTAIN_VERSION);
    string_attribute(file_, "spec", header_.spec_text);
    string_attribute(file_, "model", header_.model);
    string_attribute(file_, "source", header_.source);
    for (const auto& [k, v] : header_.settings) string_attribute(file_, k.c_str(), v);
    for (const auto& [k, v] : header_.sizes) int_attribute(file_, k.c_str(), v);
    for (std::size_t c = 0; c < schema_.size(); ++c) {
      const Column<Row>& col = schema_[c];
      const int no_row = -1;  // the id's fill value: a row whose writing was cut short
      switch (col.type) {
        case ColumnType::kInt:
          create_rows(file_, col.name.c_str(), H5T_NATIVE_INT, 1, c == 0 ? &no_row : nullptr);
          break;
        case ColumnType::kDouble:
          create_rows(file_, col.name.c_str(), H5T_NATIVE_DOUBLE, col.width(), nullptr);
          break;
        case ColumnType::kString: {
          const Handle t(fixed_string(col.string_width), H5Tclose);
          create_rows(file_, col.name.c_str(), t.get(), 1, nullptr);
          break;
        }
        case ColumnType::kRagged:
          // The items, and per row how many are its own (counts, not offsets: a
          // row's entry does not depend on the rows before it).
          create_rows(file_, col.name.c_str(), H5T_NATIVE_DOUBLE, col.width(), nullptr, kItemsPerChunk);
          create_rows(file_, count_name(col).c_str(), H5T_NATIVE_INT, 1, nullptr);
          break;
      }
    }
  }

  static constexpr hsize_t kItemsPerChunk = 512;
  static std::string count_name(const Column<Row>& col) { return col.name + "_count"; }

  // Column col of rows, appended at row `first` in one write.
  void write_column(const Column<Row>& col, const std::vector<Row>& rows, hsize_t first) {
    using namespace swmr;
    const hsize_t count = rows.size();
    switch (col.type) {
      case ColumnType::kInt: {
        std::vector<int> v;
        for (const Row& r : rows) v.push_back(col.get_int(r));
        append_rows(file_, col.name.c_str(), H5T_NATIVE_INT, first, count, 1, v.data());
        break;
      }
      case ColumnType::kDouble: {
        const hsize_t w = col.width();
        std::vector<double> v(count * w);
        for (hsize_t k = 0; k < count; ++k) col.get_doubles(rows[k], v.data() + k * w);
        append_rows(file_, col.name.c_str(), H5T_NATIVE_DOUBLE, first, count, w, v.data());
        break;
      }
      case ColumnType::kString: {
        std::vector<char> text(count * col.string_width, '\0');
        for (hsize_t k = 0; k < count; ++k) {
          const std::string s = col.get_string(rows[k]);
          s.copy(text.data() + k * col.string_width, std::min(s.size(), col.string_width - 1));
        }
        const Handle t(fixed_string(col.string_width), H5Tclose);
        append_rows(file_, col.name.c_str(), t.get(), first, count, 1, text.data());
        break;
      }
      case ColumnType::kRagged: {
        const hsize_t w = col.width();
        std::vector<int> counts;
        std::vector<double> items;
        for (const Row& r : rows) {
          const std::vector<double>& v = col.get_items(r);
          counts.push_back(static_cast<int>(v.size() / w));
          items.insert(items.end(), v.begin(), v.end());
        }
        hsize_t& written = items_[col.name];
        if (!items.empty())
          append_rows(file_, col.name.c_str(), H5T_NATIVE_DOUBLE, written, items.size() / w, w, items.data());
        written += items.size() / w;
        append_rows(file_, count_name(col).c_str(), H5T_NATIVE_INT, first, count, 1, counts.data());
        break;
      }
    }
  }

  // Data rows, flush, ids, flush: a row counts once its id is there.
  void write_rows(const std::vector<Row>& rows) {
    using namespace swmr;
    if (rows.empty()) return;
    // HDF5 prints its error stack unless told not to, per thread (Debian's build is
    // thread-safe): this may be the writer thread's first HDF5 call. Errors throw.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    for (std::size_t c = 1; c < schema_.size(); ++c) write_column(schema_[c], rows, rows_);
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
    write_column(schema_.front(), rows, rows_);
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
    rows_ += rows.size();
    flushed_.store(static_cast<std::size_t>(rows_), std::memory_order_release);
  }

  herr_t close_file() {
    const herr_t status = file_ >= 0 ? H5Fclose(file_) : 0;
    file_ = -1;
    return status;
  }

  std::string path_;
  JournalHeader header_;
  Schema<Row> schema_;
  hid_t file_ = -1;
  hsize_t rows_ = 0;                               // written, by the writer thread
  std::atomic<std::size_t> held_;                  // initial + appended (rows())
  std::atomic<std::size_t> flushed_{0};            // written and flushed (rows_flushed())
  std::map<std::string, hsize_t> items_;           // per ragged column, items written
  std::unique_ptr<BackgroundWriter<Row>> writer_;  // last: its thread uses everything above
};

// The `kind` attribute of an attain journal ("sweep_journal", ...), or "" when `path`
// is not an HDF5 file opened as a journal is (a complete results file, another file).
inline std::string journal_kind(const std::string& path) {
  using namespace swmr;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    check_global_heaps(path);  // the latest format checksums metadata, not the global heap
  } catch (const InputError&) {
    return "";
  }
  const hid_t fapl = latest_format_fapl();
  H5Pset_metadata_read_attempts(fapl, 2);  // as Journal::read: a damaged block is told at once
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) return "";
  const Handle file(f, H5Fclose);
  return read_string_attribute(f, "kind");
}

template <class Row>
typename Journal<Row>::Contents Journal<Row>::read(const std::string& path, const JournalHeader& expected,
                                                   const std::string& what,
                                                   const std::function<Schema<Row>(const JournalHeader&)>& schema_for) {
  using namespace swmr;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  check_global_heaps(path);  // the latest format checksums metadata, not the global heap
  const hid_t fapl = latest_format_fapl();
  // An SWMR reader retries a metadata block whose checksum fails 100 times with
  // growing sleeps, waiting for a writer to finish it: minutes on a damaged or
  // cut journal, whose writer is gone. Two tries tell a damaged block at once.
  H5Pset_metadata_read_attempts(fapl, 2);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) throw InputError("'" + path + "' is not a readable attain " + what);
  const Handle file(f, H5Fclose);
  if (const std::string kind = read_string_attribute(f, "kind"); kind != expected.kind)
    throw InputError("'" + path + "' is not an attain " + what +
                     (kind.empty() ? "" : " (it is a " + kind + ": resume it with the spec that made it)"));
  Contents c;
  c.header = expected;
  c.header.spec_text = read_string_attribute(f, "spec");
  c.header.model = read_string_attribute(f, "model");
  c.header.source = read_string_attribute(f, "source");  // "" in a journal from before it was kept
  for (auto& [k, v] : c.header.settings) v = read_string_attribute(f, k.c_str());
  for (auto& [k, v] : c.header.sizes) v = read_int_attribute(f, k.c_str());
  const Schema<Row> schema = schema_for(c.header);
  // Every dataset is opened first. One that cannot be (seen once in 60 kill -9s on a
  // loaded machine, tests/system/kill_stress.py: its object header caught mid-update; or a
  // journal of another attain, with other columns) leaves no row that can be told
  // complete: every one is solved again, as a cut row would be.
  hsize_t listed = 0, rows = 0;
  std::string opening;
  const auto rows_in = [&](const std::string& dataset) {
    opening = dataset;
    return rows_of(f, dataset.c_str());
  };
  try {
    listed = rows = rows_in(schema.front().name);
    for (const Column<Row>& col : schema) {
      rows = std::min(rows, rows_in(col.type == ColumnType::kRagged ? count_name(col) : col.name));
      if (col.type == ColumnType::kRagged) (void)rows_in(col.name);  // its items
    }
  } catch (const InputError&) {
    c.unopenable_dataset = opening;
    c.damaged_rows = listed;
    return c;
  }
  c.rows.resize(rows);
  std::vector<char> row_complete(rows, 1), unreadable(rows, 0);
  for (const Column<Row>& col : schema) {
    const char* name = col.name.c_str();
    switch (col.type) {
      case ColumnType::kInt: {
        const auto v = read_rows<int>(f, name, H5T_NATIVE_INT, rows, 1, unreadable);
        for (hsize_t i = 0; i < rows; ++i) {
          if (&col == &schema.front() && v[i] < 0 && !unreadable[i]) row_complete[i] = 0;
          if (row_complete[i]) col.set_int(c.rows[i], v[i]);
        }
        break;
      }
      case ColumnType::kDouble: {
        const hsize_t w = col.width();
        const auto v = read_rows<double>(f, name, H5T_NATIVE_DOUBLE, rows, w, unreadable);
        for (hsize_t i = 0; i < rows; ++i)
          if (row_complete[i]) col.set_doubles(c.rows[i], v.data() + i * w);
        break;
      }
      case ColumnType::kString: {
        const auto v = read_string_rows(f, name, col.string_width, rows, unreadable);
        for (hsize_t i = 0; i < rows; ++i)
          if (row_complete[i]) {
            const char* text = v.data() + i * col.string_width;
            col.set_string(c.rows[i], std::string(text, strnlen(text, col.string_width)));
          }
        break;
      }
      case ColumnType::kRagged: {
        // Rows are complete in order (the writer appends them so), and so are their items.
        const auto counts = read_rows<int>(f, count_name(col).c_str(), H5T_NATIVE_INT, rows, 1, unreadable);
        hsize_t total = 0, usable = 0;
        while (usable < rows && row_complete[usable] && !unreadable[usable] && counts[usable] >= 0)
          total += counts[usable++];
        const hsize_t w = col.width();
        const hsize_t available = rows_of(f, name);
        while (total > available) total -= counts[--usable];  // items cut short: those rows with them
        // Items that cannot be read: the rows from the first of them on go.
        std::vector<char> item_unreadable(total, 0);
        const auto v = read_rows<double>(f, name, H5T_NATIVE_DOUBLE, total, w, item_unreadable);
        for (hsize_t i = 0, at = 0; i < usable; at += counts[i], ++i)
          if (std::any_of(item_unreadable.begin() + static_cast<std::ptrdiff_t>(at),
                          item_unreadable.begin() + static_cast<std::ptrdiff_t>(at + counts[i]),
                          [](char u) { return u != 0; })) {
            unreadable[i] = 1;
            usable = i;
            break;
          }
        hsize_t at = 0;
        for (hsize_t i = 0; i < rows; ++i) {
          if (i >= usable) {
            row_complete[i] = 0;
            continue;
          }
          const auto n = static_cast<hsize_t>(counts[i]);
          col.set_items(c.rows[i], std::vector<double>(v.begin() + at * w, v.begin() + (at + n) * w));
          at += n;
        }
        break;
      }
    }
  }
  // Rows after the first cut short, or unreadable, are dropped with it (the writer
  // appends in order; a resume solves them again).
  hsize_t complete = 0;
  while (complete < rows && row_complete[complete] && !unreadable[complete]) ++complete;
  for (hsize_t i = complete; i < rows; ++i) c.damaged_rows += unreadable[i] != 0 || row_complete[i] != 0;
  if (std::find(unreadable.begin(), unreadable.end(), 1) == unreadable.end()) c.damaged_rows = 0;
  c.rows.resize(complete);
  return c;
}

}  // namespace attain::store
