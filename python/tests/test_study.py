"""flexdyn.study (docs/studies.md): case order, isolation of failing and crashing cases, the same
table from the local pool and from a Dask LocalCluster, and the batch-scheduler scripts of
examples/studies/ against the same cases.

The model is a small static cantilever written into tmp_path (a few milliseconds per solve):
most of a case's time is its process starting.
"""

import math
import os
import pathlib
import subprocess
import sys
import tempfile

import pytest

import flexdyn
from flexdyn.study import StudyTable, cases

SOURCE_DIR = pathlib.Path(
    os.environ.get("FLEXDYN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)
BUILD_DIR = pathlib.Path(os.environ.get("FLEXDYN_BUILD_DIR", SOURCE_DIR / "build"))
BINARY = pathlib.Path(os.environ.get("FLEXDYN_BINARY", BUILD_DIR / "flexdyn"))

E_KEY = "sections.rod.material.E"
FORCE_KEY = "loads.0.force"

# A 1 m rod of radius 10 mm clamped at the root, a tip load along -z (SI units).
CANTILEVER = """\
title: study cantilever
analysis: {type: static, steps: 2, solver: newton}
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: rod, section: rod, from: root, to: tip, elements: 8}
supports:
  - {node: root, fix: all}
loads:
  - {node: tip, force: [0, 0, -10]}
output: {vtk: false}
"""
RADIUS = 0.01
LENGTH = 1.0

E_VALUES = [7.0e10, 2.1e11]
FORCES = [[0, 0, -5.0], [0, 0, -10.0], [0, 0, -20.0], [0, 0, -40.0]]


def tip_uz(results):
    """The measure of these tests: the tip's final vertical displacement."""
    return {"tip_uz": float(results.node("tip")["uz"][-1])}


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "cantilever.yaml"
    path.write_text(CANTILEVER)
    return flexdyn.load(path)


@pytest.fixture(scope="module", autouse=True)
def scratch_tmpdir(tmp_path_factory):
    """Temporary files of the study (case directories) and of Dask's workers under pytest's
    directory: TMPDIR for this process and the processes it starts."""
    scratch = tmp_path_factory.mktemp("tmpdir")
    saved = os.environ.get("TMPDIR")
    os.environ["TMPDIR"] = str(scratch)
    tempfile.tempdir = None  # tempfile reads TMPDIR again
    yield scratch
    if saved is None:
        del os.environ["TMPDIR"]
    else:
        os.environ["TMPDIR"] = saved
    tempfile.tempdir = None


@pytest.fixture(scope="module")
def dask_client(tmp_path_factory):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None,
                                       local_directory=str(tmp_path_factory.mktemp("dask")))
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_cases_grid_runs_the_last_key_fastest_and_zip_pairs_the_lists():
    grid = cases({"a": [1, 2], "b": ["x", "y", "z"]}, mode="grid")
    assert grid == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"},
                    {"a": 2, "b": "x"}, {"a": 2, "b": "y"}, {"a": 2, "b": "z"}]
    assert cases({"a": [1, 2], "b": ["x", "y"]}, mode="zip") == [{"a": 1, "b": "x"},
                                                                 {"a": 2, "b": "y"}]
    with pytest.raises(ValueError, match="equal length.*a: 2, b: 3"):
        cases({"a": [1, 2], "b": ["x", "y", "z"]}, mode="zip")
    with pytest.raises(ValueError, match="'grid' or 'zip'"):
        cases({"a": [1]}, mode="product")
    with pytest.raises(TypeError, match="values of 'a' must be a list"):
        cases({"a": 7.0e10})
    with pytest.raises(ValueError, match="no values for 'a'"):
        cases({"a": []})
    with pytest.raises(ValueError, match="'status' is a column"):
        cases({"status": [1]})


