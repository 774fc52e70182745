"""Type stubs of ``hvrs._hvrs``, the compiled half of :mod:`hvrs`.

Units are SI throughout (a metric's unit is in a result's ``"units"``); the
five design variables are dimensionless ratios, in the order of
:data:`VARIABLES`:

- ``delta`` δ = kh/ks, the HVRS spring over the suspension spring;
- ``chi`` χ = ch/cu, the HVRS damper over the tyre damping;
- ``varsigma`` ς = mh/mu, the HVRS mass over the wheel mass;
- ``u_h``, the HVRS stroke over the suspension stroke (the P(H) blend's
  limit Mh = u_h·M; it changes nothing without a blend);
- ``xi`` ξ = cs/(2√(ks·ms)), the shock absorber's damping ratio.
"""

from collections.abc import Mapping, Sequence
from os import PathLike
from typing import Any, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

VARIABLES: list[str]
"""The design variables' names in array order: delta, chi, varsigma, u_h, xi."""

Study = Union[Mapping[str, Any], str, "PathLike[str]"]
"""A study: a dict with a study file's keys, or the path of a study file."""

class StudyError(ValueError):
    """A study, a key or an argument the study format refuses.

    ``str(e)`` is the CLI's message, one line per error (every error of a
    study at once), each naming the field by its JSON path and the value
    given: ``road.speed_kmh: must be finite and positive (got -1.0)``. A study
    read from a file starts each line with the file's path, exactly as the
    CLI's ``error:`` lines do.
    """

    fields: list[str]
    """The fields the errors name, in order (``["road.class", "designs[0].delta"]``)."""

def evaluate(
    designs: Union[npt.ArrayLike, Mapping[str, npt.ArrayLike]],
    *,
    metrics: Optional[Sequence[str]] = None,
    blend: Optional[Literal["velocity", "displacement", "none"]] = "velocity",
    road: Optional[Mapping[str, Any]] = None,
    vehicle: Optional[Mapping[str, Any]] = None,
    spectrum: Optional[Mapping[str, Any]] = None,
    scenarios: Optional[Sequence[Mapping[str, Any]]] = None,
    threads: Optional[int] = None,
) -> dict[str, Any]:
    """Every metric of n designs, as the CLI's ``evaluate`` kind computes them
    (bit for bit), in parallel with the GIL released.

    ``designs``: a float64 array of shape (n, 5), columns in :data:`VARIABLES`
    order, read in place whatever its layout (C or Fortran order, a slice,
    a broadcast, read-only); or a mapping of the five names to arrays of n
    values or single values (a dict, a pandas DataFrame). Anything else is
    converted with ``numpy.asarray(designs, dtype=float64)`` (a copy).

    The keys are an evaluate study file's, with its defaults
    (docs/study-format.md): ``vehicle`` (``ms`` kg, ``mu`` kg, ``ks`` N/m,
    ``ku`` N/m, ``cu`` N·s/m, ``g`` m/s²; default the paper's Table 1),
    ``road`` (``class`` "A"–"H", ``speed_kmh``, ``class_value``,
    ``waviness``; default class D at 60 km/h), ``blend`` (the paper's P(H):
    "velocity", the default, "displacement" or "none"), ``spectrum`` (the
    band the metrics integrate over, the study file's ``model.grid``:
    ``f_min_hz``, ``f_max_hz``, ``points``, ``spacing``; default the paper's
    1000 points from 0.1 to 100 Hz), ``metrics`` (names; default every
    metric; leaving out the ``*_avg`` metrics saves a square root per
    frequency), ``scenarios`` (named cases, a study file's list: the design
    is hardware on the nominal vehicle). ``threads``: worker threads
    (default every core); the numbers do not depend on it.

    Returns a dict with the CLI's sections and fields:

    - ``"traditional"``, ``"hvrs"``, ``"hvrs_linear"``: each a dict of metric
      name to a float64 array of shape (n,), or (n, k) with k scenarios (a
      column per scenario, in their order). ``traditional`` is the 2-DOF car
      with the same shock absorber (only ξ matters); ``hvrs`` the HVRS under
      the blend (the paper's method: with a blend its powers are the
      blend's, not a physical dissipation); ``hvrs_linear`` the unblended
      HVRS, the physical linear model. ``"sections"`` says so in words.
    - ``"failed"``: bool array of the same shape, True where the design could
      not be evaluated (its metrics are NaN); ``"infeasible"``: the reason
      for each, keyed by design index (by (design, scenario) with
      scenarios), in the CLI's words (``designs[3].xi: must be finite and
      positive (got -0.1)``).
    - ``"metrics"`` (names, in result order), ``"units"`` (SI unit by name),
      ``"scenarios"`` (with scenarios: each one's vehicle, road and weight),
      ``"conventions"`` (grid, road PSD, blend and its reference peak M,
      vehicle), ``"evaluations"`` (rows: n·k), ``"kind"`` ("evaluate").

    Raises :class:`StudyError` for a bad key or a designs array of the wrong
    shape, ``KeyboardInterrupt`` on Ctrl-C (within one chunk of 1024 rows).
    """

