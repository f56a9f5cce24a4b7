"""Figures of flexdyn results: the one implementation of tools/flexdyn-plot (docs/visualization.md).

Each figure function takes a ``Results`` object (flexdyn.results) or a result directory, returns
the matplotlib Figure it drew on, and never shows it (``plt.show()`` or a notebook does that):

    history(results, node, quantity, ax=None)            a node's quantity against time
    load_displacement(results, node, quantity, ax=None)  the load factor against it (statics)
    energy(results, ax=None)                             the energy balance
    shapes(results, times=None, ax=None)                 deformed shapes at output times
    campbell(results, ax=None)                           frequencies against spin rate
    mode_shapes(results, modes=6, rate=None)             modes on the state linearized about
    load_factors(results, ax=None)                       buckling load factors

Given ``ax`` (an Axes, or one per panel), a function draws there instead of making a figure.
``save_figures(results, out)`` writes the files of the command line, which is ``main(argv)``.

Pure Python with numpy and matplotlib: the compiled solver is not needed. matplotlib is imported
when a figure is drawn, so importing this module neither needs it nor picks a backend.
"""

import argparse
import base64
import csv
import math
import os
import struct
import sys
import warnings
import xml.etree.ElementTree as ElementTree

import numpy as np

from .results import TABLE_FILES, Results, read_table

__all__ = [
    "history", "load_displacement", "energy", "shapes", "campbell", "mode_shapes",
    "load_factors", "save_figures", "main", "node_values", "largest_displacement_node",
    "analysis_of", "read_vtk_connectivity", "PlotError", "QUANTITIES", "PLOTS", "VIEWS",
]

