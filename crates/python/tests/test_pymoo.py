"""hvrs.pymoo: a study's problem in pymoo, NSGA-II on it, its points confirmed by the CLI."""

import pickle

import numpy as np
import pytest

import hvrs
from conftest import STUDIES, as_study, optional


@pytest.fixture(scope="module")
def pm():
    optional("pymoo")
    import hvrs.pymoo

    return hvrs.pymoo


def test_the_problem_is_the_study_s(pm):
    p = pm.problem(STUDIES / "shock-absorber.json")
    # u_h is fixed: four free variables; blend none, so the study model is
    # the linear one and its rows are held once.
    assert p.var_names == ["delta", "chi", "varsigma", "xi"]
    assert (p.n_var, p.n_obj, p.n_ieq_constr) == (4, 2, 3)
    assert p.xl.tolist() == [0.3, 0.5, 0.002, 0.1] and p.xu.tolist() == [5.0, 20.0, 0.05, 0.6]
    assert p.obj_names == ["power_damper", "accel_rms"]
    assert [l["metric"] for l in p.search.limits] == ["dyn_load_rms", "deflection_rms", "hvrs_stroke_rms"]
    assert p.search.limits[2]["max"] == 0.00629
    assert p.search.conventions["blend"] == "none"
    # The paper's study holds its rows in both models.
    q = pm.problem(STUDIES / "pareto.json")
    assert [l["model"] for l in q.search.limits] == ["model", "model", "linear", "linear"]


def test_pickled_it_is_the_same_problem(pm):
    p = pm.problem(STUDIES / "shock-absorber.json")
    q = pickle.loads(pickle.dumps(p))
    x = np.array([[1.0, 5.0, 0.01, 0.3], [2.0, 10.0, 0.02, 0.4]])
    assert np.array_equal(q.evaluate(x, return_as_dictionary=True)["F"], p.evaluate(x, return_as_dictionary=True)["F"])


def test_nsga2_s_points_are_what_the_cli_computes(pm, cli):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    path = STUDIES / "shock-absorber.json"
    problem = pm.problem(path)
    res = minimize(problem, NSGA2(pop_size=40), ("n_gen", 25), seed=1, verbose=False)
    assert res.X is not None and len(res.X) >= 5
    x = np.atleast_2d(res.X)
    f = np.atleast_2d(res.F)
    g = np.atleast_2d(res.G)
    assert (g <= 0).all(), "NSGA-II's front holds every constraint"
    d = problem.designs(x)
    assert np.array_equal(d[:, 3], np.full(len(d), 0.1)), "u_h is the study's fixed value"
    import json

    study = json.loads(path.read_text())
    doc = cli.run({"kind": "evaluate", "road": study["road"], "model": study["model"], "designs": as_study(d)})
    rows = doc["results"]
    # The objectives in the study's model (blend none: the HVRS as is).
    cli_f = np.array([[r["hvrs"][m] for m in problem.obj_names] for r in rows])
    assert np.array_equal(cli_f, f)
    # Every constraint row, g = value / limit - 1, from the CLI's numbers.
    section = {"model": "hvrs", "linear": "hvrs_linear"}
    cli_g = np.array(
        [[r[section[l["model"]]][l["metric"]] / l["max"] - 1 for l in problem.search.limits] for r in rows]
    )
    assert np.allclose(cli_g, g, rtol=0, atol=1e-12)
    assert (cli_g <= 0).all(), "the CLI confirms every point feasible"
    # The limits relative to the traditional reference are the CLI's reference.
    ref = hvrs.run({**study, "exploration": {"samples": 1}, "front": {"points": 3}, "verify": False, "refinement": {"budget": 1}})
    limits = {l["metric"]: l["max"] for l in problem.search.limits}
    assert limits["dyn_load_rms"] == 1.05 * ref["reference"]["metrics"]["dyn_load_rms"]


def test_a_study_that_is_not_a_search_is_refused(pm):
    with pytest.raises(hvrs.StudyError, match="kind: a search problem comes from a pareto or optimise study"):
        pm.problem(STUDIES / "evaluate.json")
    with pytest.raises(hvrs.StudyError) as e:
        hvrs.SearchProblem(np.zeros(3)).evaluate(np.zeros((2, 1)))
    assert e.value.fields == ["(top level)"]
