// What both journals share: the file is created under a temporary name, given
// its columns and the rows carried over by a resume, and only then moved into
// place (so the path always holds a valid journal); during the run one writer
// thread appends batches of rows, each row counting once its id is written after
// everything else is flushed. The journals say what their columns are.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/store/background_writer.hpp"
#include "io/store/swmr_rows.hpp"

namespace attain::store {

template <class Row>
class JournalFile {
 public:
  using Setup = std::function<void(hid_t file)>;  // attributes and columns (the id column included)
  using WriteData = std::function<void(hid_t file, const Row& row, hsize_t index)>;  // all but the id
  using IdOf = std::function<int(const Row& row)>;

  JournalFile(const std::string& path, std::string id_column, const Setup& setup, WriteData write_data, IdOf id_of,
              const std::vector<Row>& initial)
      : id_column_(std::move(id_column)), write_data_(std::move(write_data)), id_of_(std::move(id_of)) {
    using namespace swmr;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const std::string tmp = path + ".new";
    const hid_t fapl = latest_format_fapl();
    file_ = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file_ < 0) {
      const std::string cause = h5::system_cause();
      throw std::runtime_error("cannot create the journal '" + tmp + "'" + (cause.empty() ? "" : ": " + cause));
    }
    try {
      setup(file_);
      check(H5Fstart_swmr_write(file_), "starting SWMR mode");
      write_rows(initial);
      check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
      writer_ = std::make_unique<BackgroundWriter<Row>>([this](const std::vector<Row>& rows) { write_rows(rows); });
      if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw std::runtime_error("cannot move the journal into place at '" + path + "'");
    } catch (...) {
      writer_.reset();
      H5Fclose(file_);
      file_ = -1;
      std::remove(tmp.c_str());
      throw;
    }
  }
  ~JournalFile() {
    try {
      close();
    } catch (...) {
      // An explicit close() reports write errors; a destructor during unwinding stays quiet.
    }
  }
  JournalFile(const JournalFile&) = delete;
  JournalFile& operator=(const JournalFile&) = delete;

  // Queues a row for the writer thread; never throws (it runs inside OpenMP regions).
  void append(const Row& row) noexcept {
    if (writer_) writer_->push(row);
  }

  // Whether writing has failed; close() then rethrows the error. Any thread.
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

 private:
  void write_rows(const std::vector<Row>& rows) {
    using namespace swmr;
    if (rows.empty()) return;
    // HDF5 prints its error stack unless told not to, per thread (Debian's build is
    // thread-safe): this may be the writer thread's first HDF5 call. Errors throw.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    for (std::size_t k = 0; k < rows.size(); ++k) write_data_(file_, rows[k], rows_ + k);
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const int id = id_of_(rows[k]);
      append_row(file_, id_column_.c_str(), H5T_NATIVE_INT, rows_ + k, 1, &id);
    }
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the journal");
    rows_ += rows.size();
  }

  herr_t close_file() {
    const herr_t status = file_ >= 0 ? H5Fclose(file_) : 0;
    file_ = -1;
    return status;
  }

  std::string id_column_;
  WriteData write_data_;
  IdOf id_of_;
  hid_t file_ = -1;
  hsize_t rows_ = 0;
  std::unique_ptr<BackgroundWriter<Row>> writer_;  // last: its thread uses everything above
};

// Opens a journal that a run left, for reading, checks its kind, and returns
// read(file); the file is closed however read ends.
template <class Read>
auto read_journal(const std::string& path, const char* kind, const std::string& what, Read&& read) {
  using namespace swmr;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = latest_format_fapl();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) throw InputError("'" + path + "' is not a readable attain " + what);
  try {
    if (read_string_attribute(f, "kind") != kind) throw InputError("'" + path + "' is not an attain " + what);
    auto contents = read(f);
    H5Fclose(f);
    return contents;
  } catch (...) {
    H5Fclose(f);
    throw;
  }
}

}  // namespace attain::store
