add_library(attain_engine
  model/model_info.cpp
  validate.cpp
  thread_clock.cpp
  integrators/rk4.cpp
  problems/terminal_problem.cpp
  problems/terminal_solve.cpp
  problems/switching_time_problem.cpp
  problems/switching_time_newton.cpp
  problems/minimum_time_certificate.cpp
  integrators/input_signal.cpp
  integrators/cvodes_sensitivity.cpp
  integrators/dopri5_sensitivity.cpp
  problems/identification_problem.cpp
  optim/optimizer.cpp
  optim/lbfgsb.cpp
  optim/thesis_cg.cpp
  optim/projected_lm.cpp
)
attain_include_root(attain_engine engine)
target_link_libraries(attain_engine PUBLIC Eigen3::Eigen PRIVATE ${ATTAIN_LBFGSB_LIBRARIES}
  # Debian's sunlinsoldense_static names sunmatrixdense_shared as its dependency, which
  # the link line then carries after it: the static matrix, listed before the linear
  # solver, has resolved every matrix symbol by then, and --as-needed drops the .so
  # (`ldd build/attain` lists no SUNDIALS library).
  SUNDIALS::cvodes_${ATTAIN_STATIC_SUFFIX} SUNDIALS::nvecserial_${ATTAIN_STATIC_SUFFIX}
  SUNDIALS::sunmatrixdense_${ATTAIN_STATIC_SUFFIX} SUNDIALS::sunlinsoldense_${ATTAIN_STATIC_SUFFIX})
