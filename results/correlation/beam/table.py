"""The beam table of results/README.md (correlation/beam) and its tests, from the stored runs.

    python3 results/correlation/beam/table.py   (needs pandas, pyarrow, scipy)

Rows: the independent bonds (paper-beam-2mm, M = 5 %, same base seed) and each λ of
correlation-beam. Per row: n of runs with a fitted trunk (|deflection| defined) among the `ok`
ones, the mean |deflection| with its 95 % t interval, the runs above 7° and the largest with its
resolution, the mean |lateral offset| (mm) with its 95 % t interval, the runs with more than one
branch, the mean peak load with its 95 % t interval. Tests against the independent row:
Fisher's exact test (two-sided) on the runs above 7°, Welch's t on |deflection|; over the
correlated `ok` runs, Spearman's ρ of |deflection| and of the peak load against λ.
"""

import pathlib

import numpy as np
import pandas as pd
from scipy import stats

root = pathlib.Path(__file__).resolve().parents[3]
beam = pd.read_parquet(root / "results/correlation/beam/runs.parquet")
indep = pd.read_parquet(root / "results/paper-beam-2mm/runs.parquet")
indep = indep[(indep.heterogeneity == 0.05) & indep.copy_of.isna()]
beam = beam[beam.copy_of.isna()] if "copy_of" in beam else beam


def t_ci(x):
    x = np.asarray(x, float)
    m = x.mean()
    h = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return m, m - h, m + h


def row(name, g):
    ok = g[g.status == "ok"]
    d = ok.abs_deflection.dropna()
    above = ok[ok.abs_deflection > 7.0].sort_values("abs_deflection")
    big = ok.loc[ok.abs_deflection.idxmax()] if len(d) else None
    m, lo, hi = t_ci(d) if len(d) > 1 else (float("nan"),) * 3
    pm, plo, phi = t_ci(ok.peak_load)
    lat = ok.abs_lateral_offset.dropna() * 1e3
    om, olo, ohi = t_ci(lat) if len(lat) > 1 else (float("nan"),) * 3
    branched = int((ok.branch_count > 1).sum())
    largest = (
        f"{big.abs_deflection:.2f}° (resolution {big.deflection_resolution:.2f}°)"
        if big is not None
        else "–"
    )
    above_txt = ", ".join(f"{v:.2f}°" for v in above.abs_deflection)
    statuses = g.status.value_counts().to_dict()
    print(
        f"| {name} | {len(d)} ({len(ok)} ok of {len(g)} stored; {statuses}) | {m:.2f}° [{lo:.2f}, {hi:.2f}] "
        f"| {len(above)}{' (' + above_txt + ')' if len(above) else ''} "
        f"| {largest} "
        f"| {om:.2f} [{olo:.2f}, {ohi:.2f}] (n = {len(lat)}) | {branched}/{len(ok)} "
        f"| {pm:.2f} [{plo:.2f}, {phi:.2f}] |"
    )
    return d, above, ok


print(
    "| λ | n (deflection) | |deflection| | runs above 7° | largest "
    "| |lateral offset| mm | branched | peak load N |"
)
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
d0, a0, ok0 = row("independent (paper-beam-2mm, M = 5 %)", indep)
lam = "heterogeneity.correlation_length"
per = {}
for v, g in beam.groupby(lam):
    per[v] = row(f"λ = {v * 1e3:g} mm", g)

print()
for v, (d, above, ok) in per.items():
    _, p_f = stats.fisher_exact(
        [[len(above), len(d) - len(above)], [len(a0), len(d0) - len(a0)]]
    )
    w = stats.ttest_ind(d, d0, equal_var=False)
    diff = d.mean() - d0.mean()
    ci = w.confidence_interval(0.95)
    print(
        f"λ = {v * 1e3:g} mm: runs above 7° {len(above)}/{len(d)} against {len(a0)}/{len(d0)}: "
        f"Fisher p = {p_f:.3f}; |deflection| {diff:+.2f}° [{ci.low:.2f}, {ci.high:.2f}] "
        f"(Welch t = {w.statistic:.2f}, df = {w.df:.1f}, p = {w.pvalue:.3f}; n = {len(d)} against {len(d0)})"
    )

ok = beam[beam.status == "ok"]
dd = ok.dropna(subset=["abs_deflection"])
r1 = stats.spearmanr(dd[lam], dd.abs_deflection)
r2 = stats.spearmanr(ok[lam], ok.peak_load)
print(
    f"Spearman |deflection| against λ: ρ = {r1.statistic:.2f}, p = {r1.pvalue:.2f} (n = {len(dd)}); "
    f"peak load against λ: ρ = {r2.statistic:.2f}, p = {r2.pvalue:.2f} (n = {len(ok)})"
)
print()
print("stop reasons and cost per λ:")
for v, g in beam.groupby(lam):
    print(
        f"  λ = {v * 1e3:g} mm: {g.stop_reason.value_counts().to_dict()}; "
        f"force evaluations {int(g.steps.min())}–{int(g.steps.max())}, wall {g.wall_s.min():.0f}–{g.wall_s.max():.0f} s"
    )
