find_package(GTest REQUIRED)
include(GoogleTest)

function(attain_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE attain_io GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

attain_test(models_test models_test.cpp)
attain_test(engine_test rk4_test.cpp terminal_problem_test.cpp optimizer_test.cpp)
attain_test(cli_test cli_test.cpp)
target_compile_definitions(cli_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test attain)
attain_test(sweeps_test time_sweep_test.cpp bracket_test.cpp campaign_test.cpp)
attain_test(io_test spec_test.cpp background_writer_test.cpp row_schema_test.cpp)
attain_test(identification_test identification_test.cpp)
attain_test(resume_test resume_test.cpp)
target_compile_definitions(resume_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(resume_test attain)

# The figures, through `attain plot`: every PNG exists, opens and is not blank.
add_test(NAME plot_figures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py --via-attain
          --script ${PROJECT_SOURCE_DIR}/io/plot/attain_plot.py --attain $<TARGET_FILE:attain>
          --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(plot_figures PROPERTIES TIMEOUT 600)
# The plot package's readers and figure functions on small synthetic results files.
add_test(NAME plot_unit COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_unit_test.py)
set_tests_properties(plot_unit PROPERTIES TIMEOUT 120)
# The identification file read the way pyPESTO's HDF5 reader reads it.
add_test(NAME pypesto_layout
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pypesto_layout_test.py
          --attain $<TARGET_FILE:attain> --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(pypesto_layout PROPERTIES TIMEOUT 300)
attain_test(multistart_test multistart_test.cpp start_sampler_test.cpp identifiability_test.cpp)
target_compile_definitions(multistart_test PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The headline runs against tests/answers/*.out (values with stated tolerances).
attain_test(answers_test answers_test.cpp)
target_compile_definitions(answers_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(answers_test attain)
