// A results file's seal (io/store/seal.hpp): written once the file is complete,
// checked before HDF5 parses a byte. Every single flipped bit, anywhere in the
// file, must be reported; an intact file, a file of an earlier attain and a file
// read with --ignore-checksum must not be.
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"

#include "support/cli_run.hpp"

namespace attain::store {
namespace {

std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_seal", name); }

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A small file with what a results file has: variable-length strings (the global
// heap, which HDF5 does not checksum), attributes, a compressed dataset.
void write_small_results_file(const std::string& path, bool sealed) {
  H5::Exception::dontPrint();
  {
    H5::H5File f(path, H5F_ACC_TRUNC, sealed ? sealed_file_properties() : H5::FileCreatPropList::DEFAULT);
    H5::Group root = f.openGroup("/");
    h5::attribute(root, "kind", std::string("sweep"));
    h5::attribute(root, "spec", std::string("[model]\nname = \"double_integrator\"\n"));
    H5::Group g = f.createGroup("/sweep");
    h5::write(g, "status", std::vector<std::string>{"converged", "max_iterations", "converged"});
    std::vector<double> phi(300);
    for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = 1.0 / static_cast<double>(i + 1);
    h5::write(g, "phi", phi, {100, 3}, true, 10);
  }
  if (sealed) seal_results_file(path);
}

TEST(Seal, AnIntactFileChecksOutAndHdf5StillReadsIt) {
  const std::string path = temp_path("intact.h5");
  write_small_results_file(path, true);
  EXPECT_EQ(verify_results_file(path), SealState::kSealed);
  EXPECT_EQ(read_bytes(path).rfind("attain results file seal 1\nbytes ", 0), 0u);
  H5::H5File f(path, H5F_ACC_RDONLY);  // the user block is HDF5's own: any reader skips it
  EXPECT_EQ(h5::read_string_attr(f.openGroup("/"), "kind"), "sweep");
  std::filesystem::remove(path);
}

TEST(Seal, EveryFlippedBitAnywhereIsReportedDamaged) {
  const std::string path = temp_path("flipped.h5"), bad = temp_path("flipped_bad.h5");
  write_small_results_file(path, true);
  const std::string bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), kSealBytes);
  std::mt19937 rng(5);
  int missed = 0;
  // Every byte once (a random bit of it): the seal, its zero padding, HDF5's
  // superblock, object headers, the global heap, the compressed chunks.
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (rng() % 8)));
    write_bytes(bad, flipped);
    try {
      verify_results_file(bad);
      ++missed;
      ADD_FAILURE() << "a bit flipped at byte " << at << " of " << bytes.size() << " passed the seal";
    } catch (const InputError& e) {
      if (std::string(e.what()).find("is damaged") == std::string::npos) ADD_FAILURE() << e.what();
    }
    if (missed > 5) break;
  }
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
}

TEST(Seal, ACutFileAndAChangedFileSaySoAndIgnoreChecksumReadsTheChangedOne) {
  const std::string path = temp_path("changed.h5");
  write_small_results_file(path, true);
  const std::string bytes = read_bytes(path);
  write_bytes(path, bytes.substr(0, bytes.size() - 100));
  try {
    verify_results_file(path);
    ADD_FAILURE() << "a cut file passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut short"), std::string::npos) << e.what();
  }
  write_bytes(path, bytes);
  {
    H5::H5File f(path, H5F_ACC_RDWR);  // a user adds an attribute with HDF5 (or h5py)
    h5::attribute(f, "note", std::string("checked by hand"));
  }
  try {
    verify_results_file(path);
    ADD_FAILURE() << "a changed file passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--ignore-checksum"), std::string::npos) << e.what();
  }
  EXPECT_EQ(verify_results_file(path, true), SealState::kSealed);
  std::filesystem::remove(path);
}

TEST(Seal, AFileWithoutAUserBlockIsUnsealedAndCannotBeSealed) {
  const std::string path = temp_path("unsealed.h5");
  write_small_results_file(path, false);
  EXPECT_EQ(verify_results_file(path), SealState::kUnsealed);  // an earlier attain's file is read as before
  EXPECT_THROW(seal_results_file(path), std::runtime_error);
  EXPECT_EQ(verify_results_file(path), SealState::kUnsealed);  // and left as it was
  std::filesystem::remove(path);
}

