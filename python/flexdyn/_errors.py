"""The exceptions of the flexdyn module (docs/python.md, "Errors").

Pure Python: the compiled module raises ModelError through this class, and results from other
processes (flexdyn.study) carry these exceptions across pickling.
"""

__all__ = ["ModelError", "SolverError", "Interrupted"]


class ModelError(ValueError):
    """Bad input: a model the reader rejects, an override that selects nothing or is not valid.

    ``messages`` holds every diagnostic, each as the command line prints it: FILE:LINE:COL for
    text of a model file, the key path for a dictionary's entries and for overrides.
    ``str(error)`` is the messages joined by newlines.
    """

    def __init__(self, messages):
        if isinstance(messages, str):
            messages = [messages]
        self.messages = list(messages)
        super().__init__("\n".join(self.messages))

    def __reduce__(self):
        return (type(self), (self.messages,))


class SolverError(RuntimeError):
    """A run that did not finish: the solver failed (exit_status 1) or it was interrupted.

    ``exit_status`` is the command line's exit code for the same run, ``message`` the reason
    (summary.json's message) and ``results`` the Results of the rows written until then.
    """

    def __init__(self, message, exit_status=1, results=None):
        self.message = message
        self.exit_status = exit_status
        self.results = results
        super().__init__(message)

    def __reduce__(self):
        return (type(self), (self.message, self.exit_status, self.results))


class Interrupted(SolverError, KeyboardInterrupt):
    """A run stopped by Ctrl-C (SIGINT) or SIGTERM: exit_status 130, the rows so far kept.

    Both a SolverError and a KeyboardInterrupt, so that ``except KeyboardInterrupt`` stops a
    script as Ctrl-C always does, and ``except flexdyn.SolverError`` sees the partial results.
    """

    def __init__(self, message, exit_status=130, results=None):
        super().__init__(message, exit_status, results)
