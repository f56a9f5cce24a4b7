"""flexdyn.run: the command line's results bit for bit, failures, progress, Ctrl-C, the GIL."""

import json
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import pytest

from conftest import EXAMPLES, SOURCE_DIR, cantilever, python_env, run_python

import flexdyn

# A run long enough to be stopped: 16 stiff elements on the explicit integrator (about 8 s).
LONG = cantilever(
    elements=16,
    analysis={"type": "dynamic", "t_end": 1.0, "integrator": "verner"},
    output={"every": 0.002, "vtk": False},
)
LONG_ROWS = 501 * 17  # output times 0, 0.002, ..., 1 for 17 nodes


def files(directory):
    return sorted(p.relative_to(directory) for p in directory.rglob("*") if p.is_file())


def without_wall_seconds(path):
    return re.sub(r'"wall_seconds": *[0-9.e+-]+', '"wall_seconds": X', path.read_text())


def assert_same_files(d1, d2):
    """Every file of d2 byte for byte that of d1, summary.json but for wall_seconds."""
    assert files(d1) == files(d2)
    for name in files(d1):
        if name.name == "summary.json":
            assert without_wall_seconds(d1 / name) == without_wall_seconds(d2 / name)
        else:
            assert (d1 / name).read_bytes() == (d2 / name).read_bytes(), name


def assert_same_tables(expected, actual):
    assert list(expected.tables) == list(actual.tables)
    for name, table in expected.tables.items():
        other = actual.tables[name]
        assert table.dtype == other.dtype, name
        for column in table.dtype.names:
            if table.dtype[column].kind == "f":
                assert np.array_equal(table[column], other[column], equal_nan=True), column
                assert table[column].tobytes() == other[column].tobytes(), column  # same bits
            else:
                assert table[column].tolist() == other[column].tolist(), column


@pytest.mark.parametrize(
    "example", ["bend45.yaml", "hub_appendages.yaml", "rotating_blade_campbell.yaml"]
)
def test_results_are_those_of_the_command_line_bit_for_bit(example, tmp_path, cli):
    path = EXAMPLES / example
    d1, d2 = tmp_path / "cli", tmp_path / "python"
    cli("run", path, "--out", d1, "--quiet")
    expected = flexdyn.read_results(d1)
    assert expected.ok

    model = flexdyn.load(path)
    in_memory = flexdyn.run(model)
    assert in_memory.dir is None and in_memory.ok
    assert_same_tables(expected, in_memory)

    kept = flexdyn.run(model, out=d2)
    assert kept.dir == d2
    assert_same_tables(expected, kept)
    assert_same_files(d1, d2)
    assert kept.summary.keys() == expected.summary.keys()


def test_a_model_from_a_dict_runs_as_its_file(tmp_path, cli):
    model = flexdyn.Model.from_dict(cantilever(), name="beam")
    path = tmp_path / "beam.yaml"
    model.save(path)
    cli("run", path, "--out", tmp_path / "cli", "--quiet")
    assert_same_tables(flexdyn.read_results(tmp_path / "cli"), flexdyn.run(model))


def test_dict_strings_stay_the_same_ids():
    # Ids that YAML would read as a number or a boolean unquoted, and one with a comma.
    d = cantilever()
    d["nodes"] = [{"id": "007", "position": [0, 0, 0]}, {"id": "on", "position": [1, 0, 0]}]
    d["members"][0].update({"from": "007", "to": "on", "id": "a,b"})
    d["supports"][0]["node"] = "007"
    d["analysis"]["t_end"] = 0.001
    results = flexdyn.run(flexdyn.Model.from_dict(d))
    assert len(results.node("on")) == 101 and len(results.reaction("007")) == 101
    assert results.element("a,b:1")["element"][0] == "a,b:1"


