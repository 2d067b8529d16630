# io/ is four libraries behind their own include walls (../CMakeLists.txt):
#   attain_spec   io/spec: a spec read into the configs the engine runs; only reads (no
#                 HDF5, no compiler, no integrator): never the store, the CLI, the data
#                 or the model builder
#   attain_data   io/data: an identification's data, loaded after its spec is read
#   attain_model_build  io/models: model libraries compiled, cached and loaded
#   attain_store  io/store: journals and results files, written and read by the
#                 kinds' schemas; never a spec or the CLI
#   attain_cli    io/cli: the commands, on top of both
#   a transport   io/mpi: how a run reaches other ranks (below)
# HDF5's C and C++ APIs, for what reads or writes HDF5 files (the tests that read results too).
add_library(attain_hdf5 INTERFACE)
target_include_directories(attain_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(attain_hdf5 INTERFACE ${ATTAIN_HDF5_LIBRARIES} ZLIB::ZLIB)
if(ATTAIN_STATIC_LIBS)
  target_link_options(attain_hdf5 INTERFACE "LINKER:--as-needed")  # see ATTAIN_STATIC_LIBS in ../CMakeLists.txt
endif()

add_library(attain_spec
  spec/toml_reader.cpp
  spec/spec_common.cpp
  spec/inline_model_spec.cpp
  spec/sweep_spec.cpp
  spec/parameter_sweep_spec.cpp
  spec/identify_spec.cpp
)
attain_include_root(attain_spec io/spec)
target_include_directories(attain_spec PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(attain_spec PUBLIC attain_models attain_sweeps toml11::toml11)
add_dependencies(attain_spec attain_version_header)

# What a read spec's data are (a CSV or HDF5 file, or a synthesis through CVODES): loaded
# after reading, by the programs that run an identification.
add_library(attain_data data/observations.cpp)
attain_include_root(attain_data io/data)
target_link_libraries(attain_data PUBLIC attain_spec attain_hdf5 attain_store)

# Model libraries built with this build's compiler and headers: `attain build-model`, and
# the cache behind inline models (the CLI's ModelLoader).
add_library(attain_model_build models/model_builder.cpp models/installation.cpp)
attain_include_root(attain_model_build io/models)
target_include_directories(attain_model_build PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(attain_model_build PUBLIC attain_models)
add_dependencies(attain_model_build attain_version_header)

add_library(attain_store
  store/h5.cpp
  store/output_file.cpp
  store/seal.cpp
  store/results_file.cpp
  store/kinds/sweep.cpp
  store/kinds/parameter_sweep.cpp
  store/result_rows.cpp
  store/table_io.cpp
  store/attribute_schema.cpp
  store/enumerations.cpp
  store/kinds/identify.cpp
  store/kinds/profile.cpp
  store/task_trace_file.cpp
)
attain_include_root(attain_store io/store)
target_include_directories(attain_store PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(attain_store PUBLIC attain_sweeps attain_hdf5 OpenMP::OpenMP_CXX Threads::Threads)
add_dependencies(attain_store attain_version_header)

# The transport's interface (mpi_run.hpp, the coordinator): headers over the store's rows.
add_library(attain_mpi_headers INTERFACE)
attain_include_root(attain_mpi_headers io/mpi)
target_link_libraries(attain_mpi_headers INTERFACE attain_store)

# PEtab problems: the YAML file and tables read, the SBML model turned into an inline model
# (libsbml), its formulas into evaluated observables, simulated through CVODES. Only
# reads and simulates: the CLI builds the model (attain_model_build) and writes the files.
add_library(attain_petab petab/sbml_model.cpp petab/petab_problem.cpp petab/petab_simulate.cpp petab/petab_identify.cpp)
attain_include_root(attain_petab io/petab)
target_link_libraries(attain_petab PUBLIC attain_models PRIVATE ${ATTAIN_SBML_LIBRARIES} ${ATTAIN_YAML_LIBRARIES})

add_library(attain_cli
  cli/entry.cpp
  cli/command_line.cpp
  cli/commands_models.cpp
  cli/commands_simulate.cpp
  cli/commands_sweep.cpp
  cli/commands_parameter_sweep.cpp
  cli/policy_report.cpp
  cli/commands_policy.cpp
  cli/commands_profile.cpp
  cli/commands_show.cpp
  cli/commands_export.cpp
  cli/trace_report.cpp
  cli/commands_identify.cpp
  cli/identify_report.cpp
  cli/commands_plot.cpp
  cli/parse_util.cpp
  cli/memory_guard.cpp
  cli/interrupt.cpp
  cli/progress.cpp
  cli/run_options.cpp
  cli/model_libraries.cpp
  cli/commands_model_tools.cpp
  cli/commands_petab.cpp
)
attain_include_root(attain_cli io/cli)
target_link_libraries(attain_cli PUBLIC attain_spec attain_data attain_model_build attain_store attain_mpi_headers attain_petab CLI11::CLI11
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(ATTAIN_FUZZ)  # coverage for the fuzz targets (tests/fuzz), in what reads their inputs
  foreach(library attain_spec attain_data attain_store attain_cli)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
# Everything of io/, for the programs on top (attain, the benchmarks, the fuzz targets).
add_library(attain_io INTERFACE)
target_link_libraries(attain_io INTERFACE attain_cli)

# What `attain build-model` compiles model libraries with: this build's compiler (by its
# real, versioned name: /usr/bin/c++ is whichever compiler the alternatives point to) and
# headers. Only GCC's: clang++ resolves to clang, which would compile as C.
set(ATTAIN_CXX_REAL "${CMAKE_CXX_COMPILER}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  get_filename_component(ATTAIN_CXX_REAL "${CMAKE_CXX_COMPILER}" REALPATH)
endif()
get_target_property(ATTAIN_EIGEN_DIRS Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET ATTAIN_EIGEN_DIRS 0 ATTAIN_EIGEN_DIR)
set_source_files_properties(models/model_builder.cpp PROPERTIES COMPILE_DEFINITIONS
  "ATTAIN_CXX_COMPILER=\"${ATTAIN_CXX_REAL}\";ATTAIN_EIGEN_INCLUDE_DIR=\"${ATTAIN_EIGEN_DIR}\"")

# How a run reaches other ranks is the one thing `attain` and `attain-mpi` do not share:
# every other object is the same, built once. attain_single_process (no MPI in it,
# nothing to load at run time) for `attain`, the benchmarks and the fuzz targets;
# attain_mpi_transport (mpi_run.cpp, MPI_Init and the batches) for `attain-mpi`
# (docs/cluster.md). Object libraries: their objects go into the program itself, so no
# archive order decides which transport a program gets.
add_library(attain_single_process OBJECT mpi/single_process.cpp)
target_link_libraries(attain_single_process PUBLIC attain_mpi_headers)

add_executable(attain cli/main.cpp)
target_link_libraries(attain PRIVATE attain_io attain_single_process)
attain_exports_for_model_libraries(attain)  # models call into the engine's non-inline code

# Across MPI ranks: built whenever MPI is found (libopenmpi-dev); -DATTAIN_MPI=OFF skips it.
if(ATTAIN_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(attain_mpi_transport OBJECT mpi/mpi_run.cpp)
    target_link_libraries(attain_mpi_transport PUBLIC attain_mpi_headers MPI::MPI_CXX)
    add_executable(attain-mpi cli/main.cpp)
    target_link_libraries(attain-mpi PRIVATE attain_io attain_mpi_transport)
    attain_exports_for_model_libraries(attain-mpi)
  else()
    message(STATUS "MPI not found (libopenmpi-dev): attain-mpi is not built")
  endif()
endif()
