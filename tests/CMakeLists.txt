# tests/ is laid out as the code is: engine/, models/, sweeps/ and io/ test those libraries
# (each program links only its library), cli/ runs the attain binary, system/ holds the
# Python and shell checks of whole runs (the battery, kill -9 stress, MPI, figures,
# layouts, pyPESTO's reader, comparing two binaries' files); support/ the shared helpers.
find_package(GTest REQUIRED)
include(GoogleTest)

# attain_test(NAME SOURCES... LINKS LIBRARIES...): a GoogleTest program linking only
# the libraries of what it tests (none for the tests that run the attain binary, but
# HDF5 when they read its files), with tests/ (support/) on its include path.
function(attain_test name)
  cmake_parse_arguments(T "" "" "LINKS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LINKS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

attain_test(models_test models/models_test.cpp models/observables_test.cpp LINKS attain_models)
attain_test(engine_test engine/rk4_test.cpp engine/terminal_problem_test.cpp engine/optimizer_test.cpp engine/jet_test.cpp
            LINKS attain_models)
attain_test(cli_test cli/cli_test.cpp LINKS attain_hdf5 nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test attain)
attain_test(sweeps_test sweeps/time_sweep_test.cpp sweeps/bracket_test.cpp sweeps/campaign_test.cpp sweeps/polish_test.cpp
            LINKS attain_spec)
target_compile_definitions(sweeps_test PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
attain_test(parameter_sweep_test sweeps/parameter_sweep_test.cpp LINKS attain_sweeps)
attain_test(parameter_sweep_cli_test cli/parameter_sweep_cli_test.cpp LINKS nlohmann_json::nlohmann_json)
attain_test(profile_cli_test cli/profile_cli_test.cpp LINKS attain_hdf5)
target_compile_definitions(profile_cli_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(profile_cli_test attain)
target_compile_definitions(parameter_sweep_cli_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(parameter_sweep_cli_test attain)
attain_test(io_test io/spec_test.cpp io/background_writer_test.cpp io/row_schema_test.cpp io/h5_chunks_test.cpp io/seal_test.cpp
            LINKS attain_data attain_store)
attain_test(identification_problem_test engine/identification_problem_test.cpp LINKS attain_models)
attain_test(dopri5_alloc_test engine/dopri5_alloc_test.cpp LINKS attain_models)
attain_test(resume_test cli/resume_test.cpp LINKS attain_hdf5)
target_compile_definitions(resume_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(resume_test attain)

# The bad-input battery (docs/errors.md): a thousand bad inputs and a hundred faults
# against the CLI; no crash, no hang, no exit 0 on bad input, no file damaged.
add_test(NAME bad_input_battery
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/bad_input_battery.py
          --attain $<TARGET_FILE:attain> --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(bad_input_battery PROPERTIES TIMEOUT 900 LABELS battery)

# SIGKILL, SIGINT and SIGTERM at 15 seeded moments of each of four run kinds (a sweep, a
# 600-start identification, a parameter sweep, a profile), each resumed to the end and
# compared with the uninterrupted run (about a minute).
add_test(NAME kill_stress
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/kill_stress.py
          --attain $<TARGET_FILE:attain> --specs ${PROJECT_SOURCE_DIR}/specs --kills 15)
set_tests_properties(kill_stress PROPERTIES TIMEOUT 900 LABELS stress)

# The figures, through `attain plot`: every PNG exists, opens and is not blank.
add_test(NAME plot_figures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/plot_test.py --via-attain
          --script ${PROJECT_SOURCE_DIR}/io/plot/attain_plot.py --attain $<TARGET_FILE:attain>
          --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(plot_figures PROPERTIES TIMEOUT 600)
# The code follows .clang-format (clang-format 14): a change that does not fails here.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME code_format
    COMMAND sh -c "find engine models sweeps io python tests bench examples -name '*.cpp' -o -name '*.hpp' | xargs '${CLANG_FORMAT}' --dry-run --Werror"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(code_format PROPERTIES TIMEOUT 300)
endif()
# Every group's `attributes` table against what the group carries, and docs/results.md's
# attribute tables against the layouts.
add_test(NAME attribute_layouts
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/layout_test.py --attain $<TARGET_FILE:attain>
          --specs ${PROJECT_SOURCE_DIR}/specs --docs ${PROJECT_SOURCE_DIR}/docs/results.md)
set_tests_properties(attribute_layouts PROPERTIES TIMEOUT 300)
# The plot package's readers and figure functions on small synthetic results files.
# Every output block README.md prints (after its "<!-- output of: … -->" marker) is what
# those commands print now; --write puts the new numbers in.
add_test(NAME readme_outputs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/readme_test.py --attain $<TARGET_FILE:attain>)
set_tests_properties(readme_outputs PROPERTIES TIMEOUT 300)
# attain export of a file of each kind: every CSV column equals the dataset it names.
add_test(NAME export_round_trip
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/export_test.py --attain $<TARGET_FILE:attain>
          --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(export_round_trip PROPERTIES TIMEOUT 300)
# attain outside its tree: a copy of the repository built and installed to a temporary
# prefix, the copy deleted, then a sweep, an inline model, build-model, plot and an
# identification from the prefix alone, find_package(attain) building a model library in a
# separate project, and the .deb (cpack) installed with dpkg, run and removed (as root).
# Builds attain once more (about 4 minutes on 2 cores).
add_test(NAME install
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/install_test.py --source ${PROJECT_SOURCE_DIR}
          --jobs 2)
set_tests_properties(install PROPERTIES TIMEOUT 1200 LABELS install RUN_SERIAL ON)
# The Python module: pip install . into a fresh venv (no network), then tests/python with
# pytest: attain.sweep is the CLI's sweep to the bit, Ctrl-C keeps a journal that resume
# completes, the figures draw into given Axes. Its CMake build stays in python-module/.
add_test(NAME python_module
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/python_test.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/python-module $<TARGET_FILE:attain> ${CMAKE_BUILD_TYPE})
set_tests_properties(python_module PROPERTIES TIMEOUT 1200 LABELS python RUN_SERIAL ON)
# The policy table's points polished as single sweeps are: τ* and switching times to 1e-9
# against single sweeps, a recall at every cell's midpoint within the sweep's tolerance.
add_test(NAME policy_polish
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/policy_polish_test.py --attain $<TARGET_FILE:attain>
          --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(policy_polish PROPERTIES TIMEOUT 600)
add_test(NAME plot_unit COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/plot_unit_test.py)
set_tests_properties(plot_unit PROPERTIES TIMEOUT 120)
# pyPESTO's own reader and plots on every shipped identification's file (pyPESTO 0.6.0
# from third_party/pypesto, or PYPESTO_SRC); skipped, visibly, when it cannot be imported.
add_test(NAME pypesto_reader
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/pypesto_reader_test.py
          --attain $<TARGET_FILE:attain> --specs ${PROJECT_SOURCE_DIR}/specs)
set_tests_properties(pypesto_reader PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
attain_test(multistart_test sweeps/multistart_test.cpp sweeps/noise_and_profile_test.cpp sweeps/start_sampler_test.cpp
            sweeps/identifiability_test.cpp LINKS attain_data)
target_compile_definitions(multistart_test PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The headline runs against tests/answers/*.out (values with stated tolerances).
attain_test(trace_test sweeps/trace_test.cpp LINKS attain_data)
target_compile_definitions(trace_test PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
attain_test(answers_test cli/answers_test.cpp LINKS attain_store)
target_compile_definitions(answers_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>" ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(answers_test attain)

# The include walls (see the top-level CMakeLists.txt). Each source under
# include_walls/ is compiled as an object library outside `all`, with the include
# path of the library it stands for, by a test that runs the build:
#   <lib>_includes_<room>: a forbidden include; the build must fail (WILL_FAIL);
#   <lib>_includes_<room>_seen_from_io: the same source with attain_cli's include
#     path, which sees everything; must build, so the failure above is the wall's
#     and not a typo or a broken header;
#   <lib>_allowed: the library's own include path with allowed includes; must build.
# RESOURCE_LOCK: the builds share the build tree, so they run one at a time.
function(attain_include_wall name library source will_fail)
  add_library(include_wall_${name} OBJECT EXCLUDE_FROM_ALL ${source})
  # The include directories the library's own sources are compiled with (its own and
  # those its links bring), without building the library first.
  target_include_directories(include_wall_${name} PRIVATE
                             $<TARGET_PROPERTY:${library},INCLUDE_DIRECTORIES>)
  add_test(NAME include_wall.${name}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target include_wall_${name})
  set_tests_properties(include_wall.${name} PROPERTIES WILL_FAIL ${will_fail}
                       RESOURCE_LOCK attain_build_tree LABELS include_walls TIMEOUT 300)
endfunction()

foreach(wall engine:engine_includes_sweeps engine:engine_includes_io engine:engine_includes_models
             sweeps:sweeps_includes_io models:models_includes_sweeps store:store_includes_spec
             store:store_includes_cli spec:spec_includes_store spec:spec_includes_cli
             spec:spec_includes_data spec:spec_includes_model_build petab:petab_includes_store
             petab:petab_includes_sweeps)
  string(REPLACE ":" ";" wall ${wall})
  list(GET wall 0 lib)
  list(GET wall 1 name)
  attain_include_wall(${name} attain_${lib} include_walls/${name}.cpp TRUE)
  attain_include_wall(${name}_seen_from_io attain_cli include_walls/${name}.cpp FALSE)
endforeach()
foreach(lib engine models sweeps store spec petab)
  attain_include_wall(${lib}_allowed attain_${lib} include_walls/${lib}_allowed.cpp FALSE)
endforeach()

# Every header of engine/, models/, sweeps/, io/store/, io/spec/, io/data/ and io/petab/ compiled on its
# own with its library's include path: the walls then also hold for a header that no
# .cpp of its library includes (a model not yet registered, a header-only helper),
# and each header is self-contained. One generated one-line source per header.
foreach(entry engine:engine models:models sweeps:sweeps io/store:store io/spec:spec io/data:data io/petab:petab)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 folder)
  list(GET entry 1 lib)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}
       ${PROJECT_SOURCE_DIR}/${folder}/*.hpp)
  set(sources)
  foreach(header ${headers})
    string(MAKE_C_IDENTIFIER ${header} id)
    set(source ${CMAKE_CURRENT_BINARY_DIR}/include_walls/${id}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n")  # rewritten only on change
    list(APPEND sources ${source})
  endforeach()
  add_library(include_wall_${lib}_headers OBJECT EXCLUDE_FROM_ALL ${sources})
  target_include_directories(include_wall_${lib}_headers PRIVATE
                             $<TARGET_PROPERTY:attain_${lib},INCLUDE_DIRECTORIES>)
  add_test(NAME include_wall.${lib}_headers
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target include_wall_${lib}_headers -j 2)
  set_tests_properties(include_wall.${lib}_headers PROPERTIES
                       RESOURCE_LOCK attain_build_tree LABELS include_walls TIMEOUT 600)
endforeach()
attain_test(inline_model_test models/inline_model_test.cpp LINKS attain_models)
# Models of one's own: `attain build-model`, inline models through the cache, check-model.
attain_test(model_plugins_test cli/model_plugins_test.cpp LINKS attain_store)
get_target_property(ATTAIN_TEST_EIGEN_DIRS Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET ATTAIN_TEST_EIGEN_DIRS 0 ATTAIN_TEST_EIGEN_DIR)
target_compile_definitions(model_plugins_test PRIVATE ATTAIN_BINARY="$<TARGET_FILE:attain>"
  ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ATTAIN_CXX="${CMAKE_CXX_COMPILER}" ATTAIN_EIGEN_DIR="${ATTAIN_TEST_EIGEN_DIR}")
add_dependencies(model_plugins_test attain)
# Across MPI ranks (only in a build with -DATTAIN_MPI=ON; scripts/test.sh makes one):
# 3 and 2 ranks give the single-process files, a killed or silent rank, --resume.
if(TARGET attain-mpi)
  add_test(NAME mpi_runs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/mpi_test.py --attain $<TARGET_FILE:attain-mpi>
            --specs ${PROJECT_SOURCE_DIR}/specs)
  set_tests_properties(mpi_runs PROPERTIES LABELS mpi TIMEOUT 600)
endif()

# PEtab and SBML (io/petab): SBML's features against hand-written equations and central
# differences; PEtab's own test suite (third_party/petab_test_suite, judged by its own
# evaluate.py); bad PEtab input refused with file, row and column, nothing compiled.
attain_test(sbml_model_test petab/sbml_model_test.cpp LINKS attain_petab attain_model_build)
target_compile_definitions(sbml_model_test PRIVATE ATTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# It loads the models it compiles, which call into the engine: all of the engine, exported.
set_property(TARGET sbml_model_test PROPERTY LINK_LIBRARY_OVERRIDE_attain_engine WHOLE_ARCHIVE)
attain_exports_for_model_libraries(sbml_model_test)
add_test(NAME petab_test_suite
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/petab_suite_test.py $<TARGET_FILE:attain>
          ${PROJECT_SOURCE_DIR}/third_party/petab_test_suite)
set_tests_properties(petab_test_suite PROPERTIES TIMEOUT 600 LABELS petab)
add_test(NAME petab_bad_input
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/petab_bad_input_test.py $<TARGET_FILE:attain>)
set_tests_properties(petab_bad_input PROPERTIES TIMEOUT 300 LABELS petab)
add_test(NAME petab_identify
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/petab_identify_test.py $<TARGET_FILE:attain>)
set_tests_properties(petab_identify PROPERTIES TIMEOUT 900 LABELS petab)