def test_out_none_leaves_no_directory_and_writes_no_paraview_files(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    model = flexdyn.load(EXAMPLES / "hub_appendages.yaml")  # vtk: true in the file
    results = flexdyn.run(model)
    assert results.dir is None and len(results.node(13)) == 31
    assert list(tmp_path.iterdir()) == []
    kept = flexdyn.run(model, out=tmp_path / "kept")
    assert (tmp_path / "kept" / "results.pvd").is_file()
    assert_same_tables(kept, results)
    plain = flexdyn.run(model, out=tmp_path / "plain", vtk=False)  # the model says true
    assert not list((tmp_path / "plain").glob("*.vtu"))
    assert not (tmp_path / "plain" / "results.pvd").exists()
    assert_same_tables(plain, results)


def test_solver_failure_raises_solver_error_with_the_rows_so_far(tmp_path, cli):
    model = flexdyn.load(EXAMPLES / "hub_appendages.yaml")
    model.set("analysis.max_steps", 60)
    with pytest.raises(flexdyn.SolverError) as caught:
        flexdyn.run(model, out=tmp_path / "python")
    error = caught.value
    assert not isinstance(error, flexdyn.Interrupted)
    assert error.exit_status == 1
    assert "max_steps = 60" in error.message and error.message == error.results.message
    assert not error.results.ok and error.results.summary["status"] == "failed"
    rows = len(error.results.nodes)
    assert 13 <= rows < 13 * 31 and rows % 13 == 0
    # The command line fails the same way, with the same files.
    model.save(tmp_path / "short.yaml")
    process = cli("run", tmp_path / "short.yaml", "--out", tmp_path / "cli", "--quiet", check=False)
    assert process.returncode == 1
    assert_same_files(tmp_path / "cli", tmp_path / "python")
    # In memory: the same partial tables.
    with pytest.raises(flexdyn.SolverError) as again:
        flexdyn.run(model)
    assert_same_tables(error.results, again.value.results)
    assert again.value.results.dir is None


def test_static_failure_keeps_the_converged_steps():
    model = flexdyn.load(EXAMPLES / "bend45.yaml")
    model.update({"analysis.max_iterations": 1, "analysis.steps": 2})
    with pytest.raises(flexdyn.SolverError) as caught:
        flexdyn.run(model)
    assert caught.value.exit_status == 1
    assert len(caught.value.results.node("tip")) >= 1  # the unloaded state at least


def test_bad_input_found_by_the_run_is_a_model_error_naming_the_source():
    d = cantilever()
    d["sections"][0]["material"]["rho"] = 0.0  # the beam's nodes have no mass
    message = r"^beam: node 'tip' can translate but has no mass"
    with pytest.raises(flexdyn.ModelError, match=message):
        flexdyn.run(flexdyn.Model.from_dict(d, name="beam"))


def test_progress_callback_gets_the_run_state():
    reports = []
    model = flexdyn.load(EXAMPLES / "hub_appendages.yaml")
    flexdyn.run(model, progress=reports.append)
    assert reports and set(reports[-1]) == {"time", "fraction", "steps", "elapsed"}
    assert reports[-1]["fraction"] == 1.0 and reports[-1]["time"] == 0.003
    assert isinstance(reports[-1]["steps"], int) and reports[-1]["steps"] > 0
    fractions = [r["fraction"] for r in reports]
    assert fractions == sorted(fractions) and 0 <= fractions[0]
    static = []
    flexdyn.run(EXAMPLES / "bend45.yaml", progress=static.append)
    assert [r["fraction"] for r in static][-1] == pytest.approx(1.0)
    assert len(static) >= 6  # a report per load step


def test_progress_true_prints_the_progress_line(capfd):
    flexdyn.run(EXAMPLES / "bend45.yaml", progress=True)
    assert "load factor 1 (100 %)" in capfd.readouterr().err


def test_an_exception_in_the_callback_stops_the_run_and_propagates(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    calls = []

    def progress(report):
        calls.append(report)
        raise ValueError("stop here")

    model = flexdyn.Model.from_dict(LONG)
    with pytest.raises(ValueError, match="stop here"):
        flexdyn.run(model, progress=progress)
    assert len(calls) == 1 and list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError):
        flexdyn.run(model, out=tmp_path / "out", progress=progress)
    rows = len(flexdyn.read_results(tmp_path / "out").nodes)
    assert 0 < rows < LONG_ROWS


def test_threads_give_the_same_tables_and_bad_counts_raise(tmp_path):
    # 2000 elements: every element and node loop runs in parallel on 2 threads
    model = flexdyn.Model.from_dict(cantilever(2000, {"type": "dynamic", "t_end": 2.0e-6}))
    one = flexdyn.run(model, out=tmp_path / "one", threads=1)
    two = flexdyn.run(model, out=tmp_path / "two", threads=2)
    assert_same_tables(one, two)
    for name in ("nodes.csv", "elements.csv", "energy.csv", "reactions.csv"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()
    for bad in (0, -1, 1.5, "2", True):
        with pytest.raises(ValueError, match="threads"):
            flexdyn.run(EXAMPLES / "bend45.yaml", threads=bad)


def test_bad_progress_argument():
    with pytest.raises(TypeError, match="progress"):
        flexdyn.run(EXAMPLES / "bend45.yaml", progress=3)


def test_runs_release_the_gil_and_run_off_the_main_thread():
    model = flexdyn.Model.from_dict(LONG)
    model.set("analysis.t_end", 0.05)
    outcome = {}
    worker = threading.Thread(target=lambda: outcome.setdefault("results", flexdyn.run(model)))
    ticks = []
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    duration = time.monotonic() - start
    assert outcome["results"].ok and len(outcome["results"].nodes) == 26 * 17
    # The main thread ran Python throughout the run (the GIL was released): a run holding it
    # would leave one gap as long as itself (the margin is for a loaded machine).
    gaps = np.diff([start] + ticks)
    assert len(ticks) > 20 and gaps.max() < 0.5 * duration, (len(ticks), duration, gaps.max())


CHILD = """
import json, pathlib, sys
import flexdyn
marker, out, callback = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3] == "callback"
model = flexdyn.Model.from_dict(json.loads(sys.argv[4]))
def progress(report):
    marker.write_text(json.dumps(report))
try:
    if callback:
        try:
            flexdyn.run(model, out=out, progress=progress)
        except flexdyn.Interrupted as e:
            assert isinstance(e, flexdyn.SolverError) and isinstance(e, KeyboardInterrupt)
            print(json.dumps({"kind": "Interrupted", "status": e.exit_status,
                              "rows": len(e.results.nodes), "message": e.message}))
            sys.exit(0)
    else:
        flexdyn.run(model, out=out)
except KeyboardInterrupt as e:
    print(json.dumps({"kind": type(e).__name__, "status": e.exit_status,
                      "rows": len(e.results.nodes), "message": e.message}))
    sys.exit(0)
print(json.dumps({"kind": "finished"}))
"""


@pytest.mark.parametrize("callback", [True, False], ids=["callback", "no_callback"])
def test_ctrl_c_stops_the_run_cleanly_with_the_rows_so_far(tmp_path, callback):
    marker, out = tmp_path / "marker", tmp_path / "out"
    mode = "callback" if callback else ""
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, marker, out, mode, json.dumps(LONG)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=python_env(),
    )
    try:
        # Running: the callback has reported, or rows past the first output time are written.
        deadline = time.monotonic() + 30
        nodes = out / "nodes.csv"
        while time.monotonic() < deadline and child.poll() is None:
            if callback and marker.exists():
                break
            if not callback and nodes.exists() and nodes.read_text().count("\n") > 3 * 17:
                break
            time.sleep(0.02)
        assert child.poll() is None, child.communicate()
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 0, stderr
    report = json.loads(stdout.strip().splitlines()[-1])
    assert report["kind"] == "Interrupted" and report["status"] == 130
    assert 0 < report["rows"] < LONG_ROWS and report["rows"] % 17 == 0
    assert "interrupted" in report["message"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed"


def test_python_handles_ctrl_c_again_after_a_run():
    # Ctrl-C must interrupt a blocking read again: Python's handler back with its own flags
    # (a handler put back with SA_RESTART would let the read go on until the pipe's write).
    script = (
        "import os, signal, sys, threading, time, flexdyn\n"
        "before = signal.getsignal(signal.SIGINT)\n"
        "flexdyn.run(sys.argv[1])\n"
        "assert signal.getsignal(signal.SIGINT) is before\n"
        "r, w = os.pipe()\n"
        "threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "threading.Timer(5.0, os.write, (w, b'x')).start()\n"
        "start = time.monotonic()\n"
        "try:\n"
        "    os.read(r, 1)\n"
        "except KeyboardInterrupt:\n"
        "    print(round(time.monotonic() - start))\n"
        "    os._exit(0)\n"
    )
    process = run_python("-c", script, EXAMPLES / "bend45.yaml")
    assert process.returncode == 0 and process.stdout.strip() == "0", process.stderr


def test_the_worked_example_of_the_documentation_runs(tmp_path):
    process = run_python(SOURCE_DIR / "python" / "examples" / "cantilever_study.py", cwd=tmp_path)
    assert process.returncode == 0, process.stderr
    assert "tip deflection" in process.stdout
