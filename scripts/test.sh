#!/usr/bin/env bash
# Installs, builds and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
# The optional MPI build (docs/cluster.md): attain alone, then the runs across ranks.
mkdir -p build-mpi
cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=Release -DATTAIN_MPI=ON -DATTAIN_BUILD_BENCH=OFF \
  > build-mpi/build.log 2>&1 || { cat build-mpi/build.log; exit 1; }
cmake --build build-mpi -j"$(nproc)" --target attain >> build-mpi/build.log 2>&1 || { tail -n 60 build-mpi/build.log; exit 1; }
ctest --test-dir build-mpi --output-on-failure -L mpi --timeout 900
# The sanitizer and fuzz jobs (docs/errors.md): the suite under ASan + UBSan, the parallel
# tests under TSan, each libFuzzer target for 60 s from its seed corpus. Each says its time.
bash scripts/sanitize.sh asan
bash scripts/sanitize.sh tsan
start=$SECONDS
bash tests/fuzz/run.sh 60
echo "fuzz: built and run in $(( SECONDS - start )) s"
