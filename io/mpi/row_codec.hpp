// Result rows as bytes, by their row schema: what a worker rank sends back to
// rank 0. The schema that writes the journal and the file also carries the
// messages, so nothing here lists a row's columns again.
#pragma once

#include <string>
#include <vector>

#include "io/store/row_schema.hpp"
#include "sweeps/campaign/bytes.hpp"

namespace attain::mpi {

template <class Row>
std::string pack_rows(const store::Schema<Row>& schema, const std::vector<Row>& rows) {
  campaign::ByteWriter w;
  w.i64(static_cast<std::int64_t>(rows.size()));
  for (const Row& row : rows)
    for (const store::Column<Row>& c : schema) switch (c.type) {
        case store::ColumnType::kInt:
          w.i64(c.get_int(row));
          break;
        case store::ColumnType::kDouble: {
          std::vector<double> v(c.width());
          c.get_doubles(row, v.data());
          w.f64s(v);
          break;
        }
        case store::ColumnType::kString:
          w.str(c.get_string(row));
          break;
        case store::ColumnType::kRagged:
          w.f64s(c.get_items(row));
          break;
      }
  return w.take();
}

template <class Row>
std::vector<Row> unpack_rows(const store::Schema<Row>& schema, const std::string& bytes) {
  campaign::ByteReader r(bytes);
  std::vector<Row> rows(static_cast<std::size_t>(r.i64()));
  for (Row& row : rows)
    for (const store::Column<Row>& c : schema) switch (c.type) {
        case store::ColumnType::kInt:
          c.set_int(row, static_cast<int>(r.i64()));
          break;
        case store::ColumnType::kDouble: {
          const std::vector<double> v = r.f64s();
          ATTAIN_ASSERT(v.size() == c.width(), "a row message has a column of the wrong width");
          c.set_doubles(row, v.data());
          break;
        }
        case store::ColumnType::kString:
          c.set_string(row, r.str());
          break;
        case store::ColumnType::kRagged: {
          std::vector<double> v = r.f64s();
          ATTAIN_ASSERT(v.size() % c.width() == 0, "a row message has a ragged column of the wrong width");
          c.set_items(row, std::move(v));
          break;
        }
      }
  ATTAIN_ASSERT(r.done(), "a row message has bytes left over");
  return rows;
}

}  // namespace attain::mpi
