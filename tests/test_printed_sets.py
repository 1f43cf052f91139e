"""Areas of affine printed sets by 1-D integration (analysis.printed_sets), against independent oracles:
exact rational polygon clipping with the shoelace formula, closed forms with square roots (SymPy), the
quadtree of wedges.py, wedge_area (exact in t), and exact evaluation of the sides at rational points."""

from fractions import Fraction as F

import pytest
import sympy
from flint import arb, ctx, fmpq
from hypothesis import given, settings, strategies as st

from subcert.analysis import printed_sets as ps
from subcert.analysis.wedges import Window, printed_areas, wedge_area
from subcert.claims.conditions import ExactAt, parse_conditions
from subcert.exact.algebraic import RealAlgebraic
from subcert.exact.balls import rational_bounds
from subcert.exact.expr import evaluate, to_sympy

W = Window(F(-10), F(10), F(-10), F(10))
NAMES = ("x", "y")


def trees(branches):
    return [[(c.lhs, c.op, c.rhs) for t in conds for c in parse_conditions(t, NAMES)] for conds in branches]


def area(branches, w=W, prec=128) -> arb:
    old = ctx.prec
    ctx.prec = prec
    try:
        return ps.union_area(ps.read_branches(trees(branches), "x", "y"), w)
    finally:
        ctx.prec = old


def encloses(ball: arb, q) -> bool:
    lo, hi = rational_bounds(ball)
    q = F(q)
    return lo <= fmpq(q.numerator, q.denominator) <= hi


def tight(ball: arb, bits=90) -> bool:
    lo, hi = rational_bounds(ball)
    return hi - lo < fmpq(1, 2**bits)


# ----------------------------------------------------------------------------- an exact oracle: clipping
def clip(poly, a, b, c):
    """The polygon ∩ {a x + b y + c >= 0}, exactly (Sutherland–Hodgman on Fractions)."""
    out = []
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        fp, fq = a * p[0] + b * p[1] + c, a * q[0] + b * q[1] + c
        if fp >= 0:
            out.append(p)
        if (fp > 0 > fq) or (fp < 0 < fq):
            s = fp / (fp - fq)
            out.append((p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])))
    return out


def shoelace(poly) -> F:
    return abs(sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(poly, poly[1:] + poly[:1]))) / 2


def exact_area(halfplanes, w=W) -> F:
    poly = [(w.x0, w.y0), (w.x1, w.y0), (w.x1, w.y1), (w.x0, w.y1)]
    for a, b, c in halfplanes:
        poly = clip(poly, a, b, c)
        if not poly:
            return F(0)
    return shoelace(poly) if len(poly) >= 3 else F(0)


def text(a, b, c) -> str:
    return f"({a})*x + ({b})*y + ({c}) > 0"


small = st.fractions(-5, 5, max_denominator=6)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(small, small, small).filter(lambda t: t[0] != 0 or t[1] != 0), min_size=1, max_size=4))
def test_a_conjunction_of_rational_half_planes_agrees_with_exact_clipping(hps):
    a = area([[text(*h) for h in hps]])
    assert encloses(a, exact_area(hps))
    assert tight(a)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(small, small, small).filter(lambda t: t[0] != 0 or t[1] != 0), min_size=1, max_size=2),
       st.lists(st.tuples(small, small, small).filter(lambda t: t[0] != 0 or t[1] != 0), min_size=1, max_size=2))
def test_a_union_of_two_branches_is_inclusion_exclusion_of_exact_areas(h1, h2):
    a = area([[text(*h) for h in h1], [text(*h) for h in h2]])
    expected = exact_area(h1) + exact_area(h2) - exact_area(h1 + h2)
    assert encloses(a, expected) and tight(a, 90)


def test_simple_shapes_with_known_areas():
    assert encloses(area([["x > 0", "y > 0", "x + y < 1"]]), F(1, 2))
    assert encloses(area([["0 < x < 2", "0 < y < 2"], ["1 < x < 3", "1 < y < 3"]]), 7)  # overlapping squares
    assert encloses(area([["y > 3"]]), 140)  # a half-plane clipped by the window
    assert encloses(area([["x > 20"]]), 0) and encloses(area([["x = 1", "y > 0"]]), 0)  # empty; a null set
    assert encloses(area([["x != 1", "0 < y < 1", "0 < x < 1"]]), 1)  # a line less changes nothing
    assert encloses(area([["1 < 0", "y > 0"], ["0 < 1", "0 < x < 1", "0 < y < 1"]]), 1)  # constant conditions


