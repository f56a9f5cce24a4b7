"""The result files of a flexdyn run as numpy arrays (docs/python.md, "Results").

Pure Python and numpy: this module does not need the compiled solver, so that tools reading a
result directory (tools/flexdyn-plot) work without a build.

Every table is a numpy structured array whose field names are the columns of the CSV file's
header (MODEL_FORMAT.md, "Results"): the id columns (``node``, ``element``, ``joint``) hold
text (numpy str), every other column float64. The numbers are parsed by Python's float(),
which rounds correctly, so every value is the very double whose shortest text the file holds.
"""

import csv
import difflib
import io
import json
import pathlib

import numpy as np

__all__ = ["Results", "read_results", "read_table", "TABLE_FILES", "ID_COLUMNS"]

# Attribute name: result file, in the order of MODEL_FORMAT.md.
TABLE_FILES = {
    "nodes": "nodes.csv",
    "elements": "elements.csv",
    "reactions": "reactions.csv",
    "energy": "energy.csv",
    "joints": "joints.csv",
    "modes": "modes.csv",
    "mode_shapes": "mode_shapes.csv",
}
# Columns that hold ids (text) rather than numbers.
ID_COLUMNS = ("node", "element", "joint")
SUMMARY_FILE = "summary.json"


def _read_table_fast(path, text):
    """The table by numpy's C parser when the text needs no care (no quoted field, every row
    as wide as the header); None otherwise. numpy parses every number to the double nearest
    its text, as float() does (a test compares the bits)."""
    if '"' in text:
        return None
    header, _, body = text.partition("\n")
    columns = header.split(",")
    rows = body.count("\n") + (0 if body.endswith("\n") or not body else 1)
    if rows == 0 or len(set(columns)) != len(columns) or not all(columns):
        return None
    if body.count(",") != (len(columns) - 1) * rows or "\n\n" in body or "\r" in body:
        return None
    ids = [i for i, c in enumerate(columns) if c in ID_COLUMNS]
    numbers = [i for i, c in enumerate(columns) if c not in ID_COLUMNS]
    try:
        values = {}
        if numbers:
            data = np.loadtxt(
                io.StringIO(body), delimiter=",", usecols=numbers, dtype=np.float64, ndmin=2
            )
            for k, i in enumerate(numbers):
                values[columns[i]] = data[:, k]
        if ids:
            lines = body.splitlines()
            for i in ids:  # unquoted text: the field between its commas
                values[columns[i]] = np.array([line.split(",", i + 1)[i] for line in lines])
    except ValueError:
        return None  # the careful reader names the line
    if any(len(v) != rows for v in values.values()):
        return None
    table = np.empty(rows, dtype=[(c, values[c].dtype) for c in columns])
    for c in columns:
        table[c] = values[c]
    return table


def read_table(path):
    """One result CSV file as a numpy structured array (fields named by the header).

    Fields may be double-quoted (ids with commas or quotes, as the writer quotes them). Raises
    ValueError naming the file and line for a row of the wrong length or a field that is not
    a number in a number column; OSError when the file cannot be read.
    """
    path = pathlib.Path(path)
    with open(path, newline="", encoding="utf-8") as f:
        text = f.read()
    fast = _read_table_fast(path, text)
    if fast is not None:
        return fast
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        try:
            columns = next(reader)
        except StopIteration:
            raise ValueError(f"{path}: empty file, expected a header row") from None
        rows = [row for row in reader if row]
    width = len(columns)
    if len(set(columns)) != width or not all(columns):
        raise ValueError(f"{path}:1: header with empty or repeated column names: {columns}")
    for number, row in enumerate(rows, start=2):
        if len(row) != width:
            raise ValueError(f"{path}:{number}: {len(row)} fields, the header has {width}")
    fields = list(zip(*rows)) if rows else [() for _ in columns]
    values = []
    for column, field in zip(columns, fields):
        if column in ID_COLUMNS:
            values.append(np.array(field, dtype=str) if field else np.zeros(0, dtype="U1"))
            continue
        try:
            values.append(np.array([float(text) for text in field], dtype=np.float64))
        except ValueError:
            for number, text in enumerate(field, start=2):
                try:
                    float(text)
                except ValueError:
                    raise ValueError(
                        f"{path}:{number}: column '{column}': '{text}' is not a number"
                    ) from None
            raise
    table = np.empty(len(rows), dtype=[(c, v.dtype) for c, v in zip(columns, values)])
    for column, value in zip(columns, values):
        table[column] = value
    return table


