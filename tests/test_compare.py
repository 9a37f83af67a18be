"""The feedback comparison's rules for vertices GL may leave out (conformance/compare.py)."""

from __future__ import annotations

import numpy as np

from conformance.compare import _AT_VERTEX, POSITION_TOLERANCE, _match_items, _vertices, with_repeats
from conformance.observation import FeedbackItem


def _polygon(*xy: tuple[float, float]) -> FeedbackItem:
    return FeedbackItem("polygon", np.array([(x, y, 0.5, 1, 0, 0, 1) for x, y in xy], np.float64))


def test_a_repeated_vertex_comes_back_once() -> None:
    """A quad strip's quad at a sphere's pole, (a, P, P, b): GL splits it into (a, P, P), of zero
    area, which it may drop, and (a, P, b), so one copy of P stands for both."""
    items = [_polygon((0, 0), (5, 9), (5, 9), (10, 0))]
    covered = np.array([True, True, False, True])
    assert with_repeats(items, covered).tolist() == [True, True, True, True]
    assert with_repeats(items, np.array([True, False, False, True])).tolist() == [True, False, False, True]


def test_the_corners_of_a_triangle_smaller_than_the_tolerance_come_back_together() -> None:
    """Corners closer together than POSITION_TOLERANCE cannot be told apart: one GL vertex at
    any of them stands for all; a corner farther off does not."""
    d = POSITION_TOLERANCE / 3
    tiny = [_polygon((7, 7), (7 + d, 7), (7, 7 + d))]
    assert with_repeats(tiny, np.array([True, False, False])).tolist() == [True, True, True]
    small = [_polygon((7, 7), (7 + 3 * POSITION_TOLERANCE, 7), (7, 7 + d))]
    assert with_repeats(small, np.array([True, False, False])).tolist() == [True, False, True]


def test_a_repeated_vertex_is_matched_by_its_colour_range() -> None:
    """A zero-area triangle (a, P, P) lit two-sided, each copy of P with its own normal: GL
    returns both copies at one position, lit with the back colours, far from both predicted
    (front) colours.  Each GL copy goes to the model copy whose colour range holds it, not to the
    one whose prediction is nearer (random scene 26031, ``--dense --changes --edges``)."""
    model = [FeedbackItem("polygon", np.array([(0, 0, 0.5, 0.45, 1, 1, 1), (5, 9, 0.5, 1.0, 1, 1, 1),
                                               (5, 9, 0.5, 0.96, 1, 1, 1)], np.float64))]
    gl = [FeedbackItem("polygon", np.array([(0, 0, 0.5, 0.45, 1, 1, 1), (5, 9, 0.5, 0.19, 0.66, 1, 1),
                                            (5, 9, 0.5, 0.59, 1, 1, 1)], np.float64))]
    lo = np.array([[0.45, 1, 1, 1], [0.19, 0.66, 1, 1], [0.59, 1, 1, 1]])
    hi = np.array([[0.45, 1, 1, 1], [1.0, 1, 1, 1], [0.96, 1, 1, 1]])
    match, kind = _match_items(model, gl, _vertices(model), lo, hi)
    assert match.tolist() == [0, 1, 2] and np.all(kind == _AT_VERTEX)
