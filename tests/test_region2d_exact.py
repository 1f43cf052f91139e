"""Exact two-parameter criterion regions by cylindrical algebraic decomposition (region2d_exact).

Checked against three independent deciders: the exact norm at rational points (NormFormula.value), the
certified box branch-and-bound (region_boxes), and, for the paper's family (which depends on (omega, mu3) only
through t = (mu3 - 75/64)/(omega + 2)), the exact one-parameter region in t (region1d).
"""

import json
import os
from fractions import Fraction

import pytest
from flint import fmpq, fmpq_poly, fmpz_poly
from hypothesis import given, settings
from hypothesis import strategies as st

from subcert.analysis import analyze
from subcert.analysis.region1d import criterion_region
from subcert.analysis.region_boxes import branch_and_bound
from subcert.analysis.region2d_exact import WINDOW, ExactRegion2D, exact_region, sign_at
from subcert.errors import DomainError, InputError
from subcert.exact.algebraic import RealAlgebraic, real_roots
from subcert.scheme import load_scheme
from subcert.scheme.io import read_toml, scheme_from_dict

from .conftest import PROOFS, ROOT

F = Fraction
HE_PATH = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")
HE = load_scheme(HE_PATH)
TWO = load_scheme(os.path.join(ROOT, "tests", "data", "dlg-4point-two-parameter.toml"))

UNIT = ((F(0), F(1)), (F(0), F(1)))
# contains the point (-2, 75/64) where every boundary line of the paper's family meets (D vanishes there)
WIDE = ((F(-3), F(1)), (F(0), F(2)))
SMALL = ((F(-1, 2), F(1, 2)), (F(-1, 2), F(1, 2)))

# the formulas, regions and oracle answers are shared by the tests of this module (each is computed once); under
# pytest-xdist the module runs in one worker so that they are computed once per run
pytestmark = pytest.mark.xdist_group("region2d_exact")

_F: dict = {}
_R: dict = {}
_FULL: dict = {}


def formula(scheme, n, L):
    key = (id(scheme), n, L)
    if key not in _F:
        _F[key] = analyze(scheme, max_L=L, max_n=n).norm(n, L)
    return _F[key]


def region(scheme, n, L, box) -> ExactRegion2D:
    key = (id(scheme), n, L, box)
    if key not in _R:
        _R[key] = exact_region(formula(scheme, n, L), box)
    return _R[key]


def _q(v) -> fmpq:
    v = F(v) if not isinstance(v, fmpq) else v
    return v if isinstance(v, fmpq) else fmpq(v.numerator, v.denominator)


def exact_inside(f, x, y) -> bool:
    """The independent decider: the exact norm at a rational point (a pole is not in the region)."""
    p, q = f.ring.params
    try:
        return f.value({p: _q(x), q: _q(y)}) < 1
    except DomainError:
        return False


# the cases: (scheme, n = smoothness + 1, L, box); the paper's family at L = 1 for C^0, C^1, C^2
HE_CASES = [(HE, n, 1, box) for n in (1, 2, 3) for box in (UNIT, WIDE)]
TWO_CASES = [(TWO, 1, 1, SMALL), (TWO, 2, 1, SMALL), (TWO, 1, 2, SMALL), (TWO, 2, 2, SMALL)]
CASES = HE_CASES + TWO_CASES
IDS = [f"{'he' if s is HE else 'two'}-n{n}-L{L}-{'unit' if b is UNIT else 'wide' if b is WIDE else 'small'}"
       for s, n, L, b in CASES]


# -- structure ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_decomposition_is_well_formed(case):
    s, n, L, box = case
    r = region(s, n, L, box)
    (x0, x1), (y0, y1) = box
    assert r.critical[0] == RealAlgebraic.rational(x0) and r.critical[-1] == RealAlgebraic.rational(x1)
    assert all(a < b for a, b in zip(r.critical, r.critical[1:]))
    assert len(r.columns) == len(r.critical) - 1
    for col in r.columns:
        assert col.lower.cmp_rational(col.sample_x) < 0 < col.upper.cmp_rational(col.sample_x)
        # the first and last sections are the window edges y = y0, y = y1
        assert WINDOW in col.sections[0].roles and col.sections[0].sample == RealAlgebraic.rational(y0)
        assert WINDOW in col.sections[-1].roles and col.sections[-1].sample == RealAlgebraic.rational(y1)
        assert all(a.sample < b.sample for a, b in zip(col.sections, col.sections[1:]))
        assert len(col.sectors) == len(col.sections) - 1 == len(col.samples)
    # every rational critical value has its stack; the irrational ones are listed as undecided
    assert len(r.stacks) + len(r.undecided_lines) == len(r.critical)
    assert r.inside_cells() and any(not v for col in r.columns for v in col.sectors)


