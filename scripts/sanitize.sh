#!/usr/bin/env bash
# The suite under the sanitizers (CMakePresets.json), for `bash scripts/sanitize.sh asan|tsan`:
#   asan  clang with AddressSanitizer + UBSan: every ctest test but the long stress and battery
#         labels and two parameter-sweep-heavy tests; then, from the same tree, the libFuzzer
#         targets (tests/fuzz/run.sh, ATTAIN_FUZZ_SECONDS each, default 45). One build
#         serves both: the fuzz job was a second sanitized build of the whole engine.
#   tsan  clang with ThreadSanitizer and LLVM's libomp, its Archer tool annotating the
#         OpenMP runtime (GCC's libgomp is not instrumented, so TSan would see its own
#         barriers as races): the tests that run tasks on the pool and the journal's thread,
#         the chunks compressed by a team's tasks and a sweep whose polish is a task.
# HDF5, SUNDIALS and the BLAS are not instrumented; what runs inside them is not checked.
# scripts/test.sh (what CI runs) runs both after the Release suite.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?usage: bash scripts/sanitize.sh asan|tsan}
bash scripts/install-deps.sh
case "$kind" in
  asan)
    mkdir -p build-asan
    cmake --preset asan > build-asan/build.log 2>&1 || { cat build-asan/build.log; exit 1; }
    cmake --build --preset asan -j"$(nproc)" >> build-asan/build.log 2>&1 || { tail -n 60 build-asan/build.log; exit 1; }
    echo "asan: built in $SECONDS s"
    # Leaks are not checked: HDF5 and the OpenMP runtime keep allocations to the end by design.
    # The battery is left out: under ASan it took over 20 minutes even with one bad input in
    # four (`--every 4`), and its slowest numerical fault passed 600 s (9 s in Release). The
    # Release suite runs all of it; run it here by hand with
    #   ATTAIN_BATTERY_TIMEOUT=1800 python3 tests/system/bad_input_battery.py --attain build-asan/attain --specs specs --every 4
    export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # Three tests are left out: each runs the robot's parameter sweep several times over and
    # passed its 300 s only in Release (timed out under ASan on 2026-12-20); the same code
    # runs under ASan in the parameter-sweep and resume tests that remain.
    # The install and the Python module (labels install, python) build attain again, in
    # Release, from the sources: nothing of this build is in them.
    # The include walls, the code's format and the plot package's tests (its unit tests, the
    # figures, pyPESTO's reader) are left out too: they check the sources and Python, not
    # attain's memory; the runs that make their files are those of the tests that remain
    # (the Release suite runs them all).
    # The OpenMP threads sleep when idle: two tests at a time on 2 cores, each with 2 threads,
    # would otherwise spin against each other (libomp's default). With spinning waits and
    # libFuzzer's coverage in every library the suite took 536 s, with neither 249 s (the
    # two were changed together, so their shares are not separated).
    export OMP_WAIT_POLICY=passive
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE 'stress|battery|include_walls|install|python' \
      --timeout 1800 \
      -E '^(Resume\.ParameterSweepKilledAtRandomMomentsAndResumedEqualsAnUninterruptedRun|Answers\.CylindricalRobotOverItsLoad|policy_polish|code_format|plot_unit|plot_figures|pypesto_reader)$'
    echo "asan: suite run at $SECONDS s"
    bash tests/fuzz/run.sh "${ATTAIN_FUZZ_SECONDS:-45}"
    echo "asan: built and run, suite and fuzz targets, in $SECONDS s"
    ;;
  tsan)
    mkdir -p build-tsan
    cmake --preset tsan > build-tsan/build.log 2>&1 || { cat build-tsan/build.log; exit 1; }
    cmake --build --preset tsan -j"$(nproc)" >> build-tsan/build.log 2>&1 || { tail -n 60 build-tsan/build.log; exit 1; }
    echo "tsan: built in $SECONDS s"
    archer=$(ls /usr/lib/llvm-*/lib/libarcher.so | head -1)
    OMP_TOOL_LIBRARIES="$archer" TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1" \
      ctest --test-dir build-tsan --output-on-failure -j"$(nproc)" \
        -R '^(RoundExecutor|Campaign|TimeSweep|MultiStart|ParameterSweep|BackgroundWriter|Journal|Identification|H5Chunks|CliSweep\.TheResultsFileWithItsPolishDoesNotDependOnTheThreadCount)' \
        --timeout 1800
    echo "tsan: built and run in $SECONDS s"
    ;;
  *) echo "usage: bash scripts/sanitize.sh asan|tsan" >&2; exit 2 ;;
esac