QUANTITIES = {
    # name: (label, unit hint, nodes.csv columns it is computed from)
    "ux": ("ux", "displacement", ["ux"]),
    "uy": ("uy", "displacement", ["uy"]),
    "uz": ("uz", "displacement", ["uz"]),
    "x": ("x", "position", ["x"]),
    "y": ("y", "position", ["y"]),
    "z": ("z", "position", ["z"]),
    "vx": ("vx", "velocity", ["vx"]),
    "vy": ("vy", "velocity", ["vy"]),
    "vz": ("vz", "velocity", ["vz"]),
    "wx": ("wx", "angular velocity, node axes", ["wx"]),
    "wy": ("wy", "angular velocity, node axes", ["wy"]),
    "wz": ("wz", "angular velocity, node axes", ["wz"]),
    "angle": ("angle", "rotation angle 2 acos|q0| [rad]", ["q0", "q1", "q2", "q3"]),
}
DEFAULT_QUANTITIES = ["ux", "uy", "uz"]
PLOTS = {  # analysis: the plots it has, all drawn by default
    "static": ["history", "energy", "shape"],
    "dynamic": ["history", "energy", "shape"],
    "modal": ["campbell", "modes"],
    "buckling": ["modes", "factors"],
}
ALL_PLOTS = list(dict.fromkeys(name for names in PLOTS.values() for name in names))
VIEWS = {"3d": None, "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}  # view: plane axes (None: 3D)
DEFAULT_SIZE = (8.0, 6.0)
ENERGY_COLUMNS = ["kinetic", "strain", "external_work", "total"]
NODE_COLUMNS = ["time", "node", "x", "y", "z", "ux", "uy", "uz", "vx", "vy", "vz",
                "q0", "q1", "q2", "q3", "wx", "wy", "wz"]
MODAL_COLUMNS = ["rate", "mode", "frequency", "omega", "damping_ratio"]
BUCKLING_COLUMNS = ["mode", "load_factor"]
VTK_LINE = 3


class PlotError(ValueError):
    """Results that cannot give the figure asked for (a node that is not in nodes.csv, a missing
    file or column, bad options); the command line reports it in one line, exit code 2."""


def _silent(message):
    pass


def _warn(message):
    warnings.warn(message, stacklevel=3)


def _stderr_note(prefix):
    def note(message):
        print(prefix + message, file=sys.stderr)
    return note


def number_text(value):
    """Shortest text that reads back to the same double (Python's repr), like the result CSVs."""
    if math.isnan(value):
        return "nan"
    return repr(float(value))


# ------------------------------------------------------------------------------------------------
# What the figures take from the results


def _results(results):
    """A Results object, read from the directory when given a path."""
    if isinstance(results, (str, os.PathLike)):
        return Results.read(results)
    return results


def _file(results, name):
    """The path of a result file, as messages name it."""
    file = TABLE_FILES[name]
    return os.path.join(str(results.dir), file) if results.dir is not None else file


def _table(results, name, columns=()):
    """The table `name` of the results, which must have these columns."""
    table = getattr(results, name)
    where = _file(results, name)
    if table is None:
        if results.dir is None:
            raise PlotError(f"no {TABLE_FILES[name]} in these results")
        raise PlotError(f"cannot read '{where}': No such file or directory")
    header = table.dtype.names
    for column in columns:
        if column not in header:
            raise PlotError(f"'{where}' has no column '{column}' (columns: {','.join(header)})")
    return table


def _ids(table, column="node"):
    """The distinct ids of a table in file order."""
    return list(dict.fromkeys(table[column].tolist()))


def _guess_analysis(modes, energy):
    """The analysis of results without summary.json (a run still going or killed): modal and
    buckling runs have modes.csv (its header tells which); statics has no kinetic energy and
    times in [0, 1]. None when there is neither file."""
    if modes is not None:
        return "buckling" if list(modes.dtype.names[:2]) == BUCKLING_COLUMNS else "modal"
    if energy is None:
        return None
    static_like = bool(np.all(energy["kinetic"] == 0)) and bool(
        np.all((energy["time"] >= 0) & (energy["time"] <= 1)))
    return "static" if static_like else "dynamic"


def analysis_of(results):
    """'static', 'dynamic', 'modal' or 'buckling': summary.json's analysis, or as the files
    show it when there is no summary (see _guess_analysis); None when they do not tell."""
    analysis = results.summary.get("analysis")
    if analysis in PLOTS:
        return analysis
    energy = results.energy
    if energy is not None and not all(c in energy.dtype.names for c in ("time", "kinetic")):
        energy = None
    return _guess_analysis(results.modes, energy)


def _title(results, analysis):
    """The figures' title: the result directory's name, the analysis, and whether it failed."""
    failed = results.summary.get("status") == "failed"
    if results.dir is None:
        return f"{analysis or 'flexdyn'} run" + (" (failed)" if failed else "")
    name = os.path.basename(os.path.normpath(str(results.dir)))
    return name + f" ({analysis}" + (", run failed" if failed else "") + ")"


def _names(value):
    """An id or a list of ids as a list of str (None stays None)."""
    if value is None:
        return None
    if isinstance(value, (str, int, np.integer)):
        return [str(value)]
    return [str(v) for v in value]


def node_values(rows, quantity):
    """A quantity of nodes.csv rows as an array: a column, or 'angle', the rotation angle
    2 acos(|q0|) of unit q, evaluated as 2 atan2(|(q1, q2, q3)|, |q0|) (accurate near 0 and pi;
    in Python's float arithmetic, so every value is that of the same formula on the file's
    numbers)."""
    if quantity == "angle":
        q = zip(*(rows[c].tolist() for c in ("q0", "q1", "q2", "q3")))
        return np.array([2.0 * math.atan2(math.sqrt(q1 ** 2 + q2 ** 2 + q3 ** 2), abs(q0))
                         for q0, q1, q2, q3 in q], dtype=np.float64)
    return rows[quantity]


def _quantity_columns(quantity):
    return QUANTITIES[quantity][2] if quantity in QUANTITIES else [quantity]


def largest_displacement_node(results):
    """The id of the node of largest displacement |u| over the run (one with a NaN counts as
    largest: worth a look; the first in file order among equals); None when nodes.csv has no
    rows."""
    results = _results(results)
    table = _table(results, "nodes", ("node", "ux", "uy", "uz"))
    if len(table) == 0:
        return None
    ids, first, inverse = np.unique(table["node"], return_index=True, return_inverse=True)
    u2 = table["ux"] ** 2 + table["uy"] ** 2 + table["uz"] ** 2
    largest = np.full(len(ids), -np.inf)
    np.maximum.at(largest, inverse, u2)  # NaN propagates
    order = np.argsort(first)
    largest = largest[order]
    nan = np.flatnonzero(np.isnan(largest))
    return str(ids[order][nan[0] if len(nan) else int(np.argmax(largest))])


def _node_curves(results, nodes, quantities):
    """{node: {'time': array, quantity: array, ...}} of nodes.csv for these nodes."""
    columns = ["time", "node"] + [c for q in quantities for c in _quantity_columns(q)]
    table = _table(results, "nodes", list(dict.fromkeys(columns)))
    curves = {}
    for node in nodes:
        try:
            rows = results.node(node)
        except KeyError:
            ids = _ids(table)
            shown = ", ".join(ids[:10]) + (", ..." if len(ids) > 10 else "")
            raise PlotError(f"node '{node}' is not in nodes.csv (nodes: {shown})") from None
        curves[node] = {"time": rows["time"], **{q: node_values(rows, q) for q in quantities}}
    return curves


def _shape_points(table, times):
    """{t: (ids, xs, ys, zs)} of nodes.csv at each of these times exactly, in file order (empty
    where there is no row at t)."""
    points = {}
    for t in times:
        rows = table[table["time"] == t]
        points[t] = (rows["node"].tolist(), rows["x"].tolist(), rows["y"].tolist(),
                     rows["z"].tolist())
    return points


def nearest_times(requested, available, note=_silent, what="shape time", of="output time"):
    """Each requested time replaced by the nearest available one (noted when it differs), each
    once, in the order requested."""
    chosen = []
    for t in requested:
        best = min(available, key=lambda a: abs(a - t))
        if best != t:
            note(f"{what} {t:g}: nearest {of} {best!r}")
        if best not in chosen:
            chosen.append(best)
    return chosen


def _mode_rows(results, buckling):
    """Rows of modes.csv as dicts, in file order: rate, mode (int), and frequency and
    damping_ratio (modal) or load_factor (buckling, where rate is 0)."""
    table = _table(results, "modes", BUCKLING_COLUMNS if buckling else MODAL_COLUMNS)
    names = BUCKLING_COLUMNS if buckling else MODAL_COLUMNS
    modes = []
    for row in table:
        m = {name: float(row[name]) for name in names}
        if not (math.isfinite(m["mode"]) and m["mode"] == int(m["mode"])):
            raise PlotError(f"'{_file(results, 'modes')}': mode number {m['mode']!r} is not an "
                            "integer")
        m["mode"] = int(m["mode"])
        m.setdefault("rate", 0.0)
        modes.append(m)
    return modes


def _mode_shape_vectors(results, rate, wanted):
    """{mode: {node: (ux, uy, uz)}} of mode_shapes.csv at this rate for the wanted mode numbers,
    nodes in file order."""
    table = _table(results, "mode_shapes", ("rate", "mode", "node", "ux", "uy", "uz"))
    shapes = {}
    at_rate = table[table["rate"] == rate]
    for k in wanted:
        rows = at_rate[at_rate["mode"] == k]
        shapes[k] = {node: (ux, uy, uz) for node, ux, uy, uz in zip(
            rows["node"].tolist(), rows["ux"].tolist(), rows["uy"].tolist(),
            rows["uz"].tolist())}
    return shapes


def read_vtk_connectivity(result_dir, note=_warn):
    """Line cells of the first frame listed in RESULT_DIR/results.pvd as (node id, node id)
    pairs, or None when there is no VTK output (output.vtk false) or it cannot be read (then
    `note` says why)."""
    pvd = os.path.join(result_dir, "results.pvd")
    try:
        datasets = ElementTree.parse(pvd).getroot().findall("./Collection/DataSet")
    except (OSError, ElementTree.ParseError):
        return None
    if not datasets:
        return None
    vtu = os.path.join(result_dir, datasets[0].get("file", ""))
    try:
        root = ElementTree.parse(vtu).getroot()
        header = {"UInt64": "<Q", "UInt32": "<I"}[root.get("header_type", "UInt32")]
        if root.get("byte_order", "LittleEndian") != "LittleEndian":
            raise ValueError("big-endian VTK files are not supported")

        def array(parent, name):
            for da in parent.findall("DataArray"):
                if da.get("Name") == name:
                    if da.get("format") != "binary":
                        raise ValueError(f"array {name}: format {da.get('format')}")
                    raw = base64.b64decode("".join((da.text or "").split()), validate=True)
                    size = struct.calcsize(header)
                    (count,) = struct.unpack(header, raw[:size])
                    return da.get("type"), raw[size:size + count]
            raise ValueError(f"no array {name}")

        piece = root.find("./UnstructuredGrid/Piece")
        kind, ids_raw = array(piece.find("PointData"), "node_id")
        if kind != "String":
            raise ValueError("node_id is not a String array")
        ids = ids_raw.decode("utf-8", errors="replace").split("\0")[:-1]
        cells = piece.find("Cells")
        formats = {"Int64": "q", "Int32": "i", "UInt8": "B"}
        values = {}
        for name in ("connectivity", "offsets", "types"):
            kind, raw = array(cells, name)
            fmt = formats[kind]
            values[name] = struct.unpack(f"<{len(raw) // struct.calcsize(fmt)}{fmt}", raw)
    except (OSError, ElementTree.ParseError, KeyError, ValueError, AttributeError,
            struct.error) as e:
        note(f"cannot read the connectivity from '{vtu}' ({e}): shapes drawn as points")
        return None
    pairs, start = [], 0
    for end, kind in zip(values["offsets"], values["types"]):
        if kind == VTK_LINE and end - start == 2:
            a, b = values["connectivity"][start:end]
            pairs.append((ids[a], ids[b]))
        start = end
    return pairs


def _connectivity(results, connectivity, note=_warn):
    """The element lines to draw: 'auto' reads them from the results' VTK output (None without
    it: points only); otherwise the given (node id, node id) pairs, or None."""
    if isinstance(connectivity, str):
        if connectivity != "auto":
            raise ValueError(f"connectivity: 'auto', None or (node, node) pairs; got "
                             f"{connectivity!r}")
        if results.dir is None:
            return None
        return read_vtk_connectivity(str(results.dir), note)
    if connectivity is None:
        return None
    return [(str(a), str(b)) for a, b in connectivity]


# ------------------------------------------------------------------------------------------------
# Figures and axes


def _figure(figure_kw, size=DEFAULT_SIZE):
    """A new pyplot figure of figure_kw (plt.figure's keywords), of `size` unless they give one."""
    import matplotlib.pyplot as plt
    kw = dict(figure_kw)
    if kw.get("figsize") is None:
        kw["figsize"] = size
    return plt.figure(**kw)


def _given_axes(ax, count, what, figure_kw):
    """The Axes the caller gave: one, or a sequence of `count`."""
    if figure_kw:
        raise TypeError(f"figure keywords ({', '.join(figure_kw)}) apply only without ax")
    axes = list(np.ravel(ax)) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
    if len(axes) != count:
        raise ValueError(f"{what} needs {count} Axes; got {len(axes)}")
    return axes


def _finish(fig, title, kind):
    """The title of a figure this module made, and its layout."""
    if title:
        fig.suptitle(title + " - " + kind)
    fig.tight_layout()


def _node_curves_figure(results, node, quantity, ax, title, figure_kw, against_time,
                        analysis=None):
    """(figure, curves): the quantities of the nodes against time (against_time) or the time
    (load factor) against them, one panel per quantity, one line per node."""
    results = _results(results)
    analysis = analysis or analysis_of(results)
    static = analysis == "static"
    nodes = _names(node)
    if not nodes:
        largest = largest_displacement_node(results)
        if largest is None:
            raise PlotError("nodes.csv has no rows (output.nodes selects none)")
        nodes = [largest]
    nodes = list(dict.fromkeys(nodes))
    quantities = _names(quantity) or list(DEFAULT_QUANTITIES)
    curves = _node_curves(results, nodes, quantities)
    if ax is None:
        fig = _figure(figure_kw)
        axes = list(fig.subplots(len(quantities), 1, squeeze=False, sharex=against_time)[:, 0])
    else:
        axes = _given_axes(ax, len(quantities), f"{len(quantities)} quantities", figure_kw)
        fig = axes[0].figure
    time_label = "load factor" if static else "time"
    for a, q in zip(axes, quantities):
        label, hint = QUANTITIES[q][:2] if q in QUANTITIES else (q, None)
        for n in nodes:
            c = curves[n]
            if against_time:
                a.plot(c["time"], c[q], label=n)
            else:
                a.plot(c[q], c["time"], marker="o", markersize=3, label=n)
        if against_time:
            a.set_ylabel(f"{label}\n({hint})" if hint and len(quantities) < 4 else label)
            if a is axes[-1] or not a.get_shared_x_axes().joined(a, axes[-1]):
                a.set_xlabel(time_label)
        else:
            a.set_xlabel(f"{label} ({hint})" if hint else label)
            a.set_ylabel(time_label)
        a.grid(True, alpha=0.3)
        if len(nodes) > 1 or q == quantities[0]:
            a.legend(fontsize="small", title="node" if q == quantities[0] else None)
    if ax is None:
        kind = "node histories" if against_time else "load-displacement"
        _finish(fig, _title(results, analysis) if title is None else title, kind)
    return fig, curves


def history(results, node=None, quantity=None, ax=None, *, title=None, **figure_kw):
    """A node's quantity against time (the load factor of a static run).

    node: an id or a list of ids, one line each (default: the node of largest displacement);
    quantity: a key of QUANTITIES (a nodes.csv column, or 'angle') or a list, one panel each
    (default ux, uy, uz); ax: the Axes to draw on, one per quantity (default: a new figure);
    title: of a new figure (default: the directory and analysis; '' for none); figure_kw: for
    plt.figure (figsize=(8, 6), dpi, ...). Returns the Figure.
    """
    return _node_curves_figure(results, node, quantity, ax, title, figure_kw, True)[0]


def load_displacement(results, node=None, quantity=None, ax=None, *, title=None, **figure_kw):
    """The load factor (time) against a node's quantity, a marker per converged load step: the
    load-displacement curve of a static run. Arguments as history(). Returns the Figure."""
    return _node_curves_figure(results, node, quantity, ax, title, figure_kw, False)[0]


def _energy_figure(results, ax, title, figure_kw, analysis=None):
    """(figure, (time, {column: array}, change)): kinetic, strain, external work and total
    energy; below, the change of the total (the energy balance error) on its own scale."""
    results = _results(results)
    analysis = analysis or analysis_of(results)
    table = _table(results, "energy", ["time"] + ENERGY_COLUMNS)
    t = table["time"]
    change = table["total"] - table["total"][0] if len(t) else np.zeros(0)
    if ax is None:
        fig = _figure(figure_kw)
        top, bottom = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    else:
        axes = list(np.ravel(ax)) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
        top, bottom = (_given_axes(ax, 2, "the energy and its change", figure_kw)
                       if len(axes) > 1 else (axes[0], None))
        fig = top.figure
    for name in ENERGY_COLUMNS:
        top.plot(t, table[name], label=name.replace("_", " "),
                 linestyle="--" if name == "total" else "-")
    top.set_ylabel("energy")
    top.grid(True, alpha=0.3)
    top.legend(fontsize="small")
    xlabel = "load factor" if analysis == "static" else "time"
    if bottom is not None:
        bottom.plot(t, change, color="black")
        bottom.set_ylabel("total - total(0)")
        bottom.set_xlabel(xlabel)
        bottom.grid(True, alpha=0.3)
    else:
        top.set_xlabel(xlabel)
    if ax is None:
        _finish(fig, _title(results, analysis) if title is None else title, "energy balance")
    return fig, (t, {name: table[name] for name in ENERGY_COLUMNS}, change)


def energy(results, ax=None, *, title=None, **figure_kw):
    """The energy balance: kinetic, strain, external work and total energy against time (load
    factor), and below, on its own scale, the total minus its initial value.

    ax: one Axes (the energies only) or two (energies, change of the total); default a new
    figure. Other arguments as history(). Returns the Figure.
    """
    return _energy_figure(results, ax, title, figure_kw)[0]


def dress_views(ax3, planes, lows, highs, floor=0.0):
    """Labels and equal scales of a 3D view (or None) and of projections [(axes, i, j), ...] of
    points within the bounds lows, highs (per global axis); an axis whose points span less than
    floor is shown over floor about their middle (so that round-off is not blown up)."""
    def limits(i):
        middle, half = 0.5 * (lows[i] + highs[i]), 0.5 * max(highs[i] - lows[i], floor)
        return middle - half, middle + half

    names = "xyz"
    known = all(h >= l for l, h in zip(lows, highs))
    narrow = [known and highs[i] - lows[i] < floor for i in range(3)]
    for ax, i, j in planes:
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
        if narrow[i]:
            ax.set_xlim(*limits(i))
        if narrow[j]:
            ax.set_ylim(*limits(j))
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
    if ax3 is None:
        return
    ax3.set_xlabel("x")
    ax3.set_ylabel("y")
    ax3.set_zlabel("z")
    if known:
        # equal scales on the three axes; a flat direction gets a quarter of the largest span
        span = max(max(h - l for l, h in zip(lows, highs)), floor) or 1.0
        ax3.set_box_aspect([max(h - l, 0.25 * span, floor) for l, h in zip(lows, highs)])
        for i, set_limits in enumerate((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim)):
            if narrow[i]:
                set_limits(*limits(i))
    ax3.tick_params(labelsize="x-small")


def bounds(points):
    """Per global axis, the least and largest finite coordinate of (x, y, z) points (inf, -inf
    where there is none)."""
    lows, highs = [math.inf] * 3, [-math.inf] * 3
    for p in points:
        for i, v in enumerate(p):
            if math.isfinite(v):
                lows[i], highs[i] = min(lows[i], v), max(highs[i], v)
    return lows, highs


def _view_axes(ax, view):
    """(3D axes or None, [(axes, i, j), ...]) of the caller's Axes: a 3D one, or a plane one
    showing `view` (default x-y)."""
    if getattr(ax, "name", None) == "3d":
        return ax, []
    view = view or "xy"
    if VIEWS.get(view) is None:
        raise ValueError(f"view: one of xy, xz, yz for 2D axes; got {view!r}")
    return None, [(ax, *VIEWS[view])]


def _shapes_figure(results, times, ax, view, connectivity, title, figure_kw, analysis=None,
                   snap=True, note=_warn):
    """(figure, points): the structure at output times, a 3D view and the x-y, x-z, y-z
    projections (or the caller's Axes); points = {t: (ids, xs, ys, zs)}."""
    results = _results(results)
    analysis = analysis or analysis_of(results)
    static = analysis == "static"
    table = _table(results, "nodes", ("time", "node", "x", "y", "z"))
    if snap:
        available = sorted(set(table["time"].tolist()))
        if not available:
            raise PlotError("nodes.csv has no rows (output.nodes selects none)")
        requested = [float(t) for t in times] if times is not None else \
            [available[0], available[-1]]
        times = nearest_times(requested, available)
    points = _shape_points(table, times)
    connectivity = _connectivity(results, connectivity, note)
    if ax is None:
        fig = _figure(figure_kw)
        ax3 = fig.add_subplot(2, 2, 1, projection="3d")
        planes = [(fig.add_subplot(2, 2, 2), 0, 1), (fig.add_subplot(2, 2, 3), 0, 2),
                  (fig.add_subplot(2, 2, 4), 1, 2)]
    else:
        if figure_kw:
            raise TypeError(f"figure keywords ({', '.join(figure_kw)}) apply only without ax")
        ax3, planes = _view_axes(ax, view)
        fig = ax.figure
    lows, highs = [math.inf] * 3, [-math.inf] * 3
    for k, (t, (ids, xs, ys, zs)) in enumerate(sorted(points.items())):
        color = f"C{k % 10}"
        label = ("load factor " if static else "t = ") + f"{t:.6g}"
        where = {node: p for node, *p in zip(ids, xs, ys, zs)}
        for p in zip(xs, ys, zs):
            for i, v in enumerate(p):
                if math.isfinite(v):
                    lows[i], highs[i] = min(lows[i], v), max(highs[i], v)
        segments = []
        if connectivity is not None:
            segments = [(where[a], where[b]) for a, b in connectivity if a in where and b in where]
        xyz = (xs, ys, zs)
        for a, b in segments:
            if ax3 is not None:
                ax3.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=color)
            for pax, i, j in planes:
                pax.plot([a[i], b[i]], [a[j], b[j]], color=color)
        if ax3 is not None:
            ax3.scatter(xs, ys, zs, color=color, s=6, **({} if planes else {"label": label}))
        for n, (pax, i, j) in enumerate(planes):
            # the legend (one entry per time) goes with the first projection
            pax.plot(xyz[i], xyz[j], linestyle="-" if segments else "none", linewidth=0,
                     marker="o", markersize=2, color=color, label=label if n == 0 else None)
    dress_views(ax3, planes, lows, highs)
    (planes[0][0] if planes else ax3).legend(fontsize="x-small")
    if ax is None:
        _finish(fig, _title(results, analysis) if title is None else title, "deformed shape")
    return fig, points


