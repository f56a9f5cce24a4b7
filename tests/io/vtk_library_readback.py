#!/usr/bin/python3
"""Reads a flexdyn run's ParaView files with VTK itself (python3-vtk9, the library ParaView is
built on) and checks what VTK makes of them against the CSV results of the same run.

  vtk_library_readback.py RESULT_DIR         check an existing result directory
  vtk_library_readback.py --flexdyn BINARY   run BINARY on two small models (static: a bent
                                             cantilever in load steps; dynamic: an arm and a
                                             rigid body outside every element) in a temporary
                                             directory and check both

Checked, for every frame:
- results.pvd lists one DataSet per output time of energy.csv, with the same times. Debian's
  VTK 9.1 has no PVD reader (vtkPVDReader and vtkXMLCollectionReader are ParaView's), so the
  .pvd is parsed with vtkXMLDataParser, the XML parser of VTK's XML readers;
- each listed .vtu, read by vtkXMLUnstructuredGridReader, gives no VTK error or warning (all
  VTK messages are captured by a vtkStringOutputWindow; GetErrorCode() must be 0 as well). Three
  corrupted copies of one frame show that the checks are not vacuous: a truncated file and a
  broken base64 array must give VTK errors, one changed value (which VTK reads silently) must
  fail the value checks;
- the number of points is the model's node count (summary.json), point k has node_index k;
  the cells are one VTK_LINE (3) per element, in element order (element_index k, element_id),
  then one VTK_VERTEX (1) per node in no element, in node order (element_index -1, id "");
- each line joins its element's end nodes, from the first to the second, by node_id (with
  --flexdyn, against the model; for RESULT_DIR, whose model is unknown, two distinct points);
- points, displacement, velocity, angular_velocity, rotation (4 components) equal the nodes.csv
  row of the same node id and time bit for bit; b1 b2 b3 are the columns of the rotation matrix
  of the normalized q to 1e-15;
- cell data gamma, kappa, N, M equal the elements.csv row of the same element id bit for bit,
  and are NaN on vertex cells; the field data TimeValue is the frame's time bit for bit.

Exit 0 if all hold, 1 otherwise (FAIL lines on stderr), 2 bad usage, 77 when VTK's Python module
(or numpy) is missing: CTest counts the test as skipped.
"""

import csv
import json
import os
import re
import subprocess
import sys
import tempfile

try:
    import vtk
    from vtk.util import numpy_support
    import numpy as np
except ImportError as error:
    print(f"vtk_library_readback.py: skipped: {error} (Debian: apt-get install python3-vtk9)")
    sys.exit(77)

VTK_VERTEX, VTK_LINE = 1, 3
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
    return bool(condition)


def same_bits(vtk_values, csv_texts):
    """VTK's doubles equal float() of the CSV text bit for bit; any NaN equals any NaN (the CSV
    holds no NaN payload)."""
    a = np.asarray(vtk_values, dtype=np.float64).ravel()
    b = np.array([float(t) for t in csv_texts], dtype=np.float64)
    return a.shape == b.shape and bool(np.all((a.view(np.uint64) == b.view(np.uint64))
                                              | (np.isnan(a) & np.isnan(b))))


class VtkMessages:
    """Captures every error and warning VTK prints while in a `with` block."""

    def __enter__(self):
        self.window = vtk.vtkStringOutputWindow()
        vtk.vtkOutputWindow.SetInstance(self.window)
        return self

    def __exit__(self, *exc):
        output = self.window.GetOutput()
        # each message: "ERROR: In FILE, line N" (or Warning, Generic Warning), then its text
        found = re.findall(r"^(\w[\w ]*): In .*\n(.*)", output, re.MULTILINE)
        self.text = "; ".join(f"{kind}: {line}" for kind, line in found) or output.strip()
        vtk.vtkOutputWindow.SetInstance(vtk.vtkStringOutputWindow())  # drops later messages


