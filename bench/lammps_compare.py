#!/usr/bin/env python3
"""pdstudy vs LAMMPS: bond updates per second on the same lattice (issues 8 and 19).

Two LAMMPS routes: the PERI package (pair_style peri/pmb, issue 8) and the same PMB bond law
as permanent bonds (bond_style bpm/spring, ../shared/bench/lammps/in.bpm_block, each pair once,
breaking at s0), which is LAMMPS's fastest bond-based route. pdstudy runs both of its force
loops (`pdstudy bench --threads 2 --loop exact|fast`); bpm and the two pdstudy loops alternate
twice, and each keeps its best (pdstudy: the best of its 2 x 5 rounds; bpm: the best of 2 runs).
peri/pmb runs once, before them.

The 2-thread speed-up is printed beside what the machine gives two independent one-thread
copies of the same run at once, timed in the same rounds (`pdstudy bench`'s "independent
copies"): on a shared host the cores' speeds drift by tens of per cent within minutes, and a
speed-up is best judged against what the machine gives work with no synchronisation in the same
minutes (a reference, not a ceiling: the copies also hold twice the memory).

Run through bench/lammps_compare.sh, which makes the virtual environment with LAMMPS and
calls this file with that environment's python. Not part of CI.

Both codes run the 400 x 200 plate lattice (dx = 0.25 mm), horizon delta = m*dx, constant
(PMB) micromodulus, the same number of steps, on one thread / one MPI rank. LAMMPS sees a
one-layer simple-cubic slab of the same points in a non-periodic box much thicker than the
horizon, so every partner within the horizon is an in-plane lattice neighbour: its bond
family is exactly pdstudy's 2D family (|xi| <= delta).

BUPS = directed bonds (i->j; each pair counted twice) processed per second. LAMMPS's own
count of directed bonds ("total # of bonds" = sum of partner counts) is checked against the
count from the lattice offsets, and its "Loop time" (the run only, not setup, neighbour build
or partner-list build) is the time.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

NX = int(os.environ.get("NX", "400"))
NY = int(os.environ.get("NY", "200"))
STEPS = int(os.environ.get("STEPS", "100"))
MS = [int(m) for m in os.environ.get("MS", "3 6").split()]
DX = 0.25e-3  # m, the plate lattice spacing
E = 13.3e9  # Pa
RHO = 2460.0  # kg/m^3
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PDSTUDY = os.environ.get("PDSTUDY", os.path.join(REPO, "target", "release", "pdstudy"))
LMP = os.environ.get("LMP", os.path.join(os.path.dirname(sys.executable), "lmp"))
BPM_INPUT = os.environ.get(
    "BPM_INPUT", os.path.join(os.path.dirname(REPO), "shared", "bench", "lammps", "in.bpm_block"))


def lattice_directed_bonds(nx, ny, m):
    """Directed bonds of the nx x ny lattice with |xi| <= m*dx: sum over offsets of the
    number of points whose partner at that offset is inside the lattice."""
    total = 0
    for a in range(-m, m + 1):
        for b in range(-m, m + 1):
            if (a, b) != (0, 0) and a * a + b * b <= m * m:
                total += max(nx - abs(a), 0) * max(ny - abs(b), 0)
    return total


def lammps_input(m):
    delta = m * DX * (1.0 + 1e-6)  # include |xi| = delta exactly, as pdstudy's family does
    # 2D PMB micromodulus (plane stress, nu = 1/3) for a slab of thickness dx:
    # c = 9E / (pi delta^3 h), h = dx. LAMMPS's force density per bond is c * s * V_j.
    c = 9.0 * E / (math.pi * (m * DX) ** 3 * DX)
    # Stable step: the smaller of the wave-speed bound 0.5 dx / c_L and the PD bound
    # sqrt(2 rho / sum_j V_j c / |xi|) with a 0.5 safety factor.
    cl = math.sqrt(E / RHO)
    ssum = 0.0
    for a in range(-m, m + 1):
        for b in range(-m, m + 1):
            if (a, b) != (0, 0) and a * a + b * b <= m * m:
                ssum += c * DX ** 3 / (math.hypot(a, b) * DX)
    dt = min(0.5 * DX / cl, 0.5 * math.sqrt(2.0 * RHO / ssum))
    # Uniform stretching velocity field: strain rate 20/s in x and y, so bonds are stretched
    # (every bond does real work) but far below s00, so no bond breaks: LAMMPS skips broken
    # bonds, and pdstudy counts intact and broken bonds alike.
    lx, ly = NX * DX, NY * DX
    vx, vy = 20.0 * lx / 2, 20.0 * ly / 2
    skin = 0.1 * DX
    return f"""