def shapes(results, times=None, ax=None, *, view=None, connectivity="auto", title=None,
           **figure_kw):
    """The deformed structure at output times (load factors of a static run): a 3D view and
    the x-y, x-z, y-z projections at equal scales, a colour per time.

    times: each replaced by the nearest output time of nodes.csv (default: the first and the
    last); ax: a 3D Axes, or a 2D one showing `view` ('xy', 'xz' or 'yz'; default 'xy'), instead
    of a new figure; connectivity: 'auto' joins each element's nodes as the results' VTK output
    (results.pvd) gives them, points only without it; None points only; or (node id, node id)
    pairs. Other arguments as history(). Returns the Figure.
    """
    return _shapes_figure(results, times, ax, view, connectivity, title, figure_kw)[0]


def _campbell_figure(results, orders, tol, ax, title, figure_kw):
    """(figure, rows): frequency against spin rate, one line per mode number, the order lines
    k rate / 2 pi; rows are the plotted points (line, number, rate, frequency, damping ratio,
    unstable)."""
    results = _results(results)
    modes = _mode_rows(results, buckling=False)
    rates = sorted({m["rate"] for m in modes})
    if len(rates) < 2:
        raise PlotError("one spin rate: no Campbell diagram (it needs several "
                        "analysis.spin.rates)")
    if ax is None:
        fig = _figure(figure_kw)
        ax_ = fig.subplots()
    else:
        ax_ = _given_axes(ax, 1, "the Campbell diagram", figure_kw)[0]
        fig = ax_.figure
    by_number = {}
    for m in sorted(modes, key=lambda m: (m["mode"], m["rate"])):
        by_number.setdefault(m["mode"], []).append(m)
    rows, unstable_label = [], f"unstable (damping ratio < {-tol:g})"
    for k, (number, line) in enumerate(by_number.items()):
        color = f"C{k % 10}"
        ax_.plot([m["rate"] for m in line], [m["frequency"] for m in line], color=color,
                 marker="o", markersize=3, label=f"mode {number}")
        unstable = [m for m in line if m["damping_ratio"] < -tol]
        if unstable:
            ax_.plot([m["rate"] for m in unstable], [m["frequency"] for m in unstable],
                     linestyle="none", marker="X", markersize=9, color="red",
                     markeredgecolor="black", label=unstable_label, zorder=3)
            unstable_label = None  # one legend entry
        rows += [("mode", number, m["rate"], m["frequency"], m["damping_ratio"],
                  int(m["damping_ratio"] < -tol)) for m in line]
    top = max([m["frequency"] for m in modes if math.isfinite(m["frequency"])] or [0.0])
    top = 1.08 * top if top > 0 else None
    for order in orders:
        guide = [order * abs(rate) / (2 * math.pi) for rate in rates]
        ax_.plot(rates, guide, linestyle="--", linewidth=1, color="0.45", zorder=1)
        # the label where the line leaves the frame (at its end when it does not)
        at = len(guide) - 1
        if top is not None and guide[at] > top:
            at = next(i for i, f in enumerate(guide) if f > top)
        ax_.annotate(f"{order:g}P", (rates[at], min(guide[at], top or guide[at])),
                     textcoords="offset points", xytext=(-14, -10), fontsize="small",
                     color="0.3")
        rows += [("order", order, rate, f, math.nan, 0) for rate, f in zip(rates, guide)]
    if top is not None:
        ax_.set_ylim(0, top)
    ax_.set_xlim(rates[0], rates[-1])
    ax_.set_xlabel("spin rate (rad per time unit)")
    ax_.set_ylabel("frequency (cycles per time unit)")
    ax_.grid(True, alpha=0.3)
    handles, labels = ax_.get_legend_handles_labels()
    last = [k for k, label in enumerate(labels) if label.startswith("unstable")]  # at the end
    order = [k for k in range(len(labels)) if k not in last] + last
    ax_.legend([handles[k] for k in order], [labels[k] for k in order], fontsize="small",
               ncol=2 if len(by_number) > 6 else 1)
    if ax is None:
        _finish(fig, _title(results, "modal") if title is None else title, "Campbell diagram")
    return fig, rows


