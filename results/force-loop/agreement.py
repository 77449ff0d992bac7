#!/usr/bin/env python3
"""The fast force loop against the exact one on the paper's plate (issue 19).

Reads results/force-loop/runs.parquet (studies/force-loop.toml: 2 and 4 MPa, M = 0 and 5 %,
10 seeds, both loops; seed k has the same pre-broken bonds under both, so each pair of runs
differs by the loop alone) and results/convergence/convergence.parquet (the plate's
discretisation error at the paper's resolution: the metric at Dx = 0.25 mm against the finest
lattice of the same series), and prints a Markdown table: per load, M and metric, the exact and
fast means, the paired mean difference with its 95 % t interval (n pairs; M = 0 is one
deterministic run per loop, one pair; "identical" when every pair agrees bit for bit), and the
discretisation error to compare it with. The convergence series ran at 4 MPa with a 1 mm
thickness (the study's default thickness is Dx), so a relative discretisation error there is
applied to this study's exact mean; an absolute one (angles) is taken as it is.

Needs pyarrow, pandas and scipy:

    python3 results/force-loop/agreement.py > results/force-loop/agreement.md
"""
import math
import os
import sys

import pyarrow.parquet as pq
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.dirname(HERE)
METRICS = [("crack_length", "m"), ("deflection_angle", "°"), ("abs_deflection", "°"),
           ("lateral_offset", "m"), ("branch_count", ""), ("branched", ""),
           ("branching_time", "s"), ("asymmetry_index", ""), ("max_crack_speed", "m/s"),
           ("mean_crack_speed", "m/s"), ("dissipated_energy", "J")]


def discretisation():
    """(error, kind) of the metric at 0.25 mm against the finest level, per (M, metric), from
    the convergence suite: kind "relative" or "absolute", as the suite reports it."""
    t = pq.read_table(os.path.join(RESULTS, "convergence", "convergence.parquet")).to_pandas()
    out = {}
    for series, m in [("plate-dx", 0.0), ("plate-dx-M5", 0.05)]:
        s = t[(t.series == series) & (t.status == "ok")]
        for q, g in s.groupby("quantity"):
            at = g[abs(g.spacing - 0.25e-3) < 1e-9]
            if len(at) == 1 and not math.isnan(at.error.iloc[0]):
                out[(m, q)] = (abs(at.error.iloc[0]), at.error_kind.iloc[0])
    return out


def main():
    t = pq.read_table(os.path.join(HERE, "runs.parquet")).to_pandas()
    t = t[t.status == "ok"]
    # A deterministic run (M = 0) is one observation: its seeds are copies, not replicates.
    if "copy_of" in t.columns:
        t = t[t.copy_of.isna() | (t.copy_of == "")]
    loop = "solver.force_loop" if "solver.force_loop" in t.columns else "solver_force_loop"
    load = "load" if "load" in t.columns else "loading.load"
    disc = discretisation()
    print("| load (MPa) | M | metric | unit | exact mean | fast mean | fast − exact (95 % CI) | n pairs | identical pairs | discretisation error at Δx = 0.25 mm |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    worst = []
    for (ld, m), g in t.groupby([load, "heterogeneity"]):
        ex = g[g[loop] == "exact"].set_index("seed_index")
        fa = g[g[loop] == "fast"].set_index("seed_index")
        seeds = sorted(set(ex.index) & set(fa.index))
        for q, unit in METRICS:
            pairs = [(float(ex.loc[s, q]), float(fa.loc[s, q])) for s in seeds]
            pairs = [(a, b) for a, b in pairs if not (math.isnan(a) or math.isnan(b))]
            if not pairs:
                continue
            d = [b - a for a, b in pairs]
            n = len(d)
            mean = sum(d) / n
            same = sum(1 for a, b in pairs if a == b)
            if same == n:
                ci = "0 (identical)"
            elif n > 1:
                sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1))
                h = stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)
                ci = f"{mean:+.2e} ({mean - h:+.2e}, {mean + h:+.2e})"
            else:
                ci = f"{mean:+.2e} (one pair)"
            em = sum(a for a, _ in pairs) / n
            fm = sum(b for _, b in pairs) / n
            e = disc.get((m, q))
            if e is None:
                err = None
            elif e[1] == "relative":
                err = e[0] * abs(em)
            else:
                err = e[0]
            print(f"| {ld / 1e6:g} | {m:g} | {q} | {unit} | {em:.4g} | {fm:.4g} | {ci} | {n} | {same} | "
                  f"{'–' if err is None else f'{err:.2g}'} |")
            if err is not None and err > 0:
                worst.append((abs(mean) / err, ld, m, q))
    if worst:
        r, ld, m, q = max(worst)
        print(f"\nLargest |mean difference| / discretisation error: {r:.1e} ({q}, {ld / 1e6:g} MPa, "
              f"M = {m:g}). Discretisation errors: the convergence suite's plate series at 4 MPa "
              f"(plate-dx, plate-dx-M5), Dx = 0.25 mm against the finest lattice.")


if __name__ == "__main__":
    sys.exit(main())
