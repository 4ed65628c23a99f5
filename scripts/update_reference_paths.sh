#!/usr/bin/env bash
# Re-run every case and store its path as cases/<case>/reference_path.json, with the path
# figure and the first/last meshes. Run it deliberately, after a change that is meant to
# move the paths (the regression test, tests/cases_reference_paths.rs, then checks that
# nothing else does). Usage: scripts/update_reference_paths.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
bin=target/release/tearpath
for dir in cases/*/; do
  name=$(basename "$dir")
  out=$(mktemp -d)
  "$bin" run "$dir/case.json" --out "$out/run"
  cp "$out/run/path.json" "$dir/reference_path.json"
  "$bin" plot "$dir/case.json" "$dir/reference_path.json" --out "$dir/path.svg"
  last=$(ls -d "$out"/run/iter_* | tail -n 1)
  cp "$out/run/iter_000/mesh.svg" "$dir/mesh_iter_000.svg"
  cp "$last/mesh.svg" "$dir/mesh_final.svg"
  cp "$out/run/summary.json" "$out/summary-$name.json"
  echo "$name: $(python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(s["reason"], s["increments"], "increments, wall", round(s["wall_s"]["total"],1), "s")' "$out/run/summary.json" 2>/dev/null || true)"
  rm -rf "$out"
done
