"""flexdyn.results: the result files as numpy arrays, without the compiled module."""

import csv
import json

import numpy as np
import pytest

from conftest import EXAMPLES, SOURCE_DIR, run_python

from flexdyn.results import ID_COLUMNS, Results, read_results, read_table


@pytest.fixture(scope="module")
def bend(tmp_path_factory):
    """examples/bend45.yaml run by the command line."""
    from conftest import run_cli

    out = tmp_path_factory.mktemp("bend")
    run_cli("run", EXAMPLES / "bend45.yaml", "--out", out, "--quiet")
    return out


def test_tables_have_the_header_columns_and_every_number_of_the_text(bend):
    results = Results.read(bend)
    assert results.dir == bend
    assert set(results.tables) == {"nodes", "elements", "reactions", "energy"}
    assert results.joints is None and results.modes is None and results.mode_shapes is None
    for name, table in results.tables.items():
        with open(bend / f"{name}.csv", newline="") as f:
            rows = list(csv.reader(f))
        assert list(table.dtype.names) == rows[0]
        assert len(table) == len(rows) - 1
        for column in rows[0]:
            kind = table.dtype[column].kind
            assert kind == ("U" if column in ID_COLUMNS else "f"), (name, column)
        # Every number is the double whose text the file holds, to the last bit.
        for i, row in enumerate(rows[1:]):
            for column, text in zip(rows[0], row):
                value = table[column][i]
                if column in ID_COLUMNS:
                    assert value == text
                else:
                    assert np.float64(float(text)).tobytes() == np.float64(value).tobytes()


def test_summary_ok_and_message(bend):
    results = read_results(bend)
    assert results.summary == json.loads((bend / "summary.json").read_text())
    assert results.ok and results.summary["status"] == "ok"
    assert results.message == results.summary["message"]


def test_node_accessor_is_the_nodes_rows_of_that_node_in_time_order(bend):
    results = Results.read(bend)
    tip = results.node("tip")
    assert np.all(tip["node"] == "tip")
    assert len(tip) == 7  # the unloaded state and six load steps
    assert np.all(np.diff(tip["time"]) > 0)
    np.testing.assert_array_equal(tip["uz"], results.nodes["uz"][results.nodes["node"] == "tip"])
    # The printed tip displacement of the example's header (Bathe and Bolourchi: y 53.4).
    assert tip["y"][-1] == pytest.approx(53.4, abs=0.3)
    assert len(results.reaction("root")) == 7
    assert np.all(results.element("bend:1")["element"] == "bend:1")


def test_unknown_id_is_a_key_error_naming_close_ids(bend):
    results = Results.read(bend)
    with pytest.raises(KeyError, match=r"no node 'tipp' in nodes.csv; close: 'tip'"):
        results.node("tipp")
    with pytest.raises(KeyError, match=r"bend:1"):
        results.element("bend1")
    with pytest.raises(KeyError, match=r"no joints.csv"):
        results.joint("hinge")


def test_integer_ids_select_by_their_text(tmp_path):
    (tmp_path / "nodes.csv").write_text("time,node,ux\n0,7,0.5\n0,13,1\n1e-4,7,0.25\n")
    results = Results.read(tmp_path)
    np.testing.assert_array_equal(results.node(7)["ux"], [0.5, 0.25])
    np.testing.assert_array_equal(results.node("13")["time"], [0.0])
    assert results.summary == {} and not results.ok and results.message == ""


def test_quoted_ids_and_non_finite_numbers(tmp_path):
    # The writer quotes ids holding commas, quotes or line breaks (result_writer csv_field).
    text = 'time,node,ux\n0,"a,b",1.5\n0,"say ""hi""",nan\n0.1,plain,-inf\n0.2,"a,b",inf\n'
    (tmp_path / "nodes.csv").write_text(text)
    table = read_table(tmp_path / "nodes.csv")
    assert table["node"].tolist() == ["a,b", 'say "hi"', "plain", "a,b"]
    assert np.isnan(table["ux"][1]) and table["ux"][2] == -np.inf
    assert Results.read(tmp_path).node("a,b")["ux"].tolist() == [1.5, np.inf]


