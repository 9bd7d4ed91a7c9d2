"""Figure 7: velocity distributions during cooling, at equal physical time, over seeds.

The runs record histograms of c = v/sqrt(T) and the grains' moments on a
tau grid; each seed's state is read at the same physical times t omega0
(initial collision times), interpolated in t between records, up to the
stall of its clock (the slow collapse that the TC model passes: after it,
tau runs on while t hardly advances, so every later tau shows one frozen
state).  The stall's own state and the run's end are kept as states of
their own.  Per state: the pooled density, the kurtosis <c^4>/<c^2>^2 and
the tail fraction P(|c| > tail_cut), each with its standard error over
seeds; the tail fraction against a Gaussian's answers "wide wings?".

compute: the runs -> pooled densities per state, the statistics per state,
and one row per run (regularisation, stall, how far t moved after it).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..analysis.distributions import seed_states, tail_excess
from ..analysis.moments import moment_summary
from ..output import open_run
from ..theory import KURTOSIS_GAUSSIAN, KURTOSIS_UNIFORM
from .runs import regularization_note, run_row

LABELS = {"t": "at equal t", "stall": "at each seed's clock stall", "end": "at the run's end"}


def load(inputs):
    return {"runs": [open_run(p) for p in inputs["runs"]]}


def _key(s):
    return (s["label"], s["t_omega0"] if s["label"] == "t" else math.nan)


def compute(data, t_omega0=(0.0, 10.0, 30.0, 100.0, 300.0), tail_cut=3.0):
    """``t_omega0``: the physical times of the distributions (initial collision
    times, >= 0; taken in increasing order); ``tail_cut``: the |c| of the tail fraction (a bin edge)."""
    t_omega0 = sorted({float(s) for s in t_omega0})
    if any(s < 0 or not math.isfinite(s) for s in t_omega0):
        raise ValueError(f"figures.velocity.t_omega0 must be finite and >= 0; got {t_omega0}")
    runs = data["runs"]
    per_seed = [seed_states(r, t_omega0, tail_cut) for r in runs]
    c = runs[0]["c"].values
    edges = runs[0]["c_edge"].values
    dist, stats = [], []
    keys = list(dict.fromkeys(_key(s) for p in per_seed for s in p["states"]))
    for key in keys:
        states = [s for p in per_seed for s in p["states"] if _key(s) == key and s["reached"]]
        label = key[0]
        when = key[1] if label == "t" else float(np.mean([s["t_omega0"] for s in states])) if states else math.nan
        seeds = len(states)
        past = int(sum(s["past_stall"] for s in states))
        row = {"state": label, "t_omega0": when, "seeds": seeds, "seeds_past_stall": past,
               "kurtosis": math.nan, "kurtosis_se": math.nan}
        moments = [s for s in states if math.isfinite(s["c4"])]
        if len(moments) >= 2:
            m = moment_summary(np.array([s["c2"] for s in moments]), np.array([s["c4"] for s in moments]))
            row.update(kurtosis=m["kurtosis"], kurtosis_se=m["kurtosis_se"])
        elif moments:
            row["kurtosis"] = moments[0]["kurtosis"]
        row.update(tail_excess([s["tail"] for s in states], tail_cut))
        row["tail_cut"] = float(tail_cut)
        stats.append(row)
        if seeds:
            density = np.mean([s["density"] for s in states], axis=0)
            dist.append(pd.DataFrame({"state": label, "t_omega0": when, "seeds": seeds, "seeds_past_stall": past, "c": c,
                                      "c_lo": edges[:-1], "c_hi": edges[1:], "density": density}))
    rows = []
    for r, p in zip(runs, per_seed):
        row = run_row(r)
        row.update(stall_t_omega0=p["stall_t_omega0"], stall_tau=p["stall_tau"], end_t_omega0=p["end_t_omega0"],
                   t_advance_after_stall=(p["end_t_omega0"] / p["stall_t_omega0"] - 1) if math.isfinite(p["stall_t_omega0"]) else math.nan)
        rows.append(row)
    return {"distributions": pd.concat(dist, ignore_index=True), "moments": pd.DataFrame(stats), "runs": pd.DataFrame(rows)}


def _f(x):
    return float(x) if x is not None and math.isfinite(float(x)) else None


def summarise(tables):
    m, runs = tables["moments"], tables["runs"]
    stalled = runs[np.isfinite(runs["stall_t_omega0"])]
    keep = ["state", "t_omega0", "seeds", "seeds_past_stall", "kurtosis", "kurtosis_se", "tail", "tail_se", "gaussian", "tail_z", "wings"]
    rows = [{k: (_f(v) if isinstance(v, (float, np.floating)) else (int(v) if isinstance(v, (np.integer,)) else v)) for k, v in r.items() if k in keep}
            for r in m.to_dict("records")]
    return {"states": rows, "tail_cut": float(m["tail_cut"].iloc[0]), "seeds": int(len(runs)),
            "regularized_fraction": float(runs["regularized_fraction"].mean()),
            "stalled_seeds": int(len(stalled)),
            "stall_t_omega0": [float(stalled["stall_t_omega0"].min()), float(stalled["stall_t_omega0"].max())] if len(stalled) else None,
            "stall_tau": [float(stalled["stall_tau"].min()), float(stalled["stall_tau"].max())] if len(stalled) else None,
            "t_advance_after_stall": [float(stalled["t_advance_after_stall"].min()), float(stalled["t_advance_after_stall"].max())] if len(stalled) else None}


def _pm(x, e, digits=3, scale=1.0):
    if x is None:
        return "–"
    return f"{scale * x:.{digits}f} ± {scale * e:.{digits}f}" if e is not None else f"{scale * x:.{digits}f} (one seed)"


def _z(z):
    if z is None:
        return "–"
    if math.isinf(z):
        return "every seed none" if z < 0 else "every seed above"
    return f"{z:+.1f}"


def render(s):
    cut = s["tail_cut"]
    gauss = next((r["gaussian"] for r in s["states"]), math.nan)
    lines = [f"Figure 7 at equal physical time t ω0 (initial collision times), {s['seeds']} seeds, mean ± se over the seeds "
             f"that reached each time: kurtosis ⟨c⁴⟩/⟨c²⟩² of the grains (uniform {KURTOSIS_UNIFORM:g}, Gaussian "
             f"{KURTOSIS_GAUSSIAN:g}) and the tail fraction P(|c| > {cut:g}) against a Gaussian's {100 * gauss:.2f}% "
             "(wide wings: above it by more than 2 se):", "",
             f"| state | t ω0 | seeds (past their stall) | kurtosis | P(|c| > {cut:g}) (%) | (P − Gaussian)/se | tails |",
             "|---|---:|---:|---:|---:|---:|---|"]
    for r in s["states"]:
        if not r["seeds"]:
            continue
        lines.append(f"| {LABELS[r['state']]} | {r['t_omega0']:.3g} | {r['seeds']} ({r['seeds_past_stall']}) | "
                     f"{_pm(r['kurtosis'], r['kurtosis_se'])} | {_pm(r['tail'], r['tail_se'], 3, 100)} | {_z(r['tail_z'])} | {r['wings']} |")
    text = "\n".join(lines) + "\n\n"
    if s["stall_t_omega0"]:
        a, b = s["stall_t_omega0"]
        lo, hi = s["t_advance_after_stall"]
        text += (f"The clock stalls (the slow collapse that TC passes) in {s['stalled_seeds']} of {s['seeds']} seeds, "
                 f"at t ω0 = {a:.3g} … {b:.3g} (τ = {s['stall_tau'][0]:.3g} … {s['stall_tau'][1]:.3g}); from there to the "
                 f"run's end t advances by only {100 * lo:.2g} … {100 * hi:.2g}%, so every later τ shows the state at the stall. ")
    else:
        text += "No seed's clock stalls. "
    return text + f"TC made {100 * s['regularized_fraction']:.1f}% of collisions elastic."


def headline(s):
    stall = next((r for r in s["states"] if r["state"] == "stall" and r["seeds"]), None)
    if stall is None:
        return []
    return [(f"figure 7 at each seed's clock stall: kurtosis; P(|c| > {s['tail_cut']:g}) (Gaussian 3; {100 * stall['gaussian']:.2f}%)",
             f"{_pm(stall['kurtosis'], stall['kurtosis_se'])}; {_pm(stall['tail'], stall['tail_se'], 3, 100)}% ({stall['wings']} tails, "
             f"{stall['seeds']} seeds)", "tables/velocity_moments.csv")]


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
# the most states figure 7's log panel draws: a dozen shades of one colour map cannot be told apart
TAIL_STATES = 6
CAPTIONS = {
    "fig7": (
        'Figure 7 of the paper at equal physical time: the distribution of the scaled velocity v/sqrt(T) '
        'of every seed of ensemble ``{figures[velocity][ensemble]}`` read at the same t omega0 (initial '
        'collision times; between two records of every tau), pooled over the seeds that reached it, and '
        "at each seed's clock stall (red); dashed: a Gaussian of the same variance. The case collapses "
        'without regularisation, so it runs with the TC model (title: t_c and the elastic fraction); the '
        'TC model passes a slow collapse at which the clock stalls: tau runs on while t hardly advances, '
        'so every later tau shows the state at the stall. Below: the states on a log scale, for the '
        f'tails (at most {TAIL_STATES}, evenly over those above, the first and the stall among them; the title '
        'says how many); the kurtosis and the tail fraction (grains with abs(c) > 3) against t omega0 with their '
        "standard errors over seeds (dashed: the Gaussian's 3 and 0.27%; shaded: the range of the seeds' "
        "stalls; triangles: the runs' end). Wide wings or not is read from the tail fraction against the "
        "Gaussian's, in the results block."
    ),
}
# the README gallery's row of each figure: (this work, what the paper showed)
GALLERY = {
    "fig7": (
        "α = 0.95, n = L = 3·10⁴ (TC model): distributions of v/√T at equal physical time up to each seed's clock stall (red), with a Gaussian; below, the tails on a log scale, the kurtosis and P(\\|c\\| > 3) against t ω0",
        "Fig. 7: uniform → bimodal → Gaussian with wide wings",
    ),
}


def plot(tables, outputs, style):
    from ..plots.figures import velocity_distributions

    runs = tables["runs"]
    r = runs.iloc[0]
    note = regularization_note(r["regularization"], r["t_c"], r["delta"], float(runs["regularized_fraction"].mean()))
    velocity_distributions(tables["distributions"], tables["moments"], runs, r, outputs["fig7"], note, style=style, tail_states=TAIL_STATES)


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs

    return {"runs": ensemble_runs(cfg, out, cfg["figures"]["velocity"]["ensemble"])}


def rule_options(cfg):
    fig = cfg["figures"]["velocity"]
    return dict(t_omega0=fig["t_omega0"], tail_cut=fig["tail_cut"])
