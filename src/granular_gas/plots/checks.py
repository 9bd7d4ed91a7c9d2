"""Layout checks of a drawn figure, from matplotlib's artist extents.

``problems(fig)`` returns one sentence per problem (empty: the layout is
clean):

- a legend over data, over another legend, or over a title, an axis label
  or tick labels;
- tick labels that collide;
- a data line lying entirely under another one (drawn later, opaque and at
  least as wide, or of the same colour), or markers more than half under
  the markers of another series;
- an axis whose data span less than ``FILL`` of its length, and a labelled
  reference line drawn on the axes' frame.

Data are the points of lines, markers, error bars, bands and scatter in
display coordinates, restricted to the axes they are drawn in; unlabelled
reference lines (axhline/axvline, drawn in axes coordinates) and spans do
not count, labelled ones (they carry a legend entry: they are results)
count as data a legend must not cover.  A legend may sit anywhere, in or
outside an axes, so every legend is checked against the data and the text
of every axes of the figure.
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


def _line_points(line, ax, references=False):
    xy = line.get_transform().transform(np.asarray(line.get_xydata(), float))
    drawn = line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() > 0
    if not _is_data_transform(line, ax):
        if drawn:
            labelled = not line.get_label().startswith("_")
            return _densify(xy) if references and labelled else np.empty((0, 2))  # a reference line across the axes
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


def data_points(ax, references=False):
    """Display coordinates of the data drawn in ``ax`` that lie inside it
    (with ``references``, also those of labelled reference lines)."""
    parts = [np.empty((0, 2))]
    for artist in ax.get_children():
        if not artist.get_visible():
            continue
        if isinstance(artist, Line2D):
            parts.append(_line_points(artist, ax, references))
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
            xy = data_points(ax, references=True)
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


# -- legends against one another and against the figure's text -----------------
def _texts(fig, renderer):
    """(description, box) of every visible text a legend must not cover: titles,
    axis labels, tick labels and free texts of every axes, and the figure's own."""
    out = []

    def add(what, text):
        if text is not None and text.get_visible() and text.get_text().strip():
            out.append((f"{what} '{text.get_text().splitlines()[0][:40]}'", text.get_window_extent(renderer)))

    add("the figure's title", getattr(fig, "_suptitle", None))
    for t in fig.texts:
        add("a text", t)
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for title in (ax.title, getattr(ax, "_left_title", None), getattr(ax, "_right_title", None)):
            add("the title", title)
        add("the x label", ax.xaxis.label)
        add("the y label", ax.yaxis.label)
        for axis, which in ((ax.xaxis, "x"), (ax.yaxis, "y")):
            for lb in _tick_labels(axis, renderer):
                add(f"the {which} tick label", lb)
        for t in ax.texts:
            add("a text", t)
    return out


def _overlap(a, b, margin=MARGIN):
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > margin) and (min(a.y1, b.y1) - max(a.y0, b.y0) > margin)


def _legend_name(lg):
    return "legend (" + ", ".join(t.get_text().splitlines()[0] for t in lg.get_texts()[:2]) + "...)"


def legend_text_overlaps(fig, renderer):
    """Legends that overlap one another, or cover a title, an axis label or tick labels."""
    out = []
    found = legends(fig)
    boxes = [lg.get_window_extent(renderer) for lg in found]
    for i in range(len(found)):
        for j in range(i + 1, len(found)):
            if _overlap(boxes[i], boxes[j]):
                out.append(f"{_legend_name(found[i])} and {_legend_name(found[j])} overlap")
    texts = _texts(fig, renderer)
    for lg, box in zip(found, boxes):
        for what, tbox in texts:
            if _overlap(box, tbox):
                out.append(f"{_legend_name(lg)} covers {what}")
    return out


# -- lines and markers hidden under others --------------------------------------
def _px(points, fig):
    return points * fig.dpi / 72.0


def _drawn(line):
    return line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() > 0


def _marked(line):
    return line.get_marker() not in (None, "None", "none", "", " ") and line.get_markersize() > 0


def _filled(line):
    from matplotlib.markers import MarkerStyle

    return MarkerStyle(line.get_marker()).is_filled() and line.get_fillstyle() != "none" and str(line.get_markerfacecolor()) != "none"


def _data_lines(ax):
    """The data lines of ``ax`` in drawing order (zorder, then order of adding)."""
    lines = [ln for ln in ax.get_lines() if ln.get_visible() and _is_data_transform(ln, ax) and len(ln.get_xydata())]
    return sorted(lines, key=lambda ln: ln.get_zorder())  # sorted() is stable: ties keep the order of adding


def _nearest(a, b, chunk=512):
    """For each point of ``a``, the distance to the nearest point of ``b`` (display pixels)."""
    out = np.empty(len(a))
    for k in range(0, len(a), chunk):
        d = a[k:k + chunk, None, :] - b[None, :, :]
        out[k:k + chunk] = np.sqrt((d**2).sum(-1)).min(1)
    return out


def _same_colour(a, b):
    from matplotlib.colors import to_rgba

    return np.allclose(to_rgba(a.get_color()), to_rgba(b.get_color()), atol=0.02)


def _series(ax):
    """{id(line): (series name, is an error-bar cap)} from the axes' error-bar containers."""
    out = {}
    for c in ax.containers:
        lines = getattr(c, "lines", None)
        if not lines:
            continue
        data, caps = lines[0], lines[1] or ()
        name = c.get_label()
        if data is not None:
            out[id(data)] = (name, False)
        for cap in caps:
            out[id(cap)] = (name, True)
    return out


