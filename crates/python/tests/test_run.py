"""hvrs.run and hvrs.schema against the CLI; study errors in the CLI's words."""

import json
import os
import signal
import subprocess
import threading
import warnings

import pytest

import hvrs
from conftest import STUDIES, designs, as_study


def without_wall_time(doc):
    doc = json.loads(json.dumps(doc))
    doc["provenance"].pop("wall_time_s")
    return doc


def test_a_study_file_runs_as_the_cli_runs_it(cli):
    path = STUDIES / "evaluate.json"
    want = cli.run(path)
    got = hvrs.run(path)
    # The same text: the same hash, seed, threads and evaluations.
    assert without_wall_time(got) == without_wall_time(want)
    assert list(got) == list(want)
    assert got["complete"] is True


def test_a_study_dict_runs_as_the_cli_runs_its_file(cli):
    study = {
        "kind": "pareto",
        "description": "a small front",
        "model": {"blend": "none"},
        "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": 0.01, "u_h": 0.1, "xi": [0.1, 0.6]},
        "objectives": ["power_damper", "accel_rms"],
        "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
        "exploration": {"samples": 256},
        "front": {"points": 6},
        "verify": {"duration_s": 10},
        "seed": 3,
    }
    want = cli.run(study, "--seed", "4")
    got = hvrs.run(study, seed=4)
    for doc in (got, want):
        doc["provenance"].pop("study_fnv1a64")
    assert without_wall_time(got) == without_wall_time(want)
    assert got["provenance"]["seed"] == 4
    # What the CLI's result says in each model is there: the verdicts.
    assert all({"model", "linear", "time_domain"} <= set(p["verdict"]) for p in got["front"])


def test_threads_are_the_provenance_s(cli):
    path = STUDIES / "evaluate.json"
    want = cli.run(path, "--threads", "1")
    got = hvrs.run(path, threads=1)
    assert got["provenance"]["threads"] == 1
    assert without_wall_time(got) == without_wall_time(want)


def test_the_schema_is_the_cli_s(optimize):
    printed = subprocess.run([optimize, "schema"], capture_output=True, text=True, check=True)
    assert hvrs.schema() == json.loads(printed.stdout)


def test_a_bad_study_file_is_the_cli_s_message(cli):
    bad = cli.write(
        {"kind": "evaluate", "road": {"class": "Q"}, "designs": [{"delta": -1, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]},
        "bad.json",
    )
    lines, code = cli.errors(bad)
    assert code == 2 and len(lines) == 2
    with pytest.raises(hvrs.StudyError) as e:
        hvrs.run(bad)
    assert str(e.value).splitlines() == lines
    assert e.value.fields == ["road.class", "designs[0].delta"]


def test_a_bad_study_dict_names_the_field_without_a_file():
    with pytest.raises(hvrs.StudyError) as e:
        hvrs.run({"kind": "sweep", "zzz": 1})
    assert str(e.value).startswith("zzz: unknown field `zzz`, expected one of `kind`, `description`, `plots`")
    with pytest.raises(hvrs.StudyError, match="kind: unknown study kind; one of reproduce, evaluate"):
        hvrs.run({"kind": "evaluat"})
    with pytest.raises(hvrs.StudyError, match=r"designs\[0\]\.xi: must be a finite number"):
        hvrs.run({"kind": "evaluate", "designs": [{"delta": 1, "chi": 1, "varsigma": 0.01, "u_h": 0.1, "xi": float("inf")}]})
    with pytest.raises(hvrs.StudyError, match="cannot read"):
        hvrs.run(STUDIES / "no-such-study.json")
    with pytest.raises(hvrs.StudyError, match="a study must be a dict"):
        hvrs.run(["kind", "evaluate"])


def test_numpy_values_in_a_dict_are_plain_numbers(cli):
    import numpy as np

    x = designs(3)
    study = {"kind": "evaluate", "road": {"speed_kmh": np.int64(80)}, "designs": [dict(zip(hvrs.VARIABLES, row)) for row in x]}
    got = hvrs.run(study)
    want = cli.run({"kind": "evaluate", "road": {"speed_kmh": 80}, "designs": as_study(x)})
    assert got["results"] == want["results"]


def test_the_cli_s_warnings_are_python_warnings():
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        hvrs.run(STUDIES / "evaluate.json", seed=5)
    assert any("seed has no effect: evaluate studies draw no random numbers" in str(x.message) for x in w)


def test_ctrl_c_stops_a_run_and_keeps_what_it_found(ctrl_c):
    study = {
        "kind": "sweep",
        "sweep": {"method": "sobol", "samples": 200_000},
        "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05], "u_h": [0.05, 0.5], "xi": [0.1, 0.6]},
    }
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hvrs.run(study)
    doc = e.value.result
    assert doc["complete"] is False
    assert doc["reason"].startswith("interrupted by Ctrl-C (SIGINT)")