def read_vtu(path):
    """(grid, VTK's error and warning text, "" if none)."""
    with VtkMessages() as messages:
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
        reader.Update()
    text = messages.text
    if reader.GetErrorCode() != 0:
        text += f"; reader error code {reader.GetErrorCode()}"
    return reader.GetOutput(), text.strip("; ")


def read_collection(pvd):
    """[(timestep text, file)] of results.pvd, parsed by VTK's vtkXMLDataParser."""
    with VtkMessages() as messages:
        parser = vtk.vtkXMLDataParser()
        parser.SetFileName(pvd)
        parsed = parser.Parse()
    if not check(parsed and not messages.text, f"{pvd}: VTK cannot parse it: {messages.text}"):
        return []
    root = parser.GetRootElement()
    check(root.GetName() == "VTKFile" and root.GetAttribute("type") == "Collection",
          f"{pvd}: not a VTKFile of type Collection")
    collection = root.FindNestedElementWithName("Collection")
    if not check(collection is not None, f"{pvd}: no Collection element"):
        return []
    datasets = [collection.GetNestedElement(k)
                for k in range(collection.GetNumberOfNestedElements())]
    check(all(d.GetName() == "DataSet" for d in datasets), f"{pvd}: non-DataSet entries")
    return [(d.GetAttribute("timestep"), d.GetAttribute("file")) for d in datasets]


def read_csv_by_time(path, key):
    """{time: {id: row of CSV texts}}."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            out.setdefault(float(row["time"]), {})[row[key]] = row
    return out


def numpy_of(attributes, name):
    array = attributes.GetArray(name)
    return None if array is None else numpy_support.vtk_to_numpy(array)


def strings_of(attributes, name):
    array = attributes.GetAbstractArray(name)
    if array is None or not array.IsA("vtkStringArray"):
        return None
    return [array.GetValue(i) for i in range(array.GetNumberOfValues())]


def rotation_matrix(q):
    """Rotation matrices (n x 3 x 3) of the Euler parameters q (n x 4, q0 scalar), normalized."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    q0, v = q[:, 0], q[:, 1:]
    cross = np.zeros((len(q), 3, 3))
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -v[:, 2], v[:, 1], -v[:, 0]
    cross -= cross.transpose(0, 2, 1)
    return ((q0 * q0 - np.sum(v * v, axis=1))[:, None, None] * np.eye(3)
            + 2 * v[:, :, None] * v[:, None, :] + 2 * q0[:, None, None] * cross)


def check_time_value(name, grid, time_text):
    t = numpy_of(grid.GetFieldData(), "TimeValue")
    check(t is not None and same_bits(t, [time_text]), f"{name}: TimeValue {t}, time {time_text}")


def check_cells(name, grid, element_count, node_ids, model):
    """Lines per element, then vertices of the nodes in no element; each line's end nodes."""
    types = numpy_support.vtk_to_numpy(grid.GetCellTypesArray())
    offsets = numpy_support.vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    connectivity = numpy_support.vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    cells = [connectivity[offsets[c]:offsets[c + 1]].tolist() for c in range(len(types))]
    element_ids = strings_of(grid.GetCellData(), "element_id")
    element_index = numpy_of(grid.GetCellData(), "element_index")
    if not check(element_ids is not None and element_index is not None,
                 f"{name}: no element_id or element_index cell data"):
        return
    lines, vertices = cells[:element_count], cells[element_count:]
    check(types[:element_count].tolist() == [VTK_LINE] * element_count
          and types[element_count:].tolist() == [VTK_VERTEX] * len(vertices),
          f"{name}: cell types {types.tolist()}, expected {element_count} lines then vertices")
    check(element_index.tolist() == list(range(element_count)) + [-1] * len(vertices)
          and element_ids[element_count:] == [""] * len(vertices),
          f"{name}: element_index {element_index.tolist()}, element_id {element_ids}")
    in_element = {p for line in lines for p in line}
    lone = [p for p in range(len(node_ids)) if p not in in_element]
    check(vertices == [[p] for p in lone], f"{name}: vertex cells {vertices}, nodes in no element "
                                           f"{[node_ids[p] for p in lone]}")
    ends = {eid: tuple(node_ids[p] for p in line) for eid, line in zip(element_ids, lines)}
    if model:
        check(ends == model["ends"], f"{name}: element ends {ends}, model {model['ends']}")
        check([node_ids[p] for p in lone] == model["lone"],
              f"{name}: nodes in no element {[node_ids[p] for p in lone]}, model {model['lone']}")
    else:
        check(all(len(e) == 2 and e[0] != e[1] for e in ends.values()), f"{name}: lines {ends}")


