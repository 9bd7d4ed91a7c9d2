"""Check the form of the pooled variance model on many seeds per point.

For each (n, alpha): S seeds (distinct), per-seed first-e-fold slopes; the
sample sd of one seed against the model fitted on all points, and n var/c^3.

    PYTHONPATH=src python bench/variance_model_check.py
"""

import time

import numpy as np
import pandas as pd

import granular_gas as gg
from granular_gas.analysis.errors import fit_variance_model, model_sd_one, point_table

PLAN = {300: 24, 1000: 24, 3000: 24, 10000: 16, 30000: 8}
ALPHAS = (0.6, 0.7, 0.8, 0.9, 0.95, 0.98)


def main(init="uniform", haff_times=3.0, points=121):
    gg.warm_up()
    t0 = time.process_time()
    pts = []
    for n, seeds in PLAN.items():
        for j, alpha in enumerate(ALPHAS):
            tau_end = haff_times / (1 - alpha * alpha)
            grid = np.linspace(0, tau_end, points)
            y = np.full((seeds, points), np.nan)
            onset = np.full(seeds, np.nan)
            for s in range(seeds):
                ds = gg.simulate(n=n, length=float(n), alpha=alpha, seed=20_000_000 + n * 100 + 37 * j + 997 * s,
                                 init=init, tau_end=tau_end, record_tau=grid)
                y[s, : ds.sizes["tau"]] = ds["ln_T"].values
                onset[s] = ds.attrs.get("collapse_tau", np.nan)
            pts.append({"n": n, "alpha": alpha, "tau": grid, "ln_T_seed": y, "collapse_tau": onset})
    table = point_table(pts)
    model = fit_variance_model(table)
    sd1, rel = model_sd_one(model, table["n"].values, table["alpha"].values)
    table["sd_one_model"] = sd1
    table["sample_over_model"] = table["sd_one"] / sd1
    table["n_var_over_c3"] = table["n"] * table["sd_one"] ** 2 / table["one_minus_alpha2"] ** 3
    pd.set_option("display.width", 200)
    print(table[["n", "alpha", "seeds", "window_length", "two_gamma", "sd_one", "sd_one_model", "sample_over_model", "n_var_over_c3"]]
          .to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in model.items() if k not in ("cov",)})
    print(f"CPU {time.process_time() - t0:.1f} s")


if __name__ == "__main__":
    main()