def campbell(results, orders=(1, 2), damping_tol=1e-6, ax=None, *, title=None, **figure_kw):
    """The Campbell diagram of a modal run at several spin rates: each mode number's frequency
    (cycles per time unit) against the spin rate, the order lines k rate / 2 pi of `orders`
    dashed, a red cross where the damping ratio is below -damping_tol (unstable). Other
    arguments as history(). Returns the Figure."""
    return _campbell_figure(results, orders, damping_tol, ax, title, figure_kw)[0]


def mode_title(m, buckling, tol, translation):
    if buckling:
        text = f"mode {m['mode']}: load factor {m['load_factor']:.6g}"
    else:
        text = f"mode {m['mode']}: frequency {m['frequency']:.6g}"
        if m["frequency"] == 0 and m["damping_ratio"] == 0:
            text += " (rigid body)"
        elif m["damping_ratio"] < -tol:
            text += f", damping ratio {m['damping_ratio']:.3g} (unstable)"
    return text if translation else text + " (no translation: rotations only)"


def mode_grid(fig, rows, views):
    """rows x views panels, a 3D view wider, with room (in inches) for a title above each row and
    for the axis labels."""
    height = fig.get_figheight()
    top, bottom, gap = 0.9, 0.45, 0.75  # the figure's title, the last labels, between rows
    panel = (height - top - bottom - (rows - 1) * gap) / rows
    hspace = gap / panel if panel > 0.2 else 0.6
    return fig.add_gridspec(rows, len(views), left=0.06, right=0.98, bottom=bottom / height,
                            top=1 - top / height, hspace=hspace, wspace=0.45,
                            width_ratios=[1.5 if v == "3d" else 1 for v in views])


