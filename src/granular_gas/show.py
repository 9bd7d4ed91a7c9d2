"""``granular-gas show FILE``: a run file's parameters, status, collapse and metrics, for a person.

Everything shown is read from the file's own attributes (written by
:func:`granular_gas.output.describe` and the slow-collapse judgement of
:mod:`granular_gas.collapse`); nothing is recomputed except T = exp(ln T)
and counts of what the file records.  Reduced units (grain mass 1; see the
file's ``units_note``).
"""

from __future__ import annotations

import math
import os
import warnings

from .output import parameters_from_attributes

# the parameters in the order a person reads them; any others follow, sorted
PARAMETER_ORDER = (
    "n", "length", "alpha", "wall_alpha", "boundary", "v_max", "init", "seed", "x0", "v0",
    "tau_end", "t_end", "max_events", "wall_time", "regularization", "t_c", "delta", "on_collapse", "collapse_run",
    "record_tau", "snapshot_tau", "histogram_tau", "histogram_bins", "histogram_range", "moments_tau", "final_state",
)
WIDTH = 24  # of the label column


class NotARunFile(ValueError):
    """A path that is not a readable run file of ``granular-gas simulate`` (the message says why)."""


def load(path):
    """The run Dataset at ``path``, and notes on reading it (older variable names).

    Raises :class:`NotARunFile` naming the file: it does not exist, it is
    corrupt or another program's, or it is a granular-gas file of another kind
    (an ensemble series, the sticky gas) without a run's status and parameters.
    """
    from .runfile import CorruptFileError, MissingFileError, RenamedVariablesWarning, open_run

    path = os.fspath(path)
    if os.path.isdir(path):
        raise NotARunFile(f"{path!r} is a directory, not a run file")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RenamedVariablesWarning)
        try:
            ds = open_run(path)
        except MissingFileError:
            raise NotARunFile(f"run file {path!r} does not exist") from None
        except CorruptFileError as err:
            raise NotARunFile(f"{path!r} is not a readable run file of granular-gas: {err.reason}") from None
        except OSError as err:
            raise NotARunFile(f"{path!r} cannot be read: {err.strerror or err}") from None
    missing = [key for key in ("status", "parameters_hash", "final_tau") if key not in ds.attrs]
    if missing:
        raise NotARunFile(f"{path!r} is not a run file of granular-gas simulate: it has no {' or '.join(missing)} attribute "
                          f"(a file of another kind: {ds.attrs.get('title', 'no title')!r})")
    try:
        parameters_from_attributes(ds.attrs)
    except ValueError as err:
        raise NotARunFile(f"{path!r} is not a run file of granular-gas simulate: {err}") from None
    return ds, [str(w.message) for w in caught if issubclass(w.category, RenamedVariablesWarning)]


def _number(value):
    """A number as a person reads it: integers with thousands separators, others to 6 significant digits."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int) or (isinstance(value, float) and value.is_integer() and abs(value) < 1e15):
        return f"{int(value):,}"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _count(count, word):
    return f"{count:,} {word}" + ("" if count == 1 else "s")


def _value(value):
    """A parameter's value: 'none', a number, a grid summarised, or the text."""
    if value is None:
        return "none"
    if isinstance(value, list):
        if not value:
            return "none"
        if len(value) <= 6:
            return ", ".join(_number(v) for v in value)
        return f"{len(value):,} values from {_number(value[0])} to {_number(value[-1])}"
    return _number(value)


def _row(label, text, indent=2):
    return f"{' ' * indent}{label:<{WIDTH - indent}} {text}"


def _temperature(ln_T):
    if ln_T < -700:  # exp underflows float64 near -745: say it as exp(ln T)
        return f"exp({ln_T:.6g}) (ln T = {ln_T:.6g}; below the float range)"
    return f"{math.exp(ln_T):.6g} (ln T = {ln_T:.6g})"


def _collapse(a):
    if not int(a.get("collapse_detected", 0)):
        return "none detected by the engine"
    return (f"onset at tau {_number(float(a['collapse_tau']))} (t {_number(float(a['collapse_t']))}), detected at tau "
            f"{_number(float(a['collapse_detected_tau']))}; grains {a['collapse_first_grain']}..{a['collapse_last_grain']} "
            f"({_count(int(a['collapse_grains']), 'grain')}) at x = {_number(float(a['collapse_position']))}; "
            f"{_count(int(a['zero_time_after_collapse']), 'zero-time collision')} after it")


def _slow_collapse(a):
    if "slow_collapse_detected" not in a:
        return "not judged (an older file)"
    if int(a["slow_collapse_detected"]):
        return (f"onset at tau {_number(float(a['slow_collapse_tau']))} (t {_number(float(a['slow_collapse_t']))}); "
                f"criterion: {a['slow_collapse_criterion']}")
    return f"none detected; criterion: {a['slow_collapse_criterion']}"