def test_paper_family_is_degenerate_at_one_point():
    """All boundary curves are lines through (-2, 75/64): x = -2 is critical and the whole stack over it is
    decided exactly; the point itself is a pole."""
    r = region(HE, 1, 1, WIDE)
    assert any(c == RealAlgebraic.rational(-2) for c in r.critical)
    st_ = r.stacks["-2"]
    assert any(p == RealAlgebraic.rational(F(75, 64)) for p in st_.points)
    assert r.contains((F(-2), F(75, 64))) is False
    with pytest.raises(DomainError):
        formula(HE, 1, 1).value({"omega": fmpq(-2), "mu3": fmpq(75, 64)})
    for y in (F(1, 3), F(75, 64) - F(1, 10**9), F(75, 64) + F(1, 10**9), F(19, 10)):
        assert r.contains((F(-2), y)) == exact_inside(formula(HE, 1, 1), -2, y)


# -- (a) agreement with the certified box branch-and-bound ------------------------------------------------


def _points(b):
    (x0, x1), (y0, y1) = b
    yield (x0 + x1) / 2, (y0 + y1) / 2
    for x in (x0, x1):
        for y in (y0, y1):
            yield x, y


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_agrees_with_branch_and_bound(case):
    s, n, L, box = case
    r = region(s, n, L, box)
    bb = branch_and_bound(formula(s, n, L), box, min_width=F(1, 128), max_seconds=None)
    assert bb.outside
    if s is TWO or n == 1:  # (for n = 2, 3 the paper's inside wedges are too thin for boxes of width 1/128)
        assert bb.inside
    # every box: inside boxes have norm < 1 on the closed box, so also on the arcs through them
    step_in = max(1, len(bb.inside) // 150)
    step_out = max(1, len(bb.outside) // 150)
    for b in bb.inside[::step_in]:
        for p in _points(b):
            assert r.contains(p) is True, (b, p)
    for b in bb.outside[::step_out]:
        for p in _points(b):
            assert r.contains(p) is False, (b, p)


# -- (b) both sides of every section, and points on rational sections ------------------------------------


def _near(col, k, x):
    """Rational y just below and just above section k of the column over the rational x, strictly between
    it and its neighbours (from the isolating intervals)."""
    here = col.sections[k].at(x)
    below, above = col.sections[k - 1].at(x), col.sections[k + 1].at(x)
    gap = fmpq(1, 10**6)
    while not (below.hi < here.lo and here.hi < above.lo) or here.hi - here.lo > gap:
        for a in (below, here, above):
            a.refine()
    if here.is_rational():
        d = min(gap, (here.lo - below.hi) / 2, (above.lo - here.hi) / 2)
        return here.lo - d, here.lo + d, here
    return here.lo, here.hi, here


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_both_sides_of_every_section(case):
    s, n, L, box = case
    f = formula(s, n, L)
    r = region(s, n, L, box)
    checked = 0
    for col in r.columns:
        xs = [col.sample_x]
        # a second abscissa: between the lower end and the sample
        lo = col.lower
        xs.append(lo.rational_between(RealAlgebraic.rational(col.sample_x)) if not lo.is_rational()
                  else (lo.lo + col.sample_x) / 2)
        for x in xs:
            for k in range(1, len(col.sections) - 1):
                yb, ya, here = _near(col, k, x)
                assert r.contains((x, yb)) == exact_inside(f, x, yb) == col.sectors[k - 1]
                assert r.contains((x, ya)) == exact_inside(f, x, ya) == col.sectors[k]
                if here.is_rational():  # a rational point on the arc itself
                    assert r.contains((x, here.lo)) == exact_inside(f, x, here.lo) == col.sections[k].inside
                checked += 1
    assert checked > 0


_unit = st.fractions(0, 1, max_denominator=10**4)
_wide_x = st.fractions(-3, 1, max_denominator=200)
_wide_y = st.fractions(0, 2, max_denominator=200)
_small = st.fractions(F(-1, 2), F(1, 2), max_denominator=300)


@settings(max_examples=60)
@given(_unit, _unit, st.sampled_from([1, 2, 3]))
def test_random_points_paper_family(x, y, n):
    assert region(HE, n, 1, UNIT).contains((x, y)) == exact_inside(formula(HE, n, 1), x, y)


@settings(max_examples=60)
@given(_wide_x, _wide_y, st.sampled_from([1, 2, 3]))
def test_random_points_paper_family_wide(x, y, n):
    assert region(HE, n, 1, WIDE).contains((x, y)) == exact_inside(formula(HE, n, 1), x, y)


@settings(max_examples=60)
@given(_small, _small, st.sampled_from([(1, 1), (2, 1), (1, 2), (2, 2)]))
def test_random_points_two_parameter_family(x, y, nL):
    n, L = nL
    assert region(TWO, n, L, SMALL).contains((x, y)) == exact_inside(formula(TWO, n, L), x, y)


def test_two_parameter_family_on_v_zero_is_the_dlg_region():
    """On v = 0 the test family is DLG: the L = 2, C^1 region there is 0 < w < (sqrt(5) - 1)/8."""
    r = region(TWO, 2, 2, SMALL)
    # (sqrt 5 - 1)/8 is the positive root of 16 w^2 + 4 w - 1
    w_edge = real_roots(fmpz_poly([-1, 4, 16]))[1]
    lo, hi = w_edge.lo, w_edge.hi
    for w in (F(-1, 3), F(-1, 10**6), F(1, 10**6), F(1, 10), F(int(lo.p), int(lo.q)), F(int(hi.p), int(hi.q)),
              F(2, 5)):
        expected = 0 < w and w_edge.cmp_rational(fmpq(w.numerator, w.denominator)) > 0
        assert r.contains((w, F(0))) == expected, w
    assert r.contains((F(0), F(0))) is False


# -- (c) the paper's family: the 2-D region is the 1-D region in t mapped back ------------------------------


def _t_formula(n):
    """The norm formula along omega = -1, mu3 = 75/64 + t: a one-parameter family in t."""
    data = dict(read_toml(HE_PATH))
    data["parameters"] = ["t"]
    data["symbol"] = data["symbol"].replace("mu3", "(75/64 + t)").replace("omega", "(-1)")
    return analyze(scheme_from_dict(data), max_L=1, max_n=n).norm(n, 1)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_paper_family_agrees_with_the_region_in_t(n):
    f2 = formula(HE, n, 1)
    r = region(HE, n, 1, WIDE)
    reg1 = criterion_region(_t_formula(n))
    ends = [e for iv in reg1.intervals for e in (iv.lower, iv.upper) if e is not None]
    assert ends
    # exact points on both sides of each line mu3 = 75/64 + T (omega + 2), T an endpoint in t
    xs = [F(-3), F(-5, 2), F(-21, 10), F(-19, 10), F(-1), F(0), F(1, 3), F(1)]
    checked = 0
    for T in ends:
        while T.hi - T.lo > fmpq(1, 10**8) and not T.is_rational():
            T.refine()
        d = fmpq(1, 10**9)
        for t in (T.lo - d, T.hi + d):
            for x in xs:
                y = F(75, 64) + F(int(t.p), int(t.q)) * (x + 2)
                if not 0 <= y <= 2:
                    continue
                t_pt = fmpq((y - F(75, 64)).numerator, (y - F(75, 64)).denominator) / fmpq(x.numerator + 2 * x.denominator, x.denominator)
                assert r.contains((x, y)) == reg1.contains(t_pt) == exact_inside(f2, x, y)
                checked += 1
    assert checked >= 2 * len(ends)
    # the boundary curves are exactly the lines of the endpoints: each boundary polynomial, restricted to
    # omega = -1, mu3 = 75/64 + t, vanishes at an endpoint, and each endpoint is a root of one of them
    restricted = []
    for p in r.boundary_polynomials():
        acc = fmpq_poly([])
        for (a, b), c in p.to_dict().items():
            acc += int(c) * (-1) ** int(a) * fmpq_poly([fmpq(75, 64), 1]) ** int(b)
        restricted.append(acc)
    for T in ends:
        assert any(sign_at(q, T) == 0 for q in restricted), T
    for q in restricted:
        assert any(sign_at(q, T) == 0 for T in ends)


# -- output, errors ----------------------------------------------------------------------------------------


def test_as_dict_is_json_with_exact_strings():
    r = region(HE, 2, 1, UNIT)
    d = json.loads(json.dumps(r.as_dict()))
    assert d["params"] == ["omega", "mu3"] and d["box"] == [["0", "1"], ["0", "1"]]
    assert d["critical_x"][0]["exact"] == "0" and d["critical_x"][-1]["exact"] == "1"
    assert any("sqrt" in c["exact"] for c in d["critical_x"])  # closed forms of quadratic irrationals
    assert d["counts"]["columns"] == len(d["columns"]) and d["boundary_polynomials"]
    col = d["columns"][0]
    assert len(col["sectors"]) == len(col["sections"]) - 1


def test_errors():
    dlg = load_scheme(os.path.join(PROOFS, "literature", "dyn-levin-gregory-4point-family.toml"))
    with pytest.raises(InputError):
        exact_region(analyze(dlg, max_L=1, max_n=1).norm(1, 1), UNIT)
    with pytest.raises(InputError):
        exact_region(formula(HE, 1, 1), ((0.0, 1.0), (0, 1)))
    with pytest.raises(InputError):
        exact_region(formula(HE, 1, 1), ((F(1), F(0)), (F(0), F(1))))
    with pytest.raises(InputError):
        region(HE, 1, 1, UNIT).contains((F(2), F(0)))


# -- (d) the reduced projection against the full one (a brute-force oracle), and its pieces ---------------


def _grid_and_sections(r_full, box, k=9):
    """Rational points: a k x k grid of the box, and points just below, on (when rational) and just above every
    interior section of the full decomposition over its columns' sample abscissae."""
    (x0, x1), (y0, y1) = box
    pts = [(x0 + (x1 - x0) * F(i, k - 1), y0 + (y1 - y0) * F(j, k - 1)) for i in range(k) for j in range(k)]
    for col in r_full.columns:
        x = col.sample_x
        for s in range(1, len(col.sections) - 1):
            yb, ya, here = _near(col, s, x)
            pts += [(x, yb), (x, ya)] + ([(x, here.lo)] if here.is_rational() else [])
    return pts


def full_oracle(scheme, n, L, box):
    """The full projection's region (with the module's default settings) and its answers at the points of
    _grid_and_sections: (region, points, [region.contains(p) for each point])."""
    key = (id(scheme), n, L, box)
    if key not in _FULL:
        full = exact_region(formula(scheme, n, L), box, projection="full")
        pts = _grid_and_sections(full, box)
        _FULL[key] = full, pts, [full.contains(p) for p in pts]
    return _FULL[key]


REDUCED_CASES = HE_CASES + TWO_CASES


@pytest.mark.parametrize("case", REDUCED_CASES, ids=IDS)
def test_reduced_projection_gives_the_full_region(case):
    s, n, L, box = case
    full, pts, answers = full_oracle(s, n, L, box)
    red = region(s, n, L, box)
    assert red.projection == "reduced" and full.projection == "full"
    assert len(pts) > 81
    for p, want in zip(pts, answers):
        assert red.contains(p) == want, p
    # the boundary curves are a property of the region, not of the decomposition
    assert sorted(map(str, red.boundary_polynomials())) == sorted(map(str, full.boundary_polynomials()))
    # and the reduced basis is smaller: no numerator is needed, factors without zeros in the box are dropped
    assert len(red.polynomials) < len(full.polynomials)
    assert red.resultants < full.resultants


@pytest.mark.parametrize("case", [HE_CASES[1], HE_CASES[3], TWO_CASES[3]],
                         ids=["he-n1-wide", "he-n2-wide", "two-n2-L2"])
def test_resultants_skipped_for_apart_zero_sets_give_the_same_region(case, monkeypatch):
    """With the separation test on for every pair (it is off by default), pairs whose
    zero-set enclosures are apart get no resultant, and the region is still the full projection's (the full
    projection as made by default, every pairwise resultant computed)."""
    import subcert.analysis.region2d_exact as mod

    s, n, L, box = case
    full, pts, answers = full_oracle(s, n, L, box)  # before the separation test is switched on
    assert full.skipped == 0
    monkeypatch.setattr(mod, "SEPARATE_FROM", 0)
    sep = exact_region(formula(s, n, L), box)
    assert sep.skipped > 0
    for p, want in zip(pts, answers):
        assert sep.contains(p) == want, p
    assert sorted(map(str, sep.boundary_polynomials())) == sorted(map(str, full.boundary_polynomials()))


def test_zero_free_test_is_exact():
    from flint import fmpz_mpoly_ctx

    from subcert.analysis.region2d_exact import _Cache

    ctx = fmpz_mpoly_ctx.get(("x", "y"), "lex")
    x, y = ctx.gens()
    cache = _Cache(((fmpq(0), fmpq(1)), (fmpq(0), fmpq(1))), "y")
    # a circle strictly inside the box (no zero on the edges): not zero-free
    inner = (4 * x - 2) ** 2 + (4 * y - 2) ** 2 - 1
    assert cache.zero_free("inner", inner) is False
    # a circle around the box, a line missing it, a positive definite form: zero-free
    assert cache.zero_free("outer", (2 * x - 1) ** 2 + (2 * y - 1) ** 2 - 400) is True
    assert cache.zero_free("line", x + y + 1) is True
    assert cache.zero_free("pos", x ** 2 + y ** 2 + 1) is True
    assert cache.zero_free("edge", x + y - 2) is False  # touches the corner (1, 1)
    assert cache.zero_free("x", 3 * x - 1) is False and cache.zero_free("x2", 3 * x - 4) is True
    # the nodal cubic Y^2 = X^2 (X - 3), X = 4x - 2, Y = 4y - 2: its only real point in the box is the isolated
    # point (1/2, 1/2) (the branch X >= 3 lies right of the box); an isolated point is a zero too
    acnode = (4 * y - 2) ** 2 - (4 * x - 2) ** 2 * (4 * x - 5)
    assert len(acnode.factor()[1]) == 1
    assert cache.zero_free("acnode", acnode) is False
    assert cache.zero_free("acnode+", acnode + 1) is True


def test_paper_family_L2_agrees_with_boxes():
    """L = 2, C^0 on the unit window: the reduced decomposition against the certified box branch-and-bound
    (whose boxes are all outside there: the inside wedges are thinner than 1/32) and, on its inside sectors,
    against the exact norm at their samples."""
    f = formula(HE, 1, 2)
    r = region(HE, 1, 2, UNIT)
    bb = branch_and_bound(f, UNIT, min_width=F(1, 32), max_seconds=None)
    assert bb.outside
    inside = r.inside_cells()
    assert inside
    for i, k in inside:
        x, y = r.columns[i].samples[k]
        assert exact_inside(f, x, y) is True
    for boxes_, want in ((bb.inside, True), (bb.outside, False)):
        for b in boxes_[::max(1, len(boxes_) // 200)]:
            for p in _points(b):
                assert r.contains(p) is want, (b, p)


def test_L3_agrees_with_boxes_and_the_exact_norm():
    """L = 3 (the merged per-class decompositions; the paper's family at L = 3 takes tens of seconds, see
    bench/bench_region2d_exact.py): the two-parameter test family, C^0, against the certified box
    branch-and-bound at corners and centres of its decided boxes, and against the exact norm at every inside
    sector's sample and on both sides of the sections of a few columns."""
    f = formula(TWO, 1, 3)
    r = region(TWO, 1, 3, SMALL)
    assert r.L == 3 and r.projection == "reduced"
    bb = branch_and_bound(f, SMALL, min_width=F(1, 64), max_seconds=None)
    assert bb.inside and bb.outside
    for boxes_, want in ((bb.inside, True), (bb.outside, False)):
        for b in boxes_[::max(1, len(boxes_) // 40)]:
            for p in _points(b):
                assert r.contains(p) is want, (b, p)
    inside = r.inside_cells()
    assert inside
    for i, k in inside[::max(1, len(inside) // 40)]:
        x, y = r.columns[i].samples[k]
        assert exact_inside(f, x, y) is True
    for col in r.columns[::max(1, len(r.columns) // 12)]:
        x = col.sample_x
        for k in range(1, len(col.sections) - 1):
            yb, ya, _ = _near(col, k, x)
            assert r.contains((x, yb)) == exact_inside(f, x, yb) == col.sectors[k - 1]
            assert r.contains((x, ya)) == exact_inside(f, x, ya) == col.sectors[k]
