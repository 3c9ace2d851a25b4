"""Shared fixtures: the `exoforge` CLI binary built in the same target dir, a temporary catalog
for the CLI and the package alike, and a structural comparison to 1e-12."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, List

import pytest

REPO = Path(__file__).resolve().parents[3]
DATA = REPO / "data"


def _cli_binary() -> Path:
    if os.environ.get("EXOFORGE_BIN"):
        return Path(os.environ["EXOFORGE_BIN"])
    targets = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    targets.append(REPO / "target")
    for t in targets:
        for profile in ("release", "debug"):
            b = t / profile / "exoforge"
            if b.is_file():
                return b
    found = shutil.which("exoforge")
    if found:
        return Path(found)
    pytest.exit("no exoforge binary: build it (cargo build --release -p exoforge-cli) or set EXOFORGE_BIN")


BIN = _cli_binary()


@pytest.fixture(scope="session", autouse=True)
def catalog(tmp_path_factory) -> Path:
    """A fresh catalog file (created from the bundled rows on first use) for the whole run: the
    CLI gets it as EXOFORGE_CATALOG, and so does the package (the same environment variable)."""
    path = tmp_path_factory.mktemp("catalog") / "catalog.sqlite"
    os.environ["EXOFORGE_CATALOG"] = str(path)
    os.environ.pop("EXOFORGE_CATALOG_BUSY_TIMEOUT_MS", None)
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """`exoforge ARGS` with the test catalog."""
    env = dict(os.environ)
    return subprocess.run(
        [str(BIN), *args], capture_output=True, text=True, env=env, cwd=str(REPO), timeout=600
    )


def cli_json(*args: str) -> Any:
    """The CLI's `--format json` output, parsed."""
    p = run_cli(*args, "--format", "json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def cli_error(*args: str) -> str:
    """The message the CLI prints for bad input (exit code 2), without its `error: `."""
    p = run_cli(*args)
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    line = p.stderr.strip()
    assert line.startswith("error: "), line
    return line[len("error: "):]


def assert_same(got: Any, want: Any, path: str = "$", tol: float = 1e-12) -> None:
    """Structural equality: the same keys, lengths and strings; numbers within `tol` relative
    (absolute below 1); NaN and null both mean "no number"."""
    if isinstance(want, dict):
        assert isinstance(got, dict), f"{path}: {type(got)} is not a dict"
        assert list(got) == list(want), f"{path}: keys {list(got)} != {list(want)}"
        for k in want:
            assert_same(got[k], want[k], f"{path}.{k}", tol)
    elif isinstance(want, (list, tuple)):
        assert isinstance(got, (list, tuple)), f"{path}: {type(got)} is not a list"
        assert len(got) == len(want), f"{path}: length {len(got)} != {len(want)}"
        for i, (g, w) in enumerate(zip(got, want)):
            assert_same(g, w, f"{path}[{i}]", tol)
    elif isinstance(want, bool) or isinstance(got, bool):
        assert got == want, f"{path}: {got!r} != {want!r}"
    elif isinstance(want, (int, float)) or isinstance(got, (int, float)):
        g = _number(got)
        w = _number(want)
        if g is None or w is None:
            assert g is None and w is None, f"{path}: {got!r} != {want!r}"
        else:
            assert abs(g - w) <= tol * max(1.0, abs(w)), f"{path}: {g!r} != {w!r}"
    else:
        assert got == want, f"{path}: {got!r} != {want!r}"


def _number(v: Any):
    if v is None:
        return None
    f = float(v)
    return None if math.isnan(f) else f


def column(rows: List[dict], name: str) -> List[Any]:
    """One column of JSON rows."""
    return [r[name] for r in rows]
