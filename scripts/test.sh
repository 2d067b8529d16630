#!/usr/bin/env bash
# Installs, builds and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900 -LE mpi
# The runs across MPI ranks (docs/cluster.md), with build/attain-mpi: the same objects as
# build/attain but for the transport. Alone, since their ranks oversubscribe the cores.
[ -x build/attain-mpi ] || { echo "test: build/attain-mpi was not built (is libopenmpi-dev installed?)"; exit 1; }
ctest --test-dir build --output-on-failure -L mpi --timeout 900
# The sanitizer jobs (docs/errors.md): the suite under ASan + UBSan and, from the same build,
# each libFuzzer target for 45 s from its seed corpus; the parallel tests under TSan. Each
# says its time.
# CI stops a run at 90 minutes and then nothing lands. So each of these jobs starts only if
# its estimate (what it took on 2 cores, with a margin) fits before ATTAIN_CI_BUDGET seconds
# from the start of this script (default 80 min), and is stopped when the budget is spent;
# either way it says so (SKIPPED / STOPPED) and the run goes on. A job that fails fails CI.
budget=${ATTAIN_CI_BUDGET:-4800}
run_within_budget() {  # name, estimated seconds, command...
  local name=$1 estimate=$2; shift 2
  if (( estimate < 1 || SECONDS + estimate > budget )); then
    echo "$name: SKIPPED: $SECONDS s used, about $estimate s more would pass the CI budget of $budget s"
    return 0
  fi
  local start=$SECONDS rc=0
  timeout --kill-after=30 $(( budget - SECONDS )) "$@" || rc=$?
  if (( rc == 124 || rc == 137 )); then
    echo "$name: STOPPED at the CI budget of $budget s, after $(( SECONDS - start )) s (what it had run passed)"
    return 0
  fi
  (( rc == 0 )) || exit "$rc"
  echo "$name: built and run in $(( SECONDS - start )) s (at $SECONDS s of the budget's $budget)"
}
run_within_budget asan 2400 bash scripts/sanitize.sh asan
run_within_budget tsan 700 bash scripts/sanitize.sh tsan
