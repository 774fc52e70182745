"""hvrs.evaluate against the CLI's evaluate kind, input layouts, failures, errors."""

import os
import signal
import threading
import time
import tracemalloc

import numpy as np
import pytest

import hvrs
from conftest import as_study, designs, optional

SECTIONS = ("traditional", "hvrs", "hvrs_linear")


def cli_arrays(doc, metrics, k=1):
    """The CLI's rows as arrays like hvrs.evaluate's ((n,) or (n, k))."""
    rows = doc["results"]
    out = {}
    for s in SECTIONS:
        out[s] = {}
        for m in metrics:
            v = np.array([r[s][m] if s in r else np.nan for r in rows], dtype=float)
            out[s][m] = v if k == 1 else v.reshape(-1, k)
    return out


def assert_same(got, want, metrics):
    for s in SECTIONS:
        for m in metrics:
            a, b = got[s][m], want[s][m]
            assert a.shape == b.shape, (s, m)
            # The same code computes both: bit for bit.
            same = (a == b) | (np.isnan(a) & np.isnan(b))
            rel = np.nanmax(np.abs(a - b) / np.abs(b)) if not same.all() else 0.0
            assert same.all(), f"{s}.{m}: largest relative difference {rel}"


def test_every_metric_is_the_cli_s_bit_for_bit(cli):
    x = designs(300)
    doc = cli.run({"kind": "evaluate", "designs": as_study(x)})
    got = hvrs.evaluate(x)
    assert got["metrics"] == doc["metrics"] and got["units"] == doc["units"]
    assert got["conventions"] == doc["conventions"]
    assert got["evaluations"] == doc["evaluations"] == 300
    assert not got["failed"].any() and got["infeasible"] == {}
    assert_same(got, cli_arrays(doc, doc["metrics"]), doc["metrics"])


def test_the_keys_are_the_study_file_s(cli):
    x = designs(40, seed=2)
    keys = {
        "vehicle": {"ms": 2100.0, "cu": 0.0},
        "road": {"class": "C", "speed_kmh": 90, "waviness": [2.0, 2.5]},
        "metrics": ["accel_wk_rms", "power_hvrs", "dyn_load_avg"],
    }
    doc = cli.run(
        {
            "kind": "evaluate",
            "designs": as_study(x),
            "model": {"blend": "displacement", "grid": {"f_min_hz": 0.5, "f_max_hz": 50, "points": 300, "spacing": "log"}},
            **keys,
        }
    )
    got = hvrs.evaluate(
        x,
        blend="displacement",
        spectrum={"f_min_hz": 0.5, "f_max_hz": 50, "points": 300, "spacing": "log"},
        **keys,
    )
    assert got["metrics"] == doc["metrics"] == ["power_hvrs", "accel_wk_rms", "dyn_load_avg"]
    assert got["conventions"] == doc["conventions"]
    assert_same(got, cli_arrays(doc, doc["metrics"]), doc["metrics"])


def test_scenarios_are_columns_in_the_cli_s_order(cli):
    x = designs(25, seed=3)
    scenarios = [
        {"name": "nominal"},
        {"name": "laden", "vehicle": {"ms": 2800}},
        {"name": "rough", "road": {"class": "E", "speed_kmh": 40}},
    ]
    doc = cli.run({"kind": "evaluate", "designs": as_study(x), "scenarios": scenarios})
    got = hvrs.evaluate(x, scenarios=scenarios)
    assert got["scenarios"] == doc["scenarios"]
    assert got["failed"].shape == (25, 3)
    assert [r["scenario"] for r in doc["results"][:3]] == ["nominal", "laden", "rough"]
    assert_same(got, cli_arrays(doc, doc["metrics"], k=3), doc["metrics"])


def test_every_layout_reads_the_same_numbers():
    x = designs(64, seed=4)
    want = hvrs.evaluate(x, metrics=["power_total", "accel_rms"])
    wide = np.zeros((64, 9))
    wide[:, 2:7] = x
    doubled = np.repeat(x, 2, axis=0)
    frozen = x.copy()
    frozen.setflags(write=False)
    layouts = {
        "C": np.ascontiguousarray(x),
        "F": np.asfortranarray(x),
        "columns of a wider array": wide[:, 2:7],
        "every other row": doubled[::2],
        "transposed": np.ascontiguousarray(x.T).T,
        "read-only": frozen,
        "list of lists": x.tolist(),
        "dict of arrays": dict(zip(hvrs.VARIABLES, x.T)),
        "dict of lists": {k: list(v) for k, v in zip(hvrs.VARIABLES, x.T)},
    }
    for name, layout in layouts.items():
        got = hvrs.evaluate(layout, metrics=["power_total", "accel_rms"])
        for s in SECTIONS:
            for m in ("power_total", "accel_rms"):
                assert np.array_equal(got[s][m], want[s][m]), (name, s, m)
    # Another dtype is converted (a copy): float32's values, as float64.
    x32 = x.astype(np.float32)
    got = hvrs.evaluate(x32, metrics=["power_total"])
    assert np.array_equal(got["hvrs"]["power_total"], hvrs.evaluate(x32.astype(float), metrics=["power_total"])["hvrs"]["power_total"])


