// The journal of a running identification: OUT.h5.partial, one row per finished
// start, appended and flushed by one writer thread (SWMR, as the sweep's journal).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/store/background_writer.hpp"
#include "sweeps/multistart.hpp"

namespace attain::store {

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
  // Writes what is queued and closes the file; rethrows a write error.
  void close();

  struct Contents {
    IdentifyJournalHeader header;
    std::vector<StartResult> starts;  // in the order they finished
  };
  static Contents read(const std::string& path);

 private:
  // Appends rows; each counts only once its id is written, after the rest is flushed.
  void write_rows(const std::vector<StartResult>& rows);
  void write_data(const StartResult& r, unsigned long long row);

  long long file_ = -1;
  IdentifyJournalHeader header_;
  unsigned long long rows_ = 0;
  std::unique_ptr<BackgroundWriter<StartResult>> writer_;
};

}  // namespace attain::store
