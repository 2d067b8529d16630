// `attain show FILE --trace ID`: one task's per-iteration trace (read by the store:
// io/store/task_trace_file.hpp), printed as the thesis's Tables 3.1, 3.2 and 4.3 list a
// solve's iterations.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "io/store/task_trace_file.hpp"

namespace attain::cli {

using store::TaskTraceTable;

// Every entry, or with every > 1 each solve's first, every `every`-th and last.
void print_task_trace(std::ostream& os, const TaskTraceTable& t, int every);
nlohmann::ordered_json task_trace_json(const TaskTraceTable& t);

}  // namespace attain::cli
