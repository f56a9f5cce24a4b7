"""flexdyn.Model: loading, dictionaries, edits by key path, validation, summary, copies."""

import copy
import json
import pickle

import numpy as np
import pytest

from conftest import EXAMPLES, cantilever, run_python

import flexdyn

BROKEN = """\
analysis:
  type: static
  stepz: 3
sections:
  - id: rod
    EA: -1.0
    GA2: 1.0
    GA3: 1.0
    GJ: 1.0
    EI2: 1.0
    EI3: 1.0
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [1, 0]}
beams:
  - {id: e, nodes: [a, c], section: rod}
"""


def check_lines(cli, path):
    """`flexdyn check PATH` as {key: text}."""
    lines = cli("check", path).stdout.splitlines()
    return dict(line.split(": ", 1) for line in lines)


def test_load_and_summary_is_what_check_prints(cli):
    for name in ["bend45.yaml", "rotating_blade_campbell.yaml", "hub_appendages.yaml"]:
        path = EXAMPLES / name
        summary = flexdyn.load(path).summary()
        printed = check_lines(cli, path)
        assert list(summary) == list(printed), name
        for key, text in printed.items():
            value = summary[key]
            if isinstance(value, str):
                assert value == text
            elif isinstance(value, int):
                assert value == int(text), (name, key)
            else:
                assert isinstance(value, float) and value == float(text), (name, key)


def test_source_and_to_yaml_round_trip():
    model = flexdyn.load(str(EXAMPLES / "bend45.yaml"))
    assert model.source == str(EXAMPLES / "bend45.yaml")
    text = model.to_yaml()
    assert "comment" not in text and "title: 45-degree bend" in text
    again = flexdyn.Model.from_yaml(text, "bend")
    assert again.summary() == model.summary() and again.to_yaml() == text
    assert again.source == "bend"


def test_broken_file_reports_every_error_at_its_line_and_column(tmp_path, cli):
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN)
    with pytest.raises(flexdyn.ModelError) as caught:
        flexdyn.load(path)
    messages = caught.value.messages
    prefixes = [m.split(": ", 1)[0] for m in messages]
    assert prefixes == [f"{path}:{line}" for line in ["1:1", "3:3", "6:9", "14:23", "16:24"]]
    assert "unknown key 'stepz'" in messages[1] and "did you mean 'steps'" in messages[1]
    assert "expected a number > 0" in messages[2]
    assert str(caught.value) == "\n".join(messages)
    assert isinstance(caught.value, ValueError)
    # The command line reports the same diagnostics, and a count line after them.
    process = cli("check", path, check=False)
    assert process.returncode == 2
    assert process.stderr.splitlines()[: len(messages)] == messages


def test_load_with_overrides_repairs_a_file_and_keeps_the_other_lines(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN)
    overrides = {"analysis.steps": 3, "sections.rod.EA": 1.0, "nodes.b.position": [1, 0, 0]}
    with pytest.raises(flexdyn.ModelError) as caught:
        flexdyn.load(path, overrides)
    prefixes = [m.split(": ", 1)[0] for m in caught.value.messages]
    # stepz, EA and the position are repaired; the file's other errors keep their positions.
    assert prefixes == [f"{path}:1:1", f"{path}:3:3", f"{path}:16:24"]
    overrides.update({"analysis.stepz": None, "beams.e.nodes": ["a", "b"]})
    overrides["supports"] = [{"node": "a", "fix": "all"}]
    with pytest.raises(flexdyn.ModelError, match="stepz"):
        flexdyn.load(path, overrides)  # a key set to null is still a key


def test_missing_file_is_a_model_error(tmp_path):
    with pytest.raises(flexdyn.ModelError, match="missing.yaml"):
        flexdyn.load(tmp_path / "missing.yaml")


def test_broken_dict_names_the_key_paths():
    d = cantilever()
    d["sections"][0]["material"]["E"] = -5.0
    d["analysis"]["t_ends"] = 1.0
    with pytest.raises(flexdyn.ModelError) as caught:
        flexdyn.Model.from_dict(d, name="beam")
    text = str(caught.value)
    assert len(caught.value.messages) >= 2
    assert "beam: sections.rod.material.E: " in text
    assert "t_ends" in text and "beam: analysis" in text
    # No line numbers for a dictionary: the emitted text is not the user's.
    assert not any(m.startswith("beam:1") or m.startswith("beam:2") for m in caught.value.messages)


def test_free_node_without_inertia_is_refused_when_the_model_is_made(tmp_path, cli):
    # A dynamic model whose free nodes have no mass (no density, no node mass): the command
    # line's `check` refuses it (exit 2), and so does the module, when the model is loaded or
    # made and at an edit that makes it so, not only when it runs.
    d = cantilever()
    d["sections"][0]["material"] = {"E": 2.1e11, "nu": 0.3}
    path = tmp_path / "massless.yaml"
    path.write_text(json.dumps(d))  # JSON is YAML
    checked = cli("check", path, check=False)
    assert checked.returncode == 2
    with pytest.raises(flexdyn.ModelError) as caught:
        flexdyn.load(path)
    assert caught.value.messages == checked.stderr.splitlines()
    with pytest.raises(flexdyn.ModelError) as caught:
        flexdyn.Model.from_dict(d, name="massless")
    assert caught.value.messages[0].startswith("massless: ")
    model = flexdyn.Model.from_dict(cantilever())
    before = model.to_yaml()
    with pytest.raises(flexdyn.ModelError):
        model.set("sections.rod.material", {"E": 2.1e11, "nu": 0.3})
    assert model.to_yaml() == before