def run(
    study: Study,
    *,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Runs a study of any kind and returns its result document, the same as
    the CLI writes it (``optimize STUDY.json``): the kind's fields (a front's
    points with their objectives, metrics, verification and verdict in the
    study's model, the linear model and the time domain), ``complete``,
    ``reason`` and ``provenance`` (tool, version, the study text's hash,
    seed, threads, evaluations, wall time in s).

    ``study``: a dict with a study file's keys (its provenance hashes its
    JSON text; relative paths are relative to the working directory) or a
    path (read as the CLI reads it). ``seed`` overrides the study's (as
    ``--seed``), ``threads`` sets the worker threads (as ``--threads``),
    ``progress`` shows the CLI's progress bars on a terminal's stderr.
    Figures and CSV are not written (run the CLI for those).

    The study's warnings are issued as ``UserWarning``. Raises
    :class:`StudyError` for a bad study, ``RuntimeError`` for a failed run,
    and ``KeyboardInterrupt`` on Ctrl-C, whose ``result`` attribute holds
    what the run found so far (``"complete": False``).
    """

def schema() -> dict[str, Any]:
    """The JSON Schema of study files (every kind), as ``optimize schema`` prints it."""

class SearchProblem:
    """A pareto or optimise study's problem, as a peer optimiser sees it
    (:func:`hvrs.pymoo.problem` wraps it for pymoo).

    The free variables are the study's ranges (less any inert one, fixed at
    its range's midpoint); the objectives are minimised in the study's model
    (its blend, spectrum, configuration, and aggregate over its scenarios);
    the constraint rows are g = value / limit − 1, feasible where g ≤ 0,
    each constraint in each model of the study's ``feasible_in`` and each
    scenario. Picklable.
    """

    def __init__(self, study: Study) -> None: ...
    @property
    def kind(self) -> str:
        """"pareto" or "optimise"."""
    @property
    def n_var(self) -> int:
        """Number of free variables."""
    @property
    def n_obj(self) -> int:
        """Number of objectives."""
    @property
    def n_ieq_constr(self) -> int:
        """Number of constraint rows."""
    @property
    def variables(self) -> list[str]:
        """The free variables' names, in column order."""
    @property
    def xl(self) -> list[float]:
        """Lower bounds of the free variables (dimensionless)."""
    @property
    def xu(self) -> list[float]:
        """Upper bounds of the free variables (dimensionless)."""
    @property
    def objectives(self) -> list[str]:
        """The objectives' metric names (SI units), in column order."""
    @property
    def constraints(self) -> list[str]:
        """Each constraint row in words: metric, SI limit, unit, model, scenario."""
    @property
    def limits(self) -> list[dict[str, Any]]:
        """Each constraint row: ``metric``, ``max`` (the SI limit), ``model``
        ("model": the study's, with its blend; "linear": the unblended
        linear model) and ``scenario`` (None without scenarios)."""
    @property
    def inert(self) -> list[str]:
        """Ranged variables no objective or constraint depends on (fixed at the midpoint)."""
    @property
    def conventions(self) -> dict[str, Any]:
        """Grid, road, blend and its M, vehicle, spectrum and configuration."""
    @property
    def reference(self) -> dict[str, Any]:
        """The traditional reference car (ξ = 0.25) relative limits are taken on, with its metrics."""
    def evaluate(
        self, x: npt.ArrayLike, *, threads: Optional[int] = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Objectives F (n, n_obj) and constraint values G (n, n_ieq_constr)
        of the points ``x`` (n, n_var), in parallel with the GIL released; a
        point the model cannot evaluate is +inf in both."""
    def designs(self, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """The five design variables (n, 5) of the points ``x`` (n, n_var), the
        fixed ones filled in, in :data:`VARIABLES` order."""
