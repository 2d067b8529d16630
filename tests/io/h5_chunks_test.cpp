// The results file's large datasets are compressed and checksummed chunk by chunk
// on every thread and handed to HDF5 whole (h5::write): HDF5's own filters must read
// them back exactly, and a damaged chunk must fail its read rather than return
// other numbers.
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"

#include "support/cli_run.hpp"

namespace attain::h5 {
namespace {

std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_chunks", name); }

std::vector<double> random_rows(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> v(n);
  // Mostly bound values, like a control, with some smooth numbers between.
  for (std::size_t i = 0; i < n; ++i) v[i] = (i % 7 == 0) ? d(rng) : (d(rng) > 0 ? 1.0 : -1.0);
  return v;
}

// A dataset's stored chunks, as HDF5 keeps them (compressed, with their checksum), by offset.
std::map<std::vector<hsize_t>, std::vector<unsigned char>> stored_chunks(const H5::DataSet& ds) {
  hsize_t count = 0;
  const H5::DataSpace space = ds.getSpace();
  EXPECT_GE(H5Dget_num_chunks(ds.getId(), space.getId(), &count), 0);
  EXPECT_GT(count, 0u);
  const int rank = space.getSimpleExtentNdims();
  std::map<std::vector<hsize_t>, std::vector<unsigned char>> chunks;
  for (hsize_t i = 0; i < count; ++i) {
    std::vector<hsize_t> offset(static_cast<std::size_t>(rank));
    unsigned mask = 0;
    haddr_t address = 0;
    hsize_t size = 0;
    EXPECT_GE(H5Dget_chunk_info(ds.getId(), space.getId(), i, offset.data(), &mask, &address, &size), 0);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    std::uint32_t filters = 0;
    EXPECT_GE(H5Dread_chunk(ds.getId(), H5P_DEFAULT, offset.data(), &filters, bytes.data()), 0);
    chunks[offset] = std::move(bytes);
  }
  return chunks;
}

struct Shape {
  std::vector<hsize_t> dims;
  hsize_t chunk_rows;
};

TEST(H5Chunks, LargeChunkedDatasetsReadBackExactlyThroughHdf5sOwnFilters) {
  // Whole chunks, a last chunk cut short, one row per chunk, a 1-D array, and one
  // too small for the parallel path (HDF5's own filters write it).
  const std::vector<Shape> shapes = {
      {{74, 1000, 2}, 1}, {{10001, 4}, 4096}, {{333, 50}, 7}, {{70000}, 4096}, {{10, 10}, 3}};
  const std::string path = temp_path("roundtrip.h5");
  std::vector<std::vector<double>> written;
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.openGroup("/");
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      std::size_t n = 1;
      for (hsize_t s : shapes[k].dims) n *= s;
      written.push_back(random_rows(n, static_cast<unsigned>(k)));
      write(g, "d" + std::to_string(k), written.back(), shapes[k].dims, true, shapes[k].chunk_rows);
      // The same rows handed over one at a time (write_rows), as a results file's tables are.
      const std::vector<double>& rows = written.back();
      const std::size_t width = n / shapes[k].dims[0];
      const auto copy_row = [&](hsize_t r, double* out) {
        std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(r * width), width, out);
      };
      write_rows(g, "r" + std::to_string(k), shapes[k].dims, shapes[k].chunk_rows, copy_row);
      // Again from inside a team of two threads, as a sweep writes its file beside its
      // polish: the chunks are compressed by the team's tasks.
      int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
      {
        team = omp_get_num_threads();
        write_rows(g, "t" + std::to_string(k), shapes[k].dims, shapes[k].chunk_rows, copy_row);
      }
      ASSERT_EQ(team, 2) << "the team this variant needs (OMP_THREAD_LIMIT?)";
    }
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  for (std::size_t j = 0; j < 3 * shapes.size(); ++j) {
    const std::size_t k = j % shapes.size();
    const std::string dataset = std::string(1, "drt"[j / shapes.size()]) + std::to_string(k);
    SCOPED_TRACE("dataset " + dataset);
    const H5::DataSet ds = f.openDataSet(dataset);
    const H5::DSetCreatPropList plist = ds.getCreatePlist();
    ASSERT_EQ(plist.getNfilters(), 2);  // deflate, then Fletcher-32
    unsigned flags = 0;
    size_t nelmts = 1, namelen = 16;
    unsigned values[1];
    char name[16];
    unsigned config = 0;
    EXPECT_EQ(plist.getFilter(0, flags, nelmts, values, namelen, name, config), H5Z_FILTER_DEFLATE);
    nelmts = 1;
    EXPECT_EQ(plist.getFilter(1, flags, nelmts, values, namelen, name, config), H5Z_FILTER_FLETCHER32);
    EXPECT_EQ(read_doubles(f.openGroup("/"), dataset), written[k]);
    hsize_t stored = ds.getStorageSize();
    EXPECT_LT(stored, written[k].size() * sizeof(double)) << "the chunks are compressed";
    // Every way stores the same chunks, byte for byte.
    if (dataset[0] != 'd') {
      EXPECT_EQ(stored_chunks(ds), stored_chunks(f.openDataSet("d" + std::to_string(k))));
    }
  }
  std::filesystem::remove(path);
}

// A byte flipped inside a chunk of the stored data: HDF5 refuses the read, and the
// error names the dataset.
TEST(H5Chunks, AFlippedByteInAChunkFailsItsRead) {
  const std::string path = temp_path("flipped.h5");
  const std::vector<double> data = random_rows(74 * 1000 * 2, 5);
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.openGroup("/");
    write(g, "controls", data, {74, 1000, 2}, true, 1);
  }
  haddr_t address = 0;
  hsize_t size = 0;
  {
    H5::H5File f(path, H5F_ACC_RDONLY);
    const H5::DataSet ds = f.openDataSet("controls");
    const hsize_t offset[3] = {40, 0, 0};
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(ds.getId(), offset, &mask, &address, &size), 0);
    EXPECT_EQ(mask, 0u);
    ASSERT_GT(size, 8u);
  }
  {
    std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(address + size / 2));
    char c = 0;
    io.read(&c, 1);
    c = static_cast<char>(c ^ 0x10);
    io.seekp(static_cast<std::streamoff>(address + size / 2));
    io.write(&c, 1);
  }
  H5::Exception::dontPrint();
  H5::H5File f(path, H5F_ACC_RDONLY);
  const H5::Group root = f.openGroup("/");
  try {
    (void)read_doubles(root, "controls");
    ADD_FAILURE() << "a damaged chunk was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dataset 'controls' cannot be read"), std::string::npos) << what;
    EXPECT_NE(what.find("the file is damaged"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace attain::h5
