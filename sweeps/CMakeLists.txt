# Plans of independent tasks run in rounds on the campaign layer's executor.
#   campaign/        the round executor and the typed task status every run shares
#   time_sweep/      the time-optimal sweep over τ (tasks, bracket arithmetic, strategies)
#   identification/  multi-start identification, start sampling, identifiability
#   parameter_sweep/ time sweeps over a grid of parameters, x0 and targets, pooled; policies
add_library(attain_sweeps
  campaign/task_status.cpp
  campaign/task_trace.cpp
  time_sweep/time_sweep.cpp
  time_sweep/tau_task.cpp
  time_sweep/bracket.cpp
  time_sweep/sweep_plan.cpp
  time_sweep/outcome.cpp
  time_sweep/grid_strategy.cpp
  time_sweep/thesis_strategy.cpp
  time_sweep/starting_controls.cpp
  time_sweep/optimal_trajectory.cpp
  time_sweep/polish.cpp
  time_sweep/switching_structure.cpp
  identification/start_sampler.cpp
  identification/identifiability.cpp
  identification/multistart.cpp
  identification/refined_estimate.cpp
  identification/profile.cpp
  parameter_sweep/parameter_grid.cpp
  parameter_sweep/parameter_sweep.cpp
  parameter_sweep/policy.cpp
  parameter_sweep/policy_table.cpp
)
attain_include_root(attain_sweeps sweeps)
# models: allowed to sweeps by the layering (none of its files needs it yet).
# OpenMP is public: the round executor (campaign/round_executor.hpp) is a template whose
# parallel loop is compiled where it is instantiated.
target_link_libraries(attain_sweeps PUBLIC attain_engine attain_models OpenMP::OpenMP_CXX)
