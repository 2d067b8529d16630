#include "io/store/seal.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/errors.hpp"
#include "io/store/h5.hpp"

namespace attain::store {
namespace {

// A text a person can read with `head -c 512 FILE`: a version line, then the numbers.
constexpr char kMagic[] = "attain results file seal 1\n";
constexpr char kIfYouChangedIt[] = "; if you changed the file yourself, --ignore-checksum reads it anyway";
constexpr unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct Content {
  unsigned long long bytes = 0;  // the whole file's length
  unsigned long crc = 0;         // CRC-32 of the bytes after the seal
};

// Length and CRC-32 of what follows the seal, read in blocks.
Content checksum_after_seal(std::FILE* f) {
  Content c;
  if (std::fseek(f, static_cast<long>(kSealBytes), SEEK_SET) != 0) return c;
  c.crc = crc32_z(0L, Z_NULL, 0);
  // 64 KiB: a fresh 1 MiB buffer cost more in page faults than the read (2.5 ms in a VM).
  std::vector<unsigned char> block(std::size_t{1} << 16);
  std::size_t got = 0;
  while ((got = std::fread(block.data(), 1, block.size(), f)) > 0) c.crc = crc32_z(c.crc, block.data(), got);
  if (std::fseek(f, 0, SEEK_END) == 0) c.bytes = static_cast<unsigned long long>(std::ftell(f));
  return c;
}

std::string seal_text(const Content& c) {
  char text[kSealBytes] = {};
  std::snprintf(text, sizeof text, "%sbytes %llu\ncrc32 %08lx\n", kMagic, c.bytes, c.crc);
  return std::string(text, sizeof text);
}

}  // namespace

H5::FileCreatPropList sealed_file_properties() {
  H5::FileCreatPropList p;
  p.setUserblock(kSealBytes);
  return p;
}

H5::H5File create_results_file(const std::string& path, std::uintmax_t raw_bytes) {
  constexpr std::uintmax_t kInMemoryBelow = std::uintmax_t{1} << 30;
  constexpr std::size_t kTrackedPageBytes = 64 << 10;
  H5::FileAccPropList access;
  if (raw_bytes < kInMemoryBelow) {
    // The image grows by this much at a time: a sixteenth of the estimate, 1 to 16
    // MiB, is few reallocations. A flush writes only the pages written since the last
    // one. Without write tracking each flush wrote the image whole, rounded up to the
    // increment: the create's flush wrote 1 MiB of zeros (2 ms of a robot sweep's
    // results file), and the close wrote it all over again.
    const std::uintmax_t increment =
        std::clamp<std::uintmax_t>(raw_bytes / 16, std::uintmax_t{1} << 20, std::uintmax_t{16} << 20);
    access.setCore(static_cast<std::size_t>(increment), true);
    if (H5Pset_core_write_tracking(access.getId(), true, kTrackedPageBytes) < 0)
      throw IoError("HDF5 refused write tracking for the results file '" + path + "'");
  }
  // close() closes the file for real, with whatever objects the writer still holds
  // open in it, so that its last writes (the core driver's truncation to the file's
  // end) report a failure there and not in a destructor that can only print it.
  access.setFcloseDegree(H5F_CLOSE_STRONG);
  const H5::FileCreatPropList create = sealed_file_properties();
  try {
    return H5::H5File(path, H5F_ACC_TRUNC, create, access);
  } catch (const H5::Exception&) {
    // The cause is read here: the next HDF5 call (closing the property lists) clears it.
    const std::string cause = h5::system_cause();
    throw IoError("cannot create the results file '" + path + "'" + (cause.empty() ? "" : ": " + cause));
  }
}

void seal_results_file(const std::string& path) {
  File f(std::fopen(path.c_str(), "r+b"));
  if (!f) throw IoError("cannot reopen '" + path + "' to seal it: " + std::strerror(errno));
  unsigned char head[sizeof kHdf5Signature] = {};
  if (std::fread(head, 1, sizeof head, f.get()) != sizeof head || std::memcmp(head, kHdf5Signature, sizeof head) == 0)
    throw IoError("'" + path + "' has no user block for its seal (created without sealed_file_properties)");
  const std::string text = seal_text(checksum_after_seal(f.get()));
  if (std::fseek(f.get(), 0, SEEK_SET) != 0 || std::fwrite(text.data(), 1, text.size(), f.get()) != text.size() ||
      std::fflush(f.get()) != 0)
    throw IoError("cannot write the seal of '" + path + "': " + std::strerror(errno));
}

SealState verify_results_file(const std::string& path, bool ignore_checksum) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  std::array<char, kSealBytes + sizeof kHdf5Signature> head{};
  const std::size_t got = std::fread(head.data(), 1, head.size(), f.get());
  const auto hdf5_at = [&](std::size_t at) {
    return got >= at + sizeof kHdf5Signature &&
           std::memcmp(head.data() + at, kHdf5Signature, sizeof kHdf5Signature) == 0;
  };
  const std::string damaged = "'" + path + "' is damaged: ";
  if (got >= sizeof kMagic - 1 && std::memcmp(head.data(), kMagic, sizeof kMagic - 1) == 0) {
    Content stored;
    // The seal is exactly what seal_text writes, to its last zero byte.
    if (got < kSealBytes ||
        std::sscanf(head.data() + sizeof kMagic - 1, "bytes %llu\ncrc32 %lx\n", &stored.bytes, &stored.crc) != 2 ||
        seal_text(stored) != std::string(head.data(), kSealBytes))
      throw InputError(damaged + "its seal (the first " + std::to_string(kSealBytes) + " bytes) is unreadable");
    if (ignore_checksum) return SealState::kSealed;
    const Content now = checksum_after_seal(f.get());
    if (now.bytes != stored.bytes)
      throw InputError(damaged + "attain wrote " + std::to_string(stored.bytes) + " bytes, it has " +
                       std::to_string(now.bytes) + " (cut short, or changed since)" + kIfYouChangedIt);
    if (now.crc != stored.crc) {
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, "CRC-32 %08lx, attain wrote %08lx", now.crc, stored.crc);
      throw InputError(damaged + "its contents do not match its checksum (" + numbers + ")" + kIfYouChangedIt);
    }
    return SealState::kSealed;
  }
  if (hdf5_at(0)) return SealState::kUnsealed;
  if (hdf5_at(kSealBytes))
    throw InputError(damaged + "its seal (the first " + std::to_string(kSealBytes) + " bytes) is unreadable");
  return SealState::kUnsealed;  // not HDF5 at all: the caller's open says so
}

}  // namespace attain::store