def test_dict_with_numpy_values_is_the_same_model():
    d = cantilever()
    d["nodes"][1]["position"] = [1.0, 0.0, 0.0]
    plain = flexdyn.Model.from_dict(d)
    assert 'title: cantilever' in plain.to_yaml()  # words plain, as in a model file
    d["nodes"][1]["position"] = np.array([1.0, 0.0, 0.0])
    d["members"][0]["elements"] = np.int64(4)
    d["sections"][0]["material"]["E"] = np.float64(2.1e11)
    with_numpy = flexdyn.Model.from_dict(d)
    assert with_numpy.to_yaml() == plain.to_yaml()
    assert with_numpy.summary() == plain.summary() == {
        "title": "cantilever",
        "analysis": "dynamic",
        "nodes": 5,
        "elements": 4,
        "joints": 0,
        "dofs": 24,
        "mass": plain.summary()["mass"],
        "length": 1.0,
    }
    assert plain.summary()["mass"] == pytest.approx(7850 * np.pi * 1e-4)
    with pytest.raises(TypeError, match=r"nodes\[1\]\.position: set is not a model value"):
        d["nodes"][1]["position"] = {1, 2}
        flexdyn.Model.from_dict(d)


def test_set_edits_by_key_path_and_ids_select_entries():
    model = flexdyn.load(EXAMPLES / "bend45.yaml")
    mass_before = model.summary()["elements"]
    model.set("members.bend.elements", 12)
    assert model.summary()["elements"] == 12 != mass_before
    model.update({"loads.0.force": [0, 300.0, 0], "analysis.steps": np.int32(3)})
    text = model.to_yaml()
    assert "elements: 12" in text and "force: [0, 300.0, 0]" in text and "steps: 3" in text
    # Strings stay strings, numbers numbers.
    model.set("analysis.solver", "levenberg-marquardt")
    assert "solver: levenberg-marquardt" in model.to_yaml()


def test_set_on_an_unknown_key_path_names_it_and_changes_nothing():
    model = flexdyn.load(EXAMPLES / "bend45.yaml")
    before = model.to_yaml()
    with pytest.raises(flexdyn.ModelError) as caught:
        model.set("sections.squar.EA", 1.0)
    assert "set sections.squar.EA" in str(caught.value)
    assert "square" in str(caught.value)  # the entries it could have meant
    with pytest.raises(flexdyn.ModelError, match=r"set analysis.stepz: .*unknown key 'stepz'"):
        model.set("analysis.stepz", 3)
    assert model.to_yaml() == before


def test_bad_values_leave_the_model_unchanged_and_all_are_reported():
    model = flexdyn.load(EXAMPLES / "bend45.yaml")
    before, summary = model.to_yaml(), model.summary()
    with pytest.raises(flexdyn.ModelError) as caught:
        model.update(
            {"members.bend.elements": 20, "sections.square.EA": -1.0, "analysis.steps": "six"}
        )
    messages = caught.value.messages
    assert any("sections.square.EA" in m for m in messages)
    assert any("analysis.steps" in m for m in messages)
    assert model.to_yaml() == before and model.summary() == summary
    # The valid edit of the rejected update was not applied either.
    assert model.summary()["elements"] == 9


def test_copies_are_independent():
    model = flexdyn.Model.from_dict(cantilever())
    shallow, deep = copy.copy(model), copy.deepcopy(model)
    model.set("members.rod.elements", 8)
    assert model.summary()["elements"] == 8
    assert shallow.summary()["elements"] == deep.summary()["elements"] == 4
    assert shallow.source == model.source


def test_pickle_keeps_the_document_and_the_file_path(tmp_path, monkeypatch):
    path = tmp_path / "models" / "beam.yaml"
    path.parent.mkdir()
    path.write_text(flexdyn.Model.from_dict(cantilever()).to_yaml())
    monkeypatch.chdir(tmp_path)
    model = flexdyn.load("models/beam.yaml")
    model.set("analysis.t_end", 0.002)
    model.set("output.dir", "results")
    again = pickle.loads(pickle.dumps(model))
    assert again.to_yaml() == model.to_yaml()
    assert again.source == str(path)  # made absolute: another process may have another cwd
    monkeypatch.chdir(tmp_path / "models")
    results = flexdyn.run(again, out="")  # the command line's directory: output.dir
    assert results.dir == path.parent / "results" and (path.parent / "results/nodes.csv").is_file()
    from_dict = pickle.loads(pickle.dumps(flexdyn.Model.from_dict(cantilever(), name="beam")))
    assert from_dict.source == "beam"


def test_errors_pickle():
    error = pickle.loads(pickle.dumps(flexdyn.ModelError(["a: one", "a: two"])))
    assert error.messages == ["a: one", "a: two"] and str(error) == "a: one\na: two"
    failed = pickle.loads(pickle.dumps(flexdyn.Interrupted("stopped", 130, None)))
    assert isinstance(failed, KeyboardInterrupt) and failed.exit_status == 130


def test_submodules_load_when_used_and_study_stays_the_function():
    script = (
        "import sys, types\n"
        "import flexdyn\n"
        "assert 'flexdyn.study' not in sys.modules and 'flexdyn.plot' not in sys.modules\n"
        "assert 'matplotlib' not in sys.modules\n"
        "from flexdyn.study import study\n"  # binds the submodule: the function must stay
        "assert flexdyn.study is study and callable(flexdyn.study)\n"
        "assert isinstance(flexdyn.plot, types.ModuleType)\n"
        "assert flexdyn.plot.__name__ == 'flexdyn.plot'\n"
        "print(flexdyn.__version__)\n"
    )
    process = run_python("-c", script)
    assert process.returncode == 0, process.stderr
    assert process.stdout.strip() == flexdyn.__version__


def test_version_is_the_programs(cli):
    assert cli("--version").stdout.strip() == f"flexdyn {flexdyn.__version__}"