def test_square_root_coefficients_against_closed_forms():
    # 0 < x < 1, 0 < y < sqrt(2) x: the triangle of area sqrt(2)/2; and the ball is tight
    a = area([["0 < x < 1", "0 < y", "y < sqrt(2)*x"]])
    assert a.overlaps(arb(2).sqrt() / 2) and tight(a)
    # two lines with sqrt slopes through (0, 1) and the axis x = 3: (3^2/2)(sqrt(3) − sqrt(2))
    b = area([["x < 3", "1 + sqrt(2)*x < y", "y < 1 + sqrt(3)*x"]], prec=256)
    exact = sympy.Rational(9, 2) * (sympy.sqrt(3) - sympy.sqrt(2))
    lo, hi = rational_bounds(b)
    assert sympy.Rational(int(lo.p), int(lo.q)) <= exact <= sympy.Rational(int(hi.p), int(hi.q))


def test_coincident_lines_of_two_branches_are_merged_rigorously():
    """The same printed line bounds one branch from above and the other from below (as in the paper)."""
    line = "(1 + sqrt(2))/3 + (sqrt(5) - 2)*x"
    a = area([[f"y < {line}", "y > -1", "0 < x < 1"], [f"y > {line}", "y < 4", "0 < x < 1"]])
    assert encloses(a, 5) and tight(a, 60)


def test_affine_forms_agree_with_exact_evaluation_at_rational_points():
    exprs = ["3*x - (y - 2)/5 + 7/3", "-(x + 2*y)*4/3 + x", "2^3*x - y*(1 - 1/2)^2", "((x))/(-7)"]
    pts = [(F(1, 3), F(-5, 7)), (F(0), F(2)), (F(-9, 2), F(11, 13)), (F(10**6, 3), F(-1, 10**5))]
    for e in exprs:
        tree = parse_conditions(f"{e} < 0", NAMES)[0].lhs
        c, a, b = ps.affine_form(tree, "x", "y")
        for px, py in pts:
            exact = evaluate(tree, ExactAt({"x": px, "y": py}))  # the conditions' own exact evaluator
            ball = c + (a if a is not None else 0) * arb(fmpq(px.numerator, px.denominator)) \
                + (b if b is not None else 0) * arb(fmpq(py.numerator, py.denominator))
            assert encloses(ball, exact)


@pytest.mark.parametrize("cond", ["x*y < 1", "x^2 < y", "1/x < y", "sqrt(x) < y", "z < 1"])
def test_sets_that_are_not_affine_are_left_to_the_quadtree(cond):
    names = ("x", "y", "z")
    branches = [[(c.lhs, c.op, c.rhs) for c in parse_conditions(cond, names)]]
    assert ps.affine_printed_areas(branches, "x", "y", (F(0), F(0)), [], W) is None


def R(q) -> RealAlgebraic:
    q = F(q)
    return RealAlgebraic.rational(fmpq(q.numerator, q.denominator))


@settings(max_examples=20, deadline=None)
@given(st.fractions(-3, 3, max_denominator=5), st.fractions(F(1, 5), 3, max_denominator=5), st.sampled_from([1, -1]),
       st.booleans())
def test_a_wedge_piece_has_the_area_wedge_area_computes_exactly_in_t(a, width, side, unbounded):
    apex = (F(1, 3), F(-1, 5))
    span = (R(a), None if unbounded else R(a + width))
    old = ctx.prec
    ctx.prec = 128
    try:
        mine = ps.piece_area(ps.wedge_piece(apex, side, span), W)
    finally:
        ctx.prec = old
    assert mine.overlaps(wedge_area(apex, side, span, W)) and tight(mine, 90)


def test_printed_areas_agree_with_the_quadtree_and_are_tighter():
    """A printed set bounded by lines not through the apex: the 1-D bounds lie inside the quadtree's."""
    apex, spans = (F(0), F(0)), [(R(0), R(F(1, 2)))]
    w = Window(F(-1), F(1), F(-1), F(1))
    branches = [["x > 0", "y > x/4 - 1/10", "y < 3*x/5 + 1/7"], ["x < 0", "y < x/3", "y > x"]]
    new = ps.affine_printed_areas(trees(branches), "x", "y", apex, spans, w)
    conds = [[c for t in b for c in parse_conditions(t, NAMES)] for b in branches]

    def in_printed(xb, yb):
        ans = [[c.on_box({"x": xb, "y": yb}) for c in cs] for cs in conds]
        if any(all(a is True for a in an) for an in ans):
            return True
        return False if all(any(a is False for a in an) for an in ans) else None

    old = printed_areas(in_printed, apex, spans, w, max_depth=7)
    for key in ("printed", "certified", "certified_not_printed", "printed_not_certified"):
        assert F(old[key]["lower"]) <= F(new[key]["lower"]) <= F(new[key]["upper"]) <= F(old[key]["upper"]), key
        assert F(new[key]["upper"]) - F(new[key]["lower"]) <= F(2, 10**12), key  # exact up to the printing
    # the printed area, exactly: x > 0 part by clipping, x < 0 part is the triangle between y = x and y = x/3
    right = exact_area([(F(1), F(0), F(0)), (F(-1, 4), F(1), F(1, 10)), (F(3, 5), F(-1), F(1, 7))], w)
    left = exact_area([(F(-1), F(0), F(0)), (F(1, 3), F(-1), F(0)), (F(-1), F(1), F(0))], w)
    assert F(new["printed"]["lower"]) <= right + left <= F(new["printed"]["upper"])


