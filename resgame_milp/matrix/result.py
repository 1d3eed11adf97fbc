"""The result type shared by every λ̂_G engine, and its validator.

λ̂_G(m^A, m^D) (eq. (lam)) is stored as the paper prints it: a lower-triangular integer matrix,
row m^A, column m^D, zeros above the diagonal. A matrix may be *truncated*: it then holds the
rows m^A = 0..K only (``max_attack = K``, arrays of shape (K+1) × (K+1)); rows above K are not
computed, never shown as exact and never used as if they were.

Every entry carries a status. ``"optimal"`` entries are exact (``lower == upper``) and have a
witness; anything else (``"time_limit"``, ``"interrupted"``) carries proven bounds
``lower <= λ̂_G(a, d) <= upper`` and is never presented as exact. Witnesses are stored compactly
(:mod:`.witnesses`); ``attack``, ``recovery`` and the ``joint_*`` attributes read them per entry.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..connectivity import lambda_hat_within
from ..errors import InputError
from ..graphs import Network
from .witnesses import WitnessBuilder, WitnessTable, WitnessView

Witness = tuple[int, ...]
OPTIMAL = "optimal"
#: JSON witness forms of ``resgame matrix --witnesses``.
WITNESS_FORMS = ("compact", "full", "none")
#: The "format" and "version" keys of a matrix document (documents written before compact
#: witnesses carry neither and are still read).
FORMAT = "resgame-matrix"
VERSION = 2


#: A rate −λ̂_G(m,0)/m counts as below β^A only when g(m) < β^A m (1 − RATE_MARGIN): near-ties pay.
RATE_MARGIN = 1e-9


def _reach(floor: np.ndarray, held: int, reach: int, m: np.ndarray) -> np.ndarray:
    """max{k : floor[k] ≤ m} − 1 for each m: how many components beyond the first m edges can
    leave, from lower bounds floor[k] ≤ λ_k (F2). Row ``held`` leaves at most reach + 1
    components, so λ_k > held for every k ≥ reach + 2 (a k with λ_k ≤ held would be reached by
    that row): ``floor`` is raised there first (in place)."""
    first = max(2, reach + 2)
    floor[first:] = np.maximum(floor[first:], held + 1)
    return np.searchsorted(floor, m, side="right") - 2


def _pendant_gain(net: Network, held: int, reach: int, m: np.ndarray) -> np.ndarray:
    """Upper bounds on the components minus one that m edges can leave, from the pendant
    reduction (docs/theory.md, "Reductions: pendant vertices"): with p peeled edges,
    α_0(τ) = τ for τ ≤ p and p + α_0^C(τ − p) beyond, so m ≥ p edges leave at most
    p + k*_C(m − p) − 1 components more than one, k*_C from lower bounds on the core's k-way cuts.
    ``reach`` bounds what row ``held`` reaches (α_0(τ) > held for τ > reach). Without leaves: n − 1."""
    from .milp.graphops import EdgeGraph
    from .milp.kcut_bounds import kcut_floor
    from .milp.reductions import peel_leaves

    peel = peel_leaves(net)
    p = len(peel.peeled)
    if p == 0:
        return np.full(m.shape, net.n - 1, dtype=np.int64)
    if peel.core is None:  # a tree: every edge is peeled, m edges leave at most m + 1 components
        return np.minimum(m, net.n - 1)
    core = EdgeGraph(peel.core)
    floor = kcut_floor(core, core.edge_connectivity())
    # on the core everything is shifted by the p peeled edges: α_0^C(σ) = α_0(σ + p) − p
    beyond = _reach(floor, held - p, reach - p, np.maximum(m - p, 0))
    return np.where(m <= p, m, p + np.minimum(beyond, peel.core.n - 1))


@dataclass(frozen=True)
class LambdaHatMatrix:
    """λ̂_G with per-entry bounds, status and witnesses.

    Attributes
    ----------
    network : Network
        The canonical graph; edge indices in witnesses refer to ``network.edges``.
    lower, upper : ndarray of int, shape (K+1, K+1), K = max_attack (|E| unless truncated)
        Proven bounds per entry; equal where the entry is exact.
    status : ndarray of str, same shape
        ``"optimal"`` or the reason the entry is not exact; ``""`` above the diagonal.
    witnesses : WitnessTable
        An attack set E^A with |E^A| = a attaining λ̂_G(a, d) (the min in eq. (lam)) and the
        defender's best recovery E^D ⊆ E^A, |E^D| = d, for it (``witness(a, d)``).
    joint : WitnessTable or None; joint_values : ndarray or None
        For the simulation: an attack attaining the column-0 value λ̂_G(a, 0) that, among those,
        leaves the defender the least, its best recovery, and the λ̂ it yields (``joint_value[a,
        d] > λ̂_G(a, d)`` is where the count-based game of the paper and the edge-level game
        differ). Only the enumeration engine finds them.
    method : str
        The engine that produced it.
    stats : dict
        Solve statistics (time, subproblems, ...).
    protected : tuple of int
        Edges the attacker cannot jam (``harden --protect``; docs/theory.md, "Protected edges").
        Attacks are subsets of the other edges, so the complete matrix has |E| − |P| + 1 rows.
    """

    network: Network
    lower: np.ndarray
    upper: np.ndarray
    status: np.ndarray
    witnesses: WitnessTable
    joint: WitnessTable | None = None
    joint_values: np.ndarray | None = None
    method: str = "enumerate"
    stats: Mapping[str, Any] = field(default_factory=dict)
    protected: tuple[int, ...] = ()

    @property
    def attackable(self) -> int:
        """|E| − |P|: the largest attack there is (every edge unless some are protected)."""
        return self.network.m - len(self.protected)

    @property
    def size(self) -> int:
        """|E| of the graph (the full matrix has |E| + 1 rows)."""
        return self.network.m

    @property
    def rows(self) -> int:
        """Rows held: max_attack + 1."""
        return int(self.lower.shape[0])

    @property
    def max_attack(self) -> int:
        """K: the largest m^A whose row is computed (|E| unless truncated)."""
        return self.rows - 1

    @property
    def is_complete(self) -> bool:
        """Every row m^A = 0..|E| − |P| is held."""
        return self.rows == self.attackable + 1

    def _tri(self) -> np.ndarray:
        return np.tril(np.ones((self.rows, self.rows), dtype=bool))

    @property
    def rows_exact(self) -> bool:
        """Every held entry is proven optimal."""
        return bool(np.all(self.status[self._tri()] == OPTIMAL))

    @property
    def is_exact(self) -> bool:
        """The whole matrix is held and proven optimal."""
        return self.is_complete and self.rows_exact

    @property
    def values(self) -> np.ndarray:
        """The exact matrix (raises if it is truncated or any entry is only bounded)."""
        if not self.is_complete:
            raise InputError(
                f"λ̂_G is truncated to rows m^A <= {self.max_attack} of {self.attackable}; this needs the whole matrix "
                "(rerun without --max-attack)"
            )
        return self.values_up_to(self.max_attack)

    def values_up_to(self, k: int) -> np.ndarray:
        """Rows m^A = 0..k, exact (raises if any of those entries is only bounded)."""
        if k > self.max_attack:
            raise InputError(f"rows up to m^A = {k} are needed, but this matrix holds rows up to {self.max_attack}")
        tri = np.tril(np.ones((k + 1, k + 1), dtype=bool))
        st = self.status[: k + 1, : k + 1]
        if not np.all(st[tri] == OPTIMAL):
            bad = int(np.sum((st != OPTIMAL) & tri))
            why = set(st[tri].tolist()) - {OPTIMAL}
            advice = []
            if why & {"time_limit", "interrupted"}:
                advice.append(
                    "rerun with a longer --time-limit or none (finished work is resumed from the cache, unless --no-cache)"
                )
            if "size_limit" in why:
                advice.append(
                    "column 0's partition MILP is too large to build on this graph (more node pairs than "
                    "EngineOptions.kcut_max_pairs), so those entries stay proven intervals; a smaller K may be exact"
                )
            if "not_proven" in why:
                advice.append("the solver ended without proving optimality")
            raise InputError(
                f"λ̂_G is not exact: {bad} entries carry only bounds (see .lower/.upper/.status); " + "; ".join(advice)
            )
        return self.lower[: k + 1, : k + 1].copy()

    def truncated(self, k: int) -> LambdaHatMatrix:
        """The rows m^A = 0..k of this matrix (k ≤ max_attack)."""
        if k >= self.max_attack:
            return self
        r = k + 1

        def cut(t: WitnessTable | None) -> WitnessTable | None:
            if t is None:
                return None
            return WitnessTable(
                t.m, t.attack_sets, t.recovery_sets, t.attack_ref[:r, :r], t.recovery_ref[:r, :r], t.protected
            )

        return LambdaHatMatrix(
            network=self.network,
            lower=self.lower[:r, :r],
            upper=self.upper[:r, :r],
            status=self.status[:r, :r],
            witnesses=cut(self.witnesses),  # type: ignore[arg-type]
            joint=cut(self.joint),
            joint_values=None if self.joint_values is None else self.joint_values[:r, :r],
            method=self.method,
            stats={**self.stats, "max_attack": k},
            protected=self.protected,
        )

    def attack_gain_bound(self) -> np.ndarray:
        """g[m] ≥ −λ̂_G(m, 0) for every attack size m = 0..attackable (docs/theory.md, "Truncated
        matrices and the game"): from the held rows (their proven bounds), and beyond them from
        lower bounds on the minimum k-way cuts λ_k, since −λ̂_G(m, 0) = k*(m) − 1 with
        k*(m) = max{k : λ_k ≤ m} (F2). Attacks on a protected graph can only do less."""
        return self._gain.copy()

    @functools.cached_property
    def _gain(self) -> np.ndarray:
        # computed once per matrix: every game of a simulation checks its tail with it
        top = self.attackable
        held = min(self.max_attack, top)
        g = np.empty(top + 1, dtype=np.int64)
        g[: held + 1] = -self.lower[: held + 1, 0]
        if held < top:
            from .milp.graphops import EdgeGraph
            from .milp.kcut_bounds import kcut_floor

            net = self.network
            # row 0 is λ̂(0, 0) = λ; its lower bound (λ itself unless a deadline came first) keeps
            # both uses below valid: m − λ_lo ≥ m − λ, and kcut_floor needs λ_2 = λ ≥ λ_lo
            lam = int(self.lower[0, 0])
            floor = kcut_floor(EdgeGraph(net), lam)
            m = np.arange(held + 1, top + 1)
            beyond = _reach(floor, held, int(g[held]), m)  # k*(m) − 1 from the held column and floor
            # m < λ leaves G connected with λ(G − A) ≥ λ − m (F1); beyond, k*(m) − 1 components
            tail = np.where(m < lam, m - lam, np.minimum(beyond, net.n - 1))
            g[held + 1 :] = np.minimum(tail, _pendant_gain(net, held, int(g[held]), m))
        return g

    def game_rows(self, beta_attack: float) -> int:
        """The fewest rows 0..K a game with attacker cost β^A needs: every attack of more than K
        edges has a negative rate −λ̂_G(m, 0) − β^A m, proven by :meth:`attack_gain_bound`
        (docs/theory.md, "Truncated matrices and the game"); at least 1 (a game needs M ≥ 1)."""
        g = self.attack_gain_bound().astype(float)
        m = np.arange(g.size, dtype=float)
        # near-ties count as paying: the rate must be negative beyond doubt
        pays = np.flatnonzero(g[1:] >= float(beta_attack) * m[1:] * (1 - RATE_MARGIN)) + 1
        return int(max(1, pays.max() if pays.size else 0))

    def game_values(self, beta_attack: float) -> np.ndarray:
        """The exact rows a game with attacker cost β^A needs: all of them, or for a truncated
        matrix rows 0..K when :meth:`game_rows` shows that no attack of more than K edges can
        pay; otherwise an InputError naming the K that is needed. (Each game also checks that
        its energies keep those attacks clear of the tie tolerance: :meth:`check_game_tail`.)"""
        if self.is_complete:
            return self.values
        need = self.game_rows(beta_attack)
        if self.max_attack < need:
            raise InputError(
                f"this λ̂_G holds rows m^A <= {self.max_attack}, but with β^A = {beta_attack:g} an attack of up to "
                f"{need} edges can pay (proven bounds on how many components m edges can leave; docs/theory.md, "
                f'"Truncated matrices and the game"): the game needs --max-attack {need}'
                + (" (the whole matrix)" if need == self.attackable else "")
            )
        return self.values_up_to(self.max_attack)

    def check_game_tail(
        self, attacker: Any, energy_attack: float, gamma_defend: float, attacker_utility: float
    ) -> None:
        """For a game solved on the held rows 0..K of a truncated matrix: raise an InputError
        unless every attack of more than K edges is worse than the equilibrium's U^A beyond the
        tie tolerance, so that the whole game has the same equilibrium (docs/theory.md,
        "Truncated matrices and the game"). Such an attack's utility is at most
        (g(m) − β^A m)·δ^A, and every duration a game considers is at least min(Δ^A(m), γ^D)."""
        if self.is_complete:
            return
        from ..game.instance import TOL

        b, r = float(attacker.beta), float(attacker.rho)
        margin = self.tail_margin(b, b, r, float(energy_attack), float(gamma_defend))
        close = margin <= 4 * TOL * (1 + abs(float(attacker_utility)))
        if close.any():
            raise InputError(
                f"at these energies an attack of {self.max_attack + 1 + int(np.argmax(close))} edges comes within "
                f"the tie tolerance of the equilibrium found on rows m^A <= {self.max_attack}: the game needs the "
                "whole matrix (rerun without --max-attack)"
            )

    def tail_margin(
        self, beta_lo: float, beta_hi: float, rho_lo: float, energy_lo: float, gamma_defend_lo: float
    ) -> np.ndarray:
        """A lower bound on (β^A m − g(m))·min(Δ^A(m), γ^D) for each attack size m = K + 1..top
        left out of the held rows, at every β^A in [beta_lo, beta_hi] with ρ^A ≥ rho_lo, an
        energy E^A ≥ energy_lo and γ^D ≥ gamma_defend_lo: Δ^A(m) = E^A/(β^A m − ρ^A) ≥
        E_lo/(β_hi m − ρ_lo), positive since β^A > ρ^A (docs/theory.md, "Truncated matrices over
        a box of parameters"). One game is the box of one point (:meth:`check_game_tail`).
        A value ≤ 0 means no bound."""
        g = self.attack_gain_bound().astype(float)
        k = self.max_attack
        m = np.arange(k + 1, g.size, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            den = beta_hi * m - rho_lo
            dur = np.where(den > 0, max(energy_lo, 0.0) / den, 0.0)
        return (beta_lo * m - g[k + 1 :]) * np.minimum(dur, gamma_defend_lo)

    def __getitem__(self, key: tuple[int, int]) -> int:
        a, d = key
        if not 0 <= d <= a <= self.max_attack:
            raise InputError(f"entry ({a}, {d}) is not held (rows m^A = 0..{self.max_attack}, 0 <= m^D <= m^A)")
        if self.status[a, d] != OPTIMAL:
            raise InputError(f"entry ({a}, {d}) is not exact: {self.lower[a, d]} <= λ̂ <= {self.upper[a, d]}")
        return int(self.lower[a, d])

    def witness(self, a: int, d: int) -> tuple[Witness, Witness] | None:
        """(E^A, E^D) for entry (a, d), or None (not exact, or not held)."""
        return self.witnesses.get(a, d)

    @property
    def attack(self) -> WitnessView:
        return WitnessView(self.witnesses, 0)

    @property
    def recovery(self) -> WitnessView:
        return WitnessView(self.witnesses, 1)

    @property
    def joint_attack(self) -> Mapping[tuple[int, int], Witness]:
        return WitnessView(self.joint, 0) if self.joint is not None else {}

    @property
    def joint_recovery(self) -> Mapping[tuple[int, int], Witness]:
        return WitnessView(self.joint, 1) if self.joint is not None else {}

    @property
    def joint_value(self) -> Mapping[tuple[int, int], int]:
        if self.joint is None or self.joint_values is None:
            return {}
        return {k: int(self.joint_values[k]) for k in WitnessView(self.joint, 0)}

    def to_json(self, witnesses: str = "compact") -> dict[str, Any]:
        """JSON document: "matrix" as the paper prints it, "edges", bounds, status and witnesses
        (``witnesses``: "compact" — each distinct set once, :data:`.witnesses.RULE`; "full" —
        one object per entry with its edge pairs; "none")."""
        if witnesses not in WITNESS_FORMS:
            raise InputError(f"witnesses must be one of {', '.join(WITNESS_FORMS)}, got {witnesses!r}")
        rows = self.rows
        exact = self.rows_exact
        matrix = [[int(self.lower[a, d]) if d <= a else 0 for d in range(rows)] for a in range(rows)]
        doc: dict[str, Any] = {
            "format": FORMAT,
            "version": VERSION,
            "graph": self.network.to_json(),
            "method": self.method,
            "exact": self.is_exact,
            "complete": self.is_complete,
            "max_attack": self.max_attack,
            "matrix": matrix if exact else None,
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "status": [[str(x) for x in row] for row in self.status],
            "edges": [list(e) for e in self.network.edge_labels()],
            "stats": dict(self.stats),
        }
        if self.protected:
            doc["protected"] = [list(e) for e in self.network.edge_labels(self.protected)]
        if witnesses == "compact":
            doc["witnesses"] = self.witnesses.to_json()
            if self.joint is not None and self.joint_values is not None:
                doc["joint_witnesses"] = self.joint.to_json()
                doc["joint_value"] = self.joint_values.tolist()
        elif witnesses == "full":
            doc["witnesses"] = self._full_witnesses()
        return doc

    def _full_witnesses(self) -> list[dict[str, Any]]:
        out = []
        for a in range(self.rows):
            for d in range(a + 1):
                entry: dict[str, Any] = {
                    "m_attack": a,
                    "m_recover": d,
                    "status": str(self.status[a, d]),
                    "lower": int(self.lower[a, d]),
                    "upper": int(self.upper[a, d]),
                }
                w = self.witness(a, d)
                if w is not None:
                    entry["attacked_edges"] = [list(e) for e in self.network.edge_labels(w[0])]
                    entry["recovered_edges"] = [list(e) for e in self.network.edge_labels(w[1])]
                if self.joint is not None and self.joint_values is not None:
                    j = self.joint.get(a, d)
                    if j is not None:
                        entry["joint_attacked_edges"] = [list(e) for e in self.network.edge_labels(j[0])]
                        entry["joint_recovered_edges"] = [list(e) for e in self.network.edge_labels(j[1])]
                        entry["joint_value"] = int(self.joint_values[a, d])
                out.append(entry)
        return out

    def dumps(self, witnesses: str = "compact") -> str:
        return json.dumps(self.to_json(witnesses), default=json_default, allow_nan=False)

    def table(self) -> str:
        """The matrix as text; entries that are only bounded print as ``[lo,hi]``. Above the
        diagonal (m^D > m^A, not a game state) it prints 0, as the paper writes λ̂_G for Fig. 1;
        the CSV leaves those cells empty instead."""
        rows = self.rows
        cells = []
        for a in range(rows):
            row = []
            for d in range(rows):
                if d > a:
                    row.append("0")
                elif self.status[a, d] == OPTIMAL:
                    row.append(str(int(self.lower[a, d])))
                else:
                    row.append(f"[{int(self.lower[a, d])},{int(self.upper[a, d])}]")
            cells.append(row)
        width = max(len(c) for row in cells for c in row)
        lines = [" ".join(c.rjust(width) for c in row) for row in cells]
        return "\n".join(lines)


def witnesses_from_entries(
    m: int, rows: int, attack: Mapping[tuple[int, int], Witness], recovery: Mapping[tuple[int, int], Witness]
) -> WitnessTable:
    """A WitnessTable from per-entry sets (each stored as its own sorted sequence)."""
    b = WitnessBuilder(m, rows)
    for key, att in attack.items():
        b.add(key[0], key[1], sorted(att), sorted(recovery[key]))
    return b.table()


def json_default(obj: Any) -> Any:
    """numpy scalars and arrays as JSON numbers and lists (``json.dumps(..., default=...)``)."""
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(type(obj).__name__)


#: Entry statuses an engine may write.
STATUSES = (OPTIMAL, "time_limit", "interrupted", "not_computed", "size_limit", "not_proven")


def _only_ints(seq: list[Any]) -> bool:
    """Every element is a plain int (bool excluded): the type check runs in C, one set per list."""
    return set(map(type, seq)) <= {int}


def _int_grid(data: Any, name: str, size: int) -> np.ndarray:
    if not isinstance(data, list) or len(data) != size or not all(isinstance(r, list) and len(r) == size for r in data):
        raise InputError(f"matrix document: {name!r} must be a {size} x {size} list of lists (max_attack + 1 = {size})")
    for row in data:
        if not _only_ints(row):
            bad = next(x for x in row if type(x) is not int)
            raise InputError(f"matrix document: {name!r} entries must be integers, got {bad!r}")
    try:
        return np.asarray(data, dtype=np.int64)
    except OverflowError:
        raise InputError(f"matrix document: {name!r} has an integer outside the 64-bit range") from None


def _edge_pairs(data: Any, name: str) -> list[tuple[Any, Any]]:
    if not isinstance(data, list):
        raise InputError(f"matrix document: {name!r} must be a list of [u, v] pairs")
    out = []
    for e in data:
        if (
            not isinstance(e, list)
            or len(e) != 2
            or not all(isinstance(x, str | int) and not isinstance(x, bool) for x in e)
        ):
            raise InputError(f"matrix document: every entry of {name!r} must be a pair of node names, got {e!r}")
        out.append((e[0], e[1]))
    return out


def _compact_table(data: Any, m: int, rows: int, where: str) -> WitnessTable:
    if not isinstance(data, dict) or data.get("format") != "compact":
        raise InputError(f"matrix document: {where!r} must be a compact witness table")
    sets: dict[str, list[np.ndarray]] = {}
    for key in ("attack_sets", "recovery_sets"):
        raw = data.get(key)
        if not isinstance(raw, list):
            raise InputError(f"matrix document: {where}.{key} must be a list of edge-index lists")
        out = []
        for seq in raw:
            ints = isinstance(seq, list) and _only_ints(seq) and bool(seq) and 0 <= min(seq) and max(seq) < m
            arr = np.asarray(seq, dtype=np.int64) if ints else None  # in range, so int64 is safe
            if not (isinstance(seq, list) and (not seq or arr is not None)):
                raise InputError(f"matrix document: {where}.{key} entries must be edge indices in 0..{m - 1}")
            if arr is not None and len(np.unique(arr)) != len(arr):
                raise InputError(f"matrix document: {where}.{key} has a set that lists an edge twice")
            out.append(np.zeros(0, dtype=np.int32) if arr is None else arr.astype(np.int32))
        sets[key] = out
    refs = []
    for key, limit in (("attack_index", len(sets["attack_sets"])), ("recovery_index", len(sets["recovery_sets"]))):
        grid = _int_grid(data.get(key), f"{where}.{key}", rows)
        if np.any((grid < -1) | (grid >= limit)):
            raise InputError(f"matrix document: {where}.{key} refers to a set that does not exist")
        refs.append(grid.astype(np.int32))
    return WitnessTable(m, tuple(sets["attack_sets"]), tuple(sets["recovery_sets"]), refs[0], refs[1])


def _statuses_fit(row: list[Any], a: int) -> bool:
    """Row a of a status grid is well formed (the fast check; the slow one names the entry)."""
    if not set(map(type, row)) <= {str}:
        return False
    return set(row[: a + 1]) <= set(STATUSES) and set(row[a + 1 :]) <= {""}


def from_json(data: Any) -> LambdaHatMatrix:
    """Rebuild a matrix saved by :meth:`LambdaHatMatrix.to_json` (``resgame matrix --format json``),
    with compact, full or no witnesses, complete or truncated.

    Everything is checked for type and shape (the one validator for matrix documents);
    problems raise :class:`~resgame_milp.errors.InputError`. The values themselves are checked by
    :func:`validate_matrix` (see :func:`~resgame_milp.matrix.load_matrix_file`).
    """
    from ..graphs import as_network

    if not isinstance(data, dict):
        raise InputError("matrix document must be a JSON object")
    # documents before version 2 carry neither key; a present one must be ours
    if data.get("format", FORMAT) != FORMAT:
        raise InputError(f"matrix document: 'format' must be {FORMAT!r}, got {data.get('format')!r}")
    version = data.get("version", VERSION)
    if isinstance(version, bool) or version != VERSION:
        raise InputError(f"matrix document: 'version' must be {VERSION}, got {version!r}")
    g = data.get("graph")
    if not isinstance(g, dict):
        raise InputError("matrix document: 'graph' must be an object with 'edges'")
    name = g.get("name", "graph")
    net = as_network(_edge_pairs(g.get("edges"), "graph.edges"), name=name if isinstance(name, str) else "graph")
    index = {e: i for i, e in enumerate(net.edge_labels())}

    def idx(edges: Any, where: str) -> Witness:
        out = []
        for u, v in _edge_pairs(edges, where):
            if (u, v) in index:
                out.append(index[(u, v)])
            elif (v, u) in index:
                out.append(index[(v, u)])
            else:
                raise InputError(f"matrix document: {where} names an edge {u!r}-{v!r} that is not in the graph")
        return tuple(sorted(out))

    protected = idx(data["protected"], "protected") if data.get("protected") is not None else ()
    top = net.m - len(set(protected))
    k = data.get("max_attack", top)
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= top:
        raise InputError(f"matrix document: 'max_attack' must be an integer in 0..{top}, got {k!r}")
    size = k + 1
    lower = _int_grid(data.get("lower"), "lower", size)
    upper = _int_grid(data.get("upper"), "upper", size)
    status = data.get("status")
    if (
        not isinstance(status, list)
        or len(status) != size
        or not all(isinstance(r, list) and len(r) == size for r in status)
    ):
        raise InputError(f"matrix document: 'status' must be a {size} x {size} list of lists")
    for a, row in enumerate(status):
        if _statuses_fit(row, a):
            continue
        for d, x in enumerate(row):
            allowed = STATUSES if d <= a else ("",)
            if not isinstance(x, str) or x not in allowed:
                raise InputError(f"matrix document: status ({a},{d}) must be one of {list(allowed)}, got {x!r}")

    raw = data.get("witnesses")
    joint = joint_values = None
    if raw is None:
        table = WitnessTable.empty(net.m, size)
    elif isinstance(raw, dict):
        table = _compact_table(raw, net.m, size, "witnesses")
        if data.get("joint_witnesses") is not None:
            joint = _compact_table(data["joint_witnesses"], net.m, size, "joint_witnesses")
            joint_values = _int_grid(data.get("joint_value"), "joint_value", size)
    elif isinstance(raw, list):  # the full form (one object per entry; also earlier versions)
        attack, recovery, j_att, j_rec = {}, {}, {}, {}
        jv = np.zeros((size, size), dtype=np.int64)
        seen_entries: set[tuple[int, int]] = set()

        def entry_sets(w: dict[str, Any], a: int, d: int, kind: str) -> tuple[Witness, Witness]:
            # the full form lists each entry's sets whole (the padding rule is the compact form's)
            where = f"witness ({a},{d}) {kind}"
            att = idx(w[f"{kind}attacked_edges"], f"{where}attacked_edges")
            rec = idx(w.get(f"{kind}recovered_edges", []), f"{where}recovered_edges")
            if len(att) != a or len(set(att)) != a:
                raise InputError(f"matrix document: {where}attacked_edges must be {a} distinct edges, got {len(att)}")
            if len(rec) != d or len(set(rec)) != d or not set(rec) <= set(att):
                raise InputError(
                    f"matrix document: {where}recovered_edges must be {d} distinct attacked edges, got {len(rec)}"
                )
            return att, rec

        for w in raw:
            if not isinstance(w, dict):
                raise InputError("matrix document: every witness must be an object")
            a, d = w.get("m_attack"), w.get("m_recover")
            if not all(isinstance(x, int) and not isinstance(x, bool) for x in (a, d)) or not 0 <= d <= a < size:
                raise InputError(
                    f"matrix document: witness counts must satisfy 0 <= m_recover <= m_attack <= {k}, got {a}, {d}"
                )
            if (a, d) in seen_entries:
                raise InputError(f"matrix document: witness ({a},{d}) is listed twice")
            seen_entries.add((a, d))
            if "attacked_edges" in w:
                attack[a, d], recovery[a, d] = entry_sets(w, a, d, "")
            if "joint_attacked_edges" in w:
                j_att[a, d], j_rec[a, d] = entry_sets(w, a, d, "joint_")
                value = w.get("joint_value")
                if isinstance(value, bool) or not isinstance(value, int) or not -net.n <= value <= net.m:
                    # (λ̂ lies in [−(n − 1), λ]; the exact range is validate_matrix's, this one keeps int64 safe)
                    raise InputError(
                        f"matrix document: witness ({a},{d}) joint_value must be an integer in {-net.n}..{net.m}, "
                        f"got {value!r}"[:200]
                    )
                jv[a, d] = value
        table = witnesses_from_entries(net.m, size, attack, recovery)
        if j_att:
            joint, joint_values = witnesses_from_entries(net.m, size, j_att, j_rec), jv
    else:
        raise InputError("matrix document: 'witnesses' must be a compact table, a list or absent")
    if protected:  # the padding rule skips protected edges
        table = dataclasses.replace(table, protected=tuple(sorted(set(protected))))
        if joint is not None:
            joint = dataclasses.replace(joint, protected=tuple(sorted(set(protected))))
    method = data.get("method", "json")
    stats = data.get("stats", {})
    result = LambdaHatMatrix(
        network=net,
        lower=lower,
        upper=upper,
        status=np.asarray(status, dtype=object),
        witnesses=table,
        joint=joint,
        joint_values=joint_values,
        method=method if isinstance(method, str) else "json",
        stats=stats if isinstance(stats, dict) else {},
        protected=tuple(sorted(set(protected))),
    )
    _check_restated(data, result, g)
    return result


def _check_restated(data: dict[str, Any], result: LambdaHatMatrix, graph: dict[str, Any]) -> None:
    """The keys that restate what ``graph``, ``lower``, ``upper`` and ``status`` already say
    ("exact", "complete", "matrix", "edges", "graph.nodes", and each full-form witness's status
    and bounds) must agree with them: an edited file that contradicts itself is refused, never
    read one way while it says another. Absent keys are fine (hand-written documents)."""
    # the same properties to_json writes these keys from (no document is built to compare with)
    for key, value in (("exact", result.is_exact), ("complete", result.is_complete)):
        if key in data and data[key] is not value:
            said = json.dumps(data[key])[:40]
            raise InputError(f"matrix document: {key!r} is {said}, but 'status' makes it {json.dumps(value)}")
    if data.get("matrix") is not None:
        if not result.rows_exact:
            raise InputError("matrix document: 'matrix' must be null, as some entry is not exact ('status')")
        given = _int_grid(data["matrix"], "matrix", result.rows)
        expected = np.tril(result.lower)  # to_json's "matrix": λ̂ on and below the diagonal, 0 above
        bad = np.argwhere(given != expected)
        if len(bad):
            a, d = (int(x) for x in bad[0])
            rule = "0 above the diagonal" if d > a else f"'lower' there, {int(expected[a, d])}"
            raise InputError(f"matrix document: 'matrix' ({a},{d}) is {int(given[a, d])}; it must be {rule}")
    if "edges" in data:
        pairs = _edge_pairs(data["edges"], "edges")
        if len(pairs) != result.network.m or {frozenset(e) for e in pairs} != {
            frozenset(e) for e in result.network.edge_labels()
        }:
            raise InputError("matrix document: 'edges' must list the edges of 'graph.edges'")
    if "nodes" in graph:
        nodes = graph["nodes"]
        labels = {json.dumps(x) for x in result.network.labels}
        if not isinstance(nodes, list) or len(nodes) != len(labels) or {json.dumps(x) for x in nodes} != labels:
            raise InputError("matrix document: 'graph.nodes' must list each endpoint of 'graph.edges' once")
    if isinstance(data.get("witnesses"), list):
        for w in data["witnesses"]:
            a, d = w["m_attack"], w["m_recover"]
            for key, grid in (("status", result.status), ("lower", result.lower), ("upper", result.upper)):
                said = str(grid[a, d]) if key == "status" else int(grid[a, d])
                if key in w and w[key] != said:
                    raise InputError(
                        f"matrix document: witness ({a},{d}) has {key} {w[key]!r}, but '{key}' says {said!r}"
                    )


class MatrixInvalid(AssertionError):
    """A matrix that breaks an invariant of λ̂_G (an engine bug, or a damaged or edited file)."""


def _require(cond: bool, message: str) -> None:
    if not cond:
        raise MatrixInvalid(message)


def validate_matrix(result: LambdaHatMatrix, require_witnesses: bool = False) -> None:
    """Check the invariants every engine must satisfy; raise :class:`MatrixInvalid` on the first
    breach (explicit checks, not ``assert``, so that ``python -O`` keeps them).

    * shapes, bounds ordered, exact entries have ``lower == upper``, every entry within
      [−(n − 1), λ] and λ̂_G(0, 0) = λ (recomputed from the graph);
    * every witnessed exact entry equals λ̂ recomputed from its witness edge sets
      (|E^A| = a, E^D ⊆ E^A, |E^D| = d); with ``require_witnesses`` every exact entry has one;
    * every joint witness (enumeration's, for the simulation) is an attack of a edges attaining
      λ̂_G(a, 0) with a recovery of d of them that yields its stated joint value ≥ λ̂_G(a, d);
    * monotonicity (docs/theory.md, F4) on exact entries: v(a,d) ≤ v(a,d+1), v(a+1,d) ≤ v(a,d),
      v(a,d) ≤ v(a+1,d+1), v(a,a) = λ, v(a,d) ≥ v(a−d,0).
    """
    from ..connectivity import edge_connectivity

    net = result.network
    rows = result.rows
    m = rows - 1  # the last row held (|E| unless truncated)
    lo, hi, st = result.lower, result.upper, result.status
    _require(
        lo.shape == hi.shape == st.shape == (rows, rows) and rows <= result.attackable + 1,
        f"matrix shape must be square with at most |E|-|P|+1 = {result.attackable + 1} rows",
    )
    shielded = frozenset(result.protected)
    lam_g = edge_connectivity(net.n, net.edges)
    # λ̂ of each distinct remaining edge set once; max-flows only where the bound
    # min(λ(G), min degree) does not settle it (connectivity.lambda_hat_within)
    seen: dict[frozenset[int], int] = {}

    def value_after(att: Sequence[int], rec: Sequence[int]) -> int:
        gone = frozenset(att) - frozenset(rec)
        got = seen.get(gone)
        if got is None:
            got = lambda_hat_within(net.n, [e for i, e in enumerate(net.edges) if i not in gone], lam_g)
            if len(seen) < 100_000:  # bounded memory on huge matrices
                seen[gone] = got
        return got

    for a in range(m + 1):
        for d in range(a + 1):
            _require(lo[a, d] <= hi[a, d], f"bounds crossed at ({a},{d}): {lo[a, d]} > {hi[a, d]}")
            _require(
                -(net.n - 1) <= lo[a, d] and hi[a, d] <= lam_g,
                f"entry ({a},{d}) outside [-(n-1), λ] = [{-(net.n - 1)}, {lam_g}]: [{lo[a, d]}, {hi[a, d]}]",
            )
            if st[a, d] == OPTIMAL:
                _require(lo[a, d] == hi[a, d], f"optimal entry ({a},{d}) has lower != upper")
            w = result.witness(a, d)
            if require_witnesses and st[a, d] == OPTIMAL:
                _require(w is not None, f"optimal entry ({a},{d}) has no witness")
            if w is not None:
                att, rec = w
                _require(len(set(att)) == a, f"witness at ({a},{d}) attacks {len(set(att))} edges, not {a}")
                _require(not shielded & set(att), f"witness at ({a},{d}) attacks a protected edge")
                _require(len(set(rec)) == d and set(rec) <= set(att), f"bad recovery witness at ({a},{d})")
                got = value_after(att, rec)
                if st[a, d] == OPTIMAL:
                    _require(got == lo[a, d], f"witness at ({a},{d}) gives λ̂ = {got}, the matrix says {lo[a, d]}")
            j = result.joint.get(a, d) if result.joint is not None and result.joint_values is not None else None
            if j is not None:  # the simulation's joint witness (enumeration): see the class docstring
                att, rec = j
                jv = int(result.joint_values[a, d])  # type: ignore[index]
                _require(
                    len(set(att)) == a and len(set(rec)) == d and set(rec) <= set(att),
                    f"bad joint witness at ({a},{d}): sizes {len(set(att))}, {len(set(rec))}",
                )
                got = value_after(att, rec)
                _require(got == jv, f"joint witness at ({a},{d}) gives λ̂ = {got}, not {jv}")
                if st[a, 0] == OPTIMAL:
                    _require(value_after(att, ()) == lo[a, 0], f"joint attack at ({a},{d}) does not attain λ̂_G({a},0)")
                if st[a, d] == OPTIMAL:
                    _require(jv >= lo[a, d], f"joint value at ({a},{d}) is {jv}, below λ̂_G({a},{d}) = {lo[a, d]}")
    exact = st == OPTIMAL
    if exact[0, 0]:
        _require(lo[0, 0] == lam_g, f"λ̂_G(0,0) must be λ(G) = {lam_g}, got {lo[0, 0]}")
    lam = lo[0, 0]
    for a in range(m + 1):
        for d in range(a + 1):
            if not exact[a, d]:
                continue
            if a == d:
                _require(lo[a, d] == lam, f"v({a},{a}) != λ")
            if d < a and exact[a, d + 1]:
                _require(lo[a, d] <= lo[a, d + 1], f"F4 v(a,d) <= v(a,d+1) fails at ({a},{d})")
            if a < m and exact[a + 1, d]:
                _require(lo[a + 1, d] <= lo[a, d], f"F4 v(a+1,d) <= v(a,d) fails at ({a},{d})")
            if a < m and exact[a + 1, d + 1]:
                _require(lo[a, d] <= lo[a + 1, d + 1], f"F4 v(a,d) <= v(a+1,d+1) fails at ({a},{d})")
            if exact[a - d, 0]:
                _require(lo[a, d] >= lo[a - d, 0], f"F4 v(a,d) >= v(a-d,0) fails at ({a},{d})")