units           si
dimension       3
boundary        f f f
atom_style      peri
atom_modify     map array
lattice         sc {DX}
# box in lattice units: one lattice unit of margin in-plane, 20 dx thick in z (> 2 delta)
region          box block -1 {NX} -1 {NY} -{m + 4} {m + 4}
create_box      1 box
region          slab block -0.5 {NX - 0.5} -0.5 {NY - 0.5} -0.5 0.5
create_atoms    1 region slab
pair_style      peri/pmb
# pair_coeff * * c horizon s00 alpha
pair_coeff      * * {c:.10e} {delta:.10e} 1.0 0.25
set             group all density {RHO}
set             group all volume {DX ** 3:.10e}
velocity        all ramp vx -{vx} {vx} x 0 {lx} units box
velocity        all ramp vy -{vy} {vy} y 0 {ly} units box sum yes
# The neighbour list (used by peri/pmb's short-range contact loop) is built once in setup
# and never rebuilt: atoms move < 1e-5 dx in the run, and the bond loop uses the partner
# list fixed at setup anyway. A fair comparison times the force loop, not neighbour builds.
neighbor        {skin:.10e} bin
neigh_modify    every 1000000 delay 0 check no
fix             1 all nve
compute         dmg all damage/atom
compute         dsum all reduce sum c_dmg
thermo_style    custom step pe ke c_dsum
thermo          {STEPS}
timestep        {dt:.10e}
run             {STEPS}
"""


def run_lammps(m):
    with tempfile.TemporaryDirectory() as d:
        inp = os.path.join(d, "in.peri")
        with open(inp, "w") as f:
            f.write(lammps_input(m))
        env = dict(os.environ, OMP_NUM_THREADS="1")
        p = subprocess.run([LMP, "-in", inp, "-log", "none", "-nocite"], cwd=d, env=env,
                           capture_output=True, text=True)
    out = p.stdout + p.stderr
    if p.returncode != 0:
        sys.exit(f"LAMMPS failed (m = {m}, exit {p.returncode}):\n{out[-3000:]}")
    ver = re.search(r"LAMMPS \((.*?)\)", out)
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", out)
    bonds = re.search(r"total # of bonds = (\d+)", out)
    omp = re.search(r"using (\d+) OpenMP thread", out)
    if not (loop and bonds):
        sys.exit(f"could not parse LAMMPS output (m = {m}):\n{out[-3000:]}")
    # last thermo line: step pe ke damage-sum
    thermo = [l.split() for l in out.splitlines() if re.match(rf"\s*{STEPS}\s+\S+\s+\S+\s+\S+\s*$", l)]
    damage = float(thermo[-1][3]) if thermo else float("nan")
    return {
        "version": ver.group(1) if ver else "?",
        "time": float(loop.group(1)),
        "procs": int(loop.group(2)),
        "steps": int(loop.group(3)),
        "atoms": int(loop.group(4)),
        "bonds": int(bonds.group(1)),
        "omp_threads": int(omp.group(1)) if omp else 1,
        "damage_sum": damage,
    }


def run_bpm(m, runs):
    """LAMMPS bpm/spring on the nx x ny x 1 lattice of in.bpm_block (its own spacing and
    material; bonds to |xi| <= 1.01 m h, the same family as pdstudy's): directed bonds x steps
    over the loop time: the best of `runs` runs."""
    best = None
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as d:
            env = dict(os.environ, OMP_NUM_THREADS="1")
            p = subprocess.run([LMP, "-in", BPM_INPUT, "-log", "none", "-nocite",
                                "-var", "nx", str(NX), "-var", "ny", str(NY), "-var", "nz", "1",
                                "-var", "m", str(m), "-var", "nsteps", str(STEPS)],
                               cwd=d, env=env, capture_output=True, text=True)
        out = p.stdout + p.stderr
        if p.returncode != 0:
            sys.exit(f"LAMMPS bpm failed (m = {m}, exit {p.returncode}):\n{out[-3000:]}")
        loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", out)
        added = re.search(r"Added (\d+) bonds", out)
        if not (loop and added):
            sys.exit(f"could not parse LAMMPS bpm output (m = {m}):\n{out[-3000:]}")
        t = float(loop.group(1))
        if best is None or t < best["time"]:
            best = {"time": t, "bonds": 2 * int(added.group(1)), "procs": int(loop.group(2))}
    return best


def run_pdstudy(m, floop):
    cmd = [PDSTUDY, "bench", "--threads", "2", "--nx", str(NX), "--ny", str(NY), "--m", str(m),
           "--steps", str(STEPS), "--json", "--kernel", "constant", "--rounds", "5",
           "--loop", floop]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"pdstudy failed: {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def pooled(runs):
    """Several `pdstudy bench --json` reports as one: the best rounds over all of them, the
    mean of their round-by-round medians (the fields printed; the others are dropped)."""
    out = {k: runs[0][k] for k in ("bonds", "threads", "isa", "force_loop")}
    for key in ("bups_single", "bups_all", "bups_force_single", "bups_force_all",
                "bups_independent"):
        out[key] = max(r[key] for r in runs)
    out["speedup_independent"] = out["bups_independent"] / out["bups_single"]
    out["speedup_round_median"] = sum(r["speedup_round_median"] for r in runs) / len(runs)
    return out


def main():
    rows = []
    version = None
    for m in MS:
        expect = lattice_directed_bonds(NX, NY, m)
        lmp = run_lammps(m)
        version = lmp["version"]
        if lmp["bonds"] != expect:
            sys.exit(f"m = {m}: LAMMPS has {lmp['bonds']} directed bonds, the 2D lattice family "
                     f"{expect}: the slab is not the 2D family")
        if lmp["atoms"] != NX * NY or lmp["procs"] != 1 or lmp["steps"] != STEPS:
            sys.exit(f"m = {m}: unexpected LAMMPS run {lmp}")
        # bpm and pdstudy alternate, twice, and each keeps its best: the two codes see the same
        # minutes of a machine whose speed drifts (by up to a quarter, measured).
        bpm, exact, fast = None, [], []
        for _ in range(2):
            b = run_bpm(m, 1)
            bpm = b if bpm is None or b["time"] < bpm["time"] else bpm
            exact.append(run_pdstudy(m, "exact"))
            fast.append(run_pdstudy(m, "fast"))
        exact, fast = pooled(exact), pooled(fast)
        if bpm["bonds"] != expect or bpm["procs"] != 1:
            sys.exit(f"m = {m}: LAMMPS bpm has {bpm['bonds']} directed bonds on {bpm['procs']} "
                     f"procs, the 2D lattice family {expect}")
        lmp_bups = lmp["bonds"] * STEPS / lmp["time"]
        bpm_bups = bpm["bonds"] * STEPS / bpm["time"]
        for pd in (exact, fast):
            if pd["bonds"] != expect:
                print(f"note: m = {m}: pdstudy reports {pd['bonds']} directed bonds, lattice {expect}")
        rows.append((m, lmp_bups, bpm_bups, exact, fast))
    print(f"LAMMPS version: {version} (PyPI wheel, 1 MPI rank, 1 OpenMP thread)")
    print(f"lattice {NX} x {NY}, {STEPS} steps, constant (PMB) kernel; BUPS = directed bond updates/s")
    print(f"{'m':>2} {'peri/pmb':>9} {'bpm/spring':>10} {'exact 1t':>9} {'fast 1t':>9} "
          f"{'fast/peri':>9} {'exact/bpm':>9} {'fast/bpm':>8} {'2t speed-up exact, fast':>24} "
          f"{'(round by round)':>17} {'2 copies at once exact, fast':>29}")
    met = {"exact": True, "fast": True}
    slow = {"exact": [], "fast": []}
    for m, lb, bb, ex, fa in rows:
        sx, sf = ex["bups_all"] / ex["bups_single"], fa["bups_all"] / fa["bups_single"]
        print(f"{m:>2} {lb:>9.3e} {bb:>10.3e} {ex['bups_single']:>9.3e} {fa['bups_single']:>9.3e} "
              f"{fa['bups_single'] / lb:>9.1f} {ex['bups_single'] / bb:>9.2f} "
              f"{fa['bups_single'] / bb:>8.2f} {sx:>12.2f}, {sf:.2f} "
              f"{ex['speedup_round_median']:>11.2f}, {fa['speedup_round_median']:.2f} "
              f"{ex['speedup_independent']:>23.2f}, {fa['speedup_independent']:.2f}")
        for name, pd, sp in (("exact", ex, sx), ("fast", fa, sf)):
            met[name] &= pd["bups_single"] / bb >= 10.0 and sp >= 1.85
            if pd["speedup_independent"] < 1.85:
                slow[name].append(f"{pd['speedup_independent']:.2f}x one copy at m = {m}")
    for name, label in (("exact", "target (the default loop, exact"), ("fast", "the same for the fast loop")):
        what = ": >= 10x bpm/spring and a 2-thread speed-up >= 1.85 best/best at every m):" \
            if name == "exact" else ":"
        print(f"{label}{what}", "met" if met[name] else "NOT met")
        if not met[name] and slow[name]:
            print(f"  note: in these minutes two independent one-thread copies of the {name} loop's "
                  f"run at once reached only {', '.join(slow[name])}")
    print("(round by round: the mean over the two invocations of the median over rounds of a "
          "round's 1-thread over its 2-thread time; 2 copies at once: two independent one-thread "
          "runs together over one alone, best rounds)")


if __name__ == "__main__":
    main()
