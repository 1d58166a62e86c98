"""Shared helpers of the Python tests: the CLI to compare with, and sample poses."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("CABLESTAB_ROOT", Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli():
    """Runs the `cablestab` binary (the dev build `cargo xtask test` makes and passes)."""
    path = Path(os.environ.get("CABLESTAB_CLI", ROOT / "target/debug/cablestab"))
    if not path.exists():
        subprocess.run(["cargo", "build", "-p", "cablestab-cli"], cwd=ROOT, check=True)

    def run(*args, parse_json=False):
        done = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout) if parse_json else done.stdout

    return run


@pytest.fixture(scope="session")
def spiral(cli, tmp_path_factory):
    """(times, poses (N, 9)) of the paper's spiral, 5000 samples, written by `cablestab spiral`."""
    path = tmp_path_factory.mktemp("spiral") / "spiral.csv"
    cli("spiral", "--samples", 5000, "--output", path)
    data = np.genfromtxt(path, delimiter=",", names=True)
    columns = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
    return data["t"], np.column_stack([data[c] for c in columns]), path


def plain(value):
    """Arrays and tuples as lists, recursively (to compare with JSON)."""
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value
