"""Parameter studies: every case of a grid or a zip of key-path values, each solved in a
process of its own, on this machine's cores or on a Dask cluster (docs/studies.md).

    import flexdyn

    def tip(results):
        return {"tip_uz": results.node("tip")["uz"][-1]}

    table = flexdyn.study(flexdyn.load("examples/bend45.yaml"),
                          {"sections.square.EI2": [8e5, 9e5], "loads.0.force": [[0, 300, 0], [0, 600, 0]]},
                          measure=tip)
    table.to_pandas()
"""

import collections.abc
import itertools
import json
import os
import pickle
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import uuid
from concurrent.futures import ThreadPoolExecutor, as_completed

__all__ = ["study", "cases", "StudyTable"]

# The columns every table has, besides one per key path and one per measured name.
CASE_COLUMN = "case"
STATUS_COLUMN = "status"
MESSAGE_COLUMN = "message"
OK = "ok"
FAILED = "failed"

# How long a case that is being stopped (Ctrl-C) may take to write its rows and end before it
# is killed.
_STOP_GRACE_SECONDS = 5.0


class StudyTable(list):
    """The rows of a study, one dict per case in case order, and the names of its columns.

    It is a plain list of dicts (``table[3]["tip_uz"]``, ``[r for r in table if r["status"] ==
    "failed"]``); ``columns`` lists the keys of every row in order: ``case``, one per key path,
    ``status``, ``message``, then the names that the measure function returned.
    """

    def __init__(self, rows=(), columns=()):
        super().__init__(rows)
        self.columns = list(columns)

    def to_pandas(self):
        """The table as a pandas DataFrame indexed by ``case`` (needs pandas)."""
        import pandas

        return pandas.DataFrame(list(self), columns=self.columns).set_index(CASE_COLUMN)

    def failed(self):
        """The rows whose status is not ``ok``."""
        return [row for row in self if row[STATUS_COLUMN] != OK]

    def __repr__(self):
        return "StudyTable(%s, columns=%r)" % (list.__repr__(self), self.columns)

    def __reduce__(self):
        return (StudyTable, (list(self), self.columns))


