"""A pareto or optimise study's problem as a pymoo ``Problem``.

    import hvrs.pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    res = minimize(hvrs.pymoo.problem("studies/shock-absorber.json"), NSGA2(pop_size=100), ("n_gen", 100))

pymoo is an optional dependency (``pip install pymoo``); importing this
module without it raises ``ImportError`` saying so.
"""

import numpy as np

try:
    from pymoo.core.problem import Problem
except ImportError as e:  # pragma: no cover - depends on the machine
    raise ImportError("hvrs.pymoo needs pymoo: pip install pymoo") from e

from ._hvrs import SearchProblem

__all__ = ["StudyProblem", "problem"]


class StudyProblem(Problem):
    """The study's problem, vectorised: ``_evaluate`` fills ``F`` (n, n_obj),
    the objectives in the study's model (with its blend and aggregates over
    its scenarios), and ``G`` (n, n_ieq_constr), each constraint row as
    ``metric / limit - 1``, feasible where ``G <= 0``: every constraint in
    every model of the study's ``feasible_in`` (the blended model and the
    physical linear one by default) and every scenario. A point the model
    cannot evaluate is +inf in F and G.

    ``search`` is the :class:`hvrs.SearchProblem` behind it (variable and
    constraint names, conventions, the traditional reference);
    ``designs(X)`` gives the five design variables of points X, ready for
    :func:`hvrs.evaluate` or an evaluate study.
    """

    def __init__(self, study, *, threads=None):
        search = study if isinstance(study, SearchProblem) else SearchProblem(study)
        self.search = search
        self.threads = threads
        self.var_names = search.variables
        self.obj_names = search.objectives
        self.constr_names = search.constraints
        super().__init__(
            n_var=search.n_var,
            n_obj=search.n_obj,
            n_ieq_constr=search.n_ieq_constr,
            xl=np.array(search.xl, dtype=float),
            xu=np.array(search.xu, dtype=float),
            vtype=float,
        )

    def _evaluate(self, x, out, *args, **kwargs):
        f, g = self.search.evaluate(x, threads=self.threads)
        out["F"] = f
        if self.n_ieq_constr:
            out["G"] = g

    def designs(self, x):
        """The five design variables (n, 5) of points ``x`` (n, n_var)."""
        return self.search.designs(x)


def problem(study, *, threads=None):
    """The pymoo ``Problem`` of a pareto or optimise study (a dict or a path);
    ``threads`` workers per batch (default: every core)."""
    return StudyProblem(study, threads=threads)
