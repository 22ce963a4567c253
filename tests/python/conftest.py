"""Fixtures of the Python API's tests: the sample drop, written once."""
import os
import pathlib
import subprocess

import pytest

import panoprep


@pytest.fixture(scope="session")
def cli():
    """The panoprep program of the same build (PANOPREP_BIN)."""
    path = os.environ.get("PANOPREP_BIN")
    if not path:
        pytest.skip("PANOPREP_BIN is not set (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def sample(tmp_path_factory):
    """The sample plaza at detail 0.05 with 128-wide reference images."""
    d = tmp_path_factory.mktemp("sample")
    dense, simple, layout, manifest = panoprep.write_sample(str(d), detail=0.05, reference_width=128)
    return {"dir": d, "dense": dense, "simple": simple, "layout": layout, "manifest": manifest}


def run_cli(cli, *args):
    """Runs the program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True,
                       env={**os.environ, "PANOPREP_PLAIN_PAGES": "1"})
    return p.returncode, p.stdout, p.stderr


def without_times(x):
    """A report with its timing fields left out (they differ run to run)."""
    if isinstance(x, dict):
        return {k: without_times(v) for k, v in x.items()
                if "second" not in k and "peak_memory" not in k}
    if isinstance(x, list):
        return [without_times(v) for v in x]
    return x


pathlib  # noqa: B018 (imported for the tests' type hints)
