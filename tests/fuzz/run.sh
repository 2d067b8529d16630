#!/usr/bin/env bash
# The libFuzzer targets, each for a bounded time from a seed corpus of the shipped
# files:  bash tests/fuzz/run.sh [SECONDS_PER_TARGET]   (default 60)
#   fuzz_spec  the spec reader          seeds: specs/*.toml, examples/*.toml
#   fuzz_data  the CSV data reader      seeds: tests/fuzz/corpus/data/*.csv, examples/*.csv
#   fuzz_show  `attain show` (--json)   seeds: results files and a journal made here
# Every input in tests/fuzz/regressions/<target>/ (what fuzzing once found) runs first.
# A finding fails the script, its input saved under build-asan/findings/.
# The targets are built in the ASan tree (the `asan` preset, beside the suite that
# scripts/sanitize.sh asan runs there; built here if they are not yet). Needs clang and
# libclang-rt-14-dev (scripts/install-deps.sh) and a Release build/attain (scripts/build.sh)
# to make the seeds quickly.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
tree=build-asan
mkdir -p $tree
[ -f $tree/CMakeCache.txt ] || { cmake --preset asan > $tree/build.log 2>&1 || { cat $tree/build.log; exit 1; }; }
cmake --build --preset fuzz -j"$(nproc)" >> $tree/build.log 2>&1 || { tail -n 60 $tree/build.log; exit 1; }
attain=build/attain
[ -x "$attain" ] || attain=$tree/attain

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work"/spec "$work"/data "$work"/show $tree/findings
cp specs/*.toml examples/*.toml "$work"/spec/
cp tests/fuzz/corpus/data/*.csv examples/*.csv "$work"/data/
# Results files of each kind, and an interrupted run's journal.
"$attain" sweep specs/double_integrator.toml -o "$work"/show/sweep.h5 --threads 2 > /dev/null
"$attain" sweep specs/double_integrator_x0_grid.toml -o "$work"/show/parameter_sweep.h5 --threads 2 > /dev/null
"$attain" identify specs/identify_budworm_B.toml -o "$work"/show/identify.h5 --threads 2 > /dev/null
"$attain" profile "$work"/show/identify.h5 -o "$work"/show/profile.h5 --threads 2 --max-steps 5 > /dev/null
"$attain" sweep specs/cylindrical_robot.toml -o "$work"/killed.h5 --threads 2 > /dev/null 2>&1 &
sleep 0.15; kill -9 $! 2> /dev/null || true; wait || true
[ -f "$work"/killed.h5.partial ] && cp "$work"/killed.h5.partial "$work"/show/journal.h5
max_len=$(( $(stat -c %s "$work"/show/* | sort -n | tail -1) + 1024 ))

status=0
for target in spec data show; do
  fuzzer=$tree/fuzz_$target
  regressions=tests/fuzz/regressions/$target
  if compgen -G "$regressions/*" > /dev/null; then
    echo "fuzz_$target: $(ls "$regressions" | wc -l) regression inputs"
    leaks=1; [ "$target" = show ] && leaks=0
    ASAN_OPTIONS=detect_leaks=$leaks "$fuzzer" -detect_leaks=$leaks "$regressions"/* > "$work"/regress_$target.log 2>&1 ||
      { tail -n 40 "$work"/regress_$target.log; status=1; }
  fi
  len=4096; [ "$target" = show ] && len=$max_len
  # HDF5 keeps allocations to the end by design (as in the ASan job); a damaged file that
  # makes show give up leaves some inside libhdf5: leaks are not findings for show.
  leaks=1; [ "$target" = show ] && leaks=0
  start=$(date +%s)
  found=""
  # -seed fixes the mutations' sequence; the time bound fixes the cost.
  if ! ASAN_OPTIONS=detect_leaks=$leaks "$fuzzer" "$work"/$target -seed=1 -detect_leaks=$leaks -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 \
      -max_len="$len" -artifact_prefix=$tree/findings/$target- -print_final_stats=1 \
      > "$work"/fuzz_$target.log 2>&1; then
    tail -n 60 "$work"/fuzz_$target.log
    echo "fuzz_$target: FOUND a failure; its input is in $tree/findings/ (add it to $regressions)"
    status=1; found=" (a finding: see above)"
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work"/fuzz_$target.log | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$target: $runs inputs in $(( $(date +%s) - start )) s${found:-, no finding}"
done
exit $status
