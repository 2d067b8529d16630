#include "io/store/seal.hpp"

#include <sys/stat.h>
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

// HDF5's sizes of a global heap collection (H5HGpkg.h): headers aligned to 8 bytes.
constexpr std::uint64_t align8(std::uint64_t x) { return (x + 7) / 8 * 8; }

std::uint64_t decode_le(const unsigned char* p, unsigned bytes) {
  std::uint64_t v = 0;
  for (unsigned k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return v;
}

// The superblock's "size of lengths" (bytes of a length field: 2, 4 or 8), or 0 when
// the file has no superblock HDF5 would find (at 0, 512, 1024, … bytes).
unsigned size_of_lengths(std::FILE* f, std::uint64_t file_bytes) {
  for (std::uint64_t at = 0; at + 16 <= file_bytes; at = at == 0 ? 512 : at * 2) {
    unsigned char b[16];
    if (std::fseek(f, static_cast<long>(at), SEEK_SET) != 0 || std::fread(b, 1, sizeof b, f) != sizeof b) return 0;
    if (std::memcmp(b, kHdf5Signature, sizeof kHdf5Signature) != 0) continue;
    const unsigned version = b[8];
    const unsigned lengths = version < 2 ? b[14] : b[10];
    return lengths == 2 || lengths == 4 || lengths == 8 ? lengths : 0;
  }
  return 0;
}

}  // namespace

// How far past the file's end a collection may reach and still be walked (zeros there).
constexpr std::uint64_t kBeyondEndOfFile = std::uint64_t{1} << 26;

void check_global_heaps(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  if (std::fseek(f.get(), 0, SEEK_END) != 0) return;
  const auto file_bytes = static_cast<std::uint64_t>(std::ftell(f.get()));
  const unsigned L = size_of_lengths(f.get(), file_bytes);
  if (L == 0) return;  // HDF5 will not open it: its own error says so
  const std::uint64_t header = align8(4 + 1 + 3 + L), object_header = align8(2 + 2 + 4 + L);
  // Every "GCOL" in the file, in blocks overlapping by 3 bytes.
  std::vector<std::uint64_t> collections;
  {
    std::vector<unsigned char> block(std::size_t{1} << 16);
    std::uint64_t base = 0;
    std::fseek(f.get(), 0, SEEK_SET);
    std::size_t kept = 0, got = 0;
    while ((got = std::fread(block.data() + kept, 1, block.size() - kept, f.get())) > 0) {
      const std::size_t n = kept + got;
      for (const unsigned char* hit = block.data();
           (hit = static_cast<const unsigned char*>(memmem(hit, block.data() + n - hit, "GCOL", 4))) != nullptr; ++hit)
        collections.push_back(base + static_cast<std::uint64_t>(hit - block.data()));
      kept = std::min<std::size_t>(3, n);
      std::memmove(block.data(), block.data() + n - kept, kept);
      base += n - kept;
    }
  }
  const std::string damaged = "'" + path + "' is damaged: ";
  std::vector<unsigned char> heap;
  for (const std::uint64_t at : collections) {
    unsigned char h[16];
    if (std::fseek(f.get(), static_cast<long>(at), SEEK_SET) != 0 || std::fread(h, 1, 8 + L, f.get()) != 8 + L)
      continue;
    if (h[4] != 1) continue;  // HDF5 refuses another version itself
    const std::uint64_t size = decode_le(h + 8, L);
    // HDF5 reads a collection that ends past the file's last byte (but not past its end of
    // allocation) as zeros; a far larger one it refuses (end of allocation) or cannot
    // allocate, before walking it.
    if (size < header || size > file_bytes - at + kBeyondEndOfFile) continue;
    heap.assign(static_cast<std::size_t>(size), 0);
    if (std::fseek(f.get(), static_cast<long>(at), SEEK_SET) != 0) continue;
    (void)std::fread(heap.data(), 1, heap.size(), f.get());
    // H5HG__cache_heap_deserialize's walk: each object moves p forward by its header and
    // aligned size (the free-space object, index 0, by its size alone) and the last ends
    // exactly at the collection's end.
    std::uint64_t p = header;
    while (p < size) {
      if (p + object_header > size) {
        p = size;  // too small for an object header: free space
        break;
      }
      const std::uint64_t index = decode_le(heap.data() + p, 2);
      const std::uint64_t object_size = decode_le(heap.data() + p + 8, L);
      const std::uint64_t room = size - p;
      const bool fits = index > 0 ? object_size <= room && object_header + align8(object_size) <= room
                                  : object_size > 0 && object_size <= room;
      if (!fits)
        throw InputError(damaged + "its global heap collection at byte " + std::to_string(at) + " has an object of " +
                         std::to_string(object_size) + " bytes at byte " + std::to_string(at + p) +
                         " that does not fit it (HDF5 would loop or read past it)");
      p += index > 0 ? object_header + align8(object_size) : object_size;
    }
  }
}

H5::FileCreatPropList sealed_file_properties() {
  H5::FileCreatPropList p;
  p.setUserblock(kSealBytes);
  return p;
}

H5::H5File create_results_file(const std::string& path, std::uintmax_t raw_bytes) {
  // The temporary a run writes: HDF5's truncating create follows a link, onto its target.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
    throw IoError("'" + path + "' became a symbolic link while the run was computing: not written through it");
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
    if (ignore_checksum) {
      check_global_heaps(path);
      return SealState::kSealed;
    }
    const Content now = checksum_after_seal(f.get());
    if (now.bytes != stored.bytes)
      throw InputError(damaged + "attain wrote " + std::to_string(stored.bytes) + " bytes, it has " +
                       std::to_string(now.bytes) + " (cut short, or changed since)" + kIfYouChangedIt);
    if (now.crc != stored.crc) {
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, "CRC-32 %08lx, attain wrote %08lx", now.crc, stored.crc);
      throw InputError(damaged + "its contents do not match its checksum (" + numbers + ")" + kIfYouChangedIt);
    }
    check_global_heaps(path);
    return SealState::kSealed;
  }
  // Unsealed (an earlier attain's, another program's, or none HDF5 finds at 0 or 512):
  // nothing vouches for it, so its heaps are walked before HDF5 reads them.
  check_global_heaps(path);
  if (hdf5_at(0)) return SealState::kUnsealed;
  if (hdf5_at(kSealBytes))
    throw InputError(damaged + "its seal (the first " + std::to_string(kSealBytes) + " bytes) is unreadable");
  return SealState::kUnsealed;  // not HDF5 at all: the caller's open says so
}

}  // namespace attain::store
