"""Certified two-parameter criterion regions (interval branch and bound)."""

import json
import os
from fractions import Fraction

import pytest
from flint import arb, ctx, fmpq
from hypothesis import given
from hypothesis import strategies as st

from subcert.analysis import analyze
from subcert.analysis.region_boxes import INSIDE, OUTSIDE, Evaluator, PlainFormula, branch_and_bound
from subcert.errors import InputError
from subcert.exact.balls import enclose, rational_bounds
from subcert.scheme import load_scheme

from .conftest import LITERATURE, PROOFS

F = Fraction
HE = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"))
HE_F = analyze(HE, max_L=1, max_n=1).norm(1, 1)
UNIT = ((F(0), F(1)), (F(0), F(1)))
_CACHE: dict = {}


def _run(box=UNIT, min_width=F(1, 256), **kw):
    key = (box, min_width, tuple(sorted(kw.items())))
    if key not in _CACHE:
        _CACHE[key] = branch_and_bound(HE_F, box, min_width=min_width, max_seconds=None, **kw)
    return _CACHE[key]


def _norm(x, y):
    return HE_F.value({"omega": x, "mu3": y})


def _points(b):
    (x0, x1), (y0, y1) = b
    yield (x0 + x1) / 2, (y0 + y1) / 2
    for x in (x0, x1):
        for y in (y0, y1):
            yield x, y


# -- (1) exact norms at centres and corners -----------------------------------------------------------------


def test_cover_is_exact_and_complete():
    r = _run()
    assert r.params == ("omega", "mu3") and not r.partial and r.stopped == "complete"
    assert r.inside and r.outside and r.undecided
    area = lambda bs: sum(((b[0][1] - b[0][0]) * (b[1][1] - b[1][0]) for b in bs), F(0))  # noqa: E731
    assert area(r.inside) == r.inside_area and area(r.outside) == r.outside_area
    assert area(r.undecided) == r.undecided_area
    assert r.inside_area + r.outside_area + r.undecided_area == r.total == 1
    assert all(max(b[0][1] - b[0][0], b[1][1] - b[1][0]) <= r.min_width for b in r.undecided)


def test_inside_and_outside_boxes_agree_with_exact_norms():
    """The centre and corners of every inside (outside) box have exact norm < 1 (> 1). Neighbouring boxes share
    corners: each point's exact norm is computed once (about 4,500 points for 7,600 checks) and every box's
    points are still checked."""
    r = _run()
    norms: dict = {}

    def norm(x, y):
        if (x, y) not in norms:
            norms[x, y] = _norm(x, y)
        return norms[x, y]

    for b in r.inside:
        for x, y in _points(b):
            assert norm(x, y) < 1, (b, x, y)
    for b in r.outside:
        for x, y in _points(b):
            assert norm(x, y) > 1, (b, x, y)  # proved > 1 on the closed box, so in particular >= 1


@given(st.fractions(0, 1, max_denominator=10**6), st.fractions(0, 1, max_denominator=10**6))
def test_random_points_agree_with_exact_norms(x, y):
    code = _run().classify((x, y))
    if code == INSIDE:
        assert _norm(x, y) < 1
    elif code == OUTSIDE:
        assert _norm(x, y) > 1


# -- (2) the exact invariant description: a wedge in t = (mu3 - 75/64)/(omega + 2) ---------------------------

TA = enclose("(-2331529 + 4*sqrt(14082102241))/4622208", prec=200)
TB = enclose("(-571551 - 24*sqrt(28263841))/1789568", prec=200)


def _t_range(b):
    """Rigorous t-range of a box with omega + 2 > 0: t is monotone in each variable, so the corners bound it."""
    (x0, x1), (y0, y1) = b
    assert x0 + 2 > 0
    old = ctx.prec
    ctx.prec = 200
    try:
        ts = [(arb(fmpq(y.numerator, y.denominator)) - arb(fmpq(75, 64))) / arb(fmpq(x.numerator + 2 * x.denominator, x.denominator))
              for x in (x0, x1) for y in (y0, y1)]
    finally:
        ctx.prec = old
    lo = min(ts, key=lambda t: t.mid())
    hi = max(ts, key=lambda t: t.mid())
    return lo, hi


