"""Calibrate the error model of analysis/errors.py against replicate scatter.

R independent replicate ensembles (distinct seeds everywhere: no seed is
shared between points or replicates), each the full estimator: per-seed
slopes over the first e-fold, the pooled variance model fitted on that
replicate alone, k_alpha and its alpha fit, the growth with log10 n, and the
old noise-weighted k.  Prints reported se / replicate sd per number.

    PYTHONPATH=src python bench/calibrate_errors.py [--replicates 40] [--seeds 4] [--out table.csv]
"""

import argparse
import math
import time

import numpy as np
import pandas as pd

import granular_gas as gg
from granular_gas.analysis.collapse import detect_in_run
from granular_gas.analysis.calibration import calibration_table, estimator_numbers
from granular_gas.analysis.errors import fit_variance_model, point_table


def ensemble(replicate, ns, alphas, seeds, haff_times, points, init, base, shared=False):
    out = []
    for n in ns:
        for alpha in alphas:
            tau_end = haff_times / (1 - alpha * alpha)
            grid = np.linspace(0.0, tau_end, points)
            ln_T = np.full((seeds, points), np.nan)
            onset = np.full(seeds, np.nan)
            for s in range(seeds):
                if shared:  # main's scheme: seeds 0..S-1 of a replicate reused at every alpha
                    seed = base + (replicate * len(ns) + ns.index(n)) * seeds + s
                else:
                    seed = base + ((replicate * len(ns) + ns.index(n)) * len(alphas) + alphas.index(alpha)) * seeds + s
                ds = gg.simulate(n=n, length=float(n), alpha=alpha, seed=seed, init=init, tau_end=tau_end, record_tau=grid)
                m = ds.sizes["tau"]
                ln_T[s, :m] = ds["ln_T"].values
                slow = detect_in_run(ds)["onset_tau"]
                eng = ds.attrs.get("collapse_tau", math.nan)
                onset[s] = np.nanmin([math.nan if slow is None else slow, eng, math.inf])
                onset[s] = math.nan if onset[s] == math.inf else onset[s]
            out.append({"n": n, "alpha": alpha, "tau": grid, "ln_T_seed": ln_T, "collapse_tau": onset})
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--replicates", type=int, default=40)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--n", type=int, nargs="+", default=[300, 1000, 3000])
    ap.add_argument("--alpha", type=float, nargs="+", default=[0.7, 0.9, 0.95])
    ap.add_argument("--haff-times", type=float, default=3.0)
    ap.add_argument("--points", type=int, default=121)
    ap.add_argument("--init", default="uniform")
    ap.add_argument("--base-seed", type=int, default=10_000_000)
    ap.add_argument("--out", default=None)
    ap.add_argument("--shared-seeds", action="store_true", help="reuse one seed set for every alpha at an n (main's scheme)")
    a = ap.parse_args()
    gg.warm_up()
    t0 = time.process_time()
    numbers, models, tables = [], [], []
    for r in range(a.replicates):
        pts = ensemble(r, a.n, a.alpha, a.seeds, a.haff_times, a.points, a.init, a.base_seed, a.shared_seeds)
        table = point_table(pts)
        model = fit_variance_model(table)
        nums = estimator_numbers(table, model)
        nums.insert(0, "replicate", r)
        numbers.append(nums)
        models.append({"replicate": r, **{k: model[k] for k in ("ln_A", "c_exponent", "n_exponent", "chi2_per_dof")}})
        table.insert(0, "replicate", r)
        tables.append(table)
    cpu = time.process_time() - t0
    numbers = pd.concat(numbers, ignore_index=True)
    cal = calibration_table(numbers)
    pd.set_option("display.width", 200)
    pd.set_option("display.max_rows", 500)
    cols = ["quantity", "R", "mean", "sd", "se_mean", "ratio", "ratio_se", "z"]
    print(cal[cols].to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    m = pd.DataFrame(models)
    print("\nvariance model per replicate (mean, sd):")
    print(m.drop(columns="replicate").agg(["mean", "std"]).to_string(float_format=lambda x: f"{x:.4g}"))
    allt = pd.concat(tables)
    print("window reasons:", allt["window_end_reason"].value_counts().to_dict(), " statuses:", allt["status"].value_counts().to_dict())
    print(f"CPU {cpu:.1f} s for {a.replicates * len(a.n) * len(a.alpha) * a.seeds} runs")
    if a.out:
        cal.to_csv(a.out, index=False)


if __name__ == "__main__":
    main()
