#!/usr/bin/env bash
# Test of tools/flexdyn-plot: runs FLEXDYN on a tiny static, dynamic, modal (three spin rates) and
# buckling model, plots the results with --dump-data, and checks that
#  - the figures are PNG files (signature, IHDR chunk) of the pixel size that --size and --dpi ask;
#  - the plotted numbers are the result files' numbers, exactly (the dumps are compared with
#    nodes.csv, energy.csv, modes.csv and mode_shapes.csv value by value, after parsing both as
#    doubles; the Campbell diagram's order lines and the scaled mode shapes are recomputed);
#  - shape times and spin rates snap to the nearest one; a modal run is recognised without
#    summary.json; bad usage exits with code 2 and a message.
# Usage: plot_test.sh FLEXDYN_BINARY PLOT_TOOL. Exit 0 passed, 1 failed, 77 skipped (no
# python3-matplotlib).
set -euo pipefail

flexdyn=${1:?usage: plot_test.sh FLEXDYN_BINARY PLOT_TOOL}
plot=${2:?usage: plot_test.sh FLEXDYN_BINARY PLOT_TOOL}
python=/usr/bin/python3

if ! "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "SKIP: $python has no matplotlib (apt-get install python3-matplotlib)"
  exit 77
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/flexdyn_plot_test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export MPLCONFIGDIR="$tmp/mplconfig"  # matplotlib's cache, away from $HOME

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# `clamped_arm ANALYSIS ELEMENTS EI3 [INERTIA]` prints the model of an arm of unit length along x,
# clamped at its root; INERTIA, the section's inertia keys, is appended to its stiffnesses.
clamped_arm() {
  cat <<EOF
analysis: $1
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: $3${4:-}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: arm, section: s, from: root, to: tip, elements: $2}
supports:
  - {node: root, fix: all}
EOF
}

clamped_arm "{type: static, steps: 4}" 4 10.0 >"$tmp/static.yaml"
echo "loads: [{node: tip, force: [0, 5, 10]}]" >>"$tmp/static.yaml"

# A node id with a comma: quoted in nodes.csv, in the dumps and on the command line.
cat >"$tmp/dynamic.yaml" <<'EOF'
title: plot test, swinging arm
analysis: {type: dynamic, t_end: 0.5}
gravity: [0, 0, -9.81]
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 10.0, rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: "tip,a", position: [1, 0, 0], mass: 0.5, inertia: [0.01, 0.01, 0.01], velocity: [0, 1, 0]}
members:
  - {id: arm, section: s, from: root, to: "tip,a", elements: 3}
supports:
  - {node: root, fix: [ux, uy, uz]}
output: {every: 0.05}
EOF

# A spinning arm (6 elements, 3 rates; EI3 != EI2, so the in-plane and out-of-plane modes differ)
# and a compressed column (linear buckling).
clamped_arm "{type: modal, modes: 4, spin: {axis: [0, 0, 1], rates: [0, 5, 10]}}" 6 20.0 \
  ", rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005" >"$tmp/modal.yaml"
clamped_arm "{type: buckling, modes: 3}" 4 20.0 >"$tmp/buckling.yaml"
echo "loads: [{node: tip, force: [-1, 0, 0]}]" >>"$tmp/buckling.yaml"

"$flexdyn" run "$tmp/static.yaml" --out "$tmp/s_out" --quiet || fail "flexdyn run static.yaml"
"$flexdyn" run "$tmp/dynamic.yaml" --out "$tmp/d_out" --quiet || fail "flexdyn run dynamic.yaml"
"$flexdyn" run "$tmp/modal.yaml" --out "$tmp/m_out" --quiet || fail "flexdyn run modal.yaml"
"$flexdyn" run "$tmp/buckling.yaml" --out "$tmp/b_out" --quiet || fail "flexdyn run buckling.yaml"

# Static, default figure size (8 x 6 in at 100 dpi = 800 x 600 px), default node (the tip moves
# most), three quantities.
"$plot" "$tmp/s_out" --quantity uz --quantity uy --quantity angle --dump-data \
  >"$tmp/s_stdout" 2>"$tmp/s_stderr" || { cat "$tmp/s_stderr" >&2; fail "plot static"; }
grep -q "plotting node 'tip'" "$tmp/s_stderr" || fail "static: default node is not 'tip'"

# Dynamic, 6 x 4 in at 50 dpi = 300 x 200 px, into another directory, two nodes, shape times that
# are not output times.
"$plot" "$tmp/d_out" --out "$tmp/d_plots" --node "tip,a" --node root --quantity ux \
  --quantity angle --quantity wz --shape-times 0.12,10 --size 6,4 --dpi 50 --dump-data \
  >"$tmp/d_stdout" 2>"$tmp/d_stderr" || { cat "$tmp/d_stderr" >&2; fail "plot dynamic"; }

