"""flexdyn: nonlinear statics and dynamics of flexible structures, from Python (docs/python.md).

    import flexdyn
    model = flexdyn.load("examples/bend45.yaml")
    model.set("loads.0.force", [0, 300.0, 0])  # key paths as in `flexdyn run --set`
    results = flexdyn.run(model)
    results.node("tip")["uz"]                   # numpy arrays of the result files

The solver is the compiled extension flexdyn._flexdyn, built by the project's CMake into
build/python (use PYTHONPATH=build/python). Without it, flexdyn.results (reading result
directories) and flexdyn.plot still work.
"""

import importlib as _importlib
import json as _json
import math as _math
import os as _os
import pathlib as _pathlib
import re as _re
import shutil as _shutil
import sys as _sys
import tempfile as _tempfile
import threading as _threading
import types as _types

from ._errors import Interrupted, ModelError, SolverError
from .results import Results, read_results

__version__ = "0.1.0"

__all__ = [
    "Interrupted",
    "Model",
    "ModelError",
    "Results",
    "SolverError",
    "__version__",
    "load",
    "read_results",
    "run",
    "study",
]

try:
    from . import _flexdyn
except ImportError as _error:  # not built, or built for another Python
    _flexdyn = None
    _import_error = _error
else:
    _import_error = None


def _solver():
    if _flexdyn is None:
        here = _pathlib.Path(__file__).parent
        built = sorted(p.name for p in here.glob("_flexdyn*"))
        why = f"{built[0]} does not load: {_import_error}" if built else f"it is not in {here}"
        raise ImportError(
            f"flexdyn's solver, the compiled extension flexdyn._flexdyn, is missing: {why}. "
            "Build it with `cmake -S . -B build && cmake --build build` and set "
            "PYTHONPATH=build/python (it is built for /usr/bin/python3; this Python is "
            f"{_sys.executable})"
        ) from _import_error
    return _flexdyn


def __getattr__(name):
    # Submodules that import matplotlib or multiprocessing only when used.
    if name == "plot":
        return _importlib.import_module(".plot", __name__)  # binds flexdyn.plot
    if name == "study":
        from .study import study as function

        globals()["study"] = function
        return function
    raise AttributeError(f"module 'flexdyn' has no attribute {name!r}")


class _Package(_types.ModuleType):
    """The module flexdyn, whose attribute `study` is the function of flexdyn/study.py: the
    import system binds the submodule of that name here when it is first imported (by
    `from flexdyn.study import ...`, or by the function's first use), which must not hide the
    function."""

    def __setattr__(self, name, value):
        if name == "study" and isinstance(value, _types.ModuleType):
            return
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package


# --- Python values as model text -------------------------------------------------------------


# Words that YAML reads as booleans, null or numbers when they are not quoted.
_YAML_WORDS = {"true", "false", "null", "yes", "no", "on", "off", "y", "n", "nan", "inf"}
_PLAIN = _re.compile(r"[A-Za-z_][A-Za-z0-9_./-]*")


def _string_text(text):
    """A str as YAML that reads back as that string: plain when it is an unambiguous word
    (keys, ids, `verner`), so that to_yaml() reads like a model file; else quoted."""
    if _PLAIN.fullmatch(text) and text.lower() not in _YAML_WORDS:
        return text
    return _json.dumps(text, ensure_ascii=False)


def _value_text(value, where):
    """A Python value (numbers, str, bool, None, lists, tuples, dicts, numpy scalars and arrays)
    as YAML flow text that reads back to the same value: JSON, but for non-finite numbers,
    which are written .nan, .inf and -.inf. `where` names the value in a TypeError."""
    if hasattr(value, "tolist") and type(value).__module__ == "numpy":
        value = value.tolist()  # numpy scalars and arrays
    if value is None or isinstance(value, bool):
        return _json.dumps(value)
    if isinstance(value, int):
        return str(int(value))
    if isinstance(value, float):
        if _math.isnan(value):
            return ".nan"
        if _math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(float(value))
    if isinstance(value, (str, _os.PathLike)):
        return _string_text(_os.fspath(value))
    if isinstance(value, dict):
        items = []
        for key, item in value.items():
            if not isinstance(key, str):
                raise TypeError(f"{where}: key {key!r} is not a str")
            inner = f"{where}.{key}" if where else key
            items.append(f"{_string_text(key)}: {_value_text(item, inner)}")
        return "{" + ", ".join(items) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value_text(v, f"{where}[{i}]") for i, v in enumerate(value)) + "]"
    raise TypeError(
        f"{where or 'model'}: {type(value).__name__} is not a model value "
        "(numbers, str, bool, None, lists and dicts of them, numpy arrays)"
    )


def _override_texts(overrides):
    """{key_path: value} (or (key_path, value) pairs) as (key_path, YAML text) pairs."""
    items = overrides.items() if isinstance(overrides, dict) else overrides
    return [(str(key), _value_text(value, str(key))) for key, value in items]


# --- Model -----------------------------------------------------------------------------------