def test_grid_table_local_and_on_a_dask_cluster_is_the_same(model, dask_client):
    parameters = {E_KEY: E_VALUES, FORCE_KEY: FORCES}
    local = flexdyn.study(model, parameters, measure=tip_uz, workers=2, progress=False)

    assert isinstance(local, StudyTable)
    assert local.columns == ["case", E_KEY, FORCE_KEY, "status", "message", "tip_uz"]
    assert [(row["case"], row[E_KEY], row[FORCE_KEY]) for row in local] == [
        (i, E, force) for i, (E, force) in enumerate((E, f) for E in E_VALUES for f in FORCES)]
    assert [row["status"] for row in local] == ["ok"] * 8
    assert [row["message"] for row in local] == [""] * 8
    inertia = math.pi * RADIUS**4 / 4
    for row in local:
        # Within 1 % of the linear deflection P L^3 / (3 E I): the tip turns by under 2 degrees.
        linear = row[FORCE_KEY][2] * LENGTH**3 / (3 * row[E_KEY] * inertia)
        assert row["tip_uz"] == pytest.approx(linear, rel=1e-2)

    on_dask = flexdyn.study(model, parameters, measure=tip_uz, client=dask_client, progress=False)
    assert on_dask.columns == local.columns
    assert list(on_dask) == list(local)  # the same numbers, bit for bit

    frame = local.to_pandas()
    assert list(frame.index) == list(range(8))
    assert list(frame.columns) == local.columns[1:]
    assert frame["tip_uz"].tolist() == [row["tip_uz"] for row in local]


def test_zip_table_follows_the_lists(model):
    forces = [[0, 0, -40.0], [0, 0, -5.0], [0, 0, -20.0]]
    text = model.to_yaml()
    table = flexdyn.study(model, {E_KEY: [2.1e11, 7.0e10, 1.4e11], FORCE_KEY: forces},
                          mode="zip", measure=tip_uz, progress=False)
    assert [(row[E_KEY], row[FORCE_KEY]) for row in table] == list(
        zip([2.1e11, 7.0e10, 1.4e11], forces))
    assert [row["status"] for row in table] == ["ok"] * 3
    # The model itself is not changed by the study.
    assert model.to_yaml() == text


def test_rejected_values_and_solver_failures_are_failed_rows(model, dask_client):
    parameters = {
        E_KEY: [2.1e11, "stiff", 2.1e11, 2.1e11],
        "analysis.max_iterations": [100, 100, 1, 100],
        "sections.rod.shape.circle.radius": [0.01, 0.01, 0.01, -0.01],
    }
    table = flexdyn.study(model, parameters, mode="zip", measure=tip_uz, progress=False)
    assert [row["status"] for row in table] == ["ok", "failed", "failed", "failed"]
    assert table[0]["message"] == "" and table[0]["tip_uz"] < 0
    # Validation names the key path and the value; the solver says why it stopped.
    assert table[1]["message"].endswith(
        "cantilever.yaml: set sections.rod.material.E: 'E' in the material of section 'rod' "
        "is 'stiff'; expected a number > 0")
    assert "no convergence in 1 iterations" in table[2]["message"]
    assert "set sections.rod.shape.circle.radius: 'radius' in the circle of section 'rod' is " \
        "-0.01; expected a number > 0" in table[3]["message"]
    assert [row["tip_uz"] for row in table[1:]] == [None, None, None]

    on_dask = flexdyn.study(model, parameters, mode="zip", measure=tip_uz, client=dask_client,
                            progress=False)
    assert list(on_dask) == list(table)


def test_a_crashing_case_is_a_failed_row(model, monkeypatch):
    # The test hook of flexdyn/_case.py: case 1 calls os.abort() in its process.
    monkeypatch.setenv("FLEXDYN_CASE_CRASH_TEST", "1")
    table = flexdyn.study(model, {E_KEY: [7.0e10, 1.4e11, 2.1e11]}, measure=tip_uz,
                          workers=2, progress=False)
    assert [row["status"] for row in table] == ["ok", "failed", "ok"]
    assert table[1]["message"].startswith("crashed (signal 6)")
    assert table[1]["tip_uz"] is None


