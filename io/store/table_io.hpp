// A schema's rows in a results file (HDF5 C++ API): one dataset per column,
// row-major, (rows,) for a scalar, (rows, shape...) otherwise, strings of
// variable length; and the `columns` dataset that describes them.
#pragma once

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"
#include "io/store/row_schema.hpp"

namespace attain::store {

// A compound table (name, type, width, description) of entries, as `dataset` of g:
// the `columns` of a table, the `attributes` of a group (attribute_schema.hpp).
void write_entries(H5::Group& g, const std::string& dataset, const std::vector<ColumnEntry>& entries);
std::vector<ColumnEntry> read_entries(const H5::Group& g, const std::string& dataset);  // empty when absent
// The `columns` dataset: a compound table (name, type, width, description), one entry per column.
void write_column_entries(H5::Group& g, const std::vector<ColumnEntry>& entries);
std::vector<ColumnEntry> read_column_entries(const H5::Group& g);  // empty when the group has none

inline constexpr hsize_t kChunkBytes = 16 * 1024;

// About what a table holds uncompressed (a string counted as 64 bytes): the scale
// of the results file it goes into (create_results_file).
template <class Row>
std::uintmax_t raw_bytes(const Schema<Row>& schema, const std::vector<Row>& rows) {
  std::uintmax_t bytes = 0;
  for (const Column<Row>& c : schema) {
    switch (c.type) {
      case ColumnType::kInt:
        bytes += rows.size() * sizeof(int);
        break;
      case ColumnType::kDouble:
        bytes += rows.size() * c.width() * sizeof(double);
        break;
      case ColumnType::kString:
        bytes += rows.size() * 64;
        break;
      case ColumnType::kRagged:
        for (const Row& r : rows) bytes += c.get_items(r).size() * sizeof(double) + sizeof(long long);
        break;
    }
  }
  return bytes;
}

template <class Row>
void write_table(H5::Group& g, const Schema<Row>& schema, const std::vector<Row>& rows,
                 std::vector<ColumnEntry> extra_entries = {}) {
  const auto T = static_cast<hsize_t>(rows.size());
  for (const Column<Row>& c : schema) {
    switch (c.type) {
      case ColumnType::kInt: {
        std::vector<int> v;
        for (const Row& r : rows) v.push_back(c.get_int(r));
        h5::write(g, c.name, v, {T});
        break;
      }
      case ColumnType::kDouble: {
        const hsize_t w = c.width();
        std::vector<hsize_t> shape{T};
        shape.insert(shape.end(), c.shape.begin(), c.shape.end());
        if (c.shape.empty()) {  // one number per row: contiguous
          std::vector<double> v(static_cast<std::size_t>(T));
          for (hsize_t i = 0; i < T; ++i) c.get_doubles(rows[i], v.data() + i);
          h5::write(g, c.name, v, shape);
          break;
        }
        // Arrays compressed in chunks of whole rows, of about 16 KiB: a row of a
        // sweep's controls is a chunk of its own (read one task at a time), while a
        // start's 5 estimates share a chunk with 400 others (a chunk per 40-byte
        // row cost more to write and store than the row itself).
        const hsize_t rows_per_chunk = w == 0 ? 1 : std::max<hsize_t>(1, kChunkBytes / (w * sizeof(double)));
        h5::write_rows(g, c.name, shape, rows_per_chunk, [&](hsize_t i, double* out) { c.get_doubles(rows[i], out); });
        break;
      }
      case ColumnType::kString: {
        std::vector<std::string> v;
        for (const Row& r : rows) v.push_back(c.get_string(r));
        h5::write(g, c.name, v);
        break;
      }
      case ColumnType::kRagged: {
        const hsize_t w = c.width();
        std::vector<long long> offsets{0};
        std::vector<double> items;
        for (const Row& r : rows) {
          const std::vector<double>& v = c.get_items(r);
          ATTAIN_ASSERT(v.size() % w == 0, "a ragged column's items are of its width");
          items.insert(items.end(), v.begin(), v.end());
          offsets.push_back(static_cast<long long>(items.size() / w));
        }
        // Many small items: chunks of thousands, not one row's.
        h5::write(g, c.name, items, {items.size() / w, w}, true, 4096);
        H5::DataSet ds = g.openDataSet(c.name);
        h5::attribute(ds, "fields", c.fields);
        h5::write(g, offsets_name(c.name), offsets, {T + 1});
        break;
      }
    }
  }
  std::vector<ColumnEntry> entries = column_entries(schema);
  entries.insert(entries.end(), extra_entries.begin(), extra_entries.end());
  write_column_entries(g, entries);
}

// A ragged column's items into rows; a file without the column (written before
// it existed) leaves them empty.
template <class Row>
void read_ragged(const H5::Group& g, const Column<Row>& c, std::vector<Row>& rows) {
  const std::string offsets_dataset = offsets_name(c.name);
  if (!g.nameExists(c.name) && !g.nameExists(offsets_dataset)) return;
  const std::vector<long long> offsets = h5::read_llongs(g, offsets_dataset);
  const std::vector<double> v = h5::read_doubles(g, c.name);
  const std::size_t w = c.width();
  const auto inconsistent = [&](const std::string& why) {
    return InputError("the results file is inconsistent: '" + offsets_dataset + "' " + why);
  };
  if (offsets.size() != rows.size() + 1)
    throw inconsistent("has " + std::to_string(offsets.size()) + " entries for " + std::to_string(rows.size()) +
                       " rows (rows + 1 expected)");
  if (offsets.front() != 0 || static_cast<std::size_t>(offsets.back()) * w != v.size())
    throw inconsistent("does not span '" + c.name + "' (" + std::to_string(v.size()) + " values of width " +
                       std::to_string(w) + ")");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (offsets[i + 1] < offsets[i]) throw inconsistent("decreases at row " + std::to_string(i));
    c.set_items(rows[i], std::vector<double>(v.begin() + offsets[i] * static_cast<long long>(w),
                                             v.begin() + offsets[i + 1] * static_cast<long long>(w)));
  }
}