def check_point_data(name, grid, rows):
    """Points and node arrays against the nodes.csv rows of this time; b1 b2 b3 against q."""
    pd = grid.GetPointData()
    node_ids = strings_of(pd, "node_id")
    point_of = {node_id: k for k, node_id in enumerate(node_ids)}
    arrays = {"position": numpy_support.vtk_to_numpy(grid.GetPoints().GetData())}
    for array in ("displacement", "velocity", "angular_velocity", "rotation", "b1", "b2", "b3"):
        arrays[array] = numpy_of(pd, array)
        if not check(arrays[array] is not None and arrays[array].dtype == np.float64,
                     f"{name}: point data {array} missing or not Float64"):
            return
    columns = {"position": "x y z", "displacement": "ux uy uz", "velocity": "vx vy vz",
               "angular_velocity": "wx wy wz", "rotation": "q0 q1 q2 q3"}
    for node_id, row in rows.items():
        k = point_of.get(node_id)
        if not check(k is not None, f"{name}: node {node_id!r} of nodes.csv is no point"):
            continue
        for array, names in columns.items():
            texts = [row[c] for c in names.split()]
            check(same_bits(arrays[array][k], texts),
                  f"{name}: node {node_id!r} {array} {arrays[array][k].tolist()}, CSV {texts}")
    axes = rotation_matrix(arrays["rotation"])
    for j in range(3):
        error = np.max(np.abs(arrays[f"b{j + 1}"] - axes[:, :, j]), initial=0.0)
        check(error <= 1e-15, f"{name}: b{j + 1} is column {j + 1} of R(q) only to {error:.3g}")


def check_cell_data(name, grid, rows, element_count):
    """gamma kappa N M against the elements.csv rows of this time; NaN on vertex cells."""
    cd = grid.GetCellData()
    element_ids = strings_of(cd, "element_id") or []
    cell_of = {eid: c for c, eid in enumerate(element_ids[:element_count])}
    for array, prefix in (("gamma", "gamma"), ("kappa", "kappa"), ("N", "N"), ("M", "M")):
        values = numpy_of(cd, array)
        if not rows and values is None:
            continue  # a frame without element results leaves these out
        if not check(values is not None and values.shape == (grid.GetNumberOfCells(), 3),
                     f"{name}: cell data {array} missing or not 3 per cell"):
            continue
        for eid, row in rows.items():
            c = cell_of.get(eid)
            texts = [row[f"{prefix}{j}"] for j in (1, 2, 3)]
            if check(c is not None, f"{name}: element {eid!r} of elements.csv is no cell"):
                check(same_bits(values[c], texts),
                      f"{name}: element {eid!r} {array} {values[c].tolist()}, CSV {texts}")
        check(np.all(np.isnan(values[element_count:])), f"{name}: {array} not NaN on vertices")


def check_frame(name, grid, time_text, counts, node_rows, element_rows, model):
    check_time_value(name, grid, time_text)
    node_ids = strings_of(grid.GetPointData(), "node_id")
    node_index = numpy_of(grid.GetPointData(), "node_index")
    if not check(grid.GetNumberOfPoints() == counts["nodes"] and node_ids is not None
                 and len(node_ids) == counts["nodes"] and len(set(node_ids)) == len(node_ids),
                 f"{name}: {grid.GetNumberOfPoints()} points, {node_ids} node ids, model has "
                 f"{counts['nodes']} nodes"):
        return
    check(node_index is not None and node_index.tolist() == list(range(counts["nodes"])),
          f"{name}: node_index {node_index}")
    if model:
        check(sorted(node_ids) == sorted(model["nodes"]), f"{name}: node ids {node_ids}")
    check_cells(name, grid, counts["elements"], node_ids, model)
    check_point_data(name, grid, node_rows)
    check_cell_data(name, grid, element_rows, counts["elements"])


