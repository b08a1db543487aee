"""Shared fixtures of the Python module's tests (run by CTest, which sets
PYTHONPATH to the built package, FLS3D_BINARY and FLS3D_SOURCE_DIR)."""
import os
import subprocess

import numpy as np
import pytest

import fls3d

SOURCE_DIR = os.environ.get(
    "FLS3D_SOURCE_DIR",
    os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
SAMPLE = os.path.join(SOURCE_DIR, "datasets", "sample")


def run_cli(*args, check=True):
    """Runs the fls3d command; returns the CompletedProcess (text)."""
    binary = os.environ["FLS3D_BINARY"]
    result = subprocess.run([binary, *map(str, args)], capture_output=True,
                            text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"fls3d {args} failed: {result.stderr}")
    return result


def cli_error(result):
    """The message of a failed command, without the 'fls3d CMD: error: '."""
    assert result.returncode != 0
    line = result.stderr.strip().splitlines()[-1]
    return line.split(": error: ", 1)[1]


@pytest.fixture(scope="session")
def sample():
    return fls3d.read_sequence(SAMPLE)


@pytest.fixture(scope="session")
def triplet(sample):
    return sample.triplet(0)


@pytest.fixture(scope="session")
def cli_solution(tmp_path_factory, sample):
    """`fls3d solve` of the sample's first triplet: (elevation, report)."""
    out = tmp_path_factory.mktemp("solve")
    target = sample.triplets[0][0]
    run_cli("solve", "--dataset", SAMPLE, "--frame", target, "--output", out,
            "--threads", 2)
    return np.load(out / f"{target}.elevation.npy"), out
