"""Figure 7: velocity distributions during cooling, pooled over seeds.

compute: the histograms of v/sqrt(T) of every run -> pooled densities per
tau, and one row per run (regularisation, collapse, time).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.distributions import grain_kurtosis, pooled_histograms
from ..output import open_run
from ..theory import KURTOSIS_GAUSSIAN, KURTOSIS_UNIFORM
from .runs import past_collapse_note, regularization_note, run_row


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
    return {"distributions": pd.concat(rows, ignore_index=True), "moments": grain_kurtosis(runs),
            "runs": pd.DataFrame([run_row(r) for r in runs])}


def summarise(tables):
    m = tables["moments"]
    runs = tables["runs"]
    past = np.exp(runs["snapshot_ln_t"] - runs["collapse_ln_t"])
    return {"tau": m["tau"].tolist(), "kurtosis": m["kurtosis"].tolist(), "kurtosis_se": m["kurtosis_se"].tolist(),
            "seeds": m["seeds"].tolist(), "regularized_fraction": float(runs["regularized_fraction"].mean()),
            "collapse_tau": [float(x) for x in runs["collapse_tau"] if np.isfinite(x)],
            "t_over_t_collapse": [float(x) for x in past[np.isfinite(past)]]}


def render(s):
    kurt = ", ".join(f"{k:.3f} ± {e:.3f} (τ = {t:g})" if np.isfinite(e) else f"{k:.3f} (τ = {t:g}, one seed)"
                     for t, k, e in zip(s["tau"], s["kurtosis"], s["kurtosis_se"]))
    text = (f"Figure 7: kurtosis ⟨c⁴⟩/⟨c²⟩² of the grains' velocities, mean over seeds ± se: {kurt} "
            f"(uniform {KURTOSIS_UNIFORM:g}, Gaussian {KURTOSIS_GAUSSIAN:g}); TC made {100 * s['regularized_fraction']:.1f}% of collisions elastic")
    if s["t_over_t_collapse"]:
        r = s["t_over_t_collapse"]
        text += (f"; the collapse it passes sets in at τ = {min(s['collapse_tau']):.3g} … {max(s['collapse_tau']):.3g}, "
                 f"and the last distribution is at {min(r):.2f} … {max(r):.2f} times its physical time")
    return text + "."


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "fig7": (
        "Figure 7 of the paper: the distribution of the scaled velocity v/sqrt(T) at "
        "several tau, pooled over the seeds of ensemble "
        "``{figures[velocity][ensemble]}``; dashed: a Gaussian "
        "of the same variance; the lowest panel shows every tau on a log scale, for the "
        "tails.  The case collapses without "
        "regularisation, so it runs with the TC model (title: t_c and the elastic "
        "fraction).  The kurtosis at each tau is in summary.json."
    ),
}
# the README gallery's row of each figure: (this work, what the paper showed)
GALLERY = {
    "fig7": (
        "α = 0.95, n = L = 3·10⁴: distributions of v/√T from τ = 0 to 100, with a Gaussian (TC model); below, every τ on a log scale for the tails; the kurtosis per τ is in the results below",
        "Fig. 7: uniform → bimodal → Gaussian with wide wings",
    ),
}


def plot(tables, outputs, style):
    from ..plots.figures import velocity_distributions

    runs = tables["runs"]
    r = runs.iloc[0]
    note = regularization_note(r["regularization"], r["t_c"], r["delta"], float(runs["regularized_fraction"].mean()))
    note += past_collapse_note(runs)
    velocity_distributions(tables["distributions"], r, outputs["fig7"], note, style=style)


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs

    return {"runs": ensemble_runs(cfg, out, cfg["figures"]["velocity"]["ensemble"])}