def test_numbers_round_correctly(tmp_path):
    # Shortest round-trip texts of doubles whose neighbours differ in the last digit.
    values = [0.1, 1 / 3, 2.0**-1074, 1.7976931348623157e308, 5e-324, 9007199254740993.0]
    values += list(np.random.default_rng(5).standard_normal(200) * 1e-7)
    lines = ["time,kinetic"] + [f"{i},{v!r}" for i, v in enumerate(values)]
    (tmp_path / "energy.csv").write_text("\n".join(lines) + "\n")
    table = read_table(tmp_path / "energy.csv")
    assert table["kinetic"].tobytes() == np.array(values, dtype=np.float64).tobytes()


def test_every_double_reads_back_to_its_bits(tmp_path):
    # Random bit patterns (all exponents, subnormals, signed zeros) written as the shortest
    # round-trip text: numpy's parser (the fast path) gives the same doubles as float().
    bits = np.random.default_rng(11).integers(0, 2**64, size=20000, dtype=np.uint64)
    values = bits.view(np.float64)
    values = np.append(values[np.isfinite(values)], [-0.0, 5e-324, 2.2250738585072014e-308])
    lines = ["time,node,ux"] + [f"{i},n{i % 7},{v!r}" for i, v in enumerate(values.tolist())]
    (tmp_path / "nodes.csv").write_text("\n".join(lines) + "\n")
    table = read_table(tmp_path / "nodes.csv")
    expected = np.array([float(line.split(",")[2]) for line in lines[1:]])
    assert table["ux"].view(np.uint64).tolist() == expected.view(np.uint64).tolist()
    assert table["node"].tolist() == [f"n{i % 7}" for i in range(len(values))]


def test_rows_of_the_wrong_width_are_found_whatever_they_balance(tmp_path):
    # One row too wide and one too narrow hold as many commas as two good rows.
    (tmp_path / "nodes.csv").write_text("time,node,ux\n0,a,1,2\n0,b\n")
    with pytest.raises(ValueError, match=r"nodes.csv:2: 4 fields, the header has 3"):
        read_table(tmp_path / "nodes.csv")


def test_empty_table_keeps_its_columns(tmp_path):
    (tmp_path / "reactions.csv").write_text("time,node,Fx,Fy,Fz,Mx,My,Mz\n")
    table = Results.read(tmp_path).reactions
    assert len(table) == 0 and table.dtype.names[:3] == ("time", "node", "Fx")
    with pytest.raises(KeyError, match="has no rows"):
        Results.read(tmp_path).reaction("root")


def test_malformed_files_name_the_line(tmp_path):
    (tmp_path / "nodes.csv").write_text("time,node,ux\n0,a,1\n0,b\n")
    with pytest.raises(ValueError, match=r"nodes.csv:3: 2 fields, the header has 3"):
        Results.read(tmp_path)
    (tmp_path / "nodes.csv").write_text("time,node,ux\n0,a,1\n0,b,x1\n")
    with pytest.raises(ValueError, match=r"nodes.csv:3: column 'ux': 'x1' is not a number"):
        Results.read(tmp_path)
    with pytest.raises(FileNotFoundError):
        Results.read(tmp_path / "missing")


def test_to_pandas_gives_one_data_frame_per_table(bend):
    pandas = pytest.importorskip("pandas")
    frames = Results.read(bend).to_pandas()
    assert set(frames) == {"nodes", "elements", "reactions", "energy"}
    nodes = frames["nodes"]
    assert isinstance(nodes, pandas.DataFrame)
    assert list(nodes.columns) == list(Results.read(bend).nodes.dtype.names)
    tip = nodes[nodes["node"] == "tip"]
    np.testing.assert_array_equal(tip["uz"].to_numpy(), Results.read(bend).node("tip")["uz"])


def test_results_pickle():
    import pickle

    results = Results({"energy": np.zeros(2, dtype=[("time", "f8")])}, {"status": "ok"})
    again = pickle.loads(pickle.dumps(results))
    assert again.ok and again.dir is None and again.energy.tobytes() == results.energy.tobytes()


def test_results_import_without_the_compiled_module(tmp_path):
    # The source tree's package has no extension: results work, the solver says how to build.
    if list((SOURCE_DIR / "python" / "flexdyn").glob("_flexdyn*")):
        pytest.skip("an extension was built into the source tree")
    script = (
        "import flexdyn, flexdyn.results\n"
        "assert flexdyn.Results is flexdyn.results.Results\n"
        "try:\n"
        "    flexdyn.load('x.yaml')\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    process = run_python("-c", script, package_dir=SOURCE_DIR / "python", cwd=tmp_path)
    assert process.returncode == 0, process.stderr
    assert "PYTHONPATH=build/python" in process.stdout and "cmake" in process.stdout