def draw_structure(ax, where, connectivity, dims, color, linestyle, marker, markersize):
    """The points where[node] on axes ax (dims: the global axes drawn, three for a 3D view) and
    the elements between them, as one line broken between elements."""
    points = [[p[d] for p in where.values()] for d in dims]
    ax.plot(*points, linestyle="none", marker=marker, markersize=markersize, color=color)
    if connectivity is not None:
        lines = [[] for _ in dims]
        for a, b in connectivity:
            if a in where and b in where:
                for c, d in zip(lines, dims):
                    c.extend((where[a][d], where[b][d], math.nan))
        ax.plot(*lines, linestyle=linestyle, linewidth=1.5 if linestyle == "-" else 1,
                color=color)


def _linearized(results):
    """(buckling, mode rows) of a modal or buckling run."""
    analysis = analysis_of(results)
    if analysis not in ("modal", "buckling"):
        _table(results, "modes")  # names the missing file
        raise PlotError(f"a {analysis} run has no modes")
    buckling = analysis == "buckling"
    return buckling, _mode_rows(results, buckling)


def _mode_shapes_figure(results, modes, rate, scale, views, tol, connectivity, title,
                        figure_kw, analysis=None, note=_warn):
    """(figure, rows): one row of views per mode, the state linearized about (dashed) and the
    state plus the scaled shape; rows (mode, node, position, shape, drawn point) and the scale.
    modes: the mode rows to draw (of _mode_rows); rate: theirs, exactly."""
    results = _results(results)
    buckling = (analysis or analysis_of(results)) == "buckling"
    table = _table(results, "nodes", ("time", "node", "x", "y", "z"))
    # buckling: the reference (time 0 of nodes.csv), also for the nonlinear path
    rows = table[table["time"] == rate]
    if len(rows) == 0:
        raise PlotError(f"nodes.csv has no rows at {'time' if buckling else 'rate'} {rate:g}: "
                        "no mode shape figure")
    state = list(zip(rows["node"].tolist(), rows["x"].tolist(), rows["y"].tolist(),
                     rows["z"].tolist()))
    vectors = _mode_shape_vectors(results, rate, [m["mode"] for m in modes])
    for m in modes:
        if not vectors[m["mode"]]:
            raise PlotError(f"mode_shapes.csv has no rows of mode {m['mode']}" +
                            ("" if buckling else f" at rate {rate:g}"))
    connectivity = _connectivity(results, connectivity, note)
    where = {node: (x, y, z) for node, x, y, z in state}
    lows, highs = bounds(where.values())
    size = max([h - l for l, h in zip(lows, highs) if h >= l] or [0.0]) or 1.0
    drawn_scale = scale * size
    fig = _figure(figure_kw, size=(max(6.0, 2.5 * len(views)), 2.0 * len(modes) + 1.0))
    grid = mode_grid(fig, len(modes), views)
    dumped = []
    for row, m in enumerate(modes):
        shape = vectors[m["mode"]]
        base = {n: p for n, p in where.items() if n in shape}
        moved = {n: tuple(c + drawn_scale * u for c, u in zip(p, shape[n]))
                 for n, p in base.items()}
        dumped += [(m, n, base[n], shape[n], moved[n]) for n in base]
        ax3, planes = None, []
        for c, view in enumerate(views):
            if view == "3d":
                ax = ax3 = fig.add_subplot(grid[row, c], projection="3d")
                dims = (0, 1, 2)
            else:
                ax = fig.add_subplot(grid[row, c])
                planes.append((ax, *VIEWS[view]))
                dims = VIEWS[view]
            draw_structure(ax, base, connectivity, dims, "0.6", "--", ".", 2)
            draw_structure(ax, moved, connectivity, dims, "C0", "-", "o", 2)
        dress_views(ax3, planes, *bounds(list(base.values()) + list(moved.values())),
                    floor=0.25 * size)
        if ax3 is not None:  # the projections carry the numbers
            for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
                axis.set_ticklabels([])
                axis.labelpad = -12
        # a shape is divided by its largest translation, or by its largest rotation when its
        # translations are round-off (docs/modal.md): then they are 1e-12 of it at most
        translation = max(abs(u) for t in shape.values() for u in t) > 1e-6
        top = grid[row, :].get_position(fig).y1
        fig.text(0.5, top + 0.08 / fig.get_figheight(), mode_title(m, buckling, tol,
                 translation), ha="center", va="bottom", fontsize="medium")
    kind = "buckling modes" if buckling else "mode shapes"
    title = _title(results, "buckling" if buckling else "modal") if title is None else title
    fig.suptitle((title + " - " if title else "") + kind +
                 (f" at spin rate {rate:g}" if rate else "")
                 + f"\nlargest translation drawn {scale:g} of the structure's size",
                 y=1 - 0.08 / fig.get_figheight(), va="top", fontsize="medium")
    return fig, (dumped, drawn_scale)


def _choose_modes(modes, numbers, count, rate, buckling, note=_silent):
    """(mode rows, rate) of the mode shape figure: those of `numbers` (in this order) or the
    first `count`, at the spin rate nearest `rate` (default the first)."""
    rates = list(dict.fromkeys(m["rate"] for m in modes))  # in the order of the model's list
    chosen_rate = rates[0]
    if rate is not None:
        if buckling:
            note("--rate applies to modal runs: ignored")
        else:
            chosen_rate = nearest_times([rate], rates, note, what="rate", of="spin rate")[0]
    at_rate = sorted((m for m in modes if m["rate"] == chosen_rate), key=lambda m: m["mode"])
    if numbers:
        by_number = {m["mode"]: m for m in at_rate}
        missing = [k for k in numbers if k not in by_number]
        if missing:
            raise PlotError(f"mode {missing[0]} is not in modes.csv" +
                            ("" if buckling else f" at rate {chosen_rate:g}") +
                            f" (modes: {', '.join(str(k) for k in by_number)})")
        return [by_number[k] for k in dict.fromkeys(numbers)], chosen_rate
    return at_rate[:count], chosen_rate