// A global heap collection HDF5 1.10 would loop on (its free-space object of size 0) or
// read past (an object larger than what is left of the collection): refused before HDF5
// reads it, sealed or not, --ignore-checksum too; the intact file's heaps pass.
TEST(Seal, AGlobalHeapThatDoesNotTileItsCollectionIsRefusedBeforeHdf5ReadsIt) {
  const std::string path = temp_path("heap.h5");
  write_small_results_file(path, false);
  std::string bytes = read_bytes(path);
  EXPECT_NO_THROW(check_global_heaps(path));
  const std::size_t gcol = bytes.find("GCOL");
  ASSERT_NE(gcol, std::string::npos) << "the strings' global heap collection is not where HDF5 1.10 puts it";
  // The first object: index (2 bytes), references (2), reserved (4), size (8), after the
  // collection's 16-byte header. Its size set to 2^40 bytes, then the collection's end
  // moved onto it with index 0 and size 0 (the free-space object HDF5 never steps over).
  const auto set_u64 = [](std::string& b, std::size_t at, std::uint64_t v) {
    for (int k = 0; k < 8; ++k) b[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
  };
  std::string past = bytes;
  set_u64(past, gcol + 16 + 8, std::uint64_t{1} << 40);
  write_bytes(path, past);
  EXPECT_THROW(check_global_heaps(path), InputError);
  EXPECT_THROW(verify_results_file(path), InputError);
  std::string loop = bytes;
  loop[gcol + 16] = 0;
  loop[gcol + 17] = 0;
  set_u64(loop, gcol + 16 + 8, 0);
  write_bytes(path, loop);
  try {
    verify_results_file(path, true);
    ADD_FAILURE() << "a heap HDF5 loops on passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is damaged: its global heap collection at byte " + std::to_string(gcol)),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// create_results_file: a small file is built in memory and is on disk, whole, once
// flushed and closed; a large one (raw data of 1 GiB and more) is written as it
// goes. Either way it seals and reads back, variable-length strings of any count
// too (their writes get a conversion buffer of their own size).
TEST(Seal, AResultsFileBuiltInMemoryOrOnDiskReadsBackWhole) {
  H5::Exception::dontPrint();
  std::vector<std::string> many;
  for (int i = 0; i < 5000; ++i) many.push_back("status " + std::string(static_cast<std::size_t>(i % 97), 'x'));
  for (const std::uintmax_t raw_bytes : {std::uintmax_t{1000}, std::uintmax_t{1} << 30}) {
    SCOPED_TRACE("raw_bytes " + std::to_string(raw_bytes));
    const std::string path = temp_path("created.h5");
    {
      H5::H5File f = create_results_file(path, raw_bytes);
      EXPECT_EQ(f.getAccessPlist().getDriver() == H5FD_CORE, raw_bytes < (std::uintmax_t{1} << 30));
      H5::Group g = f.createGroup("/sweep");
      h5::write(g, "one", std::vector<std::string>{"ok: cost_change"});
      h5::write(g, "many", many);
      h5::write_scalar(g, "spec", "[model]\nname = \"budworm\"\n");
      f.flush(H5F_SCOPE_GLOBAL);
      f.close();
    }
    seal_results_file(path);
    EXPECT_EQ(verify_results_file(path), SealState::kSealed);
    H5::H5File f(path, H5F_ACC_RDONLY);
    const H5::Group g = f.openGroup("/sweep");
    EXPECT_EQ(h5::read_strings(g, "one"), std::vector<std::string>{"ok: cost_change"});
    EXPECT_EQ(h5::read_strings(g, "many"), many);
    std::string spec;
    g.openDataSet("spec").read(spec, H5::StrType(H5::PredType::C_S1, H5T_VARIABLE));
    EXPECT_EQ(spec, "[model]\nname = \"budworm\"\n");
    std::filesystem::remove(path);
  }
}

}  // namespace
}  // namespace attain::store
