// The seal of a results file: a checksum of the whole file, checked before HDF5
// parses a byte of it.
//
// HDF5 1.10 trusts what it reads. Its chunked datasets carry Fletcher-32 (we set
// it), but the rest of a file in the default format has no checksum, and a
// flipped bit in the global heap (where variable-length strings live) or in an
// object header makes the library read out of bounds or free a wild pointer:
// a crash, not an error (found by tests/system/bad_input_battery.py). So every results
// file attain writes reserves HDF5's user block (bytes HDF5 skips, at the head
// of the file) and, once complete, records there the file's length and the
// CRC-32 of everything after the block. Readers verify it first; a file that
// does not check out is reported damaged and never handed to HDF5.
//
// h5py, pyPESTO and h5dump read a file with a user block as any other. A file
// changed after attain wrote it (an attribute added with h5py) no longer checks
// out: the reader says so, and `--ignore-checksum` reads it anyway.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <string>

namespace attain::store {

// Bytes reserved for the seal (HDF5 wants a power of two, at least 512).
inline constexpr hsize_t kSealBytes = 512;

// The creation properties of a results file: the user block for its seal.
[[nodiscard]] H5::FileCreatPropList sealed_file_properties();

// Creates (truncates) a results file with sealed_file_properties(). One whose raw
// data (`raw_bytes`, uncompressed: the writer's estimate) is under 1 GiB is built
// in memory and written out in one pass when it is flushed (HDF5's core driver
// with a backing store): HDF5 otherwise writes each object's metadata with a
// write of its own, and the pyPESTO layout of 1000 starts took 28 000 writes,
// 0.3 s on a virtual machine. Flush the file before closing it: a full disk then
// throws there.
[[nodiscard]] H5::H5File create_results_file(const std::string& path, std::uintmax_t raw_bytes);

// Writes the seal of a complete, closed results file created with
// sealed_file_properties(). Throws std::runtime_error if the file has no room
// for it (a writer that forgot the properties) or cannot be written.
void seal_results_file(const std::string& path);

enum class SealState {
  kSealed,    // the seal checks out
  kUnsealed,  // no user block: written by an earlier attain, or by another program
};

// Verifies the seal before anything opens `path` with HDF5. Throws InputError
// naming the file when the seal is damaged or does not match the contents
// (unless `ignore_checksum`, which skips the comparison but not the reading).
SealState verify_results_file(const std::string& path, bool ignore_checksum = false);

// Walks every global heap collection of an HDF5 file (where variable-length strings
// live) as HDF5 1.10 decodes it, and throws InputError naming the file and the byte
// when one does not tile its collection: HDF5 loops forever on an object of size 0
// (and reads out of bounds past a collection's end). A seal cannot exclude such a file
// (a CRC can be forged, and unsealed files are read too), so every file attain hands
// to HDF5 is walked first; a file attain wrote always tiles. verify_results_file calls it.
void check_global_heaps(const std::string& path);

}  // namespace attain::store
