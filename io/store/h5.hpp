// Thin helpers over the HDF5 C++ API: datasets and attributes of doubles,
// integers and strings. Row-major, as h5py and numpy read them.
#pragma once

#include <H5Cpp.h>

#include <functional>
#include <string>
#include <vector>

namespace attain::h5 {

// Dataset of doubles with the given shape, chunked along the first axis
// (chunk_rows rows per chunk) and deflate-compressed (large arrays), or
// contiguous (compress = false).
void write(H5::Group& g, const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& shape,
           bool compress = false, hsize_t chunk_rows = 1);
void write(H5::Group& g, const std::string& name, const std::vector<int>& data, const std::vector<hsize_t>& shape,
           bool compress = false);
void write(H5::Group& g, const std::string& name, const std::vector<long long>& data, const std::vector<hsize_t>& shape,
           bool compress = false);
void write(H5::Group& g, const std::string& name, const std::vector<std::string>& data);
// A compressed dataset of doubles like write(..., compress = true, chunk_rows),
// whose row r (the product of shape[1:] doubles) fill_row writes to `out`: large
// tables go to their chunks without a copy of the whole table first (a robot
// sweep's controls are 1.2 MB, fresh memory, page-faulted in). fill_row is called
// from several threads at once, so it must only read.
void write_rows(H5::Group& g, const std::string& name, const std::vector<hsize_t>& shape, hsize_t chunk_rows,
                const std::function<void(hsize_t row, double* out)>& fill_row);
// A scalar dataset holding one variable-length string.
void write_scalar(H5::Group& g, const std::string& name, const std::string& text);

// The transfer properties for a write of `elements` elements that HDF5 converts
// (variable-length strings, compound tables), whose memory and file types are at
// most `type_bytes` each. HDF5 1.10 allocates and zeroes conversion and background
// buffers of H5Pset_buffer's size, 1 MiB by default, for every such write however
// small: half of a robot sweep's results file (31 → 15 ms). These are as large as
// the write needs, up to that default.
H5::DSetMemXferPropList conversion_transfer(hsize_t elements, std::size_t type_bytes);

void attribute(H5::H5Object& o, const std::string& name, double v);
void attribute(H5::H5Object& o, const std::string& name, long long v);
void attribute(H5::H5Object& o, const std::string& name, const std::string& v);
void attribute(H5::H5Object& o, const std::string& name, const std::vector<double>& v);
void attribute(H5::H5Object& o, const std::string& name, const std::vector<std::string>& v);

// Attributes back; a missing one reads as "", NaN, 0 or empty.
std::string read_string_attr(const H5::H5Object& o, const std::string& name);
double read_double_attr(const H5::H5Object& o, const std::string& name);
long long read_int_attr(const H5::H5Object& o, const std::string& name);
std::vector<std::string> read_strings_attr(const H5::H5Object& o, const std::string& name);
std::vector<double> read_doubles_attr(const H5::H5Object& o, const std::string& name);

// Whole datasets back, any shape, flattened row-major; InputError naming the
// dataset when it is missing.
std::vector<double> read_doubles(const H5::Group& g, const std::string& name);
std::vector<int> read_ints(const H5::Group& g, const std::string& name);
std::vector<long long> read_llongs(const H5::Group& g, const std::string& name);
std::vector<std::string> read_strings(const H5::Group& g, const std::string& name);
// The first dimension of a dataset: how many rows it holds.
hsize_t rows_of(const H5::Group& g, const std::string& name);

// The operating system's words for the last HDF5 failure on this thread ("No
// space left on device"), read off HDF5's error stack; empty when it holds none.
std::string system_cause();

}  // namespace attain::h5
