#!/usr/bin/python3
"""Reads a flexdyn run's ParaView files back with Python's standard library only (xml.etree,
base64, struct: no code shared with the C++ writer or its test) and checks them against the CSV
results of the same run, value for value and bit for bit.

  vtk_readback.py RESULT_DIR           check an existing result directory
  vtk_readback.py --flexdyn BINARY     run BINARY on two small models (static, dynamic; one holds a
                                       rigid body outside every element) in a temporary directory
                                       and check both

Checks: results.pvd lists one DataSet per output time of energy.csv, in order, with the same
time text value; every listed .vtu exists, no .tmp file is left; each .vtu is an UnstructuredGrid
with header_type UInt64, little endian, inline binary arrays whose base64 is strict and whose
header byte count matches; points, displacement, velocity, rotation, angular_velocity equal the
nodes.csv row of the same node id and time, element results the elements.csv row of the same
element id; b1 b2 b3 are the columns of the rotation matrix of q; line cells join the ends of
each element and vertex cells hold the nodes in no element. Exit 0 if all hold, 1 otherwise.
"""

import base64
import csv
import math
import os
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        if len(FAILURES) <= 30:
            print("FAIL: " + message, file=sys.stderr)
    return condition


def same_double(a, b):
    """Bit-identical, except that every NaN equals every NaN (the CSV drops a NaN's sign)."""
    if math.isnan(a) and math.isnan(b):
        return True
    return struct.pack("<d", a) == struct.pack("<d", b)


def decode_array(da, header_format):
    """(attributes, values) of one inline binary DataArray."""
    check(da.get("format") == "binary", f"array {da.get('Name')}: format {da.get('format')}")
    text = da.text or ""
    check(text.strip() == text and " " not in text and "\n" not in text,
          f"array {da.get('Name')}: whitespace in its base64")
    raw = base64.b64decode(text, validate=True)
    size = struct.calcsize(header_format)
    (count,) = struct.unpack(header_format, raw[:size])
    body = raw[size:]
    check(count == len(body), f"array {da.get('Name')}: header says {count} bytes, has {len(body)}")
    kind = da.get("type")
    if kind == "String":
        check(body.endswith(b"\0") or not body, f"array {da.get('Name')}: unterminated string")
        values = body.decode("utf-8").split("\0")[:-1]
    else:
        fmt = {"Float64": "d", "Int64": "q", "Int32": "i", "UInt8": "B"}[kind]
        values = list(struct.unpack(f"<{len(body) // struct.calcsize(fmt)}{fmt}", body))
    components = int(da.get("NumberOfComponents", "1"))
    tuples = int(da.get("NumberOfTuples"))
    check(len(values) == components * tuples,
          f"array {da.get('Name')}: {len(values)} values for {tuples} x {components}")
    if components > 1:
        values = [values[i:i + components] for i in range(0, len(values), components)]
    return values


def arrays(parent, header_format):
    return {da.get("Name"): decode_array(da, header_format) for da in parent.findall("DataArray")}