def _plain(value):
    """A value as the YAML-like Python types an override takes: numpy scalars and arrays become
    numbers and lists, tuples become lists."""
    if isinstance(value, (str, bytes, bool, int, float)) or value is None:
        return value
    if isinstance(value, collections.abc.Mapping):
        return {key: _plain(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(item) for item in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _plain(value.tolist())
    return value


def cases(parameters, mode="grid"):
    """The overrides of every case of a study, in case order: a list of ``{key path: value}``.

    ``grid``: the Cartesian product of the value lists in the order of the dict's keys, the last
    key varying fastest. ``zip``: the i-th case takes the i-th value of every list; the lists must
    have equal lengths.
    """
    if not isinstance(parameters, collections.abc.Mapping):
        raise TypeError("study: the parameters must be a dict of key path -> list of values, got %s"
                        % type(parameters).__name__)
    if not parameters:
        raise ValueError("study: no parameters (a dict of key path -> list of values)")
    keys = list(parameters)
    columns = []
    for key in keys:
        if not isinstance(key, str) or not key:
            raise TypeError("study: a key path must be a non-empty string, got %r" % (key,))
        if key in (CASE_COLUMN, STATUS_COLUMN, MESSAGE_COLUMN):
            raise ValueError("study: %r is a column of the table, not a key path" % key)
        values = parameters[key]
        if isinstance(values, (str, bytes, collections.abc.Mapping)) or not isinstance(
                values, collections.abc.Iterable):
            raise TypeError("study: the values of %r must be a list, got %s"
                            % (key, type(values).__name__))
        values = [_plain(value) for value in values]
        if not values:
            raise ValueError("study: no values for %r" % key)
        columns.append(values)
    if mode == "grid":
        combinations = itertools.product(*columns)
    elif mode == "zip":
        lengths = {key: len(values) for key, values in zip(keys, columns)}
        if len(set(lengths.values())) > 1:
            raise ValueError("study: mode 'zip' needs value lists of equal length, got "
                             + ", ".join("%s: %d" % item for item in lengths.items()))
        combinations = zip(*columns)
    else:
        raise ValueError("study: mode must be 'grid' or 'zip', got %r" % (mode,))
    return [dict(zip(keys, combination)) for combination in combinations]


def _last_line(error):
    """The last line of an exception's traceback: "ZeroDivisionError: division by zero"."""
    return traceback.format_exception_only(type(error), error)[-1].strip()


def _tail(text, lines=3):
    """The last non-empty lines of a process's output, joined by newlines."""
    kept = [line.rstrip() for line in text.splitlines() if line.strip()]
    return "\n".join(kept[-lines:])


class _Children:
    """The case processes running for a local study, to stop them when the study is stopped."""

    def __init__(self):
        self._lock = threading.Lock()
        self._processes = set()
        self.stopping = False

    def add(self, process):
        with self._lock:
            if self.stopping:
                process.kill()
            self._processes.add(process)

    def remove(self, process):
        with self._lock:
            self._processes.discard(process)

    def stop(self):
        """SIGTERM: the run stops after its current step and writes its rows; kill after a
        grace period."""
        with self._lock:
            self.stopping = True
            processes = list(self._processes)
        for process in processes:
            try:
                process.send_signal(signal.SIGTERM)
            except OSError:
                pass
        deadline = time.monotonic() + _STOP_GRACE_SECONDS
        for process in processes:
            try:
                process.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()


def _child_environment():
    """The environment of a case process: this one's, with the directory that holds this flexdyn
    package first on PYTHONPATH, so that the child imports the same package however the parent
    found it."""
    environment = dict(os.environ)
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = environment.get("PYTHONPATH", "")
    environment["PYTHONPATH"] = package_parent + (os.pathsep + path if path else "")
    return environment


def _run_child(spec, case_dir, children):
    """Solves one case in a process of its own: (status, message)."""
    payload = pickle.dumps({"index": spec["index"], "model": spec["model"],
                            "overrides": spec["overrides"], "out": case_dir,
                            "vtk": None if spec["dir"] else False},
                           protocol=pickle.HIGHEST_PROTOCOL)
    process = subprocess.Popen([sys.executable, "-m", "flexdyn._case"], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=_child_environment())
    if children is not None:
        children.add(process)
    timeout = spec["timeout"]
    try:
        stdout, stderr = process.communicate(payload, timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate()
        return FAILED, "timed out after %g s" % timeout
    finally:
        if children is not None:
            children.remove(process)
    stdout = stdout.decode("utf-8", "replace")
    stderr = stderr.decode("utf-8", "replace")
    code = process.returncode

    outcome = None
    for line in reversed(stdout.splitlines()):
        if line.strip():
            try:
                outcome = json.loads(line)
            except ValueError:
                pass
            break
    if code < 0:
        message = "crashed (signal %d)" % -code
        if _tail(stderr, 1):
            message += ": " + _tail(stderr, 1)
        return FAILED, message
    if isinstance(outcome, dict) and outcome.get("status") in (OK, FAILED):
        if outcome["status"] == OK and code == 0:
            return OK, ""
        return FAILED, outcome.get("message") or _tail(stderr) or "exited with status %d" % code
    message = "exited with status %d" % code
    if _tail(stderr):
        message += ": " + _tail(stderr)
    return FAILED, message


def _measure(measure, case_dir):
    """(status, message, dict of measured values or None) of a solved case."""
    from flexdyn.results import Results

    try:
        results = Results.read(case_dir)
    except Exception as error:
        return FAILED, "reading the results: " + _last_line(error), None
    try:
        measured = measure(results)
    except Exception as error:
        return FAILED, "measure: " + _last_line(error), None
    if not isinstance(measured, collections.abc.Mapping):
        return FAILED, "measure: returned %s, not a dict" % type(measured).__name__, None
    bad = [name for name in measured if not isinstance(name, str)]
    if bad:
        return FAILED, "measure: the names must be strings, got %r" % (bad[0],), None
    return OK, "", dict(measured)


def _run_case(spec, measure, children=None):
    """One case, from its process to its measured values: (index, status, message, measured).

    Runs on the machine that runs the study (a thread of the local pool) or on a Dask worker:
    a temporary result directory is made where it runs.
    """
    index = spec["index"]
    temporary = spec["dir"] is None
    try:
        if temporary:
            case_dir = tempfile.mkdtemp(prefix="flexdyn-case-%d-" % index)
        else:
            case_dir = spec["dir"]
            if os.path.isdir(case_dir):
                shutil.rmtree(case_dir)
            os.makedirs(case_dir)
    except OSError as error:
        return index, FAILED, "result directory: " + _last_line(error), None
    try:
        status, message = _run_child(spec, case_dir, children)
        measured = None
        if status == OK and measure is not None:
            status, message, measured = _measure(measure, case_dir)
        return index, status, message, measured
    finally:
        if temporary:
            shutil.rmtree(case_dir, ignore_errors=True)


class _Progress:
    """``study: 5/16 cases done, 1 failed, 12.3 s`` on stderr: rewritten in place on a terminal,
    a line per finished case otherwise."""

    def __init__(self, total, enabled):
        self.total = total
        self.terminal = sys.stderr.isatty()
        self.enabled = self.terminal if enabled is None else bool(enabled)
        self.start = time.monotonic()
        self.done = 0
        self.failed = 0
        self.show()

    def line(self):
        return "study: %d/%d cases done, %d failed, %.1f s" % (
            self.done, self.total, self.failed, time.monotonic() - self.start)

    def show(self):
        if not self.enabled:
            return
        if self.terminal:
            sys.stderr.write("\r" + self.line() + "\033[K")
        elif self.done:
            sys.stderr.write(self.line() + "\n")
        sys.stderr.flush()

    def add(self, status):
        self.done += 1
        self.failed += status != OK
        self.show()

    def close(self):
        if self.enabled and self.terminal:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _run_local(specs, measure, workers, progress):
    outcomes = {}
    children = _Children()
    pool = ThreadPoolExecutor(max_workers=min(workers, len(specs)),
                              thread_name_prefix="flexdyn-study")
    try:
        futures = {pool.submit(_run_case, spec, measure, children): spec["index"]
                   for spec in specs}
        for future in as_completed(futures):
            try:
                outcome = future.result()
            except Exception as error:  # a fault of the study's own code, kept to its case
                outcome = (futures[future], FAILED, _last_line(error), None)
            outcomes[outcome[0]] = outcome
            progress.add(outcome[1])
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        children.stop()
        raise
    finally:
        pool.shutdown(wait=True)
    return outcomes


def _run_dask(specs, measure, client, progress):
    import distributed

    token = uuid.uuid4().hex
    futures = {}
    for spec in specs:
        key = "flexdyn-case-%s-%d" % (token, spec["index"])
        futures[client.submit(_run_case, spec, measure, key=key, pure=False)] = spec["index"]
    outcomes = {}
    try:
        for future in distributed.as_completed(list(futures)):
            try:
                outcome = future.result()
            except Exception as error:  # the task itself failed: its worker died, an import
                outcome = (futures[future], FAILED, "task: " + _last_line(error), None)
            outcomes[outcome[0]] = outcome
            progress.add(outcome[1])
    except BaseException:
        client.cancel(list(futures))
        raise
    finally:
        futures.clear()
    return outcomes


def study(model, parameters, mode="grid", client=None, workers=None, measure=None, out=None,
          progress=None, timeout=None):
    """Runs every case of a parameter study and returns its table (docs/studies.md).

    model: a ``flexdyn.Model``, the path of a model file or a model dictionary.
    parameters: ``{"key.path": [values], ...}``, the key paths of ``Model.set``.
    mode: ``grid`` (every combination, the last key varying fastest) or ``zip`` (the i-th values
        together; lists of equal length).
    client: a ``distributed.Client``: the cases run as tasks on its cluster; else on a pool of
        ``workers`` threads (default: the number of cores), each driving one case process.
    measure: ``measure(results)`` -> dict of values for the table, called with the
        ``flexdyn.results.Results`` of each solved case (where the case ran).
    out: a directory that keeps each case's result files in ``out/case_0000``, ... (on a cluster
        it must be a path the workers see); default: temporary directories, removed after
        measuring.
    progress: a progress line on stderr; default: when stderr is a terminal.
    timeout: seconds a case may run before it is killed and reported failed; default none.

    Returns a ``StudyTable``: a list of dicts, one per case in case order, with the columns
    ``case``, one per key path, ``status`` (``ok`` or ``failed``), ``message`` (why it failed,
    else empty) and one per name that ``measure`` returned (None where a case failed).
    """
    overrides = cases(parameters, mode)
    if client is not None and workers is not None:
        raise ValueError("study: workers sizes the local pool; with a client the cluster's "
                         "workers run the cases")
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError("study: workers must be a positive integer, got %r" % (workers,))
    if timeout is not None and not timeout > 0:
        raise ValueError("study: timeout must be positive seconds, got %r" % (timeout,))
    if measure is not None and not callable(measure):
        raise TypeError("study: measure must be a function of the results")

    import flexdyn

    if isinstance(model, (str, os.PathLike)):
        model = flexdyn.load(os.fspath(model))
    elif isinstance(model, collections.abc.Mapping):
        model = flexdyn.Model.from_dict(dict(model))
    model_bytes = pickle.dumps(model, protocol=pickle.HIGHEST_PROTOCOL)

    width = max(4, len(str(len(overrides) - 1)))
    root = None if out is None else os.path.abspath(os.fspath(out))
    specs = []
    for index, case_overrides in enumerate(overrides):
        case_dir = None if root is None else os.path.join(root, "case_%0*d" % (width, index))
        specs.append({"index": index, "model": model_bytes, "overrides": case_overrides,
                      "dir": case_dir, "timeout": timeout})
    if root is not None:
        os.makedirs(root, exist_ok=True)

    bar = _Progress(len(specs), progress)
    try:
        if client is None:
            outcomes = _run_local(specs, measure, workers, bar)
        else:
            outcomes = _run_dask(specs, measure, client, bar)
    finally:
        bar.close()
    return _table(overrides, outcomes)


def _table(overrides, outcomes):
    """The rows in case order; measured names in the order in which the cases first give them."""
    keys = list(overrides[0])
    reserved = {CASE_COLUMN, STATUS_COLUMN, MESSAGE_COLUMN, *keys}
    names = []
    for index in range(len(overrides)):
        for name in outcomes[index][3] or ():
            if name not in names and name not in reserved:
                names.append(name)
    rows = []
    for index, case_overrides in enumerate(overrides):
        _, status, message, measured = outcomes[index]
        clash = [name for name in measured or () if name in reserved]
        if clash:
            status, message, measured = (
                FAILED, "measure: %r is a column of the study, choose another name" % clash[0],
                None)
        row = {CASE_COLUMN: index}
        row.update(case_overrides)
        row[STATUS_COLUMN] = status
        row[MESSAGE_COLUMN] = message
        for name in names:
            row[name] = None if measured is None else measured.get(name)
        rows.append(row)
    return StudyTable(rows, [CASE_COLUMN, *keys, STATUS_COLUMN, MESSAGE_COLUMN, *names])

