#!/usr/bin/env bash
# Regenerates results/scenes: the paper's load cases at the paper's resolution, one seed each
# (issue 3). Run from the repository root: bash results/scenes/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ -z "${PDSTUDY:-}" ]; then
  cargo build --release --quiet
  PDSTUDY=target/release/pdstudy
fi
bin=$PDSTUDY
out=results/scenes
# Old outputs go first: every run folder and its summary line (this script and the README stay).
find "$out" -mindepth 1 -maxdepth 1 ! -name run.sh ! -name README.md -exec rm -rf {} +
snap_plate=(--snapshot 50us --snapshot 100us --snapshot 150us --snapshot 200us --snapshot final)
run() { local name=$1; shift; echo "== $name"; "$bin" scene "$@" --overwrite --out "$out/$name" | tee "$out/$name.txt"; }
for load in 0.5e6 1e6 2e6; do
  run plate-M0-$load notched-plate --set load=$load "${snap_plate[@]}"
done
for m in 0.025 0.05; do
  for load in 1e6 2e6; do
    run plate-M$m-$load notched-plate --set load=$load --set heterogeneity=$m --seed 0 "${snap_plate[@]}"
  done
done
# Where this model's homogeneous plate starts to branch, and the paper's s0 at 2 MPa.
run plate-M0-4e6 notched-plate --set load=4e6 "${snap_plate[@]}"
run plate-M0-2e6-eq14 notched-plate --set load=2e6 --set material.critical_stretch=paper-eq14 "${snap_plate[@]}"
# The beam at Δx = 2 mm, m = 3 (δ = 6 mm, the paper's horizon; studies/paper-beam-2mm.toml):
# a run to complete fracture at the paper's 1 mm costs about 20 min on 2 threads here.
beam2=(--set scene.spacing=2e-3 --set scene.horizon_factor=3)
run beam-M0 three-point-bending "${beam2[@]}" --snapshot 60 --snapshot 150 --snapshot 250 --snapshot final
# The quasi-static drivers on the beam of issue 15's judged case (Δx = 2 mm, m = 6, slot bonds
# cut): Newton at its default tolerance and tenfold tighter, ADR at its default tolerance.
beam6=(--set scene.spacing=2e-3)
run beam-2mm-m6-newton three-point-bending "${beam6[@]}" --snapshot final
run beam-2mm-m6-newton-tol1e-4 three-point-bending "${beam6[@]}" --set solver.tolerance=1e-4 --snapshot final
run beam-2mm-m6-adr three-point-bending "${beam6[@]}" --set solver.method=adr --snapshot final
# The load-application hypothesis: σ/Δx on each of the three rows (3σ in all) instead of
# σ/(3Δx): the paper's 1 and 2 MPa would then be this model's 3 and 6 MPa.
run plate-M0-2e6-dt035 notched-plate --set load=2e6 --set solver.dt_factor=0.35 --snapshot final
run plate-M0-1.5e6 notched-plate --set load=1.5e6 --snapshot 100us --snapshot final
run plate-M0-3e6 notched-plate --set load=3e6 "${snap_plate[@]}"
run plate-M0-6e6 notched-plate --set load=6e6 "${snap_plate[@]}"
# The beam runs to complete fracture by default now (issue 15); one heterogeneous seed of the
# paper-beam-2mm study (M = 5 %, base seed 2024, seed 0) with its snapshots.
run beam-M0.05-s0 three-point-bending "${beam2[@]}" --set heterogeneity=0.05 --seed 0 --base-seed 2024 --snapshot 60 --snapshot 150 --snapshot 250 --snapshot final