def read_csv_by_time(path, key):
    """{time: {id: row dict}} of a result CSV, times and values as floats."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["time"])
            out.setdefault(t, {})[row[key]] = {k: float(v) for k, v in row.items() if k != key}
    return out


def rotation_columns(q):
    n = math.sqrt(sum(c * c for c in q))
    q0, q1, q2, q3 = (c / n for c in q)
    r = [[q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
         [2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)],
         [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3]]
    return [[r[i][k] for i in range(3)] for k in range(3)]


def check_result_dir(result_dir):
    before = len(FAILURES)
    pvd = os.path.join(result_dir, "results.pvd")
    if not check(os.path.isfile(pvd), f"{pvd} missing (output.vtk false, or not a result dir?)"):
        return
    pvd_root = ElementTree.parse(pvd).getroot()
    check(pvd_root.get("type") == "Collection", "results.pvd is not a Collection")
    datasets = pvd_root.findall("./Collection/DataSet")
    with open(os.path.join(result_dir, "energy.csv"), newline="") as f:
        energy_times = [float(r["time"]) for r in csv.DictReader(f)]
    check(len(datasets) == len(energy_times),
          f"{len(datasets)} frames in results.pvd, {len(energy_times)} output times")
    listed = set()
    nodes_csv = read_csv_by_time(os.path.join(result_dir, "nodes.csv"), "node")
    elements_csv = read_csv_by_time(os.path.join(result_dir, "elements.csv"), "element")
    for k, (ds, t) in enumerate(zip(datasets, energy_times)):
        check(same_double(float(ds.get("timestep")), t), f"frame {k}: time {ds.get('timestep')}")
        name = ds.get("file")
        check(name == f"vtk/frame_{k:06d}.vtu", f"frame {k}: file {name}")
        listed.add(os.path.basename(name))
        root = ElementTree.parse(os.path.join(result_dir, name)).getroot()
        check(root.get("type") == "UnstructuredGrid" and root.get("byte_order") == "LittleEndian"
              and root.get("header_type") == "UInt64", f"{name}: VTKFile attributes")
        header = "<Q"
        grid = root.find("UnstructuredGrid")
        time_value = arrays(grid.find("FieldData"), header)["TimeValue"]
        check(same_double(time_value[0], t), f"{name}: TimeValue {time_value}")
        piece = grid.find("Piece")
        npoints, ncells = int(piece.get("NumberOfPoints")), int(piece.get("NumberOfCells"))
        pd = arrays(piece.find("PointData"), header)
        cd = arrays(piece.find("CellData"), header)
        points = arrays(piece.find("Points"), header)["Points"]
        cells = arrays(piece.find("Cells"), header)
        check(len(points) == npoints and len(cells["types"]) == ncells, f"{name}: counts")

        # cells: lines first (one per element), then vertices of the nodes in no element
        starts = [0] + cells["offsets"][:-1]
        in_element = set()
        for c, (s, e, kind) in enumerate(zip(starts, cells["offsets"], cells["types"])):
            ids = cells["connectivity"][s:e]
            if kind == 3:
                check(len(ids) == 2 and cd["element_index"][c] == c, f"{name}: line cell {c}")
                in_element.update(ids)
            else:
                check(kind == 1 and len(ids) == 1 and cd["element_index"][c] == -1
                      and cd["element_id"][c] == "", f"{name}: vertex cell {c}")
                check(ids[0] not in in_element, f"{name}: vertex cell {c} on an element node")
        vertices = [cells["connectivity"][s] for s, kind in zip(starts, cells["types"])
                    if kind == 1]
        check(sorted(in_element.union(vertices)) == list(range(npoints)),
              f"{name}: every point in exactly one kind of cell")

        # point data against nodes.csv
        check(pd["node_index"] == list(range(npoints)), f"{name}: node_index")
        rows = nodes_csv.get(t, {})
        point_of = {node_id: i for i, node_id in enumerate(pd["node_id"])}
        check(len(point_of) == npoints, f"{name}: node ids not unique")
        for node_id, row in rows.items():
            i = point_of.get(node_id)
            if not check(i is not None, f"{name}: node {node_id} of nodes.csv missing"):
                continue
            pairs = [(points[i], "xyz"), (pd["displacement"][i], ["ux", "uy", "uz"]),
                     (pd["velocity"][i], ["vx", "vy", "vz"]),
                     (pd["angular_velocity"][i], ["wx", "wy", "wz"]),
                     (pd["rotation"][i], ["q0", "q1", "q2", "q3"])]
            for values, columns in pairs:
                for v, c in zip(values, columns):
                    check(same_double(v, row[c]), f"{name}: node {node_id} {c}: {v!r} vs {row[c]!r}")
            expected = rotation_columns(pd["rotation"][i])
            for k_axis in range(3):
                b = pd[f"b{k_axis + 1}"][i]
                check(all(abs(b[j] - expected[k_axis][j]) <= 1e-14 for j in range(3)),
                      f"{name}: node {node_id} b{k_axis + 1} = {b}, expected {expected[k_axis]}")
        # cell data against elements.csv
        erows = elements_csv.get(t, {})
        cell_of = {eid: c for c, eid in enumerate(cd["element_id"]) if eid != ""}
        for eid, row in erows.items():
            c = cell_of.get(eid)
            if not check(c is not None, f"{name}: element {eid} of elements.csv missing"):
                continue
            for array_name, prefix in (("gamma", "gamma"), ("kappa", "kappa"), ("N", "N"),
                                       ("M", "M")):
                for j in range(3):
                    v, w = cd[array_name][c][j], row[f"{prefix}{j + 1}"]
                    check(same_double(v, w), f"{name}: element {eid} {prefix}{j + 1}: {v!r} vs {w!r}")
        for c in range(len(cell_of), ncells if "M" in cd else 0):
            check(all(math.isnan(v) for v in cd["M"][c]), f"{name}: vertex cell {c} M not NaN")
    on_disk = set(os.listdir(os.path.join(result_dir, "vtk")))
    check(on_disk == listed, f"vtk/ holds {sorted(on_disk - listed)} beyond the listed frames")
    check(not os.path.exists(os.path.join(result_dir, "results.pvd.tmp")), "results.pvd.tmp left")
    print(f"{result_dir}: {len(datasets)} frames checked, "
          f"{'ok' if len(FAILURES) == before else 'FAILED'}")


STATIC_MODEL = """\
title: readback, static
analysis: {type: static, steps: 3}
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 12.0}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: "tip <&>", position: [1, 0.5, 0]}
  - {id: corner, position: [1, 0.5, 1]}
