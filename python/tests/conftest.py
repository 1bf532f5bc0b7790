"""Shared fixtures: the repository root and the `qzs-cont` binary the Python results are compared
with (QZS_CONT_BIN, else the workspace's release build)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs `qzs-cont ARGS...` and returns the completed process (stdout, stderr, returncode)."""
    binary = pathlib.Path(os.environ.get("QZS_CONT_BIN", ROOT / "target" / "release" / "qzs-cont"))
    if not binary.is_file():
        pytest.fail(
            f"{binary} not found: build it with `cargo build --release -p qzs-cli` "
            "or set QZS_CONT_BIN to a qzs-cont binary"
        )

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(binary), *args], capture_output=True, text=True, cwd=ROOT)

    return run
