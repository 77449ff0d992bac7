#!/usr/bin/env bash
# Regenerates one study's (or suite's) folder of results/ from its file: removes the folder's
# old outputs (runs, tables, report, figures, the file kept there), runs it, and collects it.
# Run from anywhere: bash results/run-study.sh paper-plate (the file is studies/<name>.toml,
# its folder the file's `output`, by default results/<name>).
set -euo pipefail
cd "$(dirname "$0")/.."
name=${1:?usage: bash results/run-study.sh NAME (studies/NAME.toml)}
study=studies/$name.toml
[ -f "$study" ] || { echo "no $study" >&2; exit 2; }
out=$(sed -n 's/^output *= *"\(.*\)".*/\1/p' "$study" | head -n 1)
out=${out:-results/$name}
# PDSTUDY names a binary to use (e.g. one frozen for a batch of studies); default: build.
if [ -z "${PDSTUDY:-}" ]; then
  cargo build --release --quiet
  PDSTUDY=target/release/pdstudy
fi
rm -rf "$out/runs" "$out/figures" "$out"/*.parquet "$out/report.md" "$out"/study*.toml "$out"/suite*.toml "$out/cases"
"$PDSTUDY" run "$study"
