#include "io/store/h5.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <stdexcept>

#include <omp.h>
#include <zlib.h>

#include "engine/errors.hpp"

namespace attain::h5 {

namespace {

// Deflate level of the results file's chunked datasets: 1 compresses a sweep's
// controls (mostly bound values) almost as well as 4 in half the time.
constexpr int kDeflateLevel = 1;
// Below this many bytes HDF5's own filter is as quick as compressing in parallel.
constexpr std::size_t kParallelDeflateBytes = 64 * 1024;

// Compresses and checksums the chunks of a dataset chunked along its first axis
// on every thread and hands HDF5 the finished chunks (H5Dwrite_chunk): what
// HDF5's deflate and Fletcher-32 filters would store (a zlib stream and its
// checksum per chunk), so every reader verifies and decompresses it as usual. Writing a results file is then not held
// up by one core's zlib (a robot sweep's 74 controls: 11 ms → 4 ms). HDF5's Fletcher-32 (H5Z_FILTER_FLETCHER32): sums
// of big-endian 16-bit words from 0, folded every 360 words, an odd last byte as the high half of a word; stored after
// the chunk little-endian. HDF5 verifies it on every read.
std::uint32_t fletcher32(const unsigned char* data, std::size_t bytes) {
  std::uint32_t sum1 = 0, sum2 = 0;
  for (std::size_t words = bytes / 2; words > 0;) {
    const std::size_t block = std::min<std::size_t>(words, 360);
    words -= block;
    for (std::size_t i = 0; i < block; ++i, data += 2) {
      sum1 += (static_cast<std::uint32_t>(data[0]) << 8) | data[1];
      sum2 += sum1;
    }
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  if (bytes % 2 != 0) {
    sum1 += static_cast<std::uint32_t>(data[0]) << 8;
    sum2 += sum1;
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  sum1 = (sum1 & 0xffff) + (sum1 >> 16);
  sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  return (sum2 << 16) | sum1;
}

// Copies rows [first, first + count) of a dataset into `out` (row_bytes each).
using RowCopier = std::function<void(hsize_t first, hsize_t count, unsigned char* out)>;

void write_rows_deflated(const H5::DataSet& ds, const RowCopier& copy_rows, hsize_t rows, std::size_t row_bytes,
                         hsize_t chunk_rows, std::size_t rank) {
  const std::size_t chunks = static_cast<std::size_t>((rows + chunk_rows - 1) / chunk_rows);
  const std::size_t chunk_bytes = static_cast<std::size_t>(chunk_rows) * row_bytes;
  std::vector<std::vector<unsigned char>> packed(chunks);
  std::vector<int> status(chunks, Z_OK);
  std::vector<std::exception_ptr> failed(chunks);  // nothing may leave an OpenMP region
  const auto pack = [&](std::size_t k, std::vector<unsigned char>& chunk) {
    // A chunk is stored whole: the last one's rows past the end hold the fill value 0.
    const hsize_t first = static_cast<hsize_t>(k) * chunk_rows;
    const hsize_t count = std::min(chunk_rows, rows - first);
    try {
      chunk.resize(chunk_bytes);
      copy_rows(first, count, chunk.data());
      std::fill(chunk.begin() + static_cast<std::ptrdiff_t>(count * row_bytes), chunk.end(), 0);
      uLongf size = compressBound(static_cast<uLong>(chunk_bytes));
      packed[k].resize(size);
      status[k] = compress2(packed[k].data(), &size, chunk.data(), static_cast<uLong>(chunk_bytes), kDeflateLevel);
      // The pipeline is deflate, then Fletcher-32 over the compressed bytes.
      const std::uint32_t sum = fletcher32(packed[k].data(), size);
      packed[k].resize(size + 4);
      for (int b = 0; b < 4; ++b) packed[k][size + b] = static_cast<unsigned char>(sum >> (8 * b));
    } catch (...) {
      failed[k] = std::current_exception();
    }
  };
  if (omp_in_parallel()) {
    // Inside a team (a sweep writes its file while the polish runs as a task beside
    // it), a nested region would have one thread: the chunks are tasks instead, and a
    // thread of the team that is done with its own work joins in.
    // A few tasks per thread, not one per chunk: libgomp runs a taskloop of more than
    // 64 tasks per thread on the encountering thread alone.
    const int threads = omp_get_num_threads();
    const auto tasks =
        static_cast<std::ptrdiff_t>(std::clamp<std::size_t>(chunks, 1, 4 * static_cast<std::size_t>(threads)));
    std::vector<std::vector<unsigned char>> buffers(static_cast<std::size_t>(threads));
#pragma omp taskloop num_tasks(tasks) default(shared)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(chunks); ++k)
      pack(static_cast<std::size_t>(k),
           buffers[static_cast<std::size_t>(omp_get_thread_num())]);  // a tied task stays on its thread
  } else {
#pragma omp parallel
    {
      std::vector<unsigned char> chunk;  // one per thread, reused chunk after chunk
#pragma omp for schedule(dynamic)
      for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(chunks); ++k) pack(static_cast<std::size_t>(k), chunk);
    }
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  std::vector<hsize_t> offset(rank, 0);
  for (std::size_t k = 0; k < chunks; ++k) {
    if (status[k] != Z_OK)
      throw IoError("zlib could not compress chunk " + std::to_string(k) + " of dataset '" + ds.getObjName() +
                    "' (zlib status " + std::to_string(status[k]) + ")");
    offset[0] = static_cast<hsize_t>(k) * chunk_rows;
    if (H5Dwrite_chunk(ds.getId(), H5P_DEFAULT, 0, offset.data(), packed[k].size(), packed[k].data()) < 0) {
      const std::string cause = system_cause();  // a full disk, a vanished file
      throw IoError("HDF5 could not write chunk " + std::to_string(k) + " of dataset '" + ds.getObjName() + "'" +
                    (cause.empty() ? "" : ": " + cause));
    }
  }
}

// The creation properties of a compressed dataset of `shape`, chunk_rows rows per chunk.
H5::DSetCreatPropList compressed_rows(const std::vector<hsize_t>& shape, hsize_t chunk_rows) {
  H5::DSetCreatPropList plist;
  std::vector<hsize_t> chunk = shape;
  // One row (one task) per chunk, by default: a reader pulls single tasks cheaply.
  chunk[0] = std::clamp<hsize_t>(chunk_rows, 1, shape[0]);
  for (std::size_t i = 1; i < chunk.size(); ++i) chunk[i] = std::max<hsize_t>(1, chunk[i]);
  plist.setChunk(static_cast<int>(chunk.size()), chunk.data());
  plist.setDeflate(kDeflateLevel);
  plist.setFletcher32();  // a damaged chunk fails its read instead of returning wrong numbers
  return plist;
}

template <class T>
void write_array(H5::Group& g, const std::string& name, const T* data, const std::vector<hsize_t>& shape,
                 const H5::PredType& type, bool compress, hsize_t chunk_rows = 1) {
  H5::DataSpace space(static_cast<int>(shape.size()), shape.data());
  hsize_t total = 1;
  for (hsize_t s : shape) total *= s;
  if (compress && total > 0) {
    const H5::DSetCreatPropList plist = compressed_rows(shape, chunk_rows);
    const std::size_t row_bytes = static_cast<std::size_t>(total / shape[0]) * sizeof(T);
    const std::size_t total_bytes = static_cast<std::size_t>(total) * sizeof(T);
    H5::DataSet ds = g.createDataSet(name, type, space, plist);
    const hsize_t per_chunk = std::clamp<hsize_t>(chunk_rows, 1, shape[0]);  // as compressed_rows chunks it
    if (total_bytes >= kParallelDeflateBytes && per_chunk < shape[0] && row_bytes > 0) {
      const auto* bytes = reinterpret_cast<const unsigned char*>(data);
      const auto copy = [&](hsize_t first, hsize_t count, unsigned char* out) {
        std::memcpy(out, bytes + first * row_bytes, count * row_bytes);
      };
      write_rows_deflated(ds, copy, shape[0], row_bytes, per_chunk, shape.size());
    } else {
      ds.write(data, type);
    }
    return;
  }
  H5::DataSet ds = g.createDataSet(name, type, space);
  if (total > 0) ds.write(data, type);
}

H5::StrType vlen_string() { return H5::StrType(H5::PredType::C_S1, H5T_VARIABLE); }

}  // namespace

void write(H5::Group& g, const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& shape,
           bool compress, hsize_t chunk_rows) {
  write_array(g, name, data.data(), shape, H5::PredType::NATIVE_DOUBLE, compress, chunk_rows);
}

void write(H5::Group& g, const std::string& name, const std::vector<long long>& data, const std::vector<hsize_t>& shape,
           bool compress) {
  write_array(g, name, data.data(), shape, H5::PredType::NATIVE_LLONG, compress);
}

void write(H5::Group& g, const std::string& name, const std::vector<int>& data, const std::vector<hsize_t>& shape,
           bool compress) {
  write_array(g, name, data.data(), shape, H5::PredType::NATIVE_INT, compress);
}

void write_rows(H5::Group& g, const std::string& name, const std::vector<hsize_t>& shape, hsize_t chunk_rows,
                const std::function<void(hsize_t row, double* out)>& fill_row) {
  ATTAIN_ASSERT(!shape.empty(), "write_rows writes rows: its shape starts with their number");
  hsize_t width = 1;
  for (std::size_t i = 1; i < shape.size(); ++i) width *= shape[i];
  const hsize_t rows = shape[0];
  const std::size_t row_bytes = static_cast<std::size_t>(width) * sizeof(double);
  const hsize_t per_chunk = std::clamp<hsize_t>(chunk_rows, 1, std::max<hsize_t>(rows, 1));
  if (rows == 0 || width == 0 || rows * row_bytes < kParallelDeflateBytes || per_chunk >= rows) {
    std::vector<double> v(static_cast<std::size_t>(rows * width));  // small: one buffer
    for (hsize_t r = 0; r < rows; ++r) fill_row(r, v.data() + r * width);
    write(g, name, v, shape, true, chunk_rows);
    return;
  }
  H5::DataSpace space(static_cast<int>(shape.size()), shape.data());
  H5::DataSet ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space, compressed_rows(shape, chunk_rows));
  write_rows_deflated(
      ds,
      [&](hsize_t first, hsize_t count, unsigned char* out) {
        for (hsize_t r = 0; r < count; ++r) fill_row(first + r, reinterpret_cast<double*>(out + r * row_bytes));
      },
      rows, row_bytes, per_chunk, shape.size());
}

H5::DSetMemXferPropList conversion_transfer(hsize_t elements, std::size_t type_bytes) {
  // HDF5 sizes its strips by the types as stored, which can be larger than what
  // H5Tget_size says (a variable-length string: 8 bytes in memory, 16 on file), and
  // fails a write whose buffer holds no element: 4x the size, and at least 4 KiB.
  constexpr hsize_t kFloor = 4 << 10, kHdf5Default = 1 << 20;
  const hsize_t bytes = std::max<hsize_t>(elements, 1) * 4 * std::max<std::size_t>(type_bytes, 8);
  H5::DSetMemXferPropList transfer;
  transfer.setBuffer(static_cast<std::size_t>(std::clamp(bytes, kFloor, kHdf5Default)), nullptr, nullptr);
  return transfer;
}

void write(H5::Group& g, const std::string& name, const std::vector<std::string>& data) {
  const hsize_t n = data.size();
  H5::DataSpace space(1, &n);
  const H5::StrType type = vlen_string();
  H5::DataSet ds = g.createDataSet(name, type, space);
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  if (n > 0)
    ds.write(ptrs.data(), type, H5::DataSpace::ALL, H5::DataSpace::ALL,
             conversion_transfer(n, std::max(type.getSize(), ds.getDataType().getSize())));
}

void write_scalar(H5::Group& g, const std::string& name, const std::string& text) {
  const H5::StrType type = vlen_string();
  H5::DataSet ds = g.createDataSet(name, type, H5::DataSpace(H5S_SCALAR));
  const char* p = text.c_str();
  ds.write(&p, type, H5::DataSpace::ALL, H5::DataSpace::ALL,
           conversion_transfer(1, std::max(type.getSize(), ds.getDataType().getSize())));
}

void attribute(H5::H5Object& o, const std::string& name, double v) {
  o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_DOUBLE, &v);
}

void attribute(H5::H5Object& o, const std::string& name, long long v) {
  o.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_LLONG, &v);
}

