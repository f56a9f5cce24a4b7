#!/usr/bin/env bash
# Test of tools/flexdyn-plot: runs FLEXDYN on a tiny static and a tiny dynamic model, plots the
# results with --dump-data, and checks that
#  - the figures are PNG files (signature, IHDR chunk) of the pixel size that --size and --dpi ask;
#  - the plotted numbers are the result files' numbers, exactly (the dumps are compared with
#    nodes.csv and energy.csv value by value, after parsing both as doubles);
#  - shape times snap to the nearest output time; bad usage exits with code 2 and a message.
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

cat >"$tmp/static.yaml" <<'EOF'
title: plot test, static cantilever
analysis: {type: static, steps: 4}
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 10.0}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: arm, section: s, from: root, to: tip, elements: 4}
supports:
  - {node: root, fix: all}
loads:
  - {node: tip, force: [0, 5, 10]}
EOF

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

"$flexdyn" run "$tmp/static.yaml" --out "$tmp/s_out" --quiet || fail "flexdyn run static.yaml"
"$flexdyn" run "$tmp/dynamic.yaml" --out "$tmp/d_out" --quiet || fail "flexdyn run dynamic.yaml"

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
    "s_out": (["plot_load_displacement", "plot_energy", "plot_shape"], (800, 600)),
    "d_plots": (["plot_history", "plot_energy", "plot_shape"], (300, 200)),
}
for where, (stems, size) in figures.items():
    listed = open(os.path.join(tmp, where[0] + "_stdout")).read().split()
    for stem in stems:
        path = os.path.join(tmp, where, stem + ".png")
        expect(os.path.isfile(path), f"{path} missing")
        expect(path in listed, f"{path} not printed")
        if os.path.isfile(path):
            expect(png_size(path) == size, f"{path}: {png_size(path)} px, expected {size}")
        expect(os.path.isfile(os.path.join(tmp, where, stem + ".csv")), f"{stem}.csv missing")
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

echo "plot_test: all checks passed"
