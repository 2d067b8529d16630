add_library(attain_io
  spec/toml_reader.cpp
  spec/spec_common.cpp
  spec/sweep_spec.cpp
  spec/identify_spec.cpp
  store/h5.cpp
  store/output_file.cpp
  store/sweep_store.cpp
  store/result_rows.cpp
  store/table_io.cpp
  store/identify_store.cpp
  cli/command_line.cpp
  cli/commands_models.cpp
  cli/commands_simulate.cpp
  cli/commands_sweep.cpp
  cli/commands_show.cpp
  cli/commands_identify.cpp
  cli/commands_plot.cpp
  cli/parse_util.cpp
  cli/progress.cpp
)
attain_include_root(attain_io io)
target_include_directories(attain_io PUBLIC ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_link_libraries(attain_io PUBLIC attain_models attain_sweeps CLI11::CLI11 toml11::toml11
  nlohmann_json::nlohmann_json ${HDF5_LIBRARIES} ${HDF5_CXX_LIBRARIES} OpenMP::OpenMP_CXX Threads::Threads)
add_dependencies(attain_io attain_version_header)
target_compile_definitions(attain_io PRIVATE ATTAIN_PLOT_SCRIPT_PATH="${PROJECT_SOURCE_DIR}/io/plot/attain_plot.py")

add_executable(attain cli/main.cpp)
target_link_libraries(attain PRIVATE attain_io)