def test_a_dict_broadcasts_one_value_and_a_dataframe_is_a_dict():
    x = designs(10, seed=5)
    x[:, 1] = 5.0
    want = hvrs.evaluate(x, metrics=["power_damper"])
    cols = dict(zip(hvrs.VARIABLES, x.T))
    cols["chi"] = 5.0
    got = hvrs.evaluate(cols, metrics=["power_damper"])
    assert np.array_equal(got["hvrs"]["power_damper"], want["hvrs"]["power_damper"])
    pd = optional("pandas")
    frame = pd.DataFrame(x, columns=hvrs.VARIABLES)
    frame["label"] = "x"
    got = hvrs.evaluate(frame, metrics=["power_damper"])
    assert np.array_equal(got["hvrs"]["power_damper"], want["hvrs"]["power_damper"])


def test_a_float64_array_is_read_in_place():
    # 200 000 designs as one row broadcast (stride 0, read-only, 8 MB if
    # copied): numpy reports its allocations to tracemalloc, so a copy of
    # the input would show; the results (Rust's) do not.
    row = np.array([1.5, 5.0, 0.01, 0.1, 0.25])
    x = np.broadcast_to(row, (200_000, 5))
    assert not x.flags.c_contiguous or x.strides[0] == 0
    tracemalloc.start()
    got = hvrs.evaluate(x, metrics=["power_total"])
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert got["hvrs"]["power_total"].shape == (200_000,)
    assert peak < 1_000_000, f"{peak} bytes allocated by numpy: the designs were copied"
    assert np.all(got["hvrs"]["power_total"] == got["hvrs"]["power_total"][0])


def test_a_design_the_cli_refuses_is_nan_and_says_why_in_the_cli_s_words(cli):
    x = designs(5, seed=6)
    x[1, 2] = -0.01
    x[3, 4] = 1e6
    x[4, 0] = np.nan
    got = hvrs.evaluate(x, metrics=["power_total"])
    assert got["failed"].tolist() == [False, True, False, True, True]
    assert np.isnan(got["hvrs_linear"]["power_total"][[1, 3, 4]]).all()
    assert np.isfinite(got["hvrs_linear"]["power_total"][[0, 2]]).all()
    assert sorted(got["infeasible"]) == [1, 3, 4]
    assert got["infeasible"][4] == "designs[4].delta: must be finite and positive (got NaN)"
    # The CLI refuses the same designs (a study can hold no NaN) in the same words.
    lines, code = cli.errors({"kind": "evaluate", "designs": as_study(x[:4])})
    assert code == 2
    assert [l.split(": ", 1)[1] for l in lines] == [got["infeasible"][1], got["infeasible"][3]]


def test_threads_change_nothing():
    x = designs(500, seed=7)
    one = hvrs.evaluate(x, threads=1)
    every = hvrs.evaluate(x)
    for s in SECTIONS:
        for m in one["metrics"]:
            assert np.array_equal(one[s][m], every[s][m])


def test_no_designs_is_empty_arrays():
    got = hvrs.evaluate(np.zeros((0, 5)))
    assert got["hvrs"]["power_total"].shape == (0,)
    assert got["evaluations"] == 0


@pytest.mark.parametrize(
    "kwargs, fields, words",
    [
        ({"road": {"class": "Z", "speed_kmh": -1}}, ["road.class", "road.speed_kmh"], "ISO 8608 class"),
        ({"metrics": ["power_totl"]}, ["metrics[0]"], "unknown metric; one of power_total"),
        ({"vehicle": {"mass": 1}}, ["vehicle.mass"], "unknown field `mass`, expected one of `ms`"),
        ({"blend": "paper"}, ["blend"], "unknown variant `paper`"),
        ({"spectrum": {"points": 1}}, ["spectrum.points"], "needs at least 2 points"),
        ({"road": {"speed_kmh": float("nan")}}, ["road.speed_kmh"], "must be a finite number"),
        ({"scenarios": [{"name": "a"}, {"name": "a"}]}, ["scenarios[1].name"], "names must be unique"),
        ({"threads": 0}, ["threads"], "must be at least 1"),
    ],
)
def test_bad_keys_are_study_errors_naming_the_field(kwargs, fields, words):
    with pytest.raises(hvrs.StudyError) as e:
        hvrs.evaluate(designs(2), **kwargs)
    assert isinstance(e.value, ValueError)
    assert e.value.fields == fields
    assert words in str(e.value)
    assert " at line " not in str(e.value)


@pytest.mark.parametrize(
    "bad, field",
    [
        (np.zeros((3, 4)), "designs"),
        (np.zeros(5), "designs"),
        ("designs", "designs"),
        ({"delta": [1.0], "chi": [1.0]}, "designs.varsigma"),
        ({**dict(zip(hvrs.VARIABLES, np.ones((5, 3)))), "xi": np.ones(2)}, "designs.xi"),
    ],
)
def test_bad_designs_are_study_errors(bad, field):
    with pytest.raises(hvrs.StudyError) as e:
        hvrs.evaluate(bad)
    assert e.value.fields == [field], str(e.value)


def test_ctrl_c_raises_keyboard_interrupt_promptly(ctrl_c):
    x = np.broadcast_to(np.array([1.5, 5.0, 0.01, 0.1, 0.25]), (3_000_000, 5))
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hvrs.evaluate(x, metrics=["power_total"])
    took = time.perf_counter() - started
    # 3e6 designs take about 15 s on two cores; a chunk, milliseconds.
    assert took < 3.0, took
