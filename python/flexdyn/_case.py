"""One case of a parameter study, in a process of its own (docs/studies.md, "Isolation").

Run as ``python -m flexdyn._case`` by :func:`flexdyn.study`. It reads a pickled dictionary on
stdin::

    {"index": 3,                       # the case's position in the study
     "model": b"...",                  # pickle.dumps(flexdyn.Model): its YAML text and source
     "overrides": {"key.path": value}, # applied with Model.update, validated
     "out": "/tmp/.../case_0003",      # the result directory
     "vtk": False}                     # False: no ParaView files (temporary directories)

applies the overrides, runs the model into ``out`` and writes one JSON object on its standard
output, ``{"status": "ok" | "failed", "message": "..."}``; anything the solver prints goes to
its standard error. Exit status: 0 solved, 1 the solver failed, 2 the model or an override was
rejected (or the case could not be read). A process that writes no outcome (killed by a signal,
out of memory, a crash in the solver) is reported by the parent from its exit status and
standard error.

Test hook: when the environment variable FLEXDYN_CASE_CRASH_TEST holds this case's index, the
process calls os.abort() before solving (without writing a core file), so that the tests can
check that a crashing case is a failed row and not a lost study. Nothing else reads it.
"""

import json
import os
import pickle
import sys
import traceback

EXIT_OK = 0
EXIT_SOLVER_FAILED = 1
EXIT_BAD_INPUT = 2

CRASH_TEST_VARIABLE = "FLEXDYN_CASE_CRASH_TEST"


def _last_line(error):
    """The last line of an exception's traceback: "TypeError: ..."."""
    return traceback.format_exception_only(type(error), error)[-1].strip()


def _solve(case):
    """Returns (exit status, message) for one case."""
    import flexdyn

    try:
        model = pickle.loads(case["model"])
        model.update(case["overrides"])
    except flexdyn.ModelError as error:
        return EXIT_BAD_INPUT, str(error).strip()
    except Exception as error:  # a value the binding cannot convert, a broken pickle
        traceback.print_exc()
        return EXIT_BAD_INPUT, _last_line(error)

    if os.environ.get(CRASH_TEST_VARIABLE, "") == str(case["index"]):
        import resource

        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # no core file from a test
        sys.stderr.flush()
        os.abort()

    try:
        # a temporary case directory gets no ParaView files (vtk False); else as the model says
        vtk = False if case.get("vtk") is False else None
        # one thread per case: the study runs cases side by side, one per core (same bits
        # whatever the count, docs/performance.md "Threads")
        flexdyn.run(model, out=case["out"], quiet=True, vtk=vtk, threads=1)
    except flexdyn.SolverError as error:
        return EXIT_SOLVER_FAILED, str(error).strip()
    except flexdyn.ModelError as error:
        return EXIT_BAD_INPUT, str(error).strip()
    except Exception as error:
        traceback.print_exc()
        return EXIT_SOLVER_FAILED, _last_line(error)
    return EXIT_OK, ""


def main():
    # The outcome goes to the real standard output; everything else printed from here on
    # (Python or the solver's C++ code) lands on standard error.
    outcome = os.fdopen(os.dup(sys.stdout.fileno()), "w")
    sys.stdout.flush()
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())

    try:
        case = pickle.load(sys.stdin.buffer)
    except Exception as error:
        code, message = EXIT_BAD_INPUT, "cannot read the case: " + _last_line(error)
    else:
        code, message = _solve(case)

    json.dump({"status": "ok" if code == EXIT_OK else "failed", "message": message}, outcome)
    outcome.write("\n")
    outcome.close()
    return code


if __name__ == "__main__":
    sys.exit(main())
