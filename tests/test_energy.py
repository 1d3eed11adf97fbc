import pytest

from resgame_milp.energy import PlayerParams, max_duration, max_durations


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"beta": 0.4, "kappa": 0.5, "rho": 1.2, "gamma": 0.1}, r"rho_A must be in \(0, 1\), got 1.2"),
        ({"beta": 0.4, "kappa": 0.5, "rho": 0.0, "gamma": 0.1}, r"rho_A must be in \(0, 1\), got 0"),
        ({"beta": 0.2, "kappa": 0.5, "rho": 0.3, "gamma": 0.1}, r"beta_A must be > rho_A = 0.3, got 0.2"),
        ({"beta": 0.4, "kappa": -1, "rho": 0.3, "gamma": 0.1}, r"kappa_A must be > 0, got -1"),
        ({"beta": 0.4, "kappa": 0.5, "rho": 0.3, "gamma": 0.0}, r"gamma_A must be > 0, got 0"),
    ],
)
def test_validation_messages(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PlayerParams(role="A", **kwargs)


def test_max_duration_eq_en_a():
    p = PlayerParams(beta=0.4, kappa=0.5, rho=0.3, gamma=0.1, role="A")
    # eq. (en.a) at k = 1: (κ + ρ τ^A_1) / (β m − ρ) with τ^A_1 = γ^A
    for m in range(1, 6):
        assert max_duration(p, 0.5 + 0.3 * 0.1, m) == pytest.approx(0.53 / (0.4 * m - 0.3))
    arr = max_durations(p, 0.53, 5)
    assert arr[0] == 0 and arr[5] == pytest.approx(0.53 / 1.7)
    # spending for Δ(m) uses exactly the available energy plus the recharge over Δ(m)
    d = max_duration(p, 0.53, 3)
    assert 0.4 * 3 * d == pytest.approx(0.53 + 0.3 * d)
