#!/usr/bin/env bash
# The convergence tables of docs/thesis-comparison.md §5 (beside the thesis's Tables
# 3.1, 3.2 and 4.3): one terminal problem from u = 0 per row, or the budworm case-B
# identification's start 0, with the thesis's CG and with LM; the cost J at the
# iterations the thesis prints, and how each solve ended.
#   bash bench/thesis_tables.sh [build/attain]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
attain="${1:-$here/build/attain}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# A single τ from u = 0 at N intervals: the shipped spec with its sweep narrowed to
# [τ, τ + 1e-4], two points, no coarse grid and one starting control.
variant() {  # spec tau N out
  sed -e "s/^tau_min = .*/tau_min = $2/" -e "s/^tau_max = .*/tau_max = $(awk "BEGIN{print $2 + 1e-4}")/" \
      -e "s/^points = .*/points = 2/" -e "s/^coarse_intervals = .*/coarse_intervals = 0/" \
      -e "s/^intervals = .*/intervals = $3/" -e '/^\[solver\]/a starts = ["zero"]' \
      "$here/specs/$1" > "$4"
}

# The trace of task/start 0: J at the thesis's iterations, then the last line.
costs_at() {  # file
  "$attain" show "$1" --trace 0 | /usr/bin/python3 -c '
import sys
rows = {}
head = ""
for line in sys.stdin:
    f = line.split()
    if f and f[0].endswith(":") is False and f[0].isdigit() and len(f) > 2:
        rows.setdefault(int(f[0]), float(f[1]))  # the first solve only
    elif "status" in line and not head:
        head = line.strip()
last = max(rows)
print("  " + "  ".join(f"{i}: {rows[i]:.3g}" for i in (0, 10, 20, 30, 60, 100, 150, 190) if i in rows))
print(f"  end: {rows[last]:.2g} at {last}; {head}")
'
}

echo "Table 3.1, cylindrical robot (τ = 1.1635 at N = 100, 1.17 at N = 25)"
for row in "1.1635 100 cg" "1.17 25 cg" "1.1635 100 lm"; do
  set -- $row
  variant cylindrical_robot.toml "$1" "$2" "$work/v.toml"
  "$attain" sweep "$work/v.toml" -o "$work/v.h5" --overwrite --no-polish --method "$3" > /dev/null
  echo "$3, N = $2:"; costs_at "$work/v.h5"
done

echo "Table 3.2, two-link arm (b) at τ = .759, N = 100"
for m in cg lm; do
  variant two_link_arm_b.toml 0.759 100 "$work/v.toml"
  "$attain" sweep "$work/v.toml" -o "$work/v.h5" --overwrite --no-polish --method "$m" > /dev/null
  echo "$m:"; costs_at "$work/v.h5"
done

echo "Table 4.3, budworm case B, start 0"
for m in lm cg; do
  "$attain" identify "$here/specs/identify_budworm_B.toml" -o "$work/b.h5" --overwrite --method "$m" > /dev/null
  echo "$m:"; costs_at "$work/b.h5"
done
