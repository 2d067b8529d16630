// What protects the machine from a spec whose sizes it cannot hold: the memory a
// run will need, estimated from the spec before anything is allocated, against
// half of this machine's memory. Over it, an InputError with the estimate and
// what it is made of; `--allow-large` runs it anyway.
#pragma once

#include <string>

namespace attain::cli {

struct MemoryEstimate {
  double bytes = 0.0;
  std::string made_of;  // "46 terminal problems × 1000000000 intervals × 1 control × 8 bytes"
  std::string lower;    // what to lower: "[controls] intervals or [sweep] points"
};

// The physical memory of this machine in bytes (sysconf).
double physical_memory_bytes();

// Throws InputError (field `--allow-large`) when e.bytes > half the machine's
// memory and !allow_large.
void check_memory(const MemoryEstimate& e, bool allow_large);

// "1.6 TB", "368 GB", "12 MB".
std::string format_bytes(double bytes);

}  // namespace attain::cli
