#!/usr/bin/env bash
# Two attain binaries on every shipped spec and example, on 1 and 2 threads: the
# results files must be the same (tests/system/compare_results.py: every dataset and
# attribute of the first in the second, timing and provenance aside) and so must
# what each command prints (its timing masked). For a change that must not change
# a result, run against the binary from before it:
#   bash tests/system/compare_binaries.sh BEFORE/attain AFTER/attain [THREADS...]
# Prints one line per run and ends with "N passed, N failed"; exit 1 on a difference.
set -uo pipefail
before=$1 after=$2; shift 2
threads=("$@"); [ ${#threads[@]} -gt 0 ] || threads=(1 2)
root="$(cd "$(dirname "$0")/../.." && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ATTAIN_CACHE_DIR="$tmp/cache"
passed=0 failed=0
# Timing, paths and the cache's own words vary from run to run: masked.
mask() { sed -E -e 's/[0-9.]+(e-?[0-9]+)? s( on| \(|,|$)/T s\2/g' -e "s|$tmp/[ab]|DIR|g" "$1"; }
check() {  # name, command args (OUT: the output file; DIR: the side's folder)...
  local name=$1; shift
  local args_a=("${@//OUT/$tmp/a/$name.h5}") args_b=("${@//OUT/$tmp/b/$name.h5}")
  args_a=("${args_a[@]//DIR/$tmp/a}") args_b=("${args_b[@]//DIR/$tmp/b}")
  "$before" "${args_a[@]}" > "$tmp/a/$name.out" 2> "$tmp/a/$name.err"; local rc_a=$?
  "$after" "${args_b[@]}" > "$tmp/b/$name.out" 2> "$tmp/b/$name.err"; local rc_b=$?
  local why=""
  [ $rc_a -eq $rc_b ] || why="exit $rc_a != $rc_b"
  if [ -z "$why" ] && ! diff -q <(mask "$tmp/a/$name.out") <(mask "$tmp/b/$name.out") > /dev/null; then
    why="output differs: $(diff <(mask "$tmp/a/$name.out") <(mask "$tmp/b/$name.out") | head -5 | tr '\n' ' ')"
  fi
  if [ -z "$why" ] && [ -f "$tmp/a/$name.h5" ]; then
    local cmp
    cmp=$(/usr/bin/python3 "$root/tests/system/compare_results.py" "$tmp/a/$name.h5" "$tmp/b/$name.h5" 2>&1) || why="files differ: $(echo "$cmp" | head -5 | tr '\n' ' ')"
  fi
  if [ -z "$why" ]; then passed=$((passed + 1)); echo "  same  $name"
  else failed=$((failed + 1)); echo "  DIFF  $name: $why"; fi
}
mkdir -p "$tmp/a" "$tmp/b"
for t in "${threads[@]}"; do
  for spec in "$root"/specs/*.toml "$root"/examples/rayleigh.toml; do
    base=$(basename "$spec" .toml)
    case $base in identify_*) cmd=identify ;; *) cmd=sweep ;; esac
    check "${base}_t$t" "$cmd" "$spec" -o OUT --threads "$t"
  done
  check "identify_lotka_volterra_t$t" identify "$root/examples/identify_lotka_volterra.toml" -o OUT --threads "$t"
  check "sweep_no_polish_t$t" sweep "$root/specs/cylindrical_robot.toml" -o OUT --threads "$t" --no-polish
  check "sweep_thesis_t$t" sweep "$root/specs/double_integrator.toml" -o OUT --threads "$t" --strategy thesis
  check "identify_history_t$t" identify "$root/specs/identify_budworm_B_noise.toml" -o OUT --threads "$t" --pypesto-history
  # Profiles, each binary's from its own identification file.
  check "profile_budworm_t$t" profile "DIR/identify_budworm_B_noise_t$t.h5" -o OUT --threads "$t"
  check "profile_robot_combination_t$t" profile "DIR/identify_cylindrical_robot_t$t.h5" -o OUT --threads "$t" --combination m_k+m_l
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
