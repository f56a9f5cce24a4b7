"""flexdyn.plot: the figures of tools/flexdyn-plot from Python (docs/visualization.md).

The results come from the command line (`flexdyn run ... --out DIR`); every plotted array is
compared with the result file's numbers bit for bit, parsed here with csv and float(), and the
script's files with those that flexdyn.plot.save_figures writes from a Results object.
"""

import csv
import math
import os
import pathlib
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from conftest import EXAMPLES, SOURCE_DIR, run_cli  # noqa: E402

import flexdyn.plot as plot  # noqa: E402
from flexdyn.results import Results  # noqa: E402

SCRIPT = SOURCE_DIR / "tools" / "flexdyn-plot"

BUCKLING_COLUMN = """\
analysis: {type: buckling, modes: 3}
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 20.0}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: arm, section: s, from: root, to: tip, elements: 4}
supports:
  - {node: root, fix: all}
loads: [{node: tip, force: [-1, 0, 0]}]
"""


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.fixture(autouse=True)
def no_show(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("flexdyn.plot called plt.show()")

    monkeypatch.setattr(plt, "show", refuse)


def run_example(tmp_path_factory, name, model):
    out = tmp_path_factory.mktemp(name) / "out"
    run_cli("run", model, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="module")
def bend(tmp_path_factory):
    """Statics, six load steps, no VTK output."""
    return run_example(tmp_path_factory, "bend", EXAMPLES / "bend45.yaml")


@pytest.fixture(scope="module")
def hub(tmp_path_factory):
    """Dynamics, 31 output times, with VTK output (the element connectivity)."""
    return run_example(tmp_path_factory, "hub", EXAMPLES / "hub_appendages.yaml")


@pytest.fixture(scope="module")
def blade(tmp_path_factory):
    """Modal at seven spin rates."""
    return run_example(tmp_path_factory, "blade", EXAMPLES / "rotating_blade_campbell.yaml")


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    """Linear buckling of a compressed column."""
    model = tmp_path_factory.mktemp("column") / "column.yaml"
    model.write_text(BUCKLING_COLUMN)
    return run_example(tmp_path_factory, "column", model)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def numbers(texts):
    return np.array([float(t) for t in texts], dtype=np.float64)


def same(a, b):
    """The same doubles, bit for bit (NaN included), in the same order."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def angle(r):
    q = [float(r[c]) for c in ("q0", "q1", "q2", "q3")]
    return 2 * math.atan2(math.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2), abs(q[0]))


def lines_data(fig):
    """Every line and point collection of every Axes of a figure, as arrays (to compare two
    figures' data)."""
    data = []
    for ax in fig.axes:
        for line in ax.get_lines():
            data.append([np.asarray(d, dtype=np.float64) for d in line.get_data_3d()]
                        if hasattr(line, "get_data_3d") else
                        [np.asarray(d, dtype=np.float64) for d in line.get_data()])
        for collection in ax.collections:
            offsets = getattr(collection, "_offsets3d", None)
            data.append([np.asarray(d, dtype=np.float64) for d in offsets] if offsets
                        else [np.asarray(collection.get_offsets(), dtype=np.float64)])
    return data


def assert_same_figure_data(a, b):
    da, db = lines_data(a), lines_data(b)
    assert len(da) == len(db) and da
    for la, lb in zip(da, db):
        assert len(la) == len(lb) and all(same(x, y) for x, y in zip(la, lb))


def png_size(path):
    head = pathlib.Path(path).read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    return struct.unpack(">II", head[16:24])


# ------------------------------------------------------------------------------------------------
# history, load_displacement


def test_history_lines_are_the_node_columns_of_nodes_csv_bit_for_bit(hub):
    mine = [r for r in rows(hub / "nodes.csv") if r["node"] == "13"]
    assert len(mine) == 31
    fig = plot.history(hub, "13", ["ux", "wz", "angle"])
    axes = fig.axes
    assert len(axes) == 3
    for ax, q in zip(axes, ["ux", "wz", "angle"]):
        (line,) = ax.get_lines()
        assert line.get_label() == "13"
        assert same(line.get_xdata(), numbers(r["time"] for r in mine))
        expected = [angle(r) for r in mine] if q == "angle" else numbers(r[q] for r in mine)
        assert same(line.get_ydata(), expected), q
    assert axes[-1].get_xlabel() == "time"
    assert fig._suptitle.get_text() == "out (dynamic) - node histories"


def test_history_of_several_nodes_a_line_each_in_the_given_order(hub):
    results = Results.read(hub)
    fig = plot.history(results, ["7", "1"], "uz")
    (ax,) = fig.axes
    assert [line.get_label() for line in ax.get_lines()] == ["7", "1"]
    for line, node in zip(ax.get_lines(), ["7", "1"]):
        assert same(line.get_ydata(), results.node(node)["uz"])
        assert same(line.get_xdata(), results.node(node)["time"])


def test_history_draws_on_the_given_axes_and_returns_their_figure(hub):
    fig, (a, b) = plt.subplots(2, 1)
    assert plot.history(hub, 13, ["uy", "uz"], ax=[a, b]) is fig
    assert len(a.get_lines()) == 1 and len(b.get_lines()) == 1
    assert same(b.get_lines()[0].get_ydata(), Results.read(hub).node("13")["uz"])
    assert fig._suptitle is None  # the caller's figure keeps its own title
    fig2, ax = plt.subplots()
    with pytest.raises(ValueError, match="2 quantities needs 2 Axes"):
        plot.history(hub, "13", ["uy", "uz"], ax=ax)


def test_default_node_is_the_node_of_largest_displacement(bend, hub):
    for where in (bend, hub):
        largest = {}
        for r in rows(where / "nodes.csv"):
            u2 = sum(float(r[c]) ** 2 for c in ("ux", "uy", "uz"))
            largest[r["node"]] = max(largest.get(r["node"], 0.0), u2)
        expected = max(largest, key=largest.get)
        assert plot.largest_displacement_node(where) == expected
        fig = plot.history(where, quantity="uy")
        assert [line.get_label() for line in fig.axes[0].get_lines()] == [expected]
    assert plot.largest_displacement_node(bend) == "tip"


def test_load_displacement_is_the_load_factor_against_the_column(bend):
    tip = [r for r in rows(bend / "nodes.csv") if r["node"] == "tip"]
    assert len(tip) == 7
    fig = plot.load_displacement(bend, "tip", "uy")
    (ax,) = fig.axes
    (line,) = ax.get_lines()
    assert same(line.get_xdata(), numbers(r["uy"] for r in tip))
    assert same(line.get_ydata(), numbers(r["time"] for r in tip))
    assert line.get_marker() == "o"
    assert ax.get_ylabel() == "load factor" and ax.get_xlabel() == "uy (displacement)"
    assert fig._suptitle.get_text() == "out (static) - load-displacement"
    # history of a static run: the same numbers, the load factor on the horizontal axis
    (line,) = plot.history(bend, "tip", "uy").axes[0].get_lines()
    assert same(line.get_xdata(), numbers(r["time"] for r in tip))
    assert plot.history(bend, "tip", "uy").axes[0].get_xlabel() == "load factor"


def test_unknown_node_or_column_is_a_plot_error_naming_what_exists(hub):
    with pytest.raises(plot.PlotError, match=r"node 'nope' is not in nodes.csv \(nodes: 1, 2,"):
        plot.history(hub, "nope", "ux")
    with pytest.raises(plot.PlotError, match="has no column 'speed'"):
        plot.history(hub, "13", "speed")
    with pytest.raises(plot.PlotError, match="modes.csv"):
        plot.campbell(Results.read(hub))
    with pytest.raises(FileNotFoundError):
        plot.energy(hub / "no_such_dir")


# ------------------------------------------------------------------------------------------------
# energy, shapes


def test_energy_lines_are_the_energy_csv_columns_and_the_change_of_the_total(hub, bend):
    for where, xlabel in ((hub, "time"), (bend, "load factor")):
        energy = rows(where / "energy.csv")
        fig = plot.energy(where)
        top, bottom = fig.axes
        time = numbers(e["time"] for e in energy)
        lines = top.get_lines()
        assert [line.get_label() for line in lines] == ["kinetic", "strain", "external work",
                                                        "total"]
        for line, column in zip(lines, ["kinetic", "strain", "external_work", "total"]):
            assert same(line.get_xdata(), time)
            assert same(line.get_ydata(), numbers(e[column] for e in energy)), column
        (change,) = bottom.get_lines()
        total = numbers(e["total"] for e in energy)
        assert same(change.get_ydata(), total - total[0])
        assert bottom.get_xlabel() == xlabel
    # on one given Axes: the four energies only
    fig, ax = plt.subplots()
    assert plot.energy(hub, ax=ax) is fig and len(ax.get_lines()) == 4


def test_shapes_are_drawn_at_the_node_positions_of_the_nearest_output_times(hub):
    data = rows(hub / "nodes.csv")
    times = sorted({float(r["time"]) for r in data})
    # 0.00112 is between outputs: the nearest is taken; 1.0 is beyond t_end: the last
    target = min(times, key=lambda t: abs(t - 0.00112))
    assert target != 0.00112
    fig = plot.shapes(hub, times=[0.00112, 1.0])
    ax3, xy, xz, yz = fig.axes
    assert [t.get_text() for t in xy.get_legend().get_texts()] == [
        f"t = {target:.6g}", f"t = {times[-1]:.6g}"]
    for k, t in enumerate([target, times[-1]]):
        at = [r for r in data if float(r["time"]) == t]
        x, y, z = (numbers(r[c] for r in at) for c in "xyz")
        for ax, (a, b) in ((xy, (x, y)), (xz, (x, z)), (yz, (y, z))):
            points = [line for line in ax.get_lines() if line.get_marker() == "o"]
            assert same(points[k].get_xdata(), a) and same(points[k].get_ydata(), b)
        xs, ys, zs = ax3.collections[k]._offsets3d
        assert same(xs, x) and same(ys, y) and same(zs, z)
    # hub_appendages writes VTK: each of its 12 elements is a segment per time and view
    segments = [line for line in xy.get_lines() if line.get_marker() in ("None", None, "")]
    assert len(segments) == 2 * 12


def test_shapes_without_vtk_output_are_points_and_on_given_axes(bend):
    fig = plot.shapes(bend)  # default: the first and the last load factor
    xy = fig.axes[1]
    assert [t.get_text() for t in xy.get_legend().get_texts()] == ["load factor 0",
                                                                   "load factor 1"]
    assert all(line.get_marker() == "o" for line in xy.get_lines())
    fig, ax = plt.subplots()
    assert plot.shapes(bend, [1.0], ax=ax, view="xz") is fig
    (line,) = ax.get_lines()
    last = [r for r in rows(bend / "nodes.csv") if float(r["time"]) == 1.0]
    assert same(line.get_xdata(), numbers(r["x"] for r in last))
    assert same(line.get_ydata(), numbers(r["z"] for r in last))
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "z"


def test_a_figure_of_results_has_the_data_of_the_figure_of_the_directory(hub, bend):
    results = Results.read(hub)
    for draw in (lambda r: plot.history(r, ["13", "7"], ["uy", "angle"]),
                 lambda r: plot.energy(r),
                 lambda r: plot.shapes(r, [0.0, 0.002])):
        from_path = draw(str(hub))
        assert_same_figure_data(draw(results), from_path)
        assert_same_figure_data(draw(pathlib.Path(hub)), from_path)
    # Results made in memory (as flexdyn.run without out= gives them): no directory, so no
    # VTK connectivity: the same points, no element lines
    memory = Results(Results.read(bend).tables, Results.read(bend).summary)
    assert memory.dir is None
    assert_same_figure_data(plot.load_displacement(memory, "tip", "uz"),
                            plot.load_displacement(bend, "tip", "uz"))
    assert plot.energy(memory)._suptitle.get_text() == "static run - energy balance"


# ------------------------------------------------------------------------------------------------
# modal and buckling


def test_campbell_lines_are_the_frequencies_of_modes_csv(blade):
    modes = rows(blade / "modes.csv")
    rates = sorted({float(m["rate"]) for m in modes})
    assert len(rates) == 7
    fig = plot.campbell(blade, orders=[1, 3])
    (ax,) = fig.axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    for k in sorted({int(m["mode"]) for m in modes}):
        mine = sorted((m for m in modes if int(m["mode"]) == k), key=lambda m: float(m["rate"]))
        line = lines[f"mode {k}"]
        assert same(line.get_xdata(), numbers(m["rate"] for m in mine))
        assert same(line.get_ydata(), numbers(m["frequency"] for m in mine))
    guides = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert len(guides) == 2
    for line, k in zip(guides, (1, 3)):
        assert same(line.get_ydata(), [k * abs(r) / (2 * math.pi) for r in rates])
    with pytest.raises(plot.PlotError, match="one spin rate"):
        plot.campbell(Results(
            {"modes": Results.read(blade).modes[:4]}, {"analysis": "modal"}))


def test_mode_shapes_are_the_state_plus_the_scaled_shape(blade, column):
    fig = plot.mode_shapes(blade, modes=[2], rate=5.0, views=["xy"])  # 5 -> the rate 4 or 6
    (ax,) = fig.axes
    rate = 4.0  # nearest of 0, 2, ..., 12 (the first of the two)
    state = [r for r in rows(blade / "nodes.csv") if float(r["time"]) == rate]
    shape = {s["node"]: s for s in rows(blade / "mode_shapes.csv")
             if float(s["rate"]) == rate and s["mode"] == "2"}
    span = max(max(float(r[c]) for r in state) - min(float(r[c]) for r in state) for c in "xyz")
    scale = 0.1 * span
    base, moved = ax.get_lines()[0], ax.get_lines()[2]  # points of the state, of the mode
    assert same(base.get_xdata(), numbers(r["x"] for r in state))
    assert same(moved.get_xdata(), [float(r["x"]) + scale * float(shape[r["node"]]["ux"])
                                    for r in state])
    assert same(moved.get_ydata(), [float(r["y"]) + scale * float(shape[r["node"]]["uy"])
                                    for r in state])
    fig = plot.mode_shapes(column, modes=2)
    assert len(fig.axes) == 2 * 4  # two modes, four views
    assert "buckling modes" in fig._suptitle.get_text()


def test_load_factors_are_the_bars_of_modes_csv(column):
    modes = rows(column / "modes.csv")
    fig = plot.load_factors(column)
    (ax,) = fig.axes
    assert same([bar.get_height() for bar in ax.patches], numbers(m["load_factor"] for m in modes))
    assert [bar.get_x() + bar.get_width() / 2 for bar in ax.patches] == [
        int(m["mode"]) for m in modes]


# ------------------------------------------------------------------------------------------------
# The command line and its files


def run_script(*args, env=None, script=SCRIPT):
    return subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True,
                          text=True, env=env)


def clean_env(tmp_path):
    """An environment without PYTHONPATH (so without the build), matplotlib's cache in tmp."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MPLCONFIGDIR"] = str(tmp_path / "mplconfig")
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # nothing written into the source tree
    return env


@pytest.mark.parametrize("name", ["hub", "bend", "blade", "column"])
def test_the_script_and_save_figures_write_the_same_files(name, request, tmp_path):
    """tools/flexdyn-plot (without the build: source tree only) and save_figures on a Results
    object write the same figures, byte for byte, and the same dumps."""
    where = request.getfixturevalue(name)
    by_script, by_python = tmp_path / "script", tmp_path / "python"
    process = run_script(where, "--out", by_script, "--dump-data", env=clean_env(tmp_path))
    assert process.returncode == 0, process.stderr
    printed = process.stdout.split()
    expected = {
        "hub": ["plot_history.png", "plot_energy.png", "plot_shape.png"],
        "bend": ["plot_load_displacement.png", "plot_energy.png", "plot_shape.png"],
        "blade": ["campbell.png", "mode_shapes.png"],
        "column": ["load_factors.png", "mode_shapes.png"],
    }[name]
    assert printed == [str(by_script / f) for f in expected]
    # 8 x 6 in at 100 dpi; the mode shapes 2.5 in per view (4) by 2 in per mode plus 1 (the
    # blade has 4 modes per rate, the column 3)
    sizes = {"mode_shapes.png": (1000, 900 if name == "blade" else 700)}
    for f in expected:
        assert png_size(by_script / f) == sizes.get(f, (800, 600)), f

    notes = []
    written = plot.save_figures(Results.read(where), by_python, dump_data=True,
                                note=notes.append)
    assert written == [str(by_python / f) for f in expected]
    assert sorted(os.listdir(by_python)) == sorted(os.listdir(by_script))
    for f in os.listdir(by_script):
        assert (by_python / f).read_bytes() == (by_script / f).read_bytes(), f
    assert ("\n".join("flexdyn-plot: " + n for n in notes) + "\n" if notes else "") == \
        process.stderr


def test_the_script_keeps_its_options_sizes_and_usage_errors(hub, tmp_path):
    env = clean_env(tmp_path)
    process = run_script(hub, "--out", tmp_path / "p", "--node", "7", "--quantity", "angle",
                         "--plots", "history,shape", "--size", "6,4", "--dpi", "50",
                         "--shape-times", "0.00112", env=env)
    assert process.returncode == 0, process.stderr
    assert sorted(os.listdir(tmp_path / "p")) == ["plot_history.png", "plot_shape.png"]
    assert png_size(tmp_path / "p" / "plot_history.png") == (300, 200)
    assert "shape time 0.00112: nearest output time" in process.stderr
    for args, message in (((hub, "--node", "nope"), "node 'nope' is not in nodes.csv"),
                          ((hub, "--plots", "campbell"), "'campbell' is not a plot of a dynamic"),
                          ((tmp_path / "none",), "is not a directory"),
                          ((hub, "--orders", "1,-2"), "--orders must be positive")):
        process = run_script(*args, "--out", tmp_path / "e", env=env)
        assert process.returncode == 2 and message in process.stderr, process.stderr
        assert process.stderr.startswith("flexdyn-plot: ") and process.stderr.count("\n") == 1


def test_the_script_runs_from_an_installed_package(hub, tmp_path):
    """PREFIX/bin/flexdyn-plot with the package in PREFIX/lib/python3/dist-packages (where
    `cmake --install` puts it), no source tree beside it."""
    prefix = tmp_path / "prefix"
    (prefix / "bin").mkdir(parents=True)
    package = prefix / "lib" / "python3" / "dist-packages" / "flexdyn"
    shutil.copytree(SOURCE_DIR / "python" / "flexdyn", package,
                    ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    shutil.copy(SCRIPT, prefix / "bin" / "flexdyn-plot")
    process = run_script(hub, "--out", tmp_path / "p", "--plots", "energy",
                         env=clean_env(tmp_path), script=prefix / "bin" / "flexdyn-plot")
    assert process.returncode == 0, process.stderr
    assert process.stdout.split() == [str(tmp_path / "p" / "plot_energy.png")]


def test_importing_flexdyn_plot_needs_neither_the_solver_nor_pyplot(tmp_path):
    code = ("import sys; sys.modules['flexdyn._flexdyn'] = None\n"
            "import flexdyn.plot\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib imported'\n"
            "print(flexdyn.plot.__file__)")
    env = clean_env(tmp_path)
    env["PYTHONPATH"] = str(SOURCE_DIR / "python")
    process = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=env)
    assert process.returncode == 0, process.stderr
    assert pathlib.Path(process.stdout.strip()) == SOURCE_DIR / "python" / "flexdyn" / "plot.py"