def _label(line, series):
    from matplotlib.colors import to_hex

    label = series.get(id(line), (line.get_label(), False))[0]
    if label and not label.startswith("_"):
        return label.splitlines()[0]
    return f"a {to_hex(line.get_color())} {'line' if _drawn(line) else line.get_marker() + ' series'}"


def hidden_lines(fig):
    """Data lines lying entirely under a later (opaque, at least as wide) line, or
    under one of the same colour; markers whose centre lies inside a marker drawn
    over them (more than about half covered)."""
    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        series = _series(ax)
        lines = [ln for ln in _data_lines(ax) if not series.get(id(ln), (None, False))[1]]  # error-bar caps: not data
        inside = lambda xy: xy[(xy[:, 0] >= ax.bbox.x0) & (xy[:, 0] <= ax.bbox.x1) & (xy[:, 1] >= ax.bbox.y0) & (xy[:, 1] <= ax.bbox.y1)]  # noqa: E731
        paths = [inside(_densify(ln.get_transform().transform(np.asarray(ln.get_xydata(), float)), step=1.0)) if _drawn(ln) else None
                 for ln in lines]
        centres = [inside(ln.get_transform().transform(np.asarray(ln.get_xydata(), float))) if _marked(ln) else None for ln in lines]
        for i, a in enumerate(lines):
            for j in range(i + 1, len(lines)):
                b = lines[j]
                if paths[i] is not None and len(paths[i]) > 1 and paths[j] is not None and len(paths[j]) > 1:
                    wa, wb = _px(a.get_linewidth(), fig), _px(b.get_linewidth(), fig)
                    covers = (b.get_linestyle() in ("-", "solid") and wb >= wa and (b.get_alpha() or 1.0) > 0.8) or _same_colour(a, b)
                    tol = max((wb - wa) / 2, 0.0) + 1.0
                    if covers and _nearest(paths[i], paths[j]).max() <= tol:
                        out.append(f"line '{_label(a, series)}' lies entirely under '{_label(b, series)}' in '{_name(ax)}'")
                if centres[i] is not None and len(centres[i]) and centres[j] is not None and len(centres[j]):
                                    # a filled marker (also white-filled, "open") hides what lies under it
                    ra, rb = _px(a.get_markersize(), fig) / 2, _px(b.get_markersize(), fig) / 2
                    d = _nearest(centres[i], centres[j])
                    if _filled(b):
                        covered = (d < rb) & (rb >= 0.8 * ra)  # a much smaller marker leaves a ring of the one below
                    else:  # a hollow or line marker hides only one of its own shape and size at the same place
                        covered = (d < 1.0) & (a.get_marker() == b.get_marker()) & (abs(ra - rb) < 1.0)
                    if covered.any():
                        out.append(f"{int(covered.sum())} of {len(centres[i])} markers of '{_label(a, series)}' lie more than half under "
                                   f"those of '{_label(b, series)}' in '{_name(ax)}'")
    return out


# -- axis ranges the data do not fill -------------------------------------------
# the least share of an axis's length the data (with labelled reference lines) must span
FILL = 0.5
EDGE = 1.5  # pixels: a labelled line closer than this to the frame is drawn on it


def _reference_lines(ax):
    """Labelled horizontal / vertical reference lines (axhline, axvline): ('h' or 'v', display coordinate)."""
    out = []
    for ln in ax.get_lines():
        if not ln.get_visible() or _is_data_transform(ln, ax) or not _drawn(ln) or ln.get_label().startswith("_"):
            continue
        xy = ln.get_transform().transform(np.asarray(ln.get_xydata(), float))
        if np.allclose(xy[:, 1], xy[0, 1]):
            out.append(("h", float(xy[0, 1])))
        elif np.allclose(xy[:, 0], xy[0, 0]):
            out.append(("v", float(xy[0, 0])))
    return out


def empty_ranges(fig, legend_refs=True):
    """Axes whose data span less than FILL of an axis, and labelled reference lines on the frame."""
    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        xy = data_points(ax)
        if len(xy) < 2:
            continue
        box = ax.bbox
        refs = _reference_lines(ax)
        xs = np.concatenate([xy[:, 0], [v for k, v in refs if k == "v"]])
        ys = np.concatenate([xy[:, 1], [v for k, v in refs if k == "h"]])
        for which, vals, lo, size in (("x", xs, box.x0, box.width), ("y", ys, box.y0, box.height)):
            inside = vals[(vals >= lo - EDGE) & (vals <= lo + size + EDGE)]
            share = (inside.max() - inside.min()) / size if len(inside) else 0.0
            if share < FILL:
                out.append(f"the data span {100 * share:.0f}% of the {which} axis of '{_name(ax)}' (limits {getattr(ax, f'get_{which}lim')()})")
        for kind, v in refs:
            lo, hi = (box.y0, box.y1) if kind == "h" else (box.x0, box.x1)
            if min(abs(v - lo), abs(v - hi)) < EDGE:
                out.append(f"a labelled {'horizontal' if kind == 'h' else 'vertical'} line lies on the frame of '{_name(ax)}'")
    return out


def problems(fig, hidden=True):
    """Every layout problem of ``fig`` (drawn first), as sentences; ``hidden=False``
    leaves out hidden lines and markers (for figures drawn from copies of one data set)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return (legend_overlaps(fig, renderer) + legend_text_overlaps(fig, renderer) + tick_collisions(fig, renderer)
            + (hidden_lines(fig) if hidden else []) + empty_ranges(fig))
