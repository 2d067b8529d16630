# bench_<name> from <source>, linked to `library`, with bench/ and the spec folder in reach.
function(attain_bench name source library)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${library})
  target_compile_definitions(${name} PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

attain_bench(bench_gradient_cost gradient_cost.cpp attain_io)
set_target_properties(bench_gradient_cost PROPERTIES ENABLE_EXPORTS ON)  # model libraries call into the engine
attain_bench(bench_terminal_solvers terminal_solvers.cpp attain_models)
attain_bench(bench_sweep_job sweep_job.cpp attain_io)
attain_bench(bench_identify_job identify_job.cpp attain_io)
attain_bench(bench_parameter_sweep_job parameter_sweep_job.cpp attain_io)
attain_bench(bench_profile_coverage profile_coverage.cpp attain_io)
attain_bench(bench_trace_cost trace_cost.cpp attain_io)
attain_bench(bench_polish_cost polish_cost.cpp attain_io)