def mode_shapes(results, modes=6, rate=None, scale=0.1, views=tuple(VIEWS), damping_tol=1e-6,
                *, connectivity="auto", title=None, **figure_kw):
    """The modes of a modal or buckling run, a row of views per mode: dashed grey the state
    linearized about (modal: nodes.csv at the spin rate; buckling: the reference, time 0), in
    blue the state plus the shape scaled so that its largest translation is `scale` of the
    structure's size.

    modes: how many of the first modes, or a list of mode numbers; rate: modal, the spin rate,
    replaced by the nearest of modes.csv (default the first); views: a subset of '3d', 'xy',
    'xz', 'yz'; damping_tol: a mode whose damping ratio is below -damping_tol is titled
    unstable; connectivity as in shapes(); figure_kw for plt.figure (default size 2.5 in per
    view, at least 6, by 2 in per mode plus 1). Returns the Figure.
    """
    results = _results(results)
    buckling, rows = _linearized(results)
    if not rows:
        raise PlotError("modes.csv has no rows")
    if isinstance(modes, (int, np.integer)):
        numbers, count = [], int(modes)
    else:
        numbers, count = [int(k) for k in modes], 0
    views = [views] if isinstance(views, str) else list(views)
    if not views or any(v not in VIEWS for v in views):
        raise ValueError(f"views: a subset of {', '.join(VIEWS)}; got {views}")
    chosen, rate = _choose_modes(rows, numbers, count, rate, buckling)
    return _mode_shapes_figure(results, chosen, rate, scale, views, damping_tol, connectivity,
                               title, figure_kw, "buckling" if buckling else "modal")[0]


def _load_factors_figure(results, ax, title, figure_kw):
    """(figure, (mode numbers, load factors)): a bar per buckling mode."""
    results = _results(results)
    modes = _mode_rows(results, buckling=True)
    if ax is None:
        fig = _figure(figure_kw)
        ax_ = fig.subplots()
    else:
        ax_ = _given_axes(ax, 1, "the load factors", figure_kw)[0]
        fig = ax_.figure
    numbers = [m["mode"] for m in modes]
    factors = [m["load_factor"] for m in modes]
    bars = ax_.bar(numbers, factors, color="C0")
    ax_.bar_label(bars, labels=[f"{v:.4g}" for v in factors], fontsize="small")
    ax_.axhline(0, color="black", linewidth=0.8)
    ax_.set_xticks(numbers)
    ax_.set_xlabel("mode")
    ax_.set_ylabel("load factor")
    ax_.grid(True, axis="y", alpha=0.3)
    if ax is None:
        _finish(fig, _title(results, "buckling") if title is None else title,
                "buckling load factors")
    return fig, (numbers, factors)


def load_factors(results, ax=None, *, title=None, **figure_kw):
    """The load factor of each mode of a buckling run, a bar per mode. Other arguments as
    history(). Returns the Figure."""
    return _load_factors_figure(results, ax, title, figure_kw)[0]


# ------------------------------------------------------------------------------------------------
# The files of the command line


