"""Shared look of the figures, and atomic saving."""

from __future__ import annotations

import os

import matplotlib

from ..atomic import atomic_path

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RC = {
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
}


def colours(k, cmap="viridis", span=(0.1, 0.85)):
    """``k`` colours from a perceptually uniform map, evenly over ``span`` of it (ends trimmed)."""
    m = plt.get_cmap(cmap)
    if k == 1:
        return [m(0.35)]
    lo, hi = span
    return [m(lo + (hi - lo) * i / (k - 1)) for i in range(k)]


# Set to a list to keep every saved figure open and appended to it (tests
# inspect them: granular_gas.plots.checks); None closes each after saving.
KEEP = None


def figure(*args, **kw):
    with plt.rc_context(RC):
        return plt.subplots(*args, **kw)


def save(fig, paths):
    """Save to every path (PNG, PDF...) via a temporary name and a rename."""
    for path in paths:
        path = os.fspath(path)
        os.makedirs(os.path.dirname(os.path.abspath(path)) or ".", exist_ok=True)
        ext = os.path.splitext(path)[1]
        # fixed metadata: the same figure gives the same bytes (a fresh run leaves the gallery unchanged)
        with atomic_path(path) as tmp, plt.rc_context(RC):
            fig.savefig(tmp, format=ext[1:], bbox_inches="tight", metadata={"CreationDate": None} if ext == ".pdf" else None)
    if KEEP is not None:
        KEEP.append(fig)
    else:
        plt.close(fig)
