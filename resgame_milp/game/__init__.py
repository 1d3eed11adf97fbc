"""One game of Section III: Theorem 3.3 (closed_form.py) and backward induction."""

from .backward_induction import defender_best_response, solve_game_backward_induction
from .closed_form import solve_game_closed_form
from .instance import GameInstance, GameResult, tied

__all__ = [
    "GameInstance",
    "GameResult",
    "defender_best_response",
    "solve_game_backward_induction",
    "solve_game_closed_form",
    "tied",
]
