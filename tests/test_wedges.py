"""Areas of wedges through an apex on a window (claims: certified ⊆ printed, measured)."""

from fractions import Fraction as F

import pytest
from flint import fmpq
from hypothesis import given, settings, strategies as st

from subcert.analysis.wedges import Window, minus, printed_areas, quadtree_measure, wedge_area
from subcert.exact.algebraic import RealAlgebraic
from subcert.exact.balls import rational_bounds

W = Window(F(-1), F(1), F(-1), F(1))


def R(q) -> RealAlgebraic:
    q = F(q)
    return RealAlgebraic.rational(fmpq(q.numerator, q.denominator))


def contains(ball, q: F) -> bool:
    lo, hi = rational_bounds(ball)
    return lo <= fmpq(q.numerator, q.denominator) <= hi


def test_triangles_and_half_planes():
    assert contains(wedge_area((F(0), F(0)), 1, (R(0), R(1)), W), F(1, 2))  # under y = x, above y = 0
    assert contains(wedge_area((F(0), F(0)), 1, (None, None), W), F(2))  # the right half
    assert contains(wedge_area((F(0), F(0)), -1, (R(0), None), W), F(1))  # x < 0, y < 0: t > 0
    # slopes beyond the corner clip at the top: t in (1, 2) on the right is the triangle (0,0),(1,1),(1/2,1)
    assert contains(wedge_area((F(0), F(0)), 1, (R(1), R(2)), W), F(1, 4))


def test_apex_outside_the_window_is_refused():
    with pytest.raises(ValueError):
        wedge_area((F(5), F(0)), 1, (R(0), R(1)), W)


def test_minus_is_exact():
    a = [(R(0), R(3))]
    assert [(float(x), float(y)) for x, y in minus(a, [(R(1), R(2))])] == [(0.0, 1.0), (2.0, 3.0)]
    assert minus(a, [(None, None)]) == []
    assert [(float(x), y) for x, y in minus([(R(0), None)], [(None, R(1))])] == [(1.0, None)]


@settings(max_examples=25, deadline=None)
@given(st.fractions(-3, 3, max_denominator=7), st.fractions(0, 3, max_denominator=7), st.sampled_from([1, -1]))
def test_the_sides_of_a_window_add_up(a, width, side):
    """Wedges with slopes (−∞, a), (a, a + w), (a + w, ∞) tile one side of the window."""
    apex = (F(1, 3), F(-1, 5))
    b = a + width
    parts = [wedge_area(apex, side, (None, R(a)), W), wedge_area(apex, side, (R(a), R(b)), W),
             wedge_area(apex, side, (R(b), None), W)]
    half = (W.x1 - apex[0] if side > 0 else apex[0] - W.x0) * (W.y1 - W.y0)
    assert contains(parts[0] + parts[1] + parts[2], half)


def test_quadtree_brackets_a_disc_quadrant():
    # the triangle x + y < 1 in the unit square: area 1/2
    def decide(b):
        if b[1] + b[3] < 1:
            return True
        if b[0] + b[2] >= 1:
            return False
        return None
    lo, hi = quadtree_measure(decide, (F(0), F(1), F(0), F(1)), lambda b: (b[1] - b[0]) * (b[3] - b[2]), max_depth=8)
    assert lo <= F(1, 2) <= hi and hi - lo < F(1, 50)


def test_printed_wedge_equal_to_the_certified_one():
    """A printed set that is the certified wedge itself: nothing missing, nothing over-claimed."""
    apex = (F(0), F(0))

    def in_printed(x, y):  # the double wedge 0 < y/x < 1/2
        if x > 0 and y > 0 and y - x / 2 < 0:
            return True
        if x < 0 and y < 0 and y - x / 2 > 0:
            return True
        if (x > 0 and (y < 0 or y - x / 2 > 0)) or (x < 0 and (y > 0 or y - x / 2 < 0)):
            return False
        return None

    res = printed_areas(in_printed, apex, [(R(0), R(F(1, 2)))], W, max_depth=9)
    for key in ("printed", "certified"):
        assert F(res[key]["lower"]) <= F(1, 2) <= F(res[key]["upper"])
    assert F(res["certified"]["upper"]) - F(res["certified"]["lower"]) < F(1, 10**9)
    for key in ("certified_not_printed", "printed_not_certified"):
        assert F(res[key]["lower"]) == 0 and F(res[key]["upper"]) < F(1, 20)
