"""Witness edge sets for every entry of λ̂_G, each distinct set stored once.

An entry (a, d) refers to one stored *attack sequence* and one stored *recovery sequence* (edge
indices in the canonical order). Its witness is read off them by the padding rule:

* attack E^A: the first a edges of the attack sequence, then the lowest-index edges not yet in it
  until there are a (never a protected edge: ``harden --protect``);
* recovery E^D: the first d edges of the recovery sequence that lie in E^A, then the
  lowest-index edges of E^A not yet in it until there are d.

So one attack forcing τ restorations serves every larger attack size (padding only removes
more edges), and one ordered list of restorations serves every d of a band: the engines store
O(λ·|E|) sequences for a matrix of |E|² entries (docs/design.md, "Witnesses").
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: The padding rule in words, written into JSON documents.
RULE = (
    "attack = the first a edges of attack_sets[attack_index[a][d]], padded with the lowest-index "
    "unprotected edges not in it up to a; recovery = its first d edges that are attacked, padded with the "
    "lowest-index attacked edges not in it up to d; -1 = no witness"
)


def padded(seq: Sequence[int], size: int, allowed: Sequence[int]) -> tuple[int, ...]:
    """The first ``size`` elements of ``seq`` that are in ``allowed``, then the lowest elements of
    ``allowed`` not taken yet, sorted (the padding rule of the module docstring)."""
    allowed_set = set(allowed)
    out: list[int] = []
    seen: set[int] = set()
    for e in seq:
        if len(out) >= size:
            break
        e = int(e)
        if e in allowed_set and e not in seen:
            out.append(e)
            seen.add(e)
    for e in sorted(allowed_set):
        if len(out) >= size:
            break
        if e not in seen:
            out.append(e)
            seen.add(e)
    return tuple(sorted(out))


@dataclass(frozen=True)
class WitnessTable:
    """Distinct sequences and per-entry references (module docstring).

    ``attack_ref`` and ``recovery_ref`` have the matrix's shape (rows × rows); −1 = no witness.
    ``protected`` edges are never used to pad an attack.
    """

    m: int
    attack_sets: tuple[np.ndarray, ...]
    recovery_sets: tuple[np.ndarray, ...]
    attack_ref: np.ndarray
    recovery_ref: np.ndarray
    protected: tuple[int, ...] = ()

    def get(self, a: int, d: int) -> tuple[tuple[int, ...], tuple[int, ...]] | None:
        """(E^A, E^D) of entry (a, d), or None."""
        if not (0 <= d <= a < self.attack_ref.shape[0]):
            return None
        i, j = int(self.attack_ref[a, d]), int(self.recovery_ref[a, d])
        if i < 0 or j < 0:
            return None
        free = range(self.m) if not self.protected else sorted(set(range(self.m)) - set(self.protected))
        attack = padded(self.attack_sets[i], a, free)
        return attack, padded(self.recovery_sets[j], d, attack)

    def has(self, a: int, d: int) -> bool:
        rows = self.attack_ref.shape[0]
        return 0 <= d <= a < rows and self.attack_ref[a, d] >= 0 and self.recovery_ref[a, d] >= 0

    def count(self) -> int:
        """Entries that have a witness."""
        return int(np.sum((self.attack_ref >= 0) & (self.recovery_ref >= 0)))

    def to_json(self) -> dict[str, Any]:
        return {
            "format": "compact",
            "rule": RULE,
            "attack_sets": [s.tolist() for s in self.attack_sets],
            "recovery_sets": [s.tolist() for s in self.recovery_sets],
            "attack_index": self.attack_ref.tolist(),
            "recovery_index": self.recovery_ref.tolist(),
        }

    @classmethod
    def empty(cls, m: int, rows: int) -> WitnessTable:
        none = np.full((rows, rows), -1, dtype=np.int32)
        return cls(m, (), (), none, none.copy())


class WitnessBuilder:
    """Collects witnesses entry by entry, storing each distinct sequence once."""

    def __init__(self, m: int, rows: int, protected: Sequence[int] = ()):
        self.m = m
        self.protected = tuple(sorted(set(protected)))
        self._att: dict[bytes, int] = {}
        self._rec: dict[bytes, int] = {}
        self.attack_sets: list[np.ndarray] = []
        self.recovery_sets: list[np.ndarray] = []
        self.attack_ref = np.full((rows, rows), -1, dtype=np.int32)
        self.recovery_ref = np.full((rows, rows), -1, dtype=np.int32)

    @staticmethod
    def _intern(seq: Sequence[int], index: dict[bytes, int], store: list[np.ndarray]) -> int:
        arr = np.asarray(seq, dtype=np.int32)
        key = arr.tobytes()
        k = index.get(key)
        if k is None:
            k = index[key] = len(store)
            store.append(arr)
        return k

    def add(self, a: int, d: int, attack_seq: Sequence[int], recovery_seq: Sequence[int]) -> None:
        self.attack_ref[a, d] = self._intern(attack_seq, self._att, self.attack_sets)
        self.recovery_ref[a, d] = self._intern(recovery_seq, self._rec, self.recovery_sets)

    def add_many(self, a: int, ds: Sequence[int], attack_seq: Sequence[int], recovery_seq: Sequence[int]) -> None:
        """:meth:`add` for the entries (a, d), d in ``ds``, that share both sequences."""
        self.attack_ref[a, list(ds)] = self._intern(attack_seq, self._att, self.attack_sets)
        self.recovery_ref[a, list(ds)] = self._intern(recovery_seq, self._rec, self.recovery_sets)

    def table(self) -> WitnessTable:
        return WitnessTable(
            self.m,
            tuple(self.attack_sets),
            tuple(self.recovery_sets),
            self.attack_ref,
            self.recovery_ref,
            self.protected,
        )


class WitnessView(Mapping[tuple[int, int], tuple[int, ...]]):
    """``table`` as a read-only mapping (a, d) → attack set or recovery set (``part`` 0 or 1)."""

    def __init__(self, table: WitnessTable, part: int):
        self.table = table
        self.part = part

    def __getitem__(self, key: tuple[int, int]) -> tuple[int, ...]:
        got = self.table.get(*key)
        if got is None:
            raise KeyError(key)
        return got[self.part]

    def __contains__(self, key: object) -> bool:
        return isinstance(key, tuple) and len(key) == 2 and self.table.has(*key)  # type: ignore[arg-type]

    def __iter__(self) -> Iterator[tuple[int, int]]:
        a_idx, d_idx = np.nonzero((self.table.attack_ref >= 0) & (self.table.recovery_ref >= 0))
        return iter(zip(a_idx.tolist(), d_idx.tolist(), strict=True))

    def __len__(self) -> int:
        return self.table.count()
