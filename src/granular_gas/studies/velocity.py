"""Figure 7: velocity distributions during cooling, pooled over seeds.

compute: the histograms of v/sqrt(T) of every run -> pooled densities per
tau, and one row per run (regularisation, collapse, time).
"""

from __future__ import annotations

import pandas as pd

from ..analysis.distributions import kurtosis_from_histogram, pooled_histograms
from ..output import open_run
from .runs import regularization_note, run_row


def load(inputs):
    return {"runs": [open_run(p) for p in inputs["runs"]]}


def compute(data):
    runs = data["runs"]
    p = pooled_histograms(runs)
    edges = p["c_edge"].values
    rows = []
    for i, tau in enumerate(p["histogram_tau"].values):
        rows.append(pd.DataFrame({
            "tau": float(tau), "seeds": int(p["seeds"].values[i]), "c": p["c"].values,
            "c_lo": edges[:-1], "c_hi": edges[1:], "density": p["density"].values[i],
        }))
    return {"distributions": pd.concat(rows, ignore_index=True), "runs": pd.DataFrame([run_row(r) for r in runs])}


def summarise(tables):
    d = tables["distributions"]
    taus, kurt = [], []
    for tau, g in d.groupby("tau", sort=True):
        taus.append(float(tau))
        kurt.append(float(kurtosis_from_histogram(g["density"].values, g["c"].values, (g["c_hi"] - g["c_lo"]).values)))
    return {"tau": taus, "kurtosis": kurt, "regularized_fraction": float(tables["runs"]["regularized_fraction"].mean())}


def render(s):
    kurt = ", ".join(f"{k:.2f} (τ = {t:g})" for t, k in zip(s["tau"], s["kurtosis"]))
    return (f"Figure 7: kurtosis ⟨c⁴⟩/⟨c²⟩² = {kurt} (uniform 1.8, Gaussian 3); "
            f"TC made {100 * s['regularized_fraction']:.1f}% elastic.")


def plot(tables, outputs, style):
    from ..plots.figures import velocity_distributions

    runs = tables["runs"]
    r = runs.iloc[0]
    note = regularization_note(r["regularization"], r["t_c"], r["delta"], float(runs["regularized_fraction"].mean()))
    velocity_distributions(tables["distributions"], r, outputs["fig7"], note, style=style)

