"""Helpers for the hardening tests: run the CLI, check the one-line contract, snapshot trees."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from resgame_milp.cli import main


def run(argv: list[str], capsys) -> tuple[int, str, str]:
    """main() in this process (fast); SystemExit from argparse counts as its code."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = int(exc.code)
    out = capsys.readouterr()
    return code, out.out, out.err


def run_process(argv: list[str], **kw: Any) -> subprocess.CompletedProcess:
    """The real command in a child process (signals, pipes, file descriptors)."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    env.update(kw.pop("env", {}))
    return subprocess.run(
        [sys.executable, "-m", "resgame_milp.cli", *argv], capture_output=True, text=True, env=env, **kw
    )


def assert_one_line_error(code: int, out: str, err: str, match: str | None = None, status: int = 2) -> None:
    """The contract: the status, one line on stderr naming the problem, no traceback, stdout empty."""
    assert code == status, (code, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("resgame: error:"), err
    if match is not None:
        assert match in lines[0], (match, lines[0])
    assert out == "", out


def strict_json(text: str) -> Any:
    """json.loads that refuses NaN and Infinity (RFC 8259 JSON only)."""

    def bad(name: str) -> Any:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=bad)


def snapshot(root: Path) -> dict[str, Any]:
    """Every entry under ``root``: type, mode and, for files, size and content hash."""
    out: dict[str, Any] = {}
    if not root.exists():
        return out
    for dirpath, dirnames, filenames in os.walk(root):
        for name in sorted(dirnames + filenames):
            p = Path(dirpath) / name
            st = os.lstat(p)
            entry: Any = (st.st_mode,)
            if p.is_file() and not p.is_symlink():
                entry += (st.st_size, hashlib.sha256(p.read_bytes()).hexdigest())
            elif p.is_symlink():
                entry += (os.readlink(p),)
            out[str(p.relative_to(root))] = entry
    return out
