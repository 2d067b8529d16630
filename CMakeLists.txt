cmake_minimum_required(VERSION 3.25)
project(attain VERSION 0.2.0 LANGUAGES C CXX)

# The layout is the architecture: a library per room, one CLI on top.
#   engine/  numerics (models' AD adapter, RK4 + discrete adjoint, problems, optimisers)
#   models/  one header per system and the registry
#   sweeps/  plans of independent tasks, the thread pool, τ* location, multi-start
#   io/      spec parsing, the HDF5 store, the CLI
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(ATTAIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ATTAIN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ATTAIN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ATTAIN_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; with ASan and UBSan, libFuzzer's coverage in io/)" OFF)
option(ATTAIN_PYTHON "Build attain._core, the Python module's engine (pip install . sets it; python/)" OFF)
option(ATTAIN_MPI "Also build attain-mpi, the runner across MPI ranks (mpirun -np R attain-mpi sweep|identify ...), when MPI (libopenmpi-dev) is found" ON)
# A build folder configured before the option had its present name keeps its choice.
if(DEFINED CACHE{ATTAIN_STATIC_HDF5} AND NOT DEFINED CACHE{ATTAIN_STATIC_LIBS})
  set(ATTAIN_STATIC_LIBS ${ATTAIN_STATIC_HDF5} CACHE BOOL "")
endif()
option(ATTAIN_STATIC_LIBS "Link HDF5, SUNDIALS, L-BFGS-B (with BLAS, LAPACK and the Fortran runtime), szip and zlib from Debian's static archives: every command starts faster" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# Source names in the programs (__FILE__ of internal-error messages) relative to the tree,
# so that an installation names no folder it was built in (the build folder's map last:
# it may lie inside the sources, and the last match wins).
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/= -ffile-prefix-map=${CMAKE_BINARY_DIR}/=)
if(ATTAIN_SANITIZE OR ATTAIN_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer's coverage only where the fuzz targets' inputs go (io/: the spec and data
# readers, show): on the engine's numerics it would slow every test of the tree that the
# ASan job runs and guide no fuzzer (io/CMakeLists.txt, tests/fuzz).
if(ATTAIN_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ATTAIN_FUZZ needs clang (libFuzzer): cmake --preset asan")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# Static archives (ATTAIN_STATIC_LIBS). Every shared library costs each start its
# mapping, relocations and constructors. Debian's libhdf5_serial.so alone loads 36
# more (curl, TLS and Kerberos for its S3 driver): 13 ms of the 26 ms `attain
# --version` took. L-BFGS-B brings BLAS, LAPACK, libgfortran and libquadmath, and
# SUNDIALS, szip and zlib one each: 2 ms more. The archives bring only what attain
# calls. The unused libraries that HDF5's link line names are dropped (--as-needed).
# The C, C++ and OpenMP runtimes stay shared, since model libraries (models/plugin.hpp)
# are built against them, and one process must hold one copy of each.
# The sanitizer presets keep the shared libraries: they test correctness, not start-up.
set(ATTAIN_STATIC_SUFFIX shared)
if(ATTAIN_STATIC_LIBS)
  set(ATTAIN_STATIC_SUFFIX static)
  set(HDF5_USE_STATIC_LIBRARIES ON)
  set(ZLIB_USE_STATIC_LIBS ON)
endif()
# find_package and find_library cache what they found: a build folder configured the
# other way (or before this option, when only HDF5 could be static) forgets it, or it
# would go on linking what it found then.
# A new folder clears nothing: what a first configure is given (-DLBFGSB_LIBRARY=...) stays.
if((DEFINED CACHE{ATTAIN_LINKED_SUFFIX} AND NOT ATTAIN_LINKED_SUFFIX STREQUAL ATTAIN_STATIC_SUFFIX) OR
   (NOT DEFINED CACHE{ATTAIN_LINKED_SUFFIX} AND DEFINED CACHE{ATTAIN_STATIC_HDF5}))
  get_cmake_property(cached CACHE_VARIABLES)
  foreach(v IN LISTS cached)
    if(v MATCHES "^(HDF5_(C|CXX)_LIBRARY_|ZLIB_LIBRARY|ATTAIN_ARCHIVE_)" OR v STREQUAL "LBFGSB_LIBRARY")
      unset(${v} CACHE)
    endif()
  endforeach()
endif()
set(ATTAIN_LINKED_SUFFIX ${ATTAIN_STATIC_SUFFIX} CACHE INTERNAL "how the last configure linked the libraries")
unset(ATTAIN_STATIC_HDF5 CACHE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(ZLIB REQUIRED)  # the results file compresses its large datasets itself, in parallel
find_package(SUNDIALS 6 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(toml11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# An archive, found by its file name (find_library would take the .so beside it).
function(attain_find_archive var file)
  find_library(ATTAIN_ARCHIVE_${var} NAMES ${file} PATHS ${ARGN} REQUIRED)
  set(${var} ${ATTAIN_ARCHIVE_${var}} PARENT_SCOPE)
endfunction()
# PEtab problems (io/petab): YAML and SBML. Their archives with ATTAIN_STATIC_LIBS (libxml2,
# which libsbml reads through, stays shared), the shared libraries otherwise.
find_package(yaml-cpp REQUIRED)
if(ATTAIN_STATIC_LIBS)
  # Debian puts libsbml's package files straight in lib/<arch>/cmake, where find_package does not look.
  find_package(sbml-static REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake)
  set(ATTAIN_SBML_LIBRARIES sbml-static)
  attain_find_archive(yaml_archive libyaml-cpp.a)
  set(ATTAIN_YAML_LIBRARIES ${yaml_archive})
else()
  find_package(sbml REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake)
  set(ATTAIN_SBML_LIBRARIES sbml)
  set(ATTAIN_YAML_LIBRARIES yaml-cpp)
endif()
set(ATTAIN_HDF5_LIBRARIES ${HDF5_LIBRARIES} ${HDF5_CXX_LIBRARIES})
if(ATTAIN_STATIC_LIBS)
  # The Fortran runtime of L-BFGS-B is the compiler's own archive.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgfortran.a
                  OUTPUT_VARIABLE gfortran_archive OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libquadmath.a
                  OUTPUT_VARIABLE quadmath_archive OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${gfortran_archive}" OR NOT EXISTS "${gfortran_archive}" OR
     NOT IS_ABSOLUTE "${quadmath_archive}" OR NOT EXISTS "${quadmath_archive}")
    message(FATAL_ERROR "ATTAIN_STATIC_LIBS: ${CMAKE_CXX_COMPILER} has no libgfortran.a or libquadmath.a "
                        "(install libgfortran-12-dev, or configure with -DATTAIN_STATIC_LIBS=OFF)")
  endif()
  attain_find_archive(lbfgsb_archive liblbfgsb.a)
  attain_find_archive(lapack_archive liblapack.a)
  attain_find_archive(blas_archive libblas.a)
  attain_find_archive(sz_archive libsz.a)
  attain_find_archive(aec_archive libaec.a)
  set(ATTAIN_LBFGSB_LIBRARIES ${lbfgsb_archive} ${lapack_archive} ${blas_archive} ${gfortran_archive} ${quadmath_archive})
  # HDF5's link line names szip and zlib as shared libraries: their archives instead.
  list(TRANSFORM ATTAIN_HDF5_LIBRARIES REPLACE ".*/libsz\\.so$" "${sz_archive};${aec_archive}")
  list(TRANSFORM ATTAIN_HDF5_LIBRARIES REPLACE ".*/libz\\.so$" "${ZLIB_LIBRARIES}")
  # What --exclude-libs keeps from the exported symbols: every archive linked above.
  set(ATTAIN_STATIC_ARCHIVES ${ATTAIN_LBFGSB_LIBRARIES} ${ATTAIN_HDF5_LIBRARIES})
  list(FILTER ATTAIN_STATIC_ARCHIVES INCLUDE REGEX "\\.a$")
  list(TRANSFORM ATTAIN_STATIC_ARCHIVES REPLACE ".*/" "")
  foreach(sundials cvodes nvecserial sunmatrixdense sunlinsoldense)
    list(APPEND ATTAIN_STATIC_ARCHIVES "$<TARGET_FILE_NAME:SUNDIALS::${sundials}_static>")
  endforeach()
  list(APPEND ATTAIN_STATIC_ARCHIVES "$<TARGET_FILE_NAME:sbml-static>" libyaml-cpp.a)
  list(REMOVE_DUPLICATES ATTAIN_STATIC_ARCHIVES)
  list(JOIN ATTAIN_STATIC_ARCHIVES ":" ATTAIN_STATIC_ARCHIVES)
else()
  find_library(LBFGSB_LIBRARY NAMES lbfgsb REQUIRED)
  set(ATTAIN_LBFGSB_LIBRARIES ${LBFGSB_LIBRARY})
endif()
# A program that loads model libraries (models/plugin.hpp) exports its symbols, since
# the models call into the engine. Not those of the static archives above: a model that
# uses zlib, BLAS or a Fortran runtime of its own must find its own, not attain's copy.
function(attain_exports_for_model_libraries target)
  set_target_properties(${target} PROPERTIES ENABLE_EXPORTS ON)
  if(ATTAIN_STATIC_LIBS)
    target_link_options(${target} PRIVATE "LINKER:--exclude-libs,${ATTAIN_STATIC_ARCHIVES}")
  endif()
endfunction()

# Version and git commit, refreshed at every build (not only at configure time).
add_custom_target(attain_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/attain_version.hpp
          -DCMAKE_OUT=${CMAKE_BINARY_DIR}/generated/attainBuild.cmake
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/attain_version.hpp ${CMAKE_BINARY_DIR}/generated/attainBuild.cmake)

# Include walls. Each library's include path exposes only its own folder, and a
# library sees another's only by linking it, so the rules are the link graph:
#   engine    -> engine (+ Eigen, SUNDIALS, lbfgsb)
#   models    -> engine, models
#   sweeps    -> engine, models, sweeps (never io)
#   io/spec   -> engine, models, sweeps, io/spec, io/models (never io/store, io/cli)
#   io/store  -> engine, models, sweeps, io/store (never io/spec, io/cli)
#   io/cli    -> everything
# A forbidden include ("io/..." in sweeps/, "sweeps/..." in engine/) then fails to
# compile. The root of library <room> is ${ATTAIN_INCLUDE_ROOTS}/<room> ('/' as '_'),
# holding a single entry: a symbolic link <room> -> the source folder. A link rather than a
# copy: it is made at configure time, so a fresh clone needs nothing more, and it
# follows every edit, so incremental builds never read a stale header (a copy
# would need a copy step per header and still shows the copy in diagnostics).
# The tests (linking attain_io) see every room, plus tests/; the benchmarks keep
# ${PROJECT_SOURCE_DIR} for bench/. Both sit above everything, so nothing is lost.
# tests/include_walls/ proves each wall with a build that must fail.
# Not covered: a "../" relative include walks out of any root; none is used.
set(ATTAIN_INCLUDE_ROOTS ${CMAKE_BINARY_DIR}/include_roots)
function(attain_include_root target room)
  string(REPLACE "/" "_" name ${room})
  set(root ${ATTAIN_INCLUDE_ROOTS}/${name})
  get_filename_component(parent ${root}/${room} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${room} ${root}/${room} RESULT failed SYMBOLIC)
  if(failed)
    message(FATAL_ERROR "cannot link ${root}/${room} -> ${PROJECT_SOURCE_DIR}/${room}: ${failed}")
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(sweeps)
add_subdirectory(io)
if(ATTAIN_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)  # the build tree's layout, cmake --install, the CMake package, CPack

if(ATTAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ATTAIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ATTAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