@pytest.mark.parametrize("box", [UNIT, ((F(-1), F(3)), (F(-2), F(2)))])
def test_boxes_respect_the_exact_wedge(box):
    assert TA < TB
    r = _run(box)
    assert r.inside_area > 0
    for b in r.inside:
        lo, hi = _t_range(b)
        assert lo > TA and hi < TB, b
    for b in r.outside:
        lo, hi = _t_range(b)
        assert hi < TA or lo > TB, b


# -- (3) monotonicity in the minimal width ---------------------------------------------------------------


def test_undecided_area_shrinks_when_min_width_halves():
    coarse, fine = _run(min_width=F(1, 128)), _run(min_width=F(1, 256))
    assert fine.undecided_area < coarse.undecided_area
    assert fine.inside_area >= coarse.inside_area and fine.outside_area >= coarse.outside_area
    # the same search tree: every coarse decision is kept
    assert set(coarse.cells["inside"]) <= set(fine.cells["inside"])
    assert set(coarse.cells["outside"]) <= set(fine.cells["outside"])


# -- (4) independence of the number of worker processes ------------------------------------------------------


def test_workers_do_not_change_the_result():
    box = ((F(-1), F(1)), (F(0), F(1)))
    for kw in ({}, {"target_undecided": F(1, 50)}):
        one = branch_and_bound(HE_F, box, min_width=F(1, 32), max_seconds=None, workers=1, **kw)
        two = branch_and_bound(HE_F, box, min_width=F(1, 32), max_seconds=None, workers=2, **kw)
        assert one.areas == two.areas and one.cells == two.cells and one.stopped == two.stopped


# -- stopping rules, output, errors ----------------------------------------------------------------------


def test_target_and_time_limits():
    r = _run(((F(-10), F(10)), (F(-10), F(10))), min_width=F(1, 2**12), target_undecided=F(1, 100))
    assert r.stopped == "target" and not r.partial and r.undecided_area < r.total / 100
    seen = []
    t = branch_and_bound(HE_F, UNIT, max_seconds=0.0, progress=seen.append)
    assert t.partial and t.stopped == "time" and seen and 0 <= seen[-1] <= 1
    assert t.inside_area + t.outside_area + t.undecided_area == t.total


def test_as_dict_is_json_with_exact_strings():
    d = json.loads(json.dumps(_run(min_width=F(1, 16)).as_dict()))
    assert d["params"] == ["omega", "mu3"] and d["areas"]["total"]["exact"] == "1"
    assert sum(F(d["areas"][k]["exact"]) for k in ("inside_area", "outside_area", "undecided_area")) == 1
    assert len(d["inside"]) == d["counts"]["inside"]


def test_errors():
    dlg = load_scheme(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"))
    with pytest.raises(InputError):
        branch_and_bound(analyze(dlg, max_L=1, max_n=1).norm(1, 1), UNIT)
    with pytest.raises(InputError):
        branch_and_bound(HE_F, ((0.0, 1.0), (0, 1)))
    with pytest.raises(InputError):
        branch_and_bound(HE_F, ((F(1), F(0)), (F(0), F(1))))


# -- the enclosure itself: the exact value lies in the ball --------------------------------------------------

_poly = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(-10**6, 10**6)), min_size=1, max_size=8)
_coord = st.fractions(-5, 5, max_denominator=50)


def _plain_taylor_sum(ev, tp):
    """acc = 0; acc += T_ij · Q_ij (T_00 alone), each T_ij summed term by term from scratch."""
    acc = arb(0)
    for ci, cj, const, terms in tp.coeffs:
        t = const
        for c, kl in terms:
            t = t + c * ev.P[kl]
        acc = acc + (t if (ci, cj) == (0, 0) else t * ev.Q[(ci, cj)])
    return acc


