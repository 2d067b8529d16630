#include "io/store/attribute_schema.hpp"

#include "io/store/table_io.hpp"

namespace attain::store {

const char* to_string(AttributeType type) {
  switch (type) {
    case AttributeType::kDouble:
      return "double";
    case AttributeType::kInt:
      return "int";
    case AttributeType::kString:
      return "string";
    case AttributeType::kDoubles:
      return "doubles";
    case AttributeType::kStrings:
      return "strings";
  }
  return "?";
}

void write_attribute_value(H5::H5Object& o, const std::string& name, const AttributeValue& v) {
  std::visit([&](const auto& value) { h5::attribute(o, name, value); }, v);
}

bool read_attribute_value(const H5::H5Object& o, const std::string& name, AttributeType type, AttributeValue& v) {
  if (!o.attrExists(name)) return false;
  switch (type) {
    case AttributeType::kDouble:
      v = h5::read_double_attr(o, name);
      break;
    case AttributeType::kInt:
      v = h5::read_int_attr(o, name);
      break;
    case AttributeType::kString:
      v = h5::read_string_attr(o, name);
      break;
    case AttributeType::kDoubles:
      v = h5::read_doubles_attr(o, name);
      break;
    case AttributeType::kStrings:
      v = h5::read_strings_attr(o, name);
      break;
  }
  return true;
}

void write_attribute_entries(H5::Group& g, const std::vector<ColumnEntry>& entries) {
  write_entries(g, "attributes", entries);
}

}  // namespace attain::store
