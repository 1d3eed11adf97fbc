"""resgame_milp: dynamic resilient network games (Nugraha, Cetinkaya, Hayakawa, Ishii, Zhu).

The modules follow the paper (README, "Layout"): ``graphs`` → ``matrix`` (λ̂_G, eq. (lam)) →
``game`` (Theorem 3.3) → ``repeated`` → ``consensus`` (Proposition 4.1).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("resgame_milp")  # pyproject.toml is the one place the version is written
except PackageNotFoundError:  # pragma: no cover - a source tree that was never installed
    __version__ = "0+unknown"
