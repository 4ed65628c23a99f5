#!/usr/bin/env bash
# Full-path wall times of both cases, explicit, quasi-static (LEFM) and quasi-static with
# cohesive springs, interleaved (the machine is shared and noisy: the runs of one round
# follow each other, so slow phases hit all six), and the median of each. Issue 5's
# targets: quasi-static < 5 s, explicit < 30 s per case.
# Usage: scripts/bench_full_paths.sh [ROUNDS]   (default 3)
# Prints one line per run (wall and its parts from summary.json) and the medians.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
cargo build --release --locked -q
work=$(mktemp -d)
runs=(
  "beam_mixed_mode explicit"
  "beam_mixed_mode quasi-static"
  "beam_mixed_mode quasi-static-cohesive"
  "gelatin_tension explicit"
  "gelatin_tension quasi-static"
  "gelatin_tension quasi-static-cohesive"
)
field() { # field NAME FILE: a number from summary.json's wall_s
  sed -n "s/.*\"$1\": *\([0-9.eE+-]*\).*/\1/p" "$2" | head -1
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-16s %-22s %5s %9s %9s %9s %9s\n' case method round total_s meshing_s solving_s output_s
for r in $(seq "$rounds"); do
  for run in "${runs[@]}"; do
    set -- $run
    out="$work/$1-$2-$r"
    target/release/tearpath run "cases/$1/case.json" --method "$2" --out "$out" >/dev/null 2>&1
    s="$out/summary.json"
    printf '%-16s %-22s %5s %9.2f %9.2f %9.2f %9.2f\n' "$1" "$2" "$r" \
      "$(field total "$s")" "$(field meshing "$s")" "$(field solving "$s")" "$(field output "$s")" |
      tee -a "$work/all.txt"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "medians of $rounds rounds (total wall s):"
for run in "${runs[@]}"; do
  set -- $run
  awk -v c="$1" -v m="$2" '$1 == c && $2 == m { print $4 }' "$work/all.txt" | sort -g |
    awk -v c="$1" -v m="$2" '{ v[NR] = $1 } END {
      med = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
      printf "  %-16s %-22s %7.2f  (min %.2f, max %.2f)\n", c, m, med, v[1], v[NR] }'
done
echo "runs kept in $work"