def test_the_papers_printed_c1_set_against_its_closed_form():
    """Theorem 3.1's printed C^1 set: the omega < −2 branch is empty (its lower line lies above its upper
    one there) and the other is a triangle; its area by SymPy, exactly with the square roots."""
    f1 = "(958656 - 48*sqrt(72756769) - 374847*omega - 24*sqrt(72756769)*omega)/1457792"
    f2 = "(-1361872 + 128*sqrt(547157221) - 3243461*omega + 64*sqrt(547157221)*omega)/4622208"
    branches = [["omega < -2", f"{f1} < mu3", f"mu3 < {f2}"], ["omega > -2", f"{f2} < mu3", f"mu3 < {f1}"]]
    names = ("omega", "mu3")
    tr = [[(c.lhs, c.op, c.rhs) for t in b for c in parse_conditions(t, names)] for b in branches]
    apex = (F(-2), F(75, 64))
    res = ps.affine_printed_areas(tr, "omega", "mu3", apex, [], W)
    om = sympy.Symbol("omega", real=True)
    gap = sympy.expand(to_sympy(f1, names).subs("omega", om) - to_sympy(f2, names).subs("omega", om))
    root = sympy.solve(gap, om)[0]
    exact = sympy.integrate(gap, (om, -2, root))
    assert sympy.N(root) < 10 and sympy.N(exact) > 0
    lo, hi = F(res["printed"]["lower"]), F(res["printed"]["upper"])
    assert sympy.Rational(lo.numerator, lo.denominator) <= exact <= sympy.Rational(hi.numerator, hi.denominator)
    assert hi - lo <= F(2, 10**12)
    assert F(res["certified"]["upper"]) == 0  # no certified span given: nothing certified


@settings(max_examples=40, deadline=None)
@given(st.fractions(-4, 4, max_denominator=9), st.fractions(-4, 4, max_denominator=9),
       st.fractions(0, 2, max_denominator=9), st.sampled_from([53, 128]))
def test_compiled_sides_are_the_tree_walk_ball_for_ball(x, y, r, prec):
    """Condition.on_box evaluates compiled sides (constants enclosed once per precision): the same balls as
    walking the tree with fresh constants, and an enclosure of the exact values at the box's rational points."""
    from subcert.claims.conditions import _BallBox

    texts = ["(3 - sqrt(7)*x)/(5 + y^2) < x*y - 2/3", "sqrt(2)*x^3 - (1 + sqrt(3))*y/7 >= (x - y)^2",
             "x*(y + 1/2)^-1 != 1", "(x + 2*y)/3 - 1 = 0"]
    old = ctx.prec
    ctx.prec = prec
    try:
        box = {"x": arb(fmpq(x.numerator, x.denominator), fmpq(r.numerator, r.denominator)),
               "y": arb(fmpq(y.numerator, y.denominator), fmpq(r.numerator, r.denominator))}
        for t in texts:
            for c in parse_conditions(t, NAMES):
                lhs, rhs = c._compiled
                for side, f in ((c.lhs, lhs), (c.rhs, rhs)):
                    try:
                        walked = evaluate(side, _BallBox(box))
                    except Exception as e:  # the compiled form fails alike
                        with pytest.raises(type(e)):
                            f(_BallBox(box))
                        continue
                    compiled = f(_BallBox(box))
                    if walked.is_nan():  # e.g. a square of a ball meeting a pole: undecided alike
                        assert compiled.is_nan()
                        continue
                    assert compiled.mid() == walked.mid() and compiled.rad() == walked.rad()
                    if "sqrt" not in str(side):  # the exact value at the box's centre lies in the ball
                        assert encloses(compiled, evaluate(side, ExactAt({"x": x, "y": y})))
    finally:
        ctx.prec = old