def write_dump(path, header, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for row in zip(*columns):
            w.writerow([number_text(v) for v in row])


def _check_options(o):
    """The option values that the command line checks (its messages name its options)."""
    if o["size"] is not None and not all(v > 0 for v in o["size"]):
        raise PlotError("--size and --dpi must be positive")
    if o["dpi"] <= 0:
        raise PlotError("--size and --dpi must be positive")
    for name in o["plots"] or []:
        if name not in ALL_PLOTS:
            raise PlotError(f"--plots: unknown plot '{name}'; expected a subset of "
                            + ",".join(ALL_PLOTS))
    if o["quantities"] is not None:
        for q in o["quantities"]:
            if q not in QUANTITIES:
                raise PlotError(f"--quantity: unknown quantity '{q}'; expected one of "
                                + " ".join(QUANTITIES))
    if o["modes"] <= 0 or any(k <= 0 for k in o["mode"]):
        raise PlotError("--modes and --mode must be positive (modes are numbered from 1)")
    if not (o["mode_scale"] > 0 and math.isfinite(o["mode_scale"])):
        raise PlotError(f"--mode-scale must be positive; got {o['mode_scale']:g}")
    if not (o["damping_tol"] >= 0):
        raise PlotError(f"--damping-tol must not be negative; got {o['damping_tol']:g}")
    if not o["mode_views"] or any(v not in VIEWS for v in o["mode_views"]):
        raise PlotError(f"--mode-views: expected a subset of {','.join(VIEWS)}; got "
                        f"'{','.join(o['mode_views'])}'")
    if not o["orders"] or any(not (k > 0 and math.isfinite(k)) for k in o["orders"]):
        raise PlotError("--orders must be positive")


def _read_summary(path, note):
    """summary.json as a dict; {} when it is missing or unreadable (noted)."""
    import json
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except FileNotFoundError:
        return {}
    except (OSError, ValueError) as e:
        note(f"ignoring unreadable '{path}': {e}")
        return {}
    if not isinstance(summary, dict):
        note(f"ignoring unreadable '{path}': not a JSON object")
        return {}
    return summary


class _Tables:
    """The results the figures read: a Results object as given, or one filled from a result
    directory a table at a time as the figures need them (nodes.csv can be large)."""

    def __init__(self, results, note):
        self.lazy = isinstance(results, (str, os.PathLike))
        if self.lazy:
            result_dir = os.fspath(results)
            if not os.path.isdir(result_dir):
                raise PlotError(f"'{result_dir}' is not a directory")
            summary = _read_summary(os.path.join(result_dir, "summary.json"), note)
            results = Results({}, summary, result_dir)
        self.results = results
        self.read = set()

    def need(self, *names):
        """Reads these tables (those whose files exist) unless already read."""
        for name in names:
            if not self.lazy or name in self.read:
                continue
            self.read.add(name)
            path = _file(self.results, name)
            if not os.path.isfile(path):
                continue
            try:
                setattr(self.results, name, read_table(path))
            except OSError as e:
                raise PlotError(f"cannot read '{path}': {e.strerror}") from None
            except ValueError as e:
                raise PlotError(str(e)) from None


def save_figures(results, out=None, *, plots=None, nodes=(), quantities=None, shape_times=None,
                 analysis=None, modes=6, mode=(), rate=None, mode_scale=0.1,
                 mode_views=tuple(VIEWS), orders=(1, 2), damping_tol=1e-6, size=None, dpi=100,
                 format="png", dump_data=False, close=True, note=None):
    """Writes the figures of tools/flexdyn-plot into `out` (default: the result directory) and
    returns their paths; the keywords are its options (docs/visualization.md).

    results: a Results object or a result directory (then each file is read only when a figure
    needs it). plots: a subset of PLOTS[analysis] (default all); nodes, quantities: of the
    history figure (default the node of largest displacement; ux, uy, uz); shape_times: of the
    shape figure, each replaced by the nearest output time (default the first and the last);
    analysis: instead of summary.json's; modes (a count) or mode (numbers), rate, mode_scale,
    mode_views, damping_tol: of the mode shape figure; orders: the Campbell diagram's order
    lines; size (W, H inches), dpi, format ('png', 'pdf', 'svg'); dump_data: also the plotted
    arrays as CSV next to each figure; close: close each figure once written; note: called
    with each remark (default: printed on stderr). Raises PlotError for what cannot be drawn.
    """
    note = note or _stderr_note("flexdyn.plot: ")
    if shape_times is not None:
        shape_times = [float(t) for t in np.ravel(shape_times)]
    options = dict(plots=list(plots) if plots is not None else None, nodes=_names(nodes) or [],
                   quantities=_names(quantities), shape_times=shape_times, modes=modes,
                   mode=list(mode), rate=rate, mode_scale=mode_scale,
                   mode_views=[mode_views] if isinstance(mode_views, str) else list(mode_views),
                   orders=list(orders), damping_tol=damping_tol, size=size, dpi=dpi)
    _check_options(options)
    if format not in ("png", "pdf", "svg"):
        raise PlotError(f"--format: png, pdf or svg; got '{format}'")
    tables = _Tables(results, note)
    results = tables.results
    if out is None and results.dir is None:
        raise PlotError("these results have no directory: give the one for the figures (out)")
    out_dir = os.fspath(out) if out is not None else str(results.dir)
    os.makedirs(out_dir, exist_ok=True)
    summary = results.summary

    analysis = analysis or summary.get("analysis")
    if analysis not in PLOTS:
        tables.need("modes")
        if results.modes is None:
            tables.need("energy")
            _table(results, "energy", ("time", "kinetic"))
        analysis = _guess_analysis(results.modes, results.energy)
        note(f"no analysis type in summary.json: taken as {analysis} (see --analysis)")
    plots = options["plots"] if options["plots"] is not None else list(PLOTS[analysis])
    for name in plots:
        if name not in PLOTS[analysis]:
            raise PlotError(f"--plots: '{name}' is not a plot of a {analysis} run; expected a "
                            "subset of " + ",".join(PLOTS[analysis]))
    title = _title(results, analysis)
    if summary.get("status") == "failed":
        note(f"the run failed: {summary.get('message', '')}; plotting what was written")

    written = []
    figure_kw = {"figsize": size, "dpi": dpi}

    def save(fig, stem, dump_suffix=""):
        """Writes the figure as stem.FORMAT; returns the path of its dump, stem + dump_suffix
        + .csv."""
        path = os.path.join(out_dir, f"{stem}.{format}")
        fig.savefig(path, dpi=dpi, format=format)
        written.append(path)
        if close:
            import matplotlib.pyplot as plt
            plt.close(fig)
        return os.path.join(out_dir, stem + dump_suffix + ".csv")

    def connectivity():
        pairs = read_vtk_connectivity(str(results.dir), note) if results.dir is not None \
            else None
        if pairs is None:
            note("no VTK output (results.pvd) to take the element connectivity from: shapes "
                 "drawn as points")
        return pairs

    if analysis in ("modal", "buckling"):
        _save_linearized(tables, options, plots, analysis == "buckling", title, figure_kw,
                         save, dump_data, connectivity, note)
    else:
        _save_time_run(tables, options, plots, analysis, title, figure_kw, save, dump_data,
                       connectivity, note)
    return written


def _save_time_run(tables, options, plots, analysis, title, figure_kw, save, dump_data,
                   connectivity, note):
    """The figures of a static or dynamic run."""
    results = tables.results
    static = analysis == "static"
    tables.need("energy")
    energy_table = _table(results, "energy", ["time"] + ENERGY_COLUMNS)
    need_nodes = "history" in plots
    need_shapes = "shape" in plots
    table = None
    if need_nodes or need_shapes:
        tables.need("nodes")
        table = _table(results, "nodes", NODE_COLUMNS)

    nodes = list(dict.fromkeys(options["nodes"]))
    if need_nodes and not nodes and len(table):
        largest = largest_displacement_node(results)
        nodes = [largest]
        note(f"no --node given: plotting node '{largest}' (largest displacement)")
    quantities = options["quantities"] or list(DEFAULT_QUANTITIES)

    shape_times = []
    if need_shapes:
        available = sorted(set(energy_table["time"].tolist()))
        if not available:
            note("no output times in energy.csv: no shape figure")
            need_shapes = False
        else:
            requested = options["shape_times"] or [available[0], available[-1]]
            shape_times = nearest_times(requested, available, note)
    if (need_nodes or need_shapes) and len(table) == 0:
        note("nodes.csv has no rows (output.nodes selects none): no node figures")
        need_nodes = need_shapes = False
    if need_shapes and not any(np.any(table["time"] == t) for t in shape_times):
        note("nodes.csv has no rows at the shape times: no shape figure")
        need_shapes = False

    if need_nodes:
        fig, curves = _node_curves_figure(results, nodes, quantities, None, title, figure_kw,
                                          not static, analysis)
        dump = save(fig, "plot_load_displacement" if static else "plot_history")
        if dump_data:
            # all selected nodes share the output times (one row set per output time)
            first = curves[nodes[0]]
            header = ["load_factor" if static else "time"]
            columns = [first["time"]]
            for q in quantities:
                for node in nodes:
                    if not np.array_equal(curves[node]["time"], first["time"]):
                        raise PlotError(f"node '{node}' has other output times than "
                                        f"'{nodes[0]}'")
                    header.append(f"{q}[{node}]")
                    columns.append(curves[node][q])
            write_dump(dump, header, columns)
    if "energy" in plots:
        fig, (t, values, change) = _energy_figure(results, None, title, figure_kw, analysis)
        dump = save(fig, "plot_energy")
        if dump_data:
            write_dump(dump, ["time"] + ENERGY_COLUMNS + ["total_change"],
                       [t] + [values[n] for n in ENERGY_COLUMNS] + [change])
    if need_shapes:
        fig, points = _shapes_figure(results, shape_times, None, None, connectivity(), title,
                                     figure_kw, analysis, snap=False)
        dump = save(fig, "plot_shape")
        if dump_data:
            with open(dump, "w", newline="") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(["time", "node", "x", "y", "z"])
                for t, (ids, xs, ys, zs) in sorted(points.items()):
                    for node, x, y, z in zip(ids, xs, ys, zs):
                        w.writerow([number_text(t), node, number_text(x), number_text(y),
                                    number_text(z)])


def _save_linearized(tables, options, plots, buckling, title, figure_kw, save, dump_data,
                     connectivity, note):
    """The figures of a modal or buckling run."""
    results = tables.results
    tables.need("modes")
    modes = _mode_rows(results, buckling)
    if not modes:
        note("modes.csv has no rows: no mode figures")
        return
    if options["nodes"] or options["shape_times"] is not None:
        note("--node and --shape-times apply to static and dynamic runs: ignored")
    rates = list(dict.fromkeys(m["rate"] for m in modes))
    if "campbell" in plots:
        if len(rates) > 1:
            fig, rows = _campbell_figure(results, options["orders"], options["damping_tol"],
                                         None, title, figure_kw)
            dump = save(fig, "campbell", "_data")
            if dump_data:
                with open(dump, "w", newline="") as f:
                    w = csv.writer(f, lineterminator="\n")
                    w.writerow(["line", "number", "rate", "frequency", "damping_ratio",
                                "unstable"])
                    for line, number, rate, freq, zeta, unstable in rows:
                        w.writerow([line, number_text(number) if line == "order" else number,
                                    number_text(rate), number_text(freq),
                                    "" if line == "order" else number_text(zeta), unstable])
        else:
            note("one spin rate: no Campbell diagram (it needs several analysis.spin.rates)")
    if "factors" in plots:
        fig, (numbers, factors) = _load_factors_figure(results, None, title, figure_kw)
        dump = save(fig, "load_factors", "_data")
        if dump_data:
            with open(dump, "w", newline="") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(["mode", "load_factor"])
                w.writerows([k, number_text(v)] for k, v in zip(numbers, factors))
    if "modes" not in plots:
        return
    chosen, rate = _choose_modes(modes, options["mode"], options["modes"], options["rate"],
                                 buckling, note)
    tables.need("nodes")
    table = _table(results, "nodes", NODE_COLUMNS)
    if not np.any(table["time"] == rate):
        note(f"nodes.csv has no rows at {'time' if buckling else 'rate'} {rate:g}: no mode "
             "shape figure")
        return
    tables.need("mode_shapes")
    fig, (dumped, scale) = _mode_shapes_figure(
        results, chosen, rate, options["mode_scale"], options["mode_views"],
        options["damping_tol"], connectivity(), title, figure_kw,
        "buckling" if buckling else "modal")
    dump = save(fig, "mode_shapes", "_data")
    if dump_data:
        value = "load_factor" if buckling else "frequency"
        with open(dump, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["rate", "mode", value, "node", "x", "y", "z", "ux", "uy", "uz", "scale",
                        "x_mode", "y_mode", "z_mode"])
            for m, node, p, u, q in dumped:
                w.writerow([number_text(m["rate"]), m["mode"], number_text(m[value]), node]
                           + [number_text(v) for v in (*p, *u, scale, *q)])


# ------------------------------------------------------------------------------------------------
# The command line (tools/flexdyn-plot)


def number_list(text, option):
    """Comma-separated numbers of an option, at least one."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise PlotError(f"{option} expects numbers separated by commas; got '{text}'")
    if not values:
        raise PlotError(f"{option} is empty")
    return values


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="flexdyn-plot",
        description="Plot the results of a flexdyn run (nodes.csv, energy.csv, summary.json; "
        "modal and buckling runs: modes.csv, mode_shapes.csv).",
        epilog="Example: flexdyn-plot bend45_out --node tip --quantity ux --quantity uy "
        "--shape-times 0,0.5,1")
    p.add_argument("result_dir", metavar="RESULT_DIR", help="output directory of `flexdyn run`")
    p.add_argument("--out", metavar="DIR", help="where the figures go (default RESULT_DIR)")
    p.add_argument("--node", metavar="ID", action="append", default=[],
                   help="node id to plot (repeatable); default: the node of largest displacement")
    p.add_argument("--quantity", metavar="Q", action="append", default=[],
                   choices=list(QUANTITIES),
                   help="node quantity (repeatable): " + " ".join(QUANTITIES) +
                   "; default ux uy uz")
    p.add_argument("--shape-times", metavar="T1,T2,...",
                   help="output times (load factors for statics) of the shape plot; each is "
                   "replaced by the nearest output time; default: first and last")
    p.add_argument("--plots", metavar="LIST",
                   help="comma-separated subset of the analysis' plots: static and dynamic "
                   "history,energy,shape (history is the load-displacement plot of a static "
                   "run); modal campbell,modes; buckling modes,factors; default all of them")
    p.add_argument("--analysis", choices=list(PLOTS),
                   help="override the analysis type read from summary.json")
    p.add_argument("--modes", metavar="N", type=int, default=6,
                   help="modal and buckling: how many of the first modes the mode shape figure "
                   "shows (default 6)")
    p.add_argument("--mode", metavar="K", type=int, action="append", default=[],
                   help="mode number to show in the mode shape figure (repeatable; instead of "
                   "--modes)")
    p.add_argument("--rate", metavar="R", type=float,
                   help="modal: spin rate of the mode shape figure, replaced by the nearest "
                   "rate of modes.csv; default the first")
    p.add_argument("--mode-scale", metavar="S", type=float, default=0.1,
                   help="largest mode translation drawn as this fraction of the structure's "
                   "size (default 0.1)")
    p.add_argument("--mode-views", metavar="LIST", default=",".join(VIEWS),
                   help="views of each mode, a subset of 3d,xy,xz,yz (default all)")
    p.add_argument("--orders", metavar="K1,K2,...", default="1,2",
                   help="Campbell diagram: the engine orders drawn as dashed lines "
                   "(frequency = k rate / 2 pi; default 1,2)")
    p.add_argument("--damping-tol", metavar="Z", type=float, default=1e-6,
                   help="Campbell diagram: a mode is marked unstable when its damping ratio is "
                   "below -Z (default 1e-6; the solver's round-off is about 1e-8)")
    p.add_argument("--size", metavar="W,H",
                   help="figure size in inches (default 8,6; the mode shape figure 2.5 per "
                   "view wide, at least 6, and 2 per mode, plus 1, high)")
    p.add_argument("--dpi", type=int, default=100, help="pixels per inch (default 100)")
    p.add_argument("--format", choices=["png", "pdf", "svg"], default="png",
                   help="file format (default png)")
    p.add_argument("--dump-data", action="store_true",
                   help="also write the plotted arrays as CSV next to each figure")
    p.add_argument("--show", action="store_true", help="also open the figures in a window")
    args = p.parse_args(argv)

    args.figsize = None
    if args.size is not None:
        try:
            w, h = (float(v) for v in args.size.split(","))
        except ValueError:
            raise PlotError(f"--size expects W,H in inches, e.g. 8,6; got '{args.size}'")
        args.figsize = (w, h)
    if args.plots is not None:
        args.plots = [s.strip() for s in args.plots.split(",") if s.strip()]
    if args.shape_times is not None:
        args.shape_times = number_list(args.shape_times, "--shape-times")
    args.mode_views = [v.strip() for v in args.mode_views.split(",") if v.strip()]
    args.orders = number_list(args.orders, "--orders")
    return args


def main(argv=None):
    """tools/flexdyn-plot: writes the figures of a result directory and prints their paths.
    Returns the exit code: 0 figures written; 2 bad usage or unreadable results (a one-line
    message on stderr)."""
    note = _stderr_note("flexdyn-plot: ")
    try:
        args = parse_args(sys.argv[1:] if argv is None else argv)
        import matplotlib
        if not args.show:
            matplotlib.use("Agg")
        written = save_figures(
            args.result_dir, args.out, plots=args.plots, nodes=args.node,
            quantities=args.quantity or None, shape_times=args.shape_times,
            analysis=args.analysis, modes=args.modes, mode=args.mode, rate=args.rate,
            mode_scale=args.mode_scale, mode_views=args.mode_views, orders=args.orders,
            damping_tol=args.damping_tol, size=args.figsize, dpi=args.dpi, format=args.format,
            dump_data=args.dump_data, close=not args.show, note=note)
    except PlotError as e:
        note(str(e))
        return 2
    except KeyboardInterrupt:
        return 130
    for path in written:
        print(path)
    if args.show:
        import matplotlib.pyplot as plt
        plt.show()
    return 0