def test_a_measure_that_raises_fails_its_row_only(model):
    def measure(results):
        uz = tip_uz(results)["tip_uz"]
        if uz < -1e-2:
            raise ZeroDivisionError("too far")
        return {"tip_uz": uz, "steps": results.summary["steps"]}

    table = flexdyn.study(model, {FORCE_KEY: [[0, 0, -5.0], [0, 0, -400.0]]}, measure=measure,
                          progress=False)
    assert table.columns[-2:] == ["tip_uz", "steps"]
    assert table[0]["status"] == "ok" and table[0]["steps"] == 2
    assert table[1]["status"] == "failed"
    assert table[1]["message"] == "measure: ZeroDivisionError: too far"
    assert table[1]["tip_uz"] is None and table[1]["steps"] is None

    not_a_dict = flexdyn.study(model, {E_KEY: [2.1e11]}, measure=lambda r: 1.0, progress=False)
    assert not_a_dict[0]["message"] == "measure: returned float, not a dict"


def test_result_directories_kept_under_out_and_temporary_ones_removed(model, tmp_path,
                                                                      monkeypatch):
    runs = tmp_path / "runs"
    table = flexdyn.study(model, {E_KEY: E_VALUES}, out=runs, progress=False)
    assert table.columns == ["case", E_KEY, "status", "message"]
    assert sorted(p.name for p in runs.iterdir()) == ["case_0000", "case_0001"]
    for case in runs.iterdir():
        assert (case / "nodes.csv").is_file() and (case / "summary.json").is_file()

    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    table = flexdyn.study(model, {E_KEY: E_VALUES}, measure=tip_uz, progress=False)
    assert [row["status"] for row in table] == ["ok", "ok"]
    assert list(scratch.iterdir()) == []


def test_progress_line_on_stderr(model, capfd):
    flexdyn.study(model, {E_KEY: E_VALUES}, progress=True)
    err = capfd.readouterr().err
    assert "study: 2/2 cases done, 0 failed," in err


def _cli_tip_uz(directory):
    return tip_uz(flexdyn.results.Results.read(directory))["tip_uz"]


def test_gnu_parallel_script_runs_the_same_cases_as_the_study(tmp_path):
    # Without GNU parallel installed the script runs the same command lines in a shell loop.
    runs = tmp_path / "runs"
    script = SOURCE_DIR / "examples/studies/gnu_parallel.sh"
    environment = dict(os.environ, FLEXDYN=str(BINARY), RUNS=str(runs))
    short = ["--set", "analysis.t_end=0.05"]
    subprocess.run(["bash", str(script), *short], env=environment, check=True,
                   capture_output=True, timeout=120)
    assert sorted(p.name for p in runs.iterdir()) == ["E_2.1e11", "E_7e10"]

    model = flexdyn.load(SOURCE_DIR / "examples/steel_cantilever_implicit.yaml")
    table = flexdyn.study(model, {E_KEY: [7e10, 2.1e11], "analysis.t_end": [0.05]},
                          measure=tip_uz, progress=False)
    assert [row["status"] for row in table] == ["ok", "ok"]
    assert _cli_tip_uz(runs / "E_7e10") == table[0]["tip_uz"]
    assert _cli_tip_uz(runs / "E_2.1e11") == table[1]["tip_uz"]


