#!/usr/bin/env bash
# pdstudy vs LAMMPS (pair_style peri/pmb and bond_style bpm/spring) in bond updates per second,
# issues 8 and 19.
# Not part of CI. Installs LAMMPS from PyPI into a virtual environment (reused if present),
# runs both codes on the 400 x 200 plate lattice at m = 3 and m = 6, one thread / one MPI
# rank each, and prints the ratio. Details of the LAMMPS input: bench/lammps_compare.py.
#
#   bench/lammps_compare.sh
#   LAMMPS_VENV=dir  STEPS=100  MS="3 6"  PDSTUDY=path/to/pdstudy  bench/lammps_compare.sh
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
venv="${LAMMPS_VENV:-$HOME/.cache/pdstudy-lammps-venv}"
py="$venv/bin/python"

# The wheel's liblammps links libmpi.so.12 from the `mpich` wheel, installed into $venv/lib.
has_peri() {
    LD_LIBRARY_PATH="$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$py" - <<'EOF' 2>/dev/null
from lammps import lammps
l = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
ok = "PERI" in l.installed_packages and l.has_style("pair", "peri/pmb")
l.close()
raise SystemExit(0 if ok else 1)
EOF
}

if [ ! -x "$py" ] || ! has_peri; then
    echo "setting up LAMMPS in $venv" >&2
    mkdir -p "$(dirname "$venv")"
    [ -x "$py" ] || python3 -m venv "$venv"
    "$py" -m pip install -q --upgrade pip >&2
    ok=""
    # The issue names `lammps[mpi]` (the lammps wheel plus the mpich wheel it links against);
    # plain `lammps` is the fallback.
    for spec in 'lammps[mpi]' 'lammps'; do
        if "$py" -m pip install -q "$spec" >&2; then
            if has_peri; then ok="$spec"; break; fi
            echo "pip package $spec installed but LAMMPS does not load or lacks PERI/peri/pmb" >&2
        else
            echo "pip install $spec failed" >&2
        fi
    done
    [ -n "$ok" ] || { echo "error: no LAMMPS with the PERI package could be installed" >&2; exit 1; }
    echo "installed $ok: $("$py" -m pip show lammps 2>/dev/null | grep -i '^version')" >&2
fi

pdstudy="${PDSTUDY:-$repo/target/release/pdstudy}"
if [ ! -x "$pdstudy" ]; then
    (cd "$repo" && cargo build --release >&2)
fi

export OMP_NUM_THREADS=1
PDSTUDY="$pdstudy" LMP="${LMP:-$venv/bin/lmp}" exec "$py" "$here/lammps_compare.py"
