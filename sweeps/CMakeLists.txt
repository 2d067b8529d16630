add_library(attain_sweeps
  starting_controls.cpp
  time_sweep.cpp
  optimal_trajectory.cpp
  start_sampler.cpp
  identifiability.cpp
  multistart.cpp
)
attain_include_root(attain_sweeps sweeps)
# models: allowed to sweeps by the layering (none of its files needs it yet).
target_link_libraries(attain_sweeps PUBLIC attain_engine attain_models PRIVATE OpenMP::OpenMP_CXX)
