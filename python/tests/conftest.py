"""Shared fixtures: the repository root and the `lie` command line.

The Python package must give the same results as the CLI on the same
inputs, so the tests call the `lie` binary built by cargo: `$LIE_BIN` if
set, else `target/debug/lie` or `target/release/lie` in the repository,
else it is built once with `cargo build --workspace --bins` (the
workspace's features, as `cargo test --workspace` builds it).
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def _lie_binary():
    env = os.environ.get("LIE_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "lie"
        if p.exists():
            return p
    subprocess.run(
        ["cargo", "build", "-q", "--workspace", "--bins"], cwd=ROOT, check=True
    )
    return ROOT / "target" / "debug" / "lie"


@pytest.fixture(scope="session")
def cli():
    """`cli("algebra", "heisenberg")` runs `lie algebra heisenberg --json` and parses it."""
    binary = _lie_binary()

    def run(*args):
        out = subprocess.run(
            [str(binary), *args, "--json"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def examples():
    return EXAMPLES


def assert_json_close(got, want, rtol=1e-12, atol=1e-14, where="$"):
    """`got == want` for JSON-like values, floats to a few ulps: the `lie`
    binary of the tests may be a debug build, the extension is a release
    build, and `powi` and friends may round differently between them."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and set(got) == set(want), where
        for k in want:
            assert_json_close(got[k], want[k], rtol, atol, f"{where}.{k}")
    elif isinstance(want, list):
        assert len(got) == len(want), where
        for i, (a, b) in enumerate(zip(got, want)):
            assert_json_close(a, b, rtol, atol, f"{where}[{i}]")
    elif isinstance(want, float) or isinstance(got, float):
        assert abs(got - want) <= atol + rtol * abs(want), f"{where}: {got} != {want}"
    else:
        assert got == want, where
