// The journal of a running identification: OUT.h5.partial, one row per finished
// start, appended and flushed by one writer thread (SWMR, as the sweep's journal).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sweeps/multistart.hpp"

namespace attain::store {

template <class Row>
class JournalFile;

struct IdentifyJournalHeader {
  std::string spec_text;
  std::string model;
  std::string method;
  int num_parameters = 0;
};

class IdentifyJournal {
 public:
  IdentifyJournal(const std::string& path, const IdentifyJournalHeader& header,
                  const std::vector<StartResult>& initial = {});
  ~IdentifyJournal();
  IdentifyJournal(const IdentifyJournal&) = delete;
  IdentifyJournal& operator=(const IdentifyJournal&) = delete;

  // Queues one row for the writer thread; never throws (it runs inside OpenMP regions).
  void append(const StartResult& r);
  // Whether a write has failed (the run may stop early); safe from any thread.
  [[nodiscard]] bool failed() const noexcept;
  // Writes what is queued and closes the file; rethrows a write error.
  void close();

  struct Contents {
    IdentifyJournalHeader header;
    std::vector<StartResult> starts;  // in the order they finished
  };
  static Contents read(const std::string& path);

 private:
  std::unique_ptr<JournalFile<StartResult>> file_;
};

}  // namespace attain::store
