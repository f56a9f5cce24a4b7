"""Shared machinery of tools/verification_report: running flexdyn on generated models, reading
its result files, formatting numbers and saving figures reproducibly.

Everything written into the report must be a deterministic function of flexdyn's result files
(no wall-clock times, dates or host names), so that regenerating the report on a fresh clone
gives the committed text and figures byte for byte (`tools/verification_report --check`).
"""

import concurrent.futures
import csv
import json
import math
import os
import subprocess


class CaseFailure(Exception):
    """A verification run did not finish with exit code 0."""


class Result:
    """The output directory of one `flexdyn run`, with cached, typed views of its files."""

    def __init__(self, name, directory):
        self.name = name
        self.dir = directory
        self._cache = {}

    def summary(self):
        if "summary" not in self._cache:
            with open(os.path.join(self.dir, "summary.json")) as f:
                self._cache["summary"] = json.load(f)
        return self._cache["summary"]

    def table(self, file_stem):
        """Rows of FILE_STEM.csv as dicts; every column but `node`, `element` and `joint` as
        float."""
        if file_stem not in self._cache:
            rows = []
            with open(os.path.join(self.dir, file_stem + ".csv"), newline="") as f:
                for row in csv.DictReader(f):
                    rows.append({k: (v if k in ("node", "element", "joint") else float(v))
                                 for k, v in row.items()})
            self._cache[file_stem] = rows
        return self._cache[file_stem]

    def nodes(self):
        return self.table("nodes")

    def elements(self):
        return self.table("elements")

    def energy(self):
        return self.table("energy")

    def reactions(self):
        return self.table("reactions")

    def times(self):
        """Output times (load factors of a static run) in file order, without repetition."""
        seen, out = set(), []
        for r in self.nodes():
            if r["time"] not in seen:
                seen.add(r["time"])
                out.append(r["time"])
        return out

    def history(self, node):
        """Rows of one node, in time order."""
        rows = [r for r in self.nodes() if r["node"] == node]
        if not rows:
            raise CaseFailure(f"{self.name}: no rows of node '{node}' in nodes.csv")
        return rows

    def at(self, time, node, tolerance=1e-12):
        """The row of NODE at the output time nearest TIME (within TOLERANCE)."""
        best = min(self.history(node), key=lambda r: abs(r["time"] - time))
        if abs(best["time"] - time) > tolerance * max(1.0, abs(time)):
            raise CaseFailure(f"{self.name}: no output of node '{node}' at t = {time!r}")
        return best

    def position(self, time, node):
        r = self.at(time, node)
        return (r["x"], r["y"], r["z"])

    def stat(self, key):
        return self.summary()[key]


class Context:
    """Runs models in a scratch directory and places figures under the report directory."""

    def __init__(self, flexdyn, repo, work, out, jobs=2):
        self.flexdyn = flexdyn   # path of the flexdyn program
        self.repo = repo         # repository root (examples/, tests/verification/models*/)
        self.work = work         # scratch directory: NAME.yaml and NAME/ per run
        self.out = out           # report directory: verification.md, figures/verification/
        self.jobs = jobs
        self.log = []            # (name, status line) of every run, for --verbose

    def write_model(self, name, text):
        path = os.path.join(self.work, name + ".yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def _run_one(self, name, text, expect_ok):
        path = self.write_model(name, text)
        out_dir = os.path.join(self.work, name)
        proc = subprocess.run([self.flexdyn, "run", path, "--out", out_dir, "--quiet"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if expect_ok and proc.returncode != 0:
            raise CaseFailure(f"{name}: flexdyn exited with {proc.returncode}: "
                              f"{proc.stderr.strip()}")
        result = Result(name, out_dir)
        result.returncode = proc.returncode
        result.stderr = proc.stderr
        return result

    def run(self, name, text, expect_ok=True):
        """Writes the model TEXT as NAME.yaml, runs it, returns its Result."""
        return self._run_one(name, text, expect_ok)

    def run_all(self, models, expect_ok=True):
        """Runs {name: text} side by side (self.jobs processes); returns {name: Result}."""
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs) as pool:
            futures = {name: pool.submit(self._run_one, name, text, expect_ok)
                       for name, text in models.items()}
            return {name: f.result() for name, f in futures.items()}

    def read_repo_file(self, relative):
        with open(os.path.join(self.repo, relative)) as f:
            return f.read()

    def figure(self, stem):
        """(file path to save to, markdown link target) of figure STEM.png."""
        directory = os.path.join(self.out, "figures", "verification")
        os.makedirs(directory, exist_ok=True)
        return os.path.join(directory, stem + ".png"), f"figures/verification/{stem}.png"


# ------------------------------------------------------------------------------------------------
# Figures: fixed size and resolution, no time stamp or version in the PNG, default style.

def pyplot():
    """matplotlib.pyplot on the Agg backend with the default style (no user matplotlibrc)."""
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcdefaults()
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path):
    """Writes FIG as PNG at 100 dpi without metadata that changes between runs."""
    fig.savefig(path, dpi=100, metadata={"Software": None})
    import matplotlib.pyplot as plt
    plt.close(fig)


# ------------------------------------------------------------------------------------------------
# Numbers

def norm(v):
    return math.sqrt(sum(x * x for x in v))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def distance(a, b):
    return norm(sub(a, b))


def vec(v, digits=4):
    """(x, y, z) with DIGITS decimals."""
    return "(" + ", ".join(f"{x:.{digits}f}" for x in v) + ")"


def sci(x, digits=1):
    """x in scientific notation, e.g. 2.7e-16."""
    return f"{x:.{digits}e}"


def pct(x, digits=2):
    """A ratio as a percentage, e.g. 0.0057 -> '0.57 %'."""
    return f"{100 * x:.{digits}f} %"


def table(header, rows):
    """A markdown table: HEADER a list of column titles, ROWS lists of cell texts."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def rotation_angle(row):
    """Rotation angle 2 atan2(|q_vector|, |q0|) of a nodes.csv row, in [0, pi]."""
    return 2 * math.atan2(norm((row["q1"], row["q2"], row["q3"])), abs(row["q0"]))


def rotation_matrix(row):
    """Rotation matrix (rows) of the Euler parameters of a nodes.csv row."""
    q0, q1, q2, q3 = row["q0"], row["q1"], row["q2"], row["q3"]
    return ((q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)),
            (2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)),
            (2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3))


def mat_vec(m, v):
    return tuple(sum(m[i][j] * v[j] for j in range(3)) for i in range(3))


def observed_order(coarse, medium, fine, ratio=2.0):
    """Order p from three solutions on meshes refined by RATIO: |m - c| / |f - m| = ratio^p."""
    return math.log(distance(medium, coarse) / distance(fine, medium)) / math.log(ratio)
