#!/usr/bin/env bash
# Regenerates one study's folder of results/ from its study file: removes the folder's old
# outputs (runs, tables, report, figures; the study file kept there), runs the study, and
# collects it. Run from anywhere: bash results/run-study.sh paper-plate
# (the study file is studies/<name>.toml, its folder results/<name>).
set -euo pipefail
cd "$(dirname "$0")/.."
name=${1:?usage: bash results/run-study.sh NAME (studies/NAME.toml)}
study=studies/$name.toml
out=results/$name
[ -f "$study" ] || { echo "no $study" >&2; exit 2; }
cargo build --release --quiet
rm -rf "$out/runs" "$out/figures" "$out"/*.parquet "$out/report.md" "$out"/study*.toml "$out"/suite*.toml "$out/cases"
target/release/pdstudy run "$study"
