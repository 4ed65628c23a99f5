#!/usr/bin/env bash
# Explicit full paths with and without the static bridge (`solver.bridge`, issue 17 item 4)
# against the quasi-static cohesive path, for every case in cases/, interleaved (the machine
# is shared and noisy: the runs of one round follow each other), with the median of each.
# The bridge needs a linear elastic body: a neo-Hookean case runs without it (marked "-").
# Usage: scripts/bench_bridge.sh [ROUNDS]   (default 3)
# Prints one line per run (wall, solver steps) and per case the medians and the ratios
# explicit / cohesive static, bridged / cohesive static.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
cargo build --release --locked -q
work=$(mktemp -d)
field() { # field NAME FILE: the first number after "NAME": in FILE
  sed -n "s/.*\"$1\": *\([0-9.eE+-]*\).*/\1/p" "$2" | head -1
}
cases=()
for d in cases/*/; do cases+=("$(basename "$d")"); done
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-20s %-24s %5s %9s %9s\n' case run round total_s steps
for r in $(seq "$rounds"); do
  for c in "${cases[@]}"; do
    linear=$(grep -c '"linear_elastic"' "cases/$c/case.json" || true)
    for kind in explicit bridged quasi-static-cohesive; do
      file="cases/$c/case.json"
      method=explicit
      case $kind in
        bridged)
          [ "$linear" -gt 0 ] || { printf '%-20s %-24s %5s %9s %9s\n' "$c" "$kind" "$r" - - | tee -a "$work/all.txt"; continue; }
          file="$work/$c-bridged.json"
          python3 -c 'import json,sys; c=json.load(open(sys.argv[1])); c["solver"]["bridge"]=True; json.dump(c,open(sys.argv[2],"w"))' "cases/$c/case.json" "$file";;
        quasi-static-cohesive) method=quasi-static-cohesive;;
      esac
      out="$work/$c-$kind-$r"
      target/release/tearpath run "$file" --method "$method" --out "$out" >/dev/null 2>&1
      s="$out/summary.json"
      printf '%-20s %-24s %5s %9.2f %9s\n' "$c" "$kind" "$r" "$(field total "$s")" "$(field solver_steps "$s")" |
        tee -a "$work/all.txt"
    done
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "medians of $rounds rounds (total wall s) and ratios to the cohesive static path:"
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) { print "-"; exit }
  print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
for c in "${cases[@]}"; do
  m() { awk -v c="$c" -v k="$1" '$1 == c && $2 == k && $4 != "-" { print $4 }' "$work/all.txt" | median; }
  e=$(m explicit); b=$(m bridged); q=$(m quasi-static-cohesive)
  awk -v c="$c" -v e="$e" -v b="$b" -v q="$q" 'BEGIN {
    printf "  %-20s explicit %8s  bridged %8s  cohesive static %8s  explicit/static %6.2fx  bridged/static %s\n",
      c, e, b, q, e / q, (b == "-") ? "-" : sprintf("%.2fx", b / q) }'
done
echo "runs kept in $work"