void attribute(H5::H5Object& o, const std::string& name, const std::string& v) {
  o.createAttribute(name, vlen_string(), H5::DataSpace(H5S_SCALAR)).write(vlen_string(), v);
}

void attribute(H5::H5Object& o, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  H5::DataSpace space(1, &n);
  auto a = o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, space);
  if (n > 0) a.write(H5::PredType::NATIVE_DOUBLE, v.data());
}

void attribute(H5::H5Object& o, const std::string& name, const std::vector<std::string>& v) {
  const hsize_t n = v.size();
  H5::DataSpace space(1, &n);
  auto a = o.createAttribute(name, vlen_string(), space);
  std::vector<const char*> ptrs;
  for (const auto& s : v) ptrs.push_back(s.c_str());
  if (n > 0) a.write(vlen_string(), ptrs.data());
}

// Attributes back; a missing one reads as "", NaN, 0 or empty.
std::string read_string_attr(const H5::H5Object& o, const std::string& name) {
  if (!o.attrExists(name)) return "";
  H5::Attribute a = o.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

double read_double_attr(const H5::H5Object& o, const std::string& name) {
  if (!o.attrExists(name)) return std::nan("");
  double v = 0;
  o.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

long long read_int_attr(const H5::H5Object& o, const std::string& name) {
  long long v = 0;
  if (o.attrExists(name)) o.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
  return v;
}

std::vector<std::string> read_strings_attr(const H5::H5Object& o, const std::string& name) {
  if (!o.attrExists(name)) return {};
  H5::Attribute a = o.openAttribute(name);
  const hssize_t n = a.getSpace().getSimpleExtentNpoints();
  std::vector<char*> p(n);
  H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
  a.read(st, p.data());
  std::vector<std::string> out;
  for (char* c : p) {
    out.emplace_back(c != nullptr ? c : "");
    H5free_memory(c);  // HDF5 allocated each variable-length string
  }
  return out;
}

std::vector<double> read_doubles_attr(const H5::H5Object& o, const std::string& name) {
  if (!o.attrExists(name)) return {};
  H5::Attribute a = o.openAttribute(name);
  std::vector<double> v(static_cast<std::size_t>(a.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) a.read(H5::PredType::NATIVE_DOUBLE, v.data());
  return v;
}

namespace {

H5::DataSet open_dataset(const H5::Group& g, const std::string& name) {
  if (!g.nameExists(name)) throw attain::InputError("the results file has no dataset '" + name + "'");
  return g.openDataSet(name);
}

// The innermost message of HDF5's error stack ("data error detected by Fletcher32
// checksum", "inflate() failed"): what went wrong, below the calls that passed it on.
std::string innermost_error() {
  std::string last;
  auto visit = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    auto& first = *static_cast<std::string*>(data);  // upward: the innermost comes first
    if (first.empty() && e->desc != nullptr && *e->desc != '\0') first = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &last);
  return last;
}

// A dataset read whole; a chunk whose checksum or compressed stream does not
// check out is an InputError naming the dataset, not a bare HDF5 exception.
template <class T>
void read_whole(const H5::DataSet& ds, const std::string& name, T* out, const H5::DataType& type) {
  try {
    ds.read(out, type);
  } catch (const H5::Exception&) {
    const std::string why = innermost_error();
    throw attain::InputError("dataset '" + name + "' cannot be read: " + (why.empty() ? "HDF5 read failed" : why) +
                             " (the file is damaged)");
  }
}

}  // namespace

std::vector<double> read_doubles(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = open_dataset(g, name);
  std::vector<double> v(ds.getSpace().getSimpleExtentNpoints());
  if (!v.empty()) read_whole(ds, name, v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

std::vector<int> read_ints(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = open_dataset(g, name);
  std::vector<int> v(ds.getSpace().getSimpleExtentNpoints());
  if (!v.empty()) read_whole(ds, name, v.data(), H5::PredType::NATIVE_INT);
  return v;
}

std::vector<long long> read_llongs(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = open_dataset(g, name);
  std::vector<long long> v(ds.getSpace().getSimpleExtentNpoints());
  if (!v.empty()) read_whole(ds, name, v.data(), H5::PredType::NATIVE_LLONG);
  return v;
}

std::vector<std::string> read_strings(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = open_dataset(g, name);
  const hssize_t n = ds.getSpace().getSimpleExtentNpoints();
  std::vector<char*> p(n, nullptr);
  if (n > 0) ds.read(p.data(), vlen_string());
  std::vector<std::string> out;
  for (char* c : p) {
    out.emplace_back(c != nullptr ? c : "");
    H5free_memory(c);  // HDF5 allocated each variable-length string
  }
  return out;
}

hsize_t rows_of(const H5::Group& g, const std::string& name) {
  H5::DataSpace space = open_dataset(g, name).getSpace();
  const int rank = space.getSimpleExtentNdims();
  if (rank < 1) return 1;
  std::vector<hsize_t> dims(rank);
  space.getSimpleExtentDims(dims.data());
  return dims[0];
}

std::string system_cause() {
  // The low-level write or open records errno's text in its description as
  // "... error message = 'No space left on device', ...".
  std::string cause;
  auto visit = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    static constexpr const char* kKey = "error message = '";
    if (e->desc != nullptr) {
      const char* at = std::strstr(e->desc, kKey);
      if (at != nullptr) {
        at += std::strlen(kKey);
        const char* end = std::strchr(at, '\'');
        if (end != nullptr) *static_cast<std::string*>(data) = std::string(at, end);
      }
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, visit, &cause);
  return cause;
}

}  // namespace attain::h5