# Modal, into another directory: the Campbell diagram at the default size; the first 3 modes at the
# rate nearest 6 (that is 5), default views: 4 x 2.5 in wide, 3 x 2 + 1 in high = 1000 x 700 px.
"$plot" "$tmp/m_out" --out "$tmp/m_plots" --modes 3 --rate 6 --dump-data \
  >"$tmp/m_stdout" 2>"$tmp/m_stderr" || { cat "$tmp/m_stderr" >&2; fail "plot modal"; }
grep -q "rate 6: nearest spin rate 5" "$tmp/m_stderr" || fail "rate 6 not reported as 5"

# Buckling, 6 x 4 in at 50 dpi = 300 x 200 px: modes 2 and 1 in this order, two views.
"$plot" "$tmp/b_out" --mode 2 --mode 1 --mode-views xy,xz --size 6,4 --dpi 50 --dump-data \
  >"$tmp/b_stdout" 2>"$tmp/b_stderr" || { cat "$tmp/b_stderr" >&2; fail "plot buckling"; }

# Without summary.json (a run killed before its end) the header of modes.csv tells the analysis.
mkdir "$tmp/m_copy"
cp "$tmp/m_out"/*.csv "$tmp/m_copy/"
"$plot" "$tmp/m_copy" --plots campbell >/dev/null 2>"$tmp/mc_stderr" || {
  cat "$tmp/mc_stderr" >&2
  fail "plot modal without summary.json"
}
grep -q "taken as modal" "$tmp/mc_stderr" || fail "modal run without summary.json not recognised"
[[ -f "$tmp/m_copy/campbell.png" ]] || fail "no Campbell diagram without summary.json"

"$python" - "$tmp" <<'EOF' || fail "figure or data check"
import csv, math, os, struct, sys

tmp = sys.argv[1]
errors = []

def expect(cond, what):
    if not cond:
        errors.append(what)

def png_size(path):
    with open(path, "rb") as f:
        head = f.read(33)
    expect(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature")
    length, kind = struct.unpack(">I4s", head[8:16])
    expect(kind == b"IHDR" and length == 13, f"{path}: first chunk is not IHDR")
    return struct.unpack(">II", head[16:24])

def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))

def same(a, b):
    a, b = float(a), float(b)
    return (math.isnan(a) and math.isnan(b)) or struct.pack("<d", a) == struct.pack("<d", b)

def angle(r):
    q = [float(r[c]) for c in ("q0", "q1", "q2", "q3")]
    return 2 * math.atan2(math.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2), abs(q[0]))

def value(r, q):
    return angle(r) if q == "angle" else float(r[q])

figures = {
    # where: [(figure, its pixel size, its dump)]; the dumps of the modal figures are
    # <figure>_data.csv, as mode_shapes.csv is a result file
    "s_out": [("plot_load_displacement", (800, 600), "plot_load_displacement.csv"),
              ("plot_energy", (800, 600), "plot_energy.csv"),
              ("plot_shape", (800, 600), "plot_shape.csv")],
    "d_plots": [("plot_history", (300, 200), "plot_history.csv"),
                ("plot_energy", (300, 200), "plot_energy.csv"),
                ("plot_shape", (300, 200), "plot_shape.csv")],
    "m_plots": [("campbell", (800, 600), "campbell_data.csv"),
                ("mode_shapes", (1000, 700), "mode_shapes_data.csv")],
    "b_out": [("load_factors", (300, 200), "load_factors_data.csv"),
              ("mode_shapes", (300, 200), "mode_shapes_data.csv")],
}
for where, stems in figures.items():
    listed = open(os.path.join(tmp, where[0] + "_stdout")).read().split()
    for stem, size, dump in stems:
        path = os.path.join(tmp, where, stem + ".png")
        expect(os.path.isfile(path), f"{path} missing")
        expect(path in listed, f"{path} not printed")
        if os.path.isfile(path):
            expect(png_size(path) == size, f"{path}: {png_size(path)} px, expected {size}")
        expect(os.path.isfile(os.path.join(tmp, where, dump)), f"{where}/{dump} missing")
with open(os.path.join(tmp, "b_out", "mode_shapes.csv")) as f:
    expect(f.readline() == "rate,mode,node,ux,uy,uz,rx,ry,rz\n",
           "b_out/mode_shapes.csv (a result file) overwritten by the plot tool")
expect(not os.path.exists(os.path.join(tmp, "d_out", "plot_history.png")),
       "--out ignored: figure in the result directory")

def check_nodes(result, dump, nodes, quantities, time_column):
    data = [r for r in rows(os.path.join(tmp, result, "nodes.csv"))]
    plotted = rows(dump)
    times = sorted({float(r["time"]) for r in data})
    expect([float(r[time_column]) for r in plotted] == times, f"{dump}: times")
    for node in nodes:
        mine = [r for r in data if r["node"] == node]
        expect(len(mine) == len(plotted), f"{dump}: {node}: {len(mine)} rows")
        for r, p in zip(mine, plotted):
            for q in quantities:
                expect(same(p[f"{q}[{node}]"], value(r, q)),
                       f"{dump}: {node} {q} at {r['time']}: {p[f'{q}[{node}]']} vs {value(r, q)}")

check_nodes("s_out", os.path.join(tmp, "s_out", "plot_load_displacement.csv"), ["tip"],
            ["uz", "uy", "angle"], "load_factor")
check_nodes("d_out", os.path.join(tmp, "d_plots", "plot_history.csv"), ["tip,a", "root"],
            ["ux", "angle", "wz"], "time")

for result, plots in (("s_out", "s_out"), ("d_out", "d_plots")):
    energy = rows(os.path.join(tmp, result, "energy.csv"))
    dumped = rows(os.path.join(tmp, plots, "plot_energy.csv"))
    expect(len(energy) == len(dumped) and len(energy) > 2, f"{plots}: energy rows")
    for e, d in zip(energy, dumped):
        for c in ("time", "kinetic", "strain", "external_work", "total"):
            expect(same(e[c], d[c]), f"{plots}: energy {c} at {e['time']}")
        expect(same(d["total_change"], float(e["total"]) - float(energy[0]["total"])),
               f"{plots}: total_change")

# shapes: static default = first and last load factor; dynamic 0.12 -> 0.1, 10 -> 0.5 (t_end)
for result, plots, times in (("s_out", "s_out", [0.0, 1.0]), ("d_out", "d_plots", [0.1, 0.5])):
    data = rows(os.path.join(tmp, result, "nodes.csv"))
    dumped = rows(os.path.join(tmp, plots, "plot_shape.csv"))
    expected = [r for t in times for r in data if float(r["time"]) == t]
    expect(len(expected) > 0 and len(dumped) == len(expected),
           f"{plots}: shape rows {len(dumped)}, expected {len(expected)}")
    for e, d in zip(expected, dumped):
        expect(e["node"] == d["node"], f"{plots}: shape node {d['node']} vs {e['node']}")
        for c in ("time", "x", "y", "z"):
            expect(same(e[c], d[c]), f"{plots}: shape {c} of {e['node']} at {e['time']}")

# Campbell diagram: every row of modes.csv once, as it is; the order lines k |rate| / (2 pi) at
# the rates (default orders 1 and 2); unstable = damping ratio below -1e-6 (the default tolerance).
modes = rows(os.path.join(tmp, "m_out", "modes.csv"))
rates = sorted({float(m["rate"]) for m in modes})
expect(len(rates) == 3 and len(modes) == 12, f"modal run: {len(rates)} rates, {len(modes)} modes")
campbell = rows(os.path.join(tmp, "m_plots", "campbell_data.csv"))
plotted = {(float(c["rate"]), int(c["number"])): c for c in campbell if c["line"] == "mode"}
expect(len(plotted) == len(modes) == sum(c["line"] == "mode" for c in campbell),
       f"campbell: {len(plotted)} mode points, expected {len(modes)}")
for m in modes:
    c = plotted.get((float(m["rate"]), int(m["mode"])))
    if c is None:
        errors.append(f"campbell: no point of mode {m['mode']} at rate {m['rate']}")
        continue
    for column in ("rate", "frequency", "damping_ratio"):
        expect(same(c[column], m[column]), f"campbell: {column} of mode {m['mode']} at {m['rate']}")
    expect(c["unstable"] == str(int(float(m["damping_ratio"]) < -1e-6)),
           f"campbell: unstable flag of mode {m['mode']} at {m['rate']}")
guides = [(float(c["number"]), float(c["rate"]), c["frequency"]) for c in campbell
          if c["line"] == "order"]
expected = [(k, r, k * abs(r) / (2 * math.pi)) for k in (1.0, 2.0) for r in rates]
expect(len(guides) == len(expected), f"campbell: {len(guides)} order points")
for (k, r, f), (k2, r2, f2) in zip(guides, expected):
    expect(k == k2 and r == r2 and same(f, f2), f"campbell: {k:g}P at rate {r}: {f} vs {f2}")

def check_mode_shapes(result, dump, rate, numbers, value):
    """Each dumped row: the state of nodes.csv at the rate, the mode's row of mode_shapes.csv,
    its frequency (load factor), and the drawn point = position + scale * shape with the scale a
    tenth of the largest span of the state."""
    state = [r for r in rows(os.path.join(tmp, result, "nodes.csv")) if float(r["time"]) == rate]
    span = max(max(float(r[c]) for r in state) - min(float(r[c]) for r in state) for c in "xyz")
    scale = 0.1 * (span or 1.0)
    listed = {(int(m["mode"]), float(m.get("rate", 0))): m[value]
              for m in rows(os.path.join(tmp, result, "modes.csv"))}
    shapes = {(int(s["mode"]), s["node"]): s
              for s in rows(os.path.join(tmp, result, "mode_shapes.csv"))
              if float(s["rate"]) == rate}
    dumped = rows(dump)
    expected = [(k, r) for k in numbers for r in state]
    expect(len(state) > 0 and len(dumped) == len(expected),
           f"{dump}: {len(dumped)} rows, expected {len(expected)}")
    for d, (k, r) in zip(dumped, expected):
        where = f"{dump}: mode {k} node {r['node']}"
        expect(int(d["mode"]) == k and d["node"] == r["node"],
               f"{where}: row is {d['mode']} {d['node']}")
        expect(same(d["rate"], rate) and same(d[value], listed[(k, rate)]), f"{where}: {value}")
        expect(same(d["scale"], scale), f"{where}: scale {d['scale']} vs {scale}")
        s = shapes[(k, r["node"])]
        for c in "xyz":
            expect(same(d[c], r[c]), f"{where}: {c}")
            expect(same(d["u" + c], s["u" + c]), f"{where}: u{c}")
            expect(same(d[c + "_mode"], float(r[c]) + scale * float(s["u" + c])),
                   f"{where}: {c}_mode")

check_mode_shapes("m_out", os.path.join(tmp, "m_plots", "mode_shapes_data.csv"), 5.0, [1, 2, 3],
                  "frequency")
check_mode_shapes("b_out", os.path.join(tmp, "b_out", "mode_shapes_data.csv"), 0.0, [2, 1],
                  "load_factor")
factors = rows(os.path.join(tmp, "b_out", "modes.csv"))
dumped = rows(os.path.join(tmp, "b_out", "load_factors_data.csv"))
expect(len(factors) == 3 and len(dumped) == 3, f"buckling: {len(dumped)} load factors plotted")
for f, d in zip(factors, dumped):
    expect(f["mode"] == d["mode"] and same(f["load_factor"], d["load_factor"]),
           f"buckling: load factor of mode {f['mode']}")

for e in errors[:20]:
    print("  " + e, file=sys.stderr)
sys.exit(1 if errors else 0)
EOF
grep -q "nearest output time 0.1" "$tmp/d_stderr" || fail "shape time 0.12 not reported as 0.1"
# With VTK output the shapes join the element ends (connectivity from the first .vtu); without,
# the tool says it draws points.
if [[ -f "$tmp/d_out/results.pvd" ]]; then
  if grep -q "drawn as points" "$tmp/d_stderr"; then fail "connectivity not read from results.pvd"; fi
else
  grep -q "drawn as points" "$tmp/d_stderr" || fail "no note that shapes are points only"
fi

# Bad usage: exit code 2 and a message naming the problem.
expect_usage_error() {
  local pattern=$1
  shift
  local rc=0
  "$plot" "$@" >"$tmp/err_stdout" 2>"$tmp/err_stderr" || rc=$?
  [[ $rc -eq 2 ]] || fail "'$*': exit code $rc, expected 2"
  grep -q -- "$pattern" "$tmp/err_stderr" || {
    cat "$tmp/err_stderr" >&2
    fail "'$*': message does not match '$pattern'"
  }
}
expect_usage_error "node 'nope' is not in nodes.csv" "$tmp/d_out" --node nope --plots history
expect_usage_error "invalid choice: 'uq'" "$tmp/d_out" --quantity uq --plots energy
expect_usage_error "is not a directory" "$tmp/no_such_dir" --plots energy
expect_usage_error "unknown plot 'histogram'" "$tmp/d_out" --plots histogram
expect_usage_error "'campbell' is not a plot of a dynamic run" "$tmp/d_out" --plots campbell
expect_usage_error "modes.csv" "$tmp/s_out" --analysis modal
expect_usage_error "mode 9 is not in modes.csv" "$tmp/b_out" --mode 9
expect_usage_error "mode-views" "$tmp/m_out" --mode-views xy,top
expect_usage_error "orders must be positive" "$tmp/m_out" --orders 1,-2

echo "plot_test: all checks passed"