def _recorded(ds):
    parts = []
    for dim, what in (("tau", "temperature record"), ("snapshot_tau", "snapshot"), ("histogram_tau", "histogram"),
                      ("moments_tau", "moment record")):
        count = ds.sizes.get(dim, 0)
        if count:
            first, last = (_number(float(ds[dim].values[i])) for i in (0, -1))
            parts.append(f"{_count(count, what)} (tau {first})" if count == 1 else f"{_count(count, what)} (tau {first} to {last})")
    if "x_final" in ds:
        parts.append("the final state")
    return "; ".join(parts) if parts else "no series (attributes only)"


def summary(ds, path):
    """The lines ``granular-gas show`` prints for the run Dataset ``ds`` read from ``path``."""
    a = ds.attrs
    params = parameters_from_attributes(a)
    order = [k for k in PARAMETER_ORDER if k in params] + sorted(set(params) - set(PARAMETER_ORDER))
    lines = [f"{path}: {a.get('title', 'a granular-gas run')}",
             _row("written", f"{a.get('history', 'unknown')} ({a.get('source', 'granular-gas')}, code {a.get('code_digest', 'unknown')})", 0),
             _row("units", a.get("units_note", "reduced units"), 0),
             "parameters" + (f" (hash {a['parameters_hash']})" if "parameters_hash" in a else "")]
    lines += [_row(key, _value(params[key])) for key in order]
    lines += [_row("status", f"{a['status']}: {a.get('status_message', '')}", 0),
              _row("collapse (engine)", _collapse(a), 0),
              _row("slow collapse (clock)", _slow_collapse(a), 0),
              "metrics"]
    metrics = [
        ("events", f"{_number(int(a['events']))} ({_count(int(a['collisions']), 'collision')}, {_count(int(a['wall_hits']), 'wall hit')})"),
        ("tau reached", _number(float(a["final_tau"]))),
        ("T at the end", _temperature(float(a["final_ln_T"]))),
        ("t at the end", f"{_number(float(a['final_t']))} (ln t = {float(a['final_ln_t']):.6g})"),
        ("wall time", f"{float(a['wall_time_s']):.3g} s (CPU {float(a['cpu_time_s']):.3g} s; "
                      f"{float(a['collisions_per_second']):.3g} collisions per second)"),
        ("zero-time collisions", _number(int(a["zero_time_collisions"]))),
        ("made elastic", f"{_number(int(a['tc_elastic_collisions']))} by the TC model, "
                         f"{_number(int(a['cutoff_elastic_collisions']))} by the cutoff (fraction {_number(float(a['regularized_fraction']))})"),
        ("energy ledger error", f"{float(a['energy_ledger_error']):.3g} of T0 (worst epoch {float(a['energy_ledger_epoch_error_max']):.3g})"),
        ("renormalisations", _number(int(a["renormalisations"]))),
        ("queue rebuilds", _number(int(a["queue_rebuilds"]))),
    ]
    if "momentum_drift_max" in a:
        metrics.append(("momentum drift", f"{float(a['momentum_drift_max']):.3g} (max; com velocity removed {_number(float(a['com_velocity_removed']))})"))
    lines += [_row(label, text) for label, text in metrics if text is not None]
    missing = a.get("missing_records", "none")  # absent where every record asked for was reached
    lines += [_row("recorded", _recorded(ds), 0), _row("missing records", missing, 0)]
    return lines


def has_temperature_records(ds):
    return "tau" in ds.coords and "ln_T" in ds and ds.sizes["tau"] > 0


def plot(ds, path, out):
    """Draw ln T(tau) of the run ``ds`` into ``out`` (atomically; format from its suffix), marking collapse onsets."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .atomic import atomic_path

    a = ds.attrs
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    try:
        tau = ds["tau"].values
        ax.plot(tau, ds["ln_T"].values, ".-" if tau.size <= 60 else "-", lw=1.0, ms=3, color="C0", label="ln T (records)")
        if int(a.get("collapse_detected", 0)):
            ax.axvline(float(a["collapse_tau"]), color="C3", ls="--", lw=0.9, label="collapse onset (engine)")
        if int(a.get("slow_collapse_detected", 0)):
            ax.axvline(float(a["slow_collapse_tau"]), color="C1", ls=":", lw=1.2, label="collapse onset (stalled clock)")
        ax.set_xlabel("τ = 2N/n (collisions per grain)")
        ax.set_ylabel("ln T   (T = ⟨v²⟩)")
        ax.set_title(f"{os.path.basename(path)}: n = {a.get('n')}, α = {a.get('alpha')}, {a.get('boundary')}; status {a['status']}", fontsize=10)
        ax.legend(fontsize=9)
        with atomic_path(out) as tmp:
            fig.savefig(tmp, format=plot_format(out), dpi=150)
    finally:
        plt.close(fig)


def plot_format(out):
    """The image format of ``out`` from its suffix, or None if matplotlib cannot write it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    suffix = os.path.splitext(os.fspath(out))[1].lower().lstrip(".")
    return suffix if suffix in FigureCanvasAgg.get_supported_filetypes() else None