members:
  - {id: arm, section: s, from: root, to: "tip <&>", elements: 3}
beams:
  - {id: post, nodes: ["tip <&>", corner], section: s, e2: [1, 0, 0]}
supports:
  - {node: root, fix: all}
loads:
  - {node: corner, force: [0, 3, -2], moment: [0.5, 0, 0]}
"""

DYNAMIC_MODEL = """\
title: readback, dynamic (an arm and a free rigid body)
analysis: {type: dynamic, t_end: 0.2}
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 10.0, rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0], mass: 0.5, inertia: [0.01, 0.01, 0.01], velocity: [0, 1, 0]}
  - {id: body, position: [0, 2, 0], mass: 1, inertia: [1, 2, 3], angular_velocity: [0.1, 3, 0.2]}
members:
  - {id: arm, section: s, from: root, to: tip, elements: 2}
supports:
  - {node: root, fix: [ux, uy, uz]}
output: {every: 0.05}
"""


def run_models(flexdyn):
    with tempfile.TemporaryDirectory(prefix="flexdyn_vtk_readback_") as tmp:
        for name, text in (("static", STATIC_MODEL), ("dynamic", DYNAMIC_MODEL)):
            model = os.path.join(tmp, name + ".yaml")
            with open(model, "w") as f:
                f.write(text)
            out = os.path.join(tmp, name + "_out")
            run = subprocess.run([flexdyn, "run", model, "--out", out, "--quiet"],
                                 capture_output=True, text=True)
            if not check(run.returncode == 0, f"{name}: flexdyn exit {run.returncode}: "
                                              f"{run.stderr.strip()}"):
                continue
            if not check(os.path.exists(os.path.join(out, "results.pvd")),
                         f"{name}: no results.pvd (is the VTK writer wired into `flexdyn run`?)"):
                continue
            check_result_dir(out)


def main(argv):
    if len(argv) == 2 and argv[0] == "--flexdyn":
        run_models(argv[1])
    elif len(argv) == 1 and not argv[0].startswith("-"):
        check_result_dir(argv[0])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
