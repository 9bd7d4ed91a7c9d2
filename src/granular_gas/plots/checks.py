"""Layout checks of a drawn figure: legends over data, colliding tick labels.

``problems(fig)`` returns one sentence per problem (empty: the layout is
clean).  Data are the points of lines, markers, error bars, bands and
scatter in display coordinates, restricted to the axes they are drawn in;
reference lines (axhline/axvline, drawn in axes coordinates) and spans do
not count.  A legend may sit anywhere, in or outside an axes, so every
legend is checked against the data of every axes of the figure.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import Collection
from matplotlib.legend import Legend
from matplotlib.lines import Line2D

# display pixels between samples along a line, and the margin inside a box
STEP = 2.0
MARGIN = 1.0


def _densify(xy, step=STEP):
    """Points along a polyline (display coordinates) every ``step`` pixels."""
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if len(xy) < 2:
        return xy
    out = [xy[:1]]
    for a, b in zip(xy[:-1], xy[1:]):
        k = int(np.hypot(*(b - a)) // step) + 1
        t = np.linspace(0, 1, k + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def _is_data_transform(artist, ax):
    return artist.get_transform().contains_branch(ax.transData)


def _line_points(line, ax):
    xy = line.get_transform().transform(np.asarray(line.get_xydata(), float))
    drawn = line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() > 0
    if not _is_data_transform(line, ax):
        if drawn:
            return np.empty((0, 2))  # a reference line across the axes
        return xy  # markers placed in axes coordinates (e.g. at the bottom edge)
    if drawn:
        return _densify(xy)
    return xy if line.get_marker() not in (None, "None", "none", "", " ") else np.empty((0, 2))


def _collection_points(coll, ax):
    if not _is_data_transform(coll, ax) and not coll.get_offsets().size:
        return np.empty((0, 2))
    parts = []
    offsets = np.asarray(coll.get_offsets(), float)
    paths = coll.get_paths()
    if offsets.size and len(paths) <= 1:  # scatter: one marker path at many offsets
        parts.append(coll.get_offset_transform().transform(offsets))
    else:
        trans = coll.get_transform()
        for path in paths:
            parts.append(_densify(trans.transform(path.vertices)))
    return np.concatenate(parts) if parts else np.empty((0, 2))


def data_points(ax):
    """Display coordinates of the data drawn in ``ax`` that lie inside it."""
    parts = [np.empty((0, 2))]
    for artist in ax.get_children():
        if not artist.get_visible():
            continue
        if isinstance(artist, Line2D):
            parts.append(_line_points(artist, ax))
        elif isinstance(artist, Collection):
            parts.append(_collection_points(artist, ax))
    xy = np.concatenate(parts)
    box = ax.bbox
    inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)
    return xy[inside]


def legends(fig):
    found = list(fig.legends)
    for ax in fig.axes:
        found += [c for c in ax.get_children() if isinstance(c, Legend)]
    return [lg for lg in found if lg.get_visible()]


def _name(ax):
    title = ax.get_title() or ax.get_ylabel() or "axes"
    return title.splitlines()[0][:60]


def legend_overlaps(fig, renderer):
    out = []
    for lg in legends(fig):
        box = lg.get_window_extent(renderer)
        for ax in fig.axes:
            if not ax.get_visible():
                continue
            xy = data_points(ax)
            hit = ((xy[:, 0] > box.x0 + MARGIN) & (xy[:, 0] < box.x1 - MARGIN)
                   & (xy[:, 1] > box.y0 + MARGIN) & (xy[:, 1] < box.y1 - MARGIN))
            if hit.any():
                entries = ", ".join(t.get_text() for t in lg.get_texts()[:3])
                out.append(f"legend ({entries}...) covers {int(hit.sum())} data points of '{_name(ax)}'")
    return out


def _tick_labels(axis, renderer):
    ticks = axis._update_ticks()  # the ticks that are drawn (inside the view)
    labels = [t.label1 for t in ticks] + [t.label2 for t in ticks]
    return [lb for lb in labels if lb.get_visible() and lb.get_text().strip()]


def tick_collisions(fig, renderer):
    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            labels = _tick_labels(axis, renderer)
            boxes = [lb.get_window_extent(renderer).expanded(1, 1) for lb in labels]
            for i in range(len(boxes)):
                for j in range(i + 1, len(boxes)):
                    a, b = boxes[i], boxes[j]
                    if (min(a.x1, b.x1) - max(a.x0, b.x0) > MARGIN) and (min(a.y1, b.y1) - max(a.y0, b.y0) > MARGIN):
                        out.append(f"{which} tick labels '{labels[i].get_text()}' and '{labels[j].get_text()}' collide in '{_name(ax)}'")
    return out


def problems(fig):
    """Every layout problem of ``fig`` (drawn first), as sentences."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return legend_overlaps(fig, renderer) + tick_collisions(fig, renderer)
