// The calling thread's CPU time, for the tasks' timing and the optimisers' traces.
#pragma once

namespace attain {

// Seconds of CPU time this thread has used (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

}  // namespace attain
