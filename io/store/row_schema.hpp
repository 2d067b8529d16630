// One schema per kind of result row: a table of columns (name, type, shape of
// one row's value, meaning, getter, setter) from which the journal is created,
// appended to and read back, the final results file is written, and `attain
// show` reads — and which is itself written into every file (a `columns`
// dataset beside the columns), so that the plot script and Python users read
// the columns by that table rather than by a copy of it.
//
// The first column is the row's id: the journal writes it last, after the rest
// of the row is flushed, so a row counts once its id is there. Setters run in
// column order and may read what earlier columns have set (the control is
// resampled to the row's own N, which the `intervals` column gave).
#pragma once

#include <hdf5.h>

#include <concepts>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace attain::store {

// kRagged: a variable number of items per row, each of width() doubles (a task's
// trace: one item per iteration). Stored as one flat dataset of every row's items
// and `<name>_offsets` (rows + 1): row i's items are offsets[i] .. offsets[i+1] − 1.
enum class ColumnType { kInt, kDouble, kString, kRagged };
std::string_view to_string(ColumnType t);  // "int", "double", "string", "ragged"

template <class Row>
struct Column {
  std::string name;
  ColumnType type = ColumnType::kDouble;
  std::vector<hsize_t> shape;  // of one row's value: {} a scalar, {n}, {N, m}
  std::string description;
  std::size_t string_width = 0;     // kString: the journal's fixed width in bytes, NUL included
  std::vector<std::string> fields;  // kRagged: the name of each of an item's width() values
  // A column files from before it lack: read_table leaves the row's default when it is missing.
  bool added_later = false;

  std::function<int(const Row&)> get_int;
  std::function<void(Row&, int)> set_int;
  std::function<void(const Row&, double* out)> get_doubles;  // width() values
  std::function<void(Row&, const double* in)> set_doubles;
  std::function<std::string(const Row&)> get_string;
  std::function<void(Row&, const std::string&)> set_string;
  std::function<const std::vector<double>&(const Row&)> get_items;  // kRagged: items × width() values
  std::function<void(Row&, std::vector<double>)> set_items;

  [[nodiscard]] hsize_t width() const {
    hsize_t w = 1;
    for (hsize_t s : shape) w *= s;
    return w;
  }
};

template <class Row>
using Schema = std::vector<Column<Row>>;

template <class Row>
Column<Row> int_column(std::string name, std::string description, std::function<int(const Row&)> get,
                       std::function<void(Row&, int)> set) {
  Column<Row> c;
  c.name = std::move(name);
  c.type = ColumnType::kInt;
  c.description = std::move(description);
  c.get_int = std::move(get);
  c.set_int = std::move(set);
  return c;
}

template <class Row>
Column<Row> double_column(std::string name, std::string description, std::function<double(const Row&)> get,
                          std::function<void(Row&, double)> set) {
  Column<Row> c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.get_doubles = [get = std::move(get)](const Row& r, double* out) { *out = get(r); };
  c.set_doubles = [set = std::move(set)](Row& r, const double* in) { set(r, *in); };
  return c;
}

template <class Row>
Column<Row> array_column(std::string name, std::string description, std::vector<hsize_t> shape,
                         std::function<void(const Row&, double*)> get, std::function<void(Row&, const double*)> set) {
  Column<Row> c;
  c.name = std::move(name);
  c.shape = std::move(shape);
  c.description = std::move(description);
  c.get_doubles = std::move(get);
  c.set_doubles = std::move(set);
  return c;
}

template <class Row>
Column<Row> string_column(std::string name, std::string description, std::size_t width,
                          std::function<std::string(const Row&)> get,
                          std::function<void(Row&, const std::string&)> set) {
  Column<Row> c;
  c.name = std::move(name);
  c.type = ColumnType::kString;
  c.description = std::move(description);
  c.string_width = width;
  c.get_string = std::move(get);
  c.set_string = std::move(set);
  return c;
}

template <class Row>
Column<Row> ragged_column(std::string name, std::string description, std::vector<std::string> fields,
                          std::function<const std::vector<double>&(const Row&)> get,
                          std::function<void(Row&, std::vector<double>)> set) {
  Column<Row> c;
  c.name = std::move(name);
  c.type = ColumnType::kRagged;
  c.shape = {static_cast<hsize_t>(fields.size())};
  c.description = std::move(description);
  c.fields = std::move(fields);
  c.get_items = std::move(get);
  c.set_items = std::move(set);
  return c;
}

// The name of a ragged column's offsets dataset.
inline std::string offsets_name(const std::string& ragged) { return ragged + "_offsets"; }

// A base row's column for a row type derived from it (a parameter sweep's row is
// a sweep's row with its grid point added): the same name, type and meaning.
template <class Derived, class Base>
requires std::derived_from<Derived, Base> Column<Derived> derived_column(const Column<Base>& c) {
  Column<Derived> d;
  d.name = c.name;
  d.type = c.type;
  d.shape = c.shape;
  d.description = c.description;
  d.string_width = c.string_width;
  d.fields = c.fields;
  if (c.get_int) d.get_int = [f = c.get_int](const Derived& r) { return f(r); };
  if (c.set_int) d.set_int = [f = c.set_int](Derived& r, int v) { f(r, v); };
  if (c.get_doubles) d.get_doubles = [f = c.get_doubles](const Derived& r, double* out) { f(r, out); };
  if (c.set_doubles) d.set_doubles = [f = c.set_doubles](Derived& r, const double* in) { f(r, in); };
  if (c.get_string) d.get_string = [f = c.get_string](const Derived& r) { return f(r); };
  if (c.set_string) d.set_string = [f = c.set_string](Derived& r, const std::string& v) { f(r, v); };
  if (c.get_items) d.get_items = [f = c.get_items](const Derived& r) -> const std::vector<double>& { return f(r); };
  if (c.set_items) d.set_items = [f = c.set_items](Derived& r, std::vector<double> v) { f(r, std::move(v)); };
  return d;
}

// What the `columns` dataset holds per column (written and read by h5.cpp).
struct ColumnEntry {
  std::string name;
  std::string type;  // to_string(ColumnType)
  long long width = 1;
  std::string description;
};

template <class Row>
std::vector<ColumnEntry> column_entries(const Schema<Row>& schema) {
  std::vector<ColumnEntry> entries;
  for (const Column<Row>& c : schema)
    entries.push_back({c.name, std::string(to_string(c.type)), static_cast<long long>(c.width()), c.description});
  return entries;
}

}  // namespace attain::store
