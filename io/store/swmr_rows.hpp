// Helpers for the journals: HDF5 files in SWMR mode made of extendible tables,
// one row appended (and flushed) per finished task. The C API, for H5Fstart_swmr_write
// and fixed-width strings (variable-length data is not SWMR-safe).
#pragma once

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"

namespace attain::store::swmr {

// The cause must be read at once: the next HDF5 API call clears the error stack.
[[noreturn]] inline void fail(const char* what, std::string cause = h5::system_cause()) {
  throw IoError(std::string("HDF5 error while ") + what + (cause.empty() ? "" : ": " + cause));
}
inline void check(herr_t status, const char* what) {
  if (status < 0) fail(what);
}
inline void check_id(hid_t id, const char* what) {
  if (id < 0) fail(what);
}

// Closes an HDF5 C handle when it goes out of scope, also when a check throws, so
// that a failed write leaves no object open (which would keep the file open).
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { release(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  // Closes now and returns the close's status (where cached data is written).
  herr_t release() {
    herr_t status = 0;
    if (id_ >= 0) status = close_(id_);
    id_ = -1;
    return status;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline hid_t fixed_string(std::size_t width) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, width);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

inline void string_attribute(hid_t obj, const char* name, const std::string& value) {
  const Handle t(fixed_string(value.size() + 1), H5Tclose);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(H5Acreate2(obj, name, t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check_id(a.get(), "creating an attribute");
  check(H5Awrite(a.get(), t.get(), value.c_str()), "writing an attribute");
}

inline std::string read_string_attribute(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tis_variable_str(t) > 0) {
    char* s = nullptr;
    const hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    if (H5Aread(a, mt, &s) >= 0 && s) out = s;
    H5free_memory(s);
    H5Tclose(mt);
  } else {
    std::vector<char> buf(H5Tget_size(t) + 1, '\0');
    H5Aread(a, t, buf.data());
    out = buf.data();
  }
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

inline void int_attribute(hid_t obj, const char* name, long long v) {
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(H5Acreate2(obj, name, H5T_NATIVE_LLONG, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check_id(a.get(), "creating an attribute");
  check(H5Awrite(a.get(), H5T_NATIVE_LLONG, &v), "writing an attribute");
}

inline long long read_int_attribute(hid_t obj, const char* name) {
  long long v = 0;
  if (H5Aexists(obj, name) <= 0) return 0;
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, &v);
  H5Aclose(a);
  return v;
}

// An extendible dataset of rows of `width` elements of `type`, chunk_rows rows per chunk.
inline void create_rows(hid_t file, const char* name, hid_t type, hsize_t width, const void* fill,
                        hsize_t chunk_rows = 1) {
  const int rank = width > 1 ? 2 : 1;
  hsize_t dims[2] = {0, width}, maxdims[2] = {H5S_UNLIMITED, width}, chunk[2] = {chunk_rows, width};
  const Handle space(H5Screate_simple(rank, dims, maxdims), H5Sclose);
  const Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(plist.get(), rank, chunk);
  // A row of a control is mostly bound values: deflate keeps a long sweep's journal
  // a fraction of its raw size (SWMR appends compressed chunks as any others).
  // Not a ragged column's items (chunk_rows > 1): appended a few at a time, their last
  // chunk is rewritten by every batch, and a compressed one would move each time and
  // leave the old space behind (measured: a 0.3 MB trace took 3.5 MB of journal).
  if (width > 64 && chunk_rows == 1) H5Pset_deflate(plist.get(), 1);
  // Every chunk checksummed: a damaged row fails its read (and is recomputed by a
  // resume) instead of being taken for a result.
  H5Pset_fletcher32(plist.get());
  if (fill != nullptr) H5Pset_fill_value(plist.get(), type, fill);
  const Handle ds(H5Dcreate2(file, name, type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT), H5Dclose);
  check_id(ds.get(), "creating a journal dataset");
}

// Rows first_row .. first_row + count − 1 of a journal dataset, in one write.
inline void append_rows(hid_t file, const char* name, hid_t type, hsize_t first_row, hsize_t count, hsize_t width,
                        const void* data) {
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  check_id(ds.get(), "opening a journal dataset");
  const int rank = width > 1 ? 2 : 1;
  hsize_t dims[2] = {first_row + count, width};
  check(H5Dset_extent(ds.get(), dims), "extending a journal dataset");
  const Handle fspace(H5Dget_space(ds.get()), H5Sclose);
  hsize_t start[2] = {first_row, 0}, counts[2] = {count, width};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, counts, nullptr);
  const Handle mspace(H5Screate_simple(rank, counts, nullptr), H5Sclose);
  if (H5Dwrite(ds.get(), type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) fail("writing a journal row");
  // Closing writes the dataset's cached chunks: on a full disk this is where it fails.
  if (ds.release() < 0) fail("writing a journal row");
}

inline hsize_t rows_of(hid_t file, const char* name) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  if (ds < 0) throw InputError(std::string("the journal has no dataset '") + name + "'");
  const hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(ds);
  return dims[0];
}

// Rows [0, rows) of a column (width values each; `stride` elements of T per row in
// memory, width by default), except that a row HDF5 cannot read — its chunk cut
// off by a truncated file, or failing its checksum or its decompression — is set in
// `unreadable` (and left zero) instead of failing the whole read. The column is
// read in one piece when it is intact; row by row only after that failed.
template <class T>
std::vector<T> read_rows(hid_t file, const char* name, hid_t type, hsize_t rows, hsize_t width,
                         std::vector<char>& unreadable, std::size_t stride = 0) {
  if (stride == 0) stride = width;
  std::vector<T> v(rows * stride);
  if (rows == 0) return v;
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  if (ds < 0) {
    std::fill(unreadable.begin(), unreadable.begin() + static_cast<std::ptrdiff_t>(rows), 1);
    return v;
  }
  const Handle dataset(ds, H5Dclose);
  const Handle fspace(H5Dget_space(ds), H5Sclose);
  const int rank = width > 1 ? 2 : 1;
  auto read = [&](hsize_t first, hsize_t count_rows) {
    hsize_t start[2] = {first, 0}, count[2] = {count_rows, width};
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    const Handle mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
    return H5Dread(ds, type, mspace.get(), fspace.get(), H5P_DEFAULT, v.data() + first * stride) >= 0;
  };
  if (read(0, rows)) return v;
  for (hsize_t i = 0; i < rows; ++i)
    if (!read(i, 1)) unreadable[i] = 1;
  return v;
}

// Fixed-width strings of a 1-D dataset, `width` bytes each, as read_rows reads a
// column; one '\0' more at the end.
inline std::vector<char> read_string_rows(hid_t file, const char* name, std::size_t width, hsize_t rows,
                                          std::vector<char>& unreadable) {
  const Handle type(fixed_string(width), H5Tclose);
  std::vector<char> v = read_rows<char>(file, name, type.get(), rows, 1, unreadable, width);
  v.push_back('\0');
  return v;
}

inline hid_t latest_format_fapl() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  return fapl;
}

}  // namespace attain::store::swmr
