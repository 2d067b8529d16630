// The attributes of one group of a results file, declared once — name, type,
// description, and how each is got from (and put back into) the object the group
// describes — as the row schema declares a table's columns. write_attributes
// writes them and the group's `attributes` table (beside `columns`: name, type,
// width, description); read_attributes reads them back into the object, so a
// reader never spells an attribute's name. A group's attributes are written
// through its schema only: h5::attribute is not called on it elsewhere.
#pragma once

#include <H5Cpp.h>

#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"
#include "io/store/row_schema.hpp"

namespace attain::store {

enum class AttributeType { kDouble, kInt, kString, kDoubles, kStrings };
const char* to_string(AttributeType type);

using AttributeValue = std::variant<double, long long, std::string, std::vector<double>, std::vector<std::string>>;

template <class T>
struct Attribute {
  std::string name;
  AttributeType type;
  std::string description;
  std::function<AttributeValue(const T&)> get;
  std::function<void(T&, const AttributeValue&)> set;
  // Written only when this holds (empty: always). A reader leaves the object's value
  // as it is when the attribute is absent.
  std::function<bool(const T&)> present = {};
};

template <class T>
using AttributeSchema = std::vector<Attribute<T>>;

// Attributes from members (bool members are stored as the integers 0 and 1, int
// members as 64-bit integers), or from a getter and setter of the value type.
template <class T>
Attribute<T> attr(std::string name, std::string description, double T::*m) {
  return {std::move(name), AttributeType::kDouble, std::move(description),
          [m](const T& t) { return AttributeValue(t.*m); },
          [m](T& t, const AttributeValue& v) { t.*m = std::get<double>(v); }};
}
template <class T>
Attribute<T> attr(std::string name, std::string description, int T::*m) {
  return {std::move(name), AttributeType::kInt, std::move(description),
          [m](const T& t) { return AttributeValue(static_cast<long long>(t.*m)); },
          [m](T& t, const AttributeValue& v) { t.*m = static_cast<int>(std::get<long long>(v)); }};
}
template <class T>
Attribute<T> attr(std::string name, std::string description, bool T::*m) {
  return {std::move(name), AttributeType::kInt, std::move(description),
          [m](const T& t) { return AttributeValue(static_cast<long long>(t.*m ? 1 : 0)); },
          [m](T& t, const AttributeValue& v) { t.*m = std::get<long long>(v) != 0; }};
}
template <class T>
Attribute<T> attr(std::string name, std::string description, std::string T::*m) {
  return {std::move(name), AttributeType::kString, std::move(description),
          [m](const T& t) { return AttributeValue(t.*m); },
          [m](T& t, const AttributeValue& v) { t.*m = std::get<std::string>(v); }};
}
template <class T>
Attribute<T> attr(std::string name, std::string description, std::vector<double> T::*m) {
  return {std::move(name), AttributeType::kDoubles, std::move(description),
          [m](const T& t) { return AttributeValue(t.*m); },
          [m](T& t, const AttributeValue& v) { t.*m = std::get<std::vector<double>>(v); }};
}
template <class T>
Attribute<T> attr(std::string name, std::string description, std::vector<std::string> T::*m) {
  return {std::move(name), AttributeType::kStrings, std::move(description),
          [m](const T& t) { return AttributeValue(t.*m); },
          [m](T& t, const AttributeValue& v) { t.*m = std::get<std::vector<std::string>>(v); }};
}

// The same, written only when `present` holds.
template <class T, class Present>
Attribute<T> when(Attribute<T> a, Present present) {
  a.present = std::move(present);
  return a;
}

// An attribute of Inner, the member `member` of Outer, as an attribute of Outer: a
// struct nested in another whose attributes are written on the same group.
template <class Outer, class Inner>
Attribute<Outer> nested(const Attribute<Inner>& a, Inner Outer::*member) {
  Attribute<Outer> o{a.name, a.type, a.description, [get = a.get, member](const Outer& x) { return get(x.*member); },
                     [set = a.set, member](Outer& x, const AttributeValue& v) { set(x.*member, v); }};
  if (a.present) o.present = [present = a.present, member](const Outer& x) { return present(x.*member); };
  return o;
}

// The `attributes` table's entries: name, type, width (1, or -1: as many as it holds), description.
template <class T>
std::vector<ColumnEntry> attribute_entries(const AttributeSchema<T>& schema) {
  std::vector<ColumnEntry> entries;
  for (const Attribute<T>& a : schema) {
    const bool scalar =
        a.type == AttributeType::kDouble || a.type == AttributeType::kInt || a.type == AttributeType::kString;
    entries.push_back({a.name, to_string(a.type), scalar ? 1 : -1, a.description});
  }
  return entries;
}

void write_attribute_value(H5::H5Object& o, const std::string& name, const AttributeValue& v);
// nullopt-like: false when the attribute is missing (the value is then left alone).
bool read_attribute_value(const H5::H5Object& o, const std::string& name, AttributeType type, AttributeValue& v);
// The `attributes` table of a group (a compound dataset like `columns`).
void write_attribute_entries(H5::Group& g, const std::vector<ColumnEntry>& entries);

// t's attributes on `o`, in the schema's order.
template <class T>
void write_attributes_only(H5::H5Object& o, const AttributeSchema<T>& schema, const T& t) {
  for (const Attribute<T>& a : schema) {
    if (a.present && !a.present(t)) continue;
    const AttributeValue v = a.get(t);
    ATTAIN_ASSERT(v.index() == static_cast<std::size_t>(a.type), "attribute '" + a.name + "' of another type");
    write_attribute_value(o, a.name, v);
  }
}

// t's attributes on the group g and its `attributes` table; with_table false: the
// attributes alone (the root, whose table lists what several schemas write there).
template <class T>
void write_attributes(H5::Group& g, const AttributeSchema<T>& schema, const T& t, bool with_table = true) {
  write_attributes_only(g, schema, t);
  if (with_table) write_attribute_entries(g, attribute_entries(schema));
}

// The attributes of `o` into t (those missing leave t's values as they are).
template <class T>
void read_attributes(const H5::H5Object& o, const AttributeSchema<T>& schema, T& t) {
  for (const Attribute<T>& a : schema) {
    AttributeValue v;
    if (read_attribute_value(o, a.name, a.type, v)) a.set(t, v);
  }
}

}  // namespace attain::store
