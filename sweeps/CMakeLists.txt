add_library(attain_sweeps
  starting_controls.cpp
  time_sweep.cpp
  optimal_trajectory.cpp
  start_sampler.cpp
  identifiability.cpp
  multistart.cpp
)
target_link_libraries(attain_sweeps PUBLIC attain_engine PRIVATE OpenMP::OpenMP_CXX)