def check_detection(path, frame_args):
    """Corrupted copies of one frame: VTK's errors are caught, so is a silently changed value."""
    with open(path) as f:
        text = f.read()
    points = text.index(">", text.index('Name="Points"')) + 1
    char = points + 20  # a base64 character of the point values, past the byte count
    changed = text[:char] + ("B" if text[char] == "A" else "A") + text[char + 1:]
    corruptions = {"truncated": (text[:len(text) // 2], "error"),
                   "broken base64": (text[:points] + "!!!!" + text[points + 4:], "error"),
                   "one point coordinate changed": (changed, "value")}
    with tempfile.TemporaryDirectory(prefix="flexdyn_vtk_corrupt_") as tmp:
        for what, (corrupt, caught_by) in corruptions.items():
            copy = os.path.join(tmp, os.path.basename(path))
            with open(copy, "w") as f:
                f.write(corrupt)
            grid, messages = read_vtu(copy)
            if caught_by == "error":
                check(messages, f"{path}, {what}: VTK reported nothing: error capture is vacuous")
                continue
            before = len(FAILURES)
            check_frame(f"{what} copy", grid, *frame_args)
            caught = len(FAILURES) > before
            del FAILURES[before:]
            check(not messages and caught, f"{path}, {what}: VTK messages {messages!r}, value "
                                           f"checks {'failed' if caught else 'passed'}")


def check_result_dir(result_dir, model=None):
    before = len(FAILURES)
    with open(os.path.join(result_dir, "summary.json")) as f:
        counts = json.load(f)
    with open(os.path.join(result_dir, "energy.csv"), newline="") as f:
        times = [row["time"] for row in csv.DictReader(f)]
    datasets = read_collection(os.path.join(result_dir, "results.pvd"))
    check(len(datasets) == len(times) and all(same_bits([float(d[0])], [t])
                                              for d, t in zip(datasets, times)),
          f"{result_dir}: results.pvd times {[d[0] for d in datasets]}, energy.csv {times}")
    nodes_csv = read_csv_by_time(os.path.join(result_dir, "nodes.csv"), "node")
    elements_csv = read_csv_by_time(os.path.join(result_dir, "elements.csv"), "element")
    clean_frame = None  # (path, frame_args) of a frame VTK read without complaint
    for time_text, file in datasets:
        path = os.path.join(result_dir, file)
        t = float(time_text)
        check(t in nodes_csv, f"{path}: nodes.csv has no rows at time {time_text}")
        frame_args = (time_text, counts, nodes_csv.get(t, {}), elements_csv.get(t, {}), model)
        grid, messages = read_vtu(path)
        if check(not messages, f"{path}: VTK says: {messages}"):
            check_frame(file, grid, *frame_args)
            clean_frame = (path, frame_args)
    if clean_frame:
        check_detection(*clean_frame)
    print(f"{result_dir}: {len(datasets)} frames read by VTK {vtk.vtkVersion.GetVTKVersion()}, "
          f"{'ok' if len(FAILURES) == before else 'FAILED'}")


STATIC_MODEL = {  # a cantilever bent in a quarter circle, then a straight post, in load steps
    "title": "VTK library readback, static",
    "analysis": {"type": "static", "steps": 4},
    "sections": [{"id": "s", "EA": 1.0e4, "GA2": 5.0e3, "GA3": 5.0e3, "GJ": 10.0, "EI2": 10.0,
                  "EI3": 12.0}],
    "nodes": [{"id": "root", "position": [0, 0, 0]},
              {"id": "elbow <&>", "position": [1, 1, 0]},
              {"id": 7, "position": [1, 1, 1]}],
    "members": [{"id": "m", "section": "s", "from": "root", "to": "elbow <&>", "elements": 4,
                 "arc": {"center": [0, 1, 0]}, "e2": [0, 0, 1]}],
    "beams": [{"id": "post", "nodes": ["elbow <&>", 7], "section": "s", "e2": [1, 0, 0]}],
    "supports": [{"node": "root", "fix": "all"}],
    "loads": [{"node": 7, "force": [0.5, 3, -2], "moment": [0.5, 0, 0]}],
}

DYNAMIC_MODEL = {  # an arm, and a free rigid body between its nodes in node order
    "title": "VTK library readback, dynamic",
    "analysis": {"type": "dynamic", "t_end": 0.2},
    "sections": [{"id": "s", "EA": 1.0e4, "GA2": 5.0e3, "GA3": 5.0e3, "GJ": 10.0, "EI2": 10.0,
                  "EI3": 10.0, "rhoA": 1.0, "rhoJ": 0.01, "rhoI2": 0.005, "rhoI3": 0.005}],
    "nodes": [{"id": "root", "position": [0, 0, 0]},
              {"id": "body", "position": [0, 2, 0], "mass": 1, "inertia": [1, 2, 3],
               "orientation": {"axis": [1, 1, 0], "angle_deg": 40},
               "velocity": [0.1, 0, 0], "angular_velocity": [0.1, 3, 0.2]},
              {"id": "tip", "position": [1, 0, 0], "mass": 0.5, "inertia": [0.01, 0.01, 0.01],
               "velocity": [0, 1, 0]}],
    "members": [{"id": "arm", "section": "s", "from": "root", "to": "tip", "elements": 2}],
    "supports": [{"node": "root", "fix": ["ux", "uy", "uz"]}],
    "output": {"every": 0.05},
}


def model_topology(model):
    """Node ids, element ends (first, second node id) and nodes in no element, as
    MODEL_FORMAT.md defines them: member interior nodes "<m>/<k>", elements "<m>:<k>"."""
    nodes = [str(n["id"]) for n in model["nodes"]]
    ends = {}
    for m in model.get("members", []):
        n = m["elements"]
        chain = [str(m["from"])] + [f"{m['id']}/{k}" for k in range(1, n)] + [str(m["to"])]
        nodes += chain[1:-1]
        ends.update({f"{m['id']}:{k}": (chain[k - 1], chain[k]) for k in range(1, n + 1)})
    for b in model.get("beams", []):
        ends[str(b["id"])] = tuple(str(n) for n in b["nodes"])
    in_element = {n for pair in ends.values() for n in pair}
    lone = [str(n["id"]) for n in model["nodes"] if str(n["id"]) not in in_element]
    return {"nodes": nodes, "ends": ends, "lone": lone}


def run_models(flexdyn):
    with tempfile.TemporaryDirectory(prefix="flexdyn_vtk_library_readback_") as tmp:
        for name, model in (("static", STATIC_MODEL), ("dynamic", DYNAMIC_MODEL)):
            path = os.path.join(tmp, name + ".yaml")
            with open(path, "w") as f:
                json.dump(model, f, indent=1)  # JSON is YAML
            out = os.path.join(tmp, name + "_out")
            run = subprocess.run([flexdyn, "run", path, "--out", out, "--quiet"],
                                 capture_output=True, text=True)
            if check(run.returncode == 0 and os.path.isfile(os.path.join(out, "results.pvd")),
                     f"{name}: flexdyn exit {run.returncode}, {run.stderr.strip()}"):
                check_result_dir(out, model_topology(model))


def main(argv):
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # messages go to VtkMessages
    if len(argv) == 2 and argv[0] == "--flexdyn":
        if not os.access(argv[1], os.X_OK):
            print(f"no flexdyn program at {argv[1]}", file=sys.stderr)
            return 1
        run_models(argv[1])
    elif len(argv) == 1 and not argv[0].startswith("-"):
        check_result_dir(argv[0])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    for message in FAILURES[:30]:
        print("FAIL: " + message, file=sys.stderr)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
