"""hvrs: quarter-car suspensions with and without an HVRS (Song, Dong & Gu,
Sustainability 2024, 16, 4208) from Python.

The numbers are the ``optimize`` tool's, computed by the same Rust code:

- :func:`evaluate`: arrays of designs in, a dict of arrays out (the CLI's
  ``evaluate`` kind: the traditional suspension, the HVRS under the paper's
  P(H) blend, and the unblended HVRS, the physical linear model);
- :func:`run`: any study (a dict or a path), its result document as the CLI
  writes it;
- :func:`schema`: the JSON Schema of study files;
- :mod:`hvrs.pymoo`: a pareto or optimise study's problem as a pymoo
  ``Problem`` (needs pymoo).

Bad input raises :class:`StudyError` (a ``ValueError``) with the CLI's
message and field path. Work runs with the GIL released, in parallel;
Ctrl-C raises ``KeyboardInterrupt``.
"""

from ._hvrs import VARIABLES, SearchProblem, StudyError, __version__, evaluate, run, schema

__all__ = [
    "VARIABLES",
    "SearchProblem",
    "StudyError",
    "__version__",
    "evaluate",
    "run",
    "schema",
]
