"""Shared fixtures: the CLI to compare with and the repository's studies.

`tests/pytest.rs` (the cargo test) sets HVRS_OPTIMIZE to the `optimize`
binary of the same build; run by hand, set it yourself
(`HVRS_OPTIMIZE=target/release/optimize pytest crates/python/tests`).
HVRS_REQUIRE_PYTHON (set by .ci/run) turns a missing optional tool (pymoo,
pandas) from a skip into a failure.
"""

import json
import os
import signal
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
STUDIES = REPO / "studies"
REQUIRED = bool(os.environ.get("HVRS_REQUIRE_PYTHON"))


def optional(module):
    """Imports `module`, or skips the test without it (fails under HVRS_REQUIRE_PYTHON)."""
    try:
        return __import__(module)
    except ImportError:
        if REQUIRED:
            pytest.fail(f"HVRS_REQUIRE_PYTHON is set but {module} cannot be imported")
        pytest.skip(f"{module} is not installed")


@pytest.fixture(scope="session")
def optimize():
    exe = os.environ.get("HVRS_OPTIMIZE")
    if not exe or not Path(exe).is_file():
        pytest.fail("HVRS_OPTIMIZE must name the optimize binary (tests/pytest.rs sets it)")
    return exe


class Cli:
    """The optimize binary, run on study files in a temporary folder."""

    def __init__(self, exe, folder):
        self.exe = exe
        self.folder = folder

    def write(self, study, name="study.json"):
        path = self.folder / name
        path.write_text(json.dumps(study, indent=1))
        return path

    def run(self, study, *args):
        """The result document of `study` (a dict or a path)."""
        path = study if isinstance(study, Path) else self.write(study)
        out = self.folder / (path.stem + ".out.json")
        p = subprocess.run(
            [self.exe, str(path), "--quiet", "--out", str(out), *args],
            capture_output=True,
            text=True,
        )
        assert p.returncode == 0, p.stderr
        return json.loads(out.read_text())

    def errors(self, study):
        """The CLI's error lines for a bad study (without `error: `), and its exit code."""
        path = study if isinstance(study, Path) else self.write(study)
        p = subprocess.run(
            [self.exe, str(path), "--quiet", "--out", str(self.folder / "never.json")],
            capture_output=True,
            text=True,
        )
        lines = [l.removeprefix("error: ") for l in p.stderr.splitlines() if l.startswith("error: ")]
        return lines, p.returncode


@pytest.fixture
def ctrl_c():
    """Python's own SIGINT handler (KeyboardInterrupt) for the test, whatever
    the process inherited: one started in the background of a shell without
    job control (`cmd &` in a script, some CI runners) ignores SIGINT from
    birth, and Python then leaves it ignored."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.fixture
def cli(optimize, tmp_path):
    return Cli(optimize, tmp_path)


def designs(n, seed=1):
    """n designs spread over the shipped studies' ranges, (n, 5)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    lo = np.array([0.3, 0.5, 0.003, 0.02, 0.1])
    hi = np.array([6.0, 25.0, 0.06, 0.6, 0.6])
    return lo + (hi - lo) * rng.random((n, 5))


def as_study(x):
    """Designs (n, 5) as an evaluate study's `designs`."""
    names = ["delta", "chi", "varsigma", "u_h", "xi"]
    return [dict(zip(names, map(float, row))) for row in x]
