"""Validate the clock-stall criterion (analysis/collapse.py) on real runs.

1. The issue's slow collapses (status tau_end, no engine flag).
2. The haff ensembles' runs (uniform and Gaussian, n = 1e3-1e4, alpha 0.6-0.98,
   3 seeds, 321 records to 8 Haff times): the clock ratio inside the fit
   window, flags against the window end and against the engine's collapses,
   and against the end of the 'late' window (depth 3) of beyond.k_windows.
3. Healthy runs: alpha = 1, alpha = 0.99 to tau = 50 and 400.
4. Clustering: gap statistics against the ratio, large n before the onset
   and small rings (n below the collapse size) to tau = 3000.

    PYTHONPATH=src python bench/validate_collapse.py      (about 10 s CPU)
"""

import time

import numpy as np
import pandas as pd

import granular_gas as gg
from granular_gas.analysis.collapse import clock_ratio, detect_in_run
from granular_gas.analysis.haff import fit_window


def stall_tau(tau, t, ahead=5.0, rise=0.02):
    for i in range(1, tau.size):
        j = np.searchsorted(tau, tau[i] + ahead)
        if j >= tau.size:
            return None
        if (t[j] - t[i]) / t[i] < rise:
            return float(tau[i])
    return None


def issue_cases():
    print("== 1. the issue's slow collapses")
    cases = [("haff n=L=1e4 alpha=0.95 seed %d" % s, dict(n=10000, length=1e4, alpha=0.95, seed=s, tau_end=8 / (1 - 0.95**2)), 321)
             for s in (0, 1, 2)]
    cases.append(("velocity n=L=3e4 alpha=0.95 tc 1e-8 seed 0", dict(n=30000, length=3e4, alpha=0.95, seed=0, regularization="tc", t_c=1e-8, tau_end=100), 201))
    for label, kw, pts in cases:
        ds = gg.simulate(record_tau=np.linspace(0, kw["tau_end"], pts), **kw)
        r = detect_in_run(ds)
        print(f"{label:45s} status={ds.attrs['status']} engine_flag={ds.attrs['collapse_detected']} clock_stall_tau={stall_tau(ds['tau'].values, ds['physical_time'].values)} "
              f"onset_tau={r['onset_tau']} onset_t={r['onset_t']} detected_tau={r['detected_tau']} max_ratio={r['max_ratio']:.3g} zero_time_after={r['zero_time_after_onset']}")


def haff_sweep():
    print("== 2. haff runs")
    rows = []
    for init in ("uniform", "gaussian"):
        for n in (1000, 3000, 10000):
            for a in (0.6, 0.7, 0.8, 0.9, 0.95, 0.98):
                te = 8 / (1 - a * a)
                runs = [gg.simulate(n=n, length=float(n), alpha=a, seed=s, init=init, tau_end=te, record_tau=np.linspace(0, te, 321)) for s in range(3)]
                m = min(r.sizes["tau"] for r in runs)
                tau = runs[0]["tau"].values[:m]
                mean = np.mean([r["ln_T"].values[:m] for r in runs], axis=0)
                eng = [r.attrs.get("collapse_tau", np.nan) for r in runs]
                earliest = np.nanmin(eng) if np.any(np.isfinite(eng)) else None
                i0, i1, _ = fit_window(tau, mean, earliest_collapse=earliest)
                drop = mean[0] - mean
                late_end = tau[np.argmax(drop > 3)] if np.any(drop > 3) else np.nan
                for s, r in enumerate(runs):
                    d = detect_in_run(r)
                    tab = clock_ratio(r["tau"].values, r["ln_T"].values, ln_t=r["ln_physical_time"].values, omega0=d["omega0"])
                    inside = tab[tab["tau_end"] <= tau[i1 - 1]]
                    rows.append({"init": init, "n": n, "alpha": a, "seed": s, "window_end": tau[i1 - 1], "late_window_end": late_end,
                                 "ratio_min_window": inside["ratio"].min(), "ratio_max_window": inside["ratio"].max(),
                                 "flagged": d["detected"], "onset": d["onset_tau"], "engine": bool(r.attrs["collapse_detected"]),
                                 "engine_tau": r.attrs.get("collapse_tau", np.nan)})
    df = pd.DataFrame(rows)
    on = df["onset"].astype(float)
    print(f"runs {len(df)}; clock ratio inside the fit windows: {df['ratio_min_window'].min():.3f} - {df['ratio_max_window'].max():.3f}")
    print(f"flagged inside the fit window: {int((df['flagged'] & (on <= df['window_end'])).sum())}")
    print(f"flagged (beyond the window): {int(df['flagged'].sum())}; engine collapses: {int(df['engine'].sum())}; "
          f"flagged but not by the engine: {int((df['flagged'] & ~df['engine']).sum())}; engine but not flagged: {int((~df['flagged'] & df['engine']).sum())}")
    both = df[df["flagged"] & df["engine"]]
    print(f"where both: onset earlier than the engine's collapse_tau in {int((both['onset'].astype(float) < both['engine_tau']).sum())}/{len(both)}, "
          f"by {np.median(both['engine_tau'] - both['onset'].astype(float)):.2f} tau (median)")
    inlate = df["flagged"] & (on <= df["late_window_end"])
    print(f"slow onset inside the 'late' window (depth 1-3): {int(inlate.sum())} runs:")
    print(df[inlate][["init", "n", "alpha", "seed", "late_window_end", "onset", "engine_tau"]].to_string(index=False))


def healthy():
    print("== 3. healthy runs")
    for bnd in ("walls", "periodic"):
        for n in (1000, 10000):
            for a, te in ((1.0, 50), (0.99, 50), (0.99, 400)):
                mx = []
                fl = 0
                for s in range(3):
                    ds = gg.simulate(n=n, length=float(n), alpha=a, seed=s, boundary=bnd, tau_end=te, record_tau=np.linspace(0, te, 321))
                    d = detect_in_run(ds)
                    mx.append(d["max_ratio"])
                    fl += d["detected"]
                print(f"{bnd:9s} n={n:6d} alpha={a} tau_end={te}: flagged {fl}/3, max ratio {max(mx):.3f}")


def clustering():
    print("== 4. clustering without collapse")
    for n, a, te, bnd in ((10000, 0.99, 600, "walls"), (30, 0.9, 3000, "periodic"), (60, 0.95, 3000, "periodic")):
        snaps = np.linspace(te / 10, te, 10)
        ds = gg.simulate(n=n, length=float(n), alpha=a, seed=0, boundary=bnd, tau_end=te, record_tau=np.linspace(0, te, 601),
                         snapshot_tau=snaps, on_collapse="continue")
        d = detect_in_run(ds)
        tab = clock_ratio(ds["tau"].values, ds["ln_T"].values, ln_t=ds["ln_physical_time"].values, omega0=d["omega0"])
        print(f"n={n} alpha={a} {bnd}: engine {ds.attrs['collapse_detected']}, flagged {d['detected']} onset {d['onset_tau']}, max ratio {d['max_ratio']:.3g}")
        for s in snaps:
            g = ds["gap"].sel(snapshot_tau=s).values
            row = tab[tab["tau_start"] <= s].iloc[-1]
            print(f"   tau={s:7.1f} gap CV={g.std() / g.mean():5.2f} (Poisson 1) ratio={row['ratio']:.3g}")


if __name__ == "__main__":
    gg.warm_up()
    t0 = time.process_time()
    issue_cases()
    haff_sweep()
    healthy()
    clustering()
    print(f"CPU {time.process_time() - t0:.1f} s")