// The rows back; InputError when a column is missing, of another width, or of
// another length than the first.
template <class Row>
std::vector<Row> read_table(const H5::Group& g, const Schema<Row>& schema) {
  if (schema.empty()) return {};
  const hsize_t T = h5::rows_of(g, schema.front().name);
  std::vector<Row> rows(T);
  for (const Column<Row>& c : schema) {
    if (c.added_later && !g.nameExists(c.name)) continue;
    if (c.type == ColumnType::kRagged) {
      read_ragged(g, c, rows);
      continue;
    }
    if (h5::rows_of(g, c.name) != T)
      throw InputError("the results file is inconsistent: '" + c.name + "' has " +
                       std::to_string(h5::rows_of(g, c.name)) + " rows, '" + schema.front().name + "' " +
                       std::to_string(T));
    switch (c.type) {
      case ColumnType::kInt: {
        const std::vector<int> v = h5::read_ints(g, c.name);
        if (v.size() != T)
          throw InputError("the results file is inconsistent: '" + c.name + "' is not one value per row");
        for (hsize_t i = 0; i < T; ++i) c.set_int(rows[i], v[i]);
        break;
      }
      case ColumnType::kDouble: {
        const hsize_t w = c.width();
        const std::vector<double> v = h5::read_doubles(g, c.name);
        if (v.size() != T * w)
          throw InputError("the results file is inconsistent: '" + c.name + "' holds " + std::to_string(v.size()) +
                           " values for " + std::to_string(T) + " rows of " + std::to_string(w));
        for (hsize_t i = 0; i < T; ++i) c.set_doubles(rows[i], v.data() + i * w);
        break;
      }
      case ColumnType::kString: {
        const std::vector<std::string> v = h5::read_strings(g, c.name);
        if (v.size() != T)
          throw InputError("the results file is inconsistent: '" + c.name + "' is not one text per row");
        for (hsize_t i = 0; i < T; ++i) c.set_string(rows[i], v[i]);
        break;
      }
      case ColumnType::kRagged:
        break;  // read above
    }
  }
  return rows;
}

}  // namespace attain::store