@given(_poly, _coord, _coord, st.integers(0, 6), st.integers(0, 6), st.data())
def test_taylor_enclosure_contains_exact_values(terms, x0, y0, kx, ky, data):
    poly = tuple(sorted({(a, b): c for a, b, c in terms}.items()))
    poly = tuple((a, b, c) for (a, b), c in poly)
    window = ((x0.numerator, x0.denominator, (x0 + 3).numerator, (x0 + 3).denominator),
              (y0.numerator, y0.denominator, (y0 + F(7, 3)).numerator, (y0 + F(7, 3)).denominator))
    ev = Evaluator(PlainFormula(poly, (), ()), window)
    i = data.draw(st.integers(0, 2**kx - 1))
    j = data.draw(st.integers(0, 2**ky - 1))
    sx, sy = F(3, 2**kx), F(7, 3 * 2**ky)
    u = data.draw(st.fractions(0, 1, max_denominator=1000))
    v = data.draw(st.fractions(0, 1, max_denominator=1000))
    x, y = x0 + (i + u) * sx, y0 + (j + v) * sy
    old = ctx.prec
    ctx.prec = 128
    try:
        ev._setup(kx, ky, i, j)
        ball = ev._enclose(ev.den)
        plain = _plain_taylor_sum(ev, ev.den)  # what _enclose computes, without its shortcuts: the same ball
        assert ball.mid() == plain.mid() and ball.rad() == plain.rad()
    finally:
        ctx.prec = old
    exact = sum((c * x**a * y**b for a, b, c in poly), F(0))
    lo, hi = rational_bounds(ball)
    assert F(int(lo.p), int(lo.q)) <= exact <= F(int(hi.p), int(hi.q))


def test_evaluator_caches_give_the_balls_of_a_fresh_evaluator():
    """What an Evaluator reuses within a depth (centre powers per column and row, constant Taylor terms times
    the monomial ranges) changes no ball: boxes decided one after another by one Evaluator, in an order that
    revisits columns, rows and depths, get the verdicts and states, and their D the same ball (midpoint and
    radius), as each box decided by a new Evaluator; and every polynomial's ball is the one of the plain Taylor
    sum (acc = 0; acc += T_ij · Q_ij, each T_ij summed term by term from scratch), bit for bit."""
    import random

    from subcert.analysis.region_boxes import plain_formula

    plain = plain_formula(HE_F)
    window = ((-10, 1, 10, 1), (-3, 1, 5, 2))
    rng = random.Random(3)
    boxes = []
    for kx, ky in ((3, 3), (4, 3), (3, 3), (6, 5), (6, 6), (4, 3)):
        cols, rows = rng.sample(range(2**kx), 3), rng.sample(range(2**ky), 3)
        boxes += [(kx, ky, i, j) for i in cols for j in rows for _ in range(2)]
    shared = Evaluator(plain, window)
    old = ctx.prec
    ctx.prec = 128
    try:
        for kx, ky, i, j in boxes:
            fresh = Evaluator(plain, window)
            got, want = shared.decide(kx, ky, i, j), fresh.decide(kx, ky, i, j)
            assert got == want
            shared._setup(kx, ky, i, j)
            fresh._setup(kx, ky, i, j)
            a, b = shared._enclose(shared.den), fresh._enclose(fresh.den)
            assert a.mid() == b.mid() and a.rad() == b.rad()
            for tp in [shared.den] + shared.polys:
                want = _plain_taylor_sum(shared, tp)
                got = shared._enclose(tp)
                assert got.mid() == want.mid() and got.rad() == want.rad()
    finally:
        ctx.prec = old
    assert len({(kx, ky) for kx, ky, _, _ in boxes}) == 4
    # a constant with more bits than the precision (rounded once, as by the plain sum), and a constant T_ij
    for poly in (((0, 0, 3**100 + 1),), ((0, 0, 3**100 + 1), (2, 0, 3**90 + 7), (1, 1, -5))):
        ev = Evaluator(PlainFormula(poly, (), ()), window)
        ctx.prec = 128
        try:
            ev._setup(2, 3, 1, 5)
            got, want = ev._enclose(ev.den), _plain_taylor_sum(ev, ev.den)
        finally:
            ctx.prec = old
        assert got.mid() == want.mid() and got.rad() == want.rad() and want.rad() > 0
