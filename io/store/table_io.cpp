#include "io/store/table_io.hpp"

#include <hdf5.h>

#include <cstddef>

namespace attain::store {

std::string_view to_string(ColumnType t) {
  switch (t) {
    case ColumnType::kInt:
      return "int";
    case ColumnType::kDouble:
      return "double";
    case ColumnType::kString:
      return "string";
    case ColumnType::kRagged:
      return "ragged";
  }
  return "unknown";
}

namespace {

struct EntryRecord {
  char* name;
  char* type;
  int width;
  char* description;
};

// The compound type of one `columns` entry, in memory and in the file alike.
hid_t entry_type() {
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, H5T_VARIABLE);
  H5Tset_cset(str, H5T_CSET_UTF8);
  const hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(EntryRecord));
  H5Tinsert(t, "name", offsetof(EntryRecord, name), str);
  H5Tinsert(t, "type", offsetof(EntryRecord, type), str);
  H5Tinsert(t, "width", offsetof(EntryRecord, width), H5T_NATIVE_INT);
  H5Tinsert(t, "description", offsetof(EntryRecord, description), str);
  H5Tclose(str);
  return t;
}

}  // namespace

void write_entries(H5::Group& g, const std::string& dataset, const std::vector<ColumnEntry>& entries) {
  std::vector<EntryRecord> records;
  for (const ColumnEntry& e : entries)
    records.push_back({const_cast<char*>(e.name.c_str()), const_cast<char*>(e.type.c_str()), static_cast<int>(e.width),
                       const_cast<char*>(e.description.c_str())});
  const hsize_t n = records.size();
  const hid_t type = entry_type();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(g.getId(), dataset.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t status = 0;
  if (ds >= 0 && n > 0) {
    const hid_t file_type = H5Dget_type(ds);
    const H5::DSetMemXferPropList transfer =
        h5::conversion_transfer(n, std::max(H5Tget_size(type), H5Tget_size(file_type)));
    H5Tclose(file_type);
    status = H5Dwrite(ds, type, H5S_ALL, H5S_ALL, transfer.getId(), records.data());
  }
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  H5Tclose(type);
  if (ds < 0 || status < 0) throw H5::GroupIException("write_entries", "cannot write the " + dataset + " table");
}

std::vector<ColumnEntry> read_entries(const H5::Group& g, const std::string& dataset) {
  if (!g.nameExists(dataset)) return {};
  const hid_t ds = H5Dopen2(g.getId(), dataset.c_str(), H5P_DEFAULT);
  if (ds < 0) return {};
  const hid_t space = H5Dget_space(ds);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<EntryRecord> records(n > 0 ? n : 0);
  const hid_t type = entry_type();
  std::vector<ColumnEntry> entries;
  if (n > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, records.data()) >= 0) {
    for (const EntryRecord& r : records)
      entries.push_back({r.name ? r.name : "", r.type ? r.type : "", r.width, r.description ? r.description : ""});
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, records.data());
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  return entries;
}

void write_column_entries(H5::Group& g, const std::vector<ColumnEntry>& entries) {
  write_entries(g, "columns", entries);
}

std::vector<ColumnEntry> read_column_entries(const H5::Group& g) { return read_entries(g, "columns"); }

}  // namespace attain::store