class Results:
    """The results of one run: the tables of its directory and its summary.

    Attributes ``nodes``, ``elements``, ``reactions``, ``energy``, ``joints``, ``modes`` and
    ``mode_shapes`` are structured arrays, or None when the run wrote no such file; ``tables``
    maps the names of the present ones to them. ``summary`` is summary.json as a dict,
    ``dir`` the directory (a pathlib.Path) or None when the files were not kept.
    """

    def __init__(self, tables=None, summary=None, dir=None):
        tables = dict(tables or {})
        unknown = set(tables) - set(TABLE_FILES)
        if unknown:
            raise ValueError(f"unknown result tables {sorted(unknown)}; known: {list(TABLE_FILES)}")
        for name in TABLE_FILES:
            setattr(self, name, tables.get(name))
        self.summary = dict(summary or {})
        self.dir = pathlib.Path(dir) if dir is not None else None

    @classmethod
    def read(cls, dir):
        """Reads the result files of a directory (those present) and summary.json.

        FileNotFoundError when the directory holds none of the result files.
        """
        dir = pathlib.Path(dir)
        tables = {}
        for name, file in TABLE_FILES.items():
            if (dir / file).is_file():
                tables[name] = read_table(dir / file)
        summary = {}
        if (dir / SUMMARY_FILE).is_file():
            with open(dir / SUMMARY_FILE, encoding="utf-8") as f:
                summary = json.load(f)
        if not tables and not summary:
            raise FileNotFoundError(f"{dir}: no result files (nodes.csv, summary.json, ...)")
        return cls(tables, summary, dir)

    @property
    def tables(self):
        """The present tables by name, in the order of TABLE_FILES."""
        present = ((name, getattr(self, name)) for name in TABLE_FILES)
        return {name: table for name, table in present if table is not None}

    @property
    def ok(self):
        """True when summary.json says the run succeeded."""
        return self.summary.get("status") == "ok"

    @property
    def message(self):
        """summary.json's message (the reason of a failure), '' when there is none."""
        return self.summary.get("message", "")

    def _rows(self, table_name, column, id):
        table = getattr(self, table_name)
        file = TABLE_FILES[table_name]
        if table is None:
            raise KeyError(f"no {file} in these results")
        key = str(id)
        selected = table[table[column] == key]
        if len(selected) == 0:
            ids = list(dict.fromkeys(table[column].tolist()))
            close = difflib.get_close_matches(key, ids, n=5, cutoff=0.5)
            hint = f"; close: {', '.join(map(repr, close))}" if close else ""
            if not ids:
                hint = f"; {file} has no rows"
            elif not close:
                shown = ", ".join(map(repr, ids[:8])) + (", ..." if len(ids) > 8 else "")
                hint = f"; ids: {shown}"
            raise KeyError(f"no {column} {key!r} in {file}{hint}")
        return selected

    def node(self, id):
        """The rows of nodes.csv for one node (int or str id), in time order."""
        return self._rows("nodes", "node", id)

    def element(self, id):
        """The rows of elements.csv for one element."""
        return self._rows("elements", "element", id)

    def joint(self, id):
        """The rows of joints.csv for one joint."""
        return self._rows("joints", "joint", id)

    def reaction(self, id):
        """The rows of reactions.csv for one supported or driven node."""
        return self._rows("reactions", "node", id)

    def to_pandas(self):
        """The present tables as pandas DataFrames, by name (ImportError without pandas)."""
        try:
            import pandas
        except ImportError as error:
            raise ImportError(
                "Results.to_pandas needs pandas (Debian: apt-get install python3-pandas); "
                "the tables themselves are numpy arrays: results.tables"
            ) from error
        return {name: pandas.DataFrame(table) for name, table in self.tables.items()}

    def __repr__(self):
        parts = [f"{name}: {len(table)} rows" for name, table in self.tables.items()]
        status = self.summary.get("status", "no summary")
        where = f" in {str(self.dir)!r}" if self.dir is not None else ""
        return f"<flexdyn.Results {status}{where}: {', '.join(parts) or 'no tables'}>"


def read_results(dir):
    """The results of a run's directory (Results.read)."""
    return Results.read(dir)