class Model:
    """A model: the document of a model file or dictionary, edited by key path and validated.

    Made by flexdyn.load(path), Model.from_dict(d) or Model.from_yaml(text). Every edit is
    validated as the command line validates a file; a rejected edit raises ModelError and
    leaves the model as it was.
    """

    def __init__(self, document, from_file=False):
        self._document = document
        self._from_file = from_file

    @classmethod
    def load(cls, path, overrides=None):
        """Reads and validates a model file; ModelError with FILE:LINE:COL diagnostics.

        overrides ({key_path: value}) are applied before the one validation, so that they may
        also complete a file that is not valid on its own (a template)."""
        pairs = _override_texts(overrides or {})
        return cls(_solver().Document.load(_os.fspath(path), pairs), from_file=True)

    @classmethod
    def from_dict(cls, d, name="model"):
        """A model from a dictionary of the model file's schema (numpy values allowed);
        ModelError whose messages name the key paths, prefixed by `name`."""
        if not isinstance(d, dict):
            raise TypeError(f"Model.from_dict needs a dict, not {type(d).__name__}")
        return cls.from_yaml(_value_text(d, ""), name)

    @classmethod
    def from_yaml(cls, text, name="model"):
        """A model from YAML (or JSON) text; diagnostics name key paths, prefixed by `name`."""
        return cls(_solver().Document.from_text(text, name))

    def set(self, key_path, value):
        """Sets one value by key path ("sections.rod.material.E"; ids select list entries)."""
        self.update({key_path: value})

    def update(self, overrides):
        """Applies several {key_path: value} overrides in order, validated once: on any error
        ModelError with every diagnostic, and the model is unchanged."""
        self._document.update(_override_texts(overrides))

    def summary(self):
        """What `flexdyn check` prints, as a dict (nodes, elements, joints, dofs, mass, ...)."""
        return self._document.summary()

    def to_yaml(self):
        """The model as the text of a model file (the original file's comments are not kept)."""
        return self._document.to_yaml()

    def save(self, path):
        """Writes to_yaml() into a file."""
        _pathlib.Path(path).write_text(self.to_yaml(), encoding="utf-8")

    @property
    def source(self):
        """The model file, or the name given to from_dict / from_yaml."""
        return self._document.source

    def copy(self):
        return Model(self._document.copy(), self._from_file)

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()

    def __reduce__(self):
        # A model from a file keeps its path, made absolute, so that output.dir and the
        # default result directory resolve to the same place in another process.
        source = self.source
        if self._from_file:
            source = _os.path.abspath(source)
        return (_restore_model, (self.to_yaml(), source, self._from_file))

    def __repr__(self):
        s = self.summary()
        return (
            f"<flexdyn.Model {self.source!r}: {s.get('analysis', '?')}, "
            f"{s.get('nodes', '?')} nodes, {s.get('elements', '?')} elements>"
        )


def _restore_model(text, source, from_file):
    return Model(_solver().Document.from_text(text, source), from_file)


def load(path, overrides=None):
    """Reads and validates a model file (flexdyn.Model.load)."""
    return Model.load(path, overrides)


# --- run -------------------------------------------------------------------------------------


def run(model, out=None, progress=None, quiet=True, vtk=None, threads=None):
    """Solves a model as `flexdyn run` does and returns its Results.

    model: a Model, or the path of a model file. out: the result directory (the command
    line's files, ParaView files as the model says); "": the directory the command line uses
    without --out (output.dir, else <model stem>_out beside the model file); None: a
    temporary directory without ParaView files, removed once the tables are read
    (Results.dir is then None).
    progress: None, True (the command line's progress line on stderr) or a callable given a
    dict {time, fraction, steps, elapsed} during the run; an exception it raises stops the
    run and propagates. quiet=False prints what `flexdyn run` prints. vtk: True or False
    writes the ParaView files or not whatever the model's output.vtk says (with out=DIR;
    None: as the model says). threads: the threads of the element and node loops, a
    positive integer (None: the environment's FLEXDYN_THREADS, else every core); the results
    are the same bits for any count.

    Raises SolverError (exit_status 1, .message, .results so far) when the solver fails and
    Interrupted (exit_status 130, also a KeyboardInterrupt) when Ctrl-C stops the run.
    """
    solver = _solver()
    if not isinstance(model, Model):
        model = load(model)
    progress_line = progress is True
    callback = None
    if progress is not None and progress is not False and progress is not True:
        if not callable(progress):
            raise TypeError("progress must be None, True or a callable taking a dict")
        callback = progress
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, int) or threads < 1
    ):
        raise ValueError(f"threads={threads!r}; expected a positive integer (1, 2, ...) or None")
    on_main_thread = _threading.current_thread() is _threading.main_thread()

    temporary = None
    if out is None:
        temporary = _tempfile.mkdtemp(prefix="flexdyn-")
        out_dir, vtk = temporary, False
    else:
        out_dir = _os.fspath(out)
        if vtk is not None:
            vtk = bool(vtk)
    try:
        outcome = solver.run(
            model._document,
            out_dir,
            bool(quiet),
            progress_line,
            vtk,
            threads,
            callback,
            on_main_thread,
        )
        if outcome.exit_code == solver.kExitBadInput:  # found by the run, not the reader
            message = outcome.message or "bad input"
            if not message.startswith(model.source + ":"):
                message = f"{model.source}: {message}"
            raise ModelError(message)
        results = Results.read(outcome.dir)
        if temporary is not None:
            results.dir = None
    finally:
        if temporary is not None:
            _shutil.rmtree(temporary, ignore_errors=True)

    if outcome.exit_code == solver.kExitOk:
        return results
    message = outcome.message or results.message
    if outcome.exit_code == solver.kExitInterrupted:
        raise Interrupted(message or "interrupted", outcome.exit_code, results)
    raise SolverError(message or "the solver failed", outcome.exit_code, results)