def test_slurm_array_task_is_the_study_case_of_its_index(tmp_path):
    runs = tmp_path / "runs"
    script = SOURCE_DIR / "examples/studies/slurm_array.sh"
    environment = dict(os.environ, FLEXDYN=str(BINARY), RUNS=str(runs),
                       SLURM_ARRAY_TASK_ID="6")
    subprocess.run(["bash", str(script), "--set", "analysis.t_end=0.05"], env=environment,
                   check=True, capture_output=True, timeout=120)
    assert [p.name for p in runs.iterdir()] == ["case_0006"]

    grid = cases({E_KEY: [7.0e10, 1.1e11, 1.6e11, 2.1e11],
                  "sections.rod.shape.circle.radius": [0.008, 0.010, 0.012, 0.014]})
    assert len(grid) == 16
    assert grid[6] == {E_KEY: 1.1e11, "sections.rod.shape.circle.radius": 0.012}
    model = flexdyn.load(SOURCE_DIR / "examples/steel_cantilever_implicit.yaml")
    overrides = {key: [value] for key, value in grid[6].items()}
    overrides["analysis.t_end"] = [0.05]
    table = flexdyn.study(model, overrides, measure=tip_uz, progress=False)
    assert table[0]["status"] == "ok"
    assert _cli_tip_uz(runs / "case_0006") == table[0]["tip_uz"]

    outside = subprocess.run(["bash", str(script)], env=dict(environment,
                             SLURM_ARRAY_TASK_ID="16"), capture_output=True, text=True)
    assert outside.returncode == 2 and "outside the grid" in outside.stderr


def test_model_given_as_a_path_or_a_dictionary(model, tmp_path):
    yaml = pytest.importorskip("yaml")
    parameters = {E_KEY: [7.0e10]}
    from_model = flexdyn.study(model, parameters, measure=tip_uz, progress=False)
    from_path = flexdyn.study(str(tmp_path / "cantilever.yaml"), parameters, measure=tip_uz,
                              progress=False)
    from_dict = flexdyn.study(yaml.safe_load(CANTILEVER), parameters, measure=tip_uz,
                              progress=False)
    assert from_model[0]["status"] == "ok"
    assert list(from_path) == list(from_model) and list(from_dict) == list(from_model)


@pytest.mark.parametrize("code", [
    # flexdyn/__init__.py makes flexdyn.study the function when it is first asked for, and
    # keeps it when the submodule is imported first.
    "import flexdyn; f = flexdyn.study; from flexdyn.study import study; assert f is study",
    "from flexdyn.study import cases\nimport flexdyn\ntry:\n    flexdyn.study(None, {})\n"
    "except ValueError as e:\n    assert 'no parameters' in str(e)\nelse:\n    assert False",
])
def test_flexdyn_study_is_the_function_however_it_was_imported(code):
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_a_case_over_its_timeout_is_a_failed_row():
    model = flexdyn.load(SOURCE_DIR / "examples/steel_cantilever_implicit.yaml")
    # 10 steps, well within the limit even on a loaded machine; and a million steps.
    table = flexdyn.study(model, {"analysis.t_end": [0.01, 1000.0]}, measure=tip_uz,
                          timeout=5.0, progress=False)
    assert [row["status"] for row in table] == ["ok", "failed"]
    assert table[1]["message"] == "timed out after 5 s"


STOPPED_STUDY = """
import signal, sys
import flexdyn
signal.signal(signal.SIGINT, signal.default_int_handler)
model = flexdyn.load(sys.argv[1])
try:
    flexdyn.study(model, {"analysis.t_end": [30.0, 30.0, 30.0, 30.0]}, workers=2, out=sys.argv[2],
                  progress=False)
except KeyboardInterrupt:
    sys.exit(42)
"""


def test_ctrl_c_stops_the_running_cases_with_their_rows_kept(tmp_path):
    import json
    import signal
    import time

    runs = tmp_path / "runs"
    process = subprocess.Popen([sys.executable, "-c", STOPPED_STUDY,
                                str(SOURCE_DIR / "examples/steel_cantilever_implicit.yaml"),
                                str(runs)])
    try:
        deadline = time.monotonic() + 60
        while not all((runs / case / "nodes.csv").is_file() for case in ("case_0000", "case_0001")):
            assert time.monotonic() < deadline, "the first two cases did not start"
            assert process.poll() is None
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 42
    finally:
        if process.poll() is None:
            process.kill()
    for case in ("case_0000", "case_0001"):
        summary = json.loads((runs / case / "summary.json").read_text())
        assert summary["status"] == "failed"
        assert summary["t_reached"] < 30.0
    assert not (runs / "case_0002").exists() and not (runs / "case_0003").exists()
