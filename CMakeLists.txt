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
option(ATTAIN_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; with ASan and UBSan)" OFF)
option(ATTAIN_MPI "Build the MPI runner (mpirun -np R attain sweep|identify ...); needs libopenmpi-dev" OFF)
option(ATTAIN_STATIC_HDF5 "Link HDF5's static archives (libhdf5-dev ships them): every command starts faster" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(ATTAIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ATTAIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ATTAIN_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# Debian's libhdf5_serial.so loads 36 more shared libraries at every start (curl,
# TLS and Kerberos for its S3 driver): 13 ms of the 26 ms that `attain --version`
# took, a tenth of a robot sweep. The static archives bring only what attain calls;
# the unused libraries the archive's link line names are dropped (--as-needed).
# The sanitizer presets keep the shared library: they test correctness, not start-up.
if(ATTAIN_STATIC_HDF5)
  set(HDF5_USE_STATIC_LIBRARIES ON)
endif()
# FindHDF5 caches the libraries it found: a build folder configured the other way
# forgets them, or it would go on linking what it found then.
if((ATTAIN_STATIC_HDF5 AND HDF5_C_LIBRARY_hdf5 MATCHES "\\.so") OR
   (NOT ATTAIN_STATIC_HDF5 AND HDF5_C_LIBRARY_hdf5 MATCHES "\\.a$"))
  get_cmake_property(cached CACHE_VARIABLES)
  foreach(v IN LISTS cached)
    if(v MATCHES "^HDF5_(C|CXX)_LIBRARY_")
      unset(${v} CACHE)
    endif()
  endforeach()
endif()
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(ZLIB REQUIRED)  # the results file compresses its large datasets itself, in parallel
find_package(SUNDIALS 6 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(toml11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_library(LBFGSB_LIBRARY NAMES lbfgsb REQUIRED)

# Version and git commit, refreshed at every build (not only at configure time).
add_custom_target(attain_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/attain_version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/attain_version.hpp)

# Include walls. Each library's include path exposes only its own folder, and a
# library sees another's only by linking it, so the rules are the link graph:
#   engine  -> engine (+ Eigen, SUNDIALS, lbfgsb)
#   models  -> engine, models
#   sweeps  -> engine, models, sweeps (never io)
#   io      -> everything
# A forbidden include ("io/..." in sweeps/, "sweeps/..." in engine/) then fails to
# compile. The root of library <room> is ${ATTAIN_INCLUDE_ROOTS}/<room>, holding a
# single entry: a symbolic link <room> -> the source folder. A link rather than a
# copy: it is made at configure time, so a fresh clone needs nothing more, and it
# follows every edit, so incremental builds never read a stale header (a copy
# would need a copy step per header and still shows the copy in diagnostics).
# The tests (linking attain_io) see every room, plus tests/; the benchmarks keep
# ${PROJECT_SOURCE_DIR} for bench/. Both sit above everything, so nothing is lost.
# tests/include_walls/ proves each wall with a build that must fail.
# Not covered: a "../" relative include walks out of any root; none is used.
set(ATTAIN_INCLUDE_ROOTS ${CMAKE_BINARY_DIR}/include_roots)
function(attain_include_root target room)
  set(root ${ATTAIN_INCLUDE_ROOTS}/${room})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${room} ${root}/${room} RESULT failed SYMBOLIC)
  if(failed)
    message(FATAL_ERROR "cannot link ${root}/${room} -> ${PROJECT_SOURCE_DIR}/${room}: ${failed}")
  endif()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(sweeps)
add_subdirectory(io)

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
