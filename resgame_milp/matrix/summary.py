"""λ̂_G for a person: a summary of the structure, and the spreadsheet form.

The matrix has (|E| + 1)² entries, but its content is small (docs/theory.md, F6): column 0 (how
many components each attack size can force) and one staircase per level t, D_t(a) + 1 = the
restorations the defender needs against the worst a-edge attack to reach λ̂ ≥ t + 1. The summary
prints those as runs, which is the whole matrix in a readable form.

>>> from resgame_milp.matrix import lambda_hat_matrix
>>> print(summary(lambda_hat_matrix("paper-fig1", use_cache=False)))  # doctest: +NORMALIZE_WHITESPACE
graph paper-fig1: n = 4, |E| = 5, λ = 2, method = enumerate, exact
fewest attacked edges that leave k components (column 0): k = 2: 2, 3: 4, 4: 5
restorations the defender needs against the worst attack of m^A edges:
  to reconnect (λ̂ ≥ 1): m^A 0–1: 0; 2–3: 1; 4: 2; 5: 3
  to reach λ̂ ≥ 2: m^A 0: 0; 1: 1; 2: 2; 3: 3; 4–5: 4
every entry is exact
"""

from __future__ import annotations

import io

import numpy as np

from .result import OPTIMAL, LambdaHatMatrix

#: Matrices with at most this many edges print in full by default (the widest cells then fit
#: a 120-column terminal); larger ones print the summary (``--full`` for the table).
FULL_TABLE_MAX_EDGES = 30


def _runs(values: list[str]) -> str:
    """'m^A 0–1: x; 2: y; ...' for a list indexed by m^A."""
    out = []
    start = 0
    for a in range(1, len(values) + 1):
        if a == len(values) or values[a] != values[start]:
            span = f"{start}" if a - 1 == start else f"{start}–{a - 1}"
            out.append(f"{span}: {values[start]}")
            start = a
    return "m^A " + "; ".join(out)


def _wrap(text: str, indent: str, sep: str = "; ", width: int = 110) -> str:
    lines, line = [], indent
    for part in text.split(sep):
        piece = part if line.strip() == "" else sep + part
        if len(line) + len(piece) > width and line.strip():
            lines.append(line + sep.rstrip())
            line = indent + "    " + part
        else:
            line += piece
    lines.append(line)
    return "\n".join(lines)


def staircase_bounds(mat: LambdaHatMatrix, t: int) -> tuple[np.ndarray, np.ndarray]:
    """Proven bounds on D_t(a) + 1 per held row (from the entries' bounds: d surely has λ̂ ≤ t
    where upper ≤ t, possibly where lower ≤ t; D_t is nondecreasing in d's sense by F4)."""
    lo = np.zeros(mat.rows, dtype=np.int64)
    hi = np.zeros(mat.rows, dtype=np.int64)
    for a in range(mat.rows):
        sure = np.flatnonzero(mat.upper[a, : a + 1] <= t)
        maybe = np.flatnonzero(mat.lower[a, : a + 1] <= t)
        lo[a] = int(sure.max()) + 1 if sure.size else 0
        hi[a] = int(maybe.max()) + 1 if maybe.size else 0
    return lo, hi


def staircase(mat: LambdaHatMatrix, t: int) -> list[str]:
    """D_t(a) + 1 per held row as text, ``lo..hi`` where it is only bounded."""
    lo, hi = staircase_bounds(mat, t)
    return [str(x) if x == y else f"{x}..{y}" for x, y in zip(lo.tolist(), hi.tolist(), strict=True)]


def summary(mat: LambdaHatMatrix) -> str:
    """The structure of λ̂_G in a few lines (module docstring)."""
    net = mat.network
    # λ = λ̂(0, 0); a run stopped before λ was known holds it as an interval
    lam_lo, lam = int(mat.lower[0, 0]), int(mat.upper[0, 0])
    lam_text = str(lam) if lam_lo == lam else f"{lam_lo}..{lam} (not settled)"
    state = "exact" if mat.rows_exact else "not exact"
    trunc = "" if mat.is_complete else f", rows m^A = 0..{mat.max_attack} only (truncated)"
    lines = [f"graph {net.name}: n = {net.n}, |E| = {net.m}, λ = {lam_text}, method = {mat.method}, {state}{trunc}"]
    if mat.protected:  # the attacker's edges are the others: rows stop at |E| − |P|
        from ..graphs import pair_text

        shown = ", ".join(pair_text(u, v) for u, v in net.edge_labels(mat.protected))
        lines.append(f"protected (unjammable) links: {shown}; attacks of at most |E| - |P| = {mat.attackable} links")
    col = [int(v) if s == OPTIMAL else None for v, s in zip(mat.lower[:, 0], mat.status[:, 0], strict=True)]
    cuts = []
    k = 2
    for a, v in enumerate(col):
        if v is None:
            break
        while v < 0 and 1 - v >= k:
            cuts.append(f"{k}: {a}")
            k += 1
    if cuts:
        cuts[0] = "k = " + cuts[0]
        lines.append(_wrap("fewest attacked edges that leave k components (column 0): " + ", ".join(cuts), "", ", "))
    lines.append("restorations the defender needs against the worst attack of m^A edges:")
    names = ["to reconnect (λ̂ ≥ 1)"] + [f"to reach λ̂ ≥ {t + 1}" for t in range(1, lam)]
    for t, name in enumerate(names):
        lines.append(_wrap(f"{name}: " + _runs(staircase(mat, t)), "  "))
    tri = np.tril(np.ones((mat.rows, mat.rows), dtype=bool))
    bad = (mat.status != OPTIMAL) & tri
    if bad.any():
        a_idx, _ = np.nonzero(bad)
        why = ", ".join(sorted(set(mat.status[bad].tolist())))
        lines.append(
            f"{int(bad.sum())} entries are not exact (proven bounds only; status {why}), in rows m^A = "
            f"{int(a_idx.min())}..{int(a_idx.max())}"
        )
    else:
        lines.append("every entry is exact")
    if mat.rows > FULL_TABLE_MAX_EDGES + 1:
        lines.append("the full matrix: --full (table), --format csv or --format json")
    return "\n".join(lines)


def csv_text(mat: LambdaHatMatrix) -> str:
    """The spreadsheet form: a header row, m^A in the first column, one column per m^D, empty
    cells above the diagonal, exact entries as integers and bounded ones as ``lo..hi``."""
    buf = io.StringIO()
    buf.write("m_attack," + ",".join(f"m_recover={d}" for d in range(mat.rows)) + "\n")
    for a in range(mat.rows):
        cells = []
        for d in range(mat.rows):
            if d > a:
                cells.append("")
            elif mat.status[a, d] == OPTIMAL:
                cells.append(str(int(mat.lower[a, d])))
            else:
                cells.append(f"{int(mat.lower[a, d])}..{int(mat.upper[a, d])}")
        buf.write(f"{a}," + ",".join(cells) + "\n")
    return buf.getvalue()
