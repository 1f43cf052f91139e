"""Exact one-parameter regions and real algebraic numbers."""

import os
from fractions import Fraction

from flint import fmpq, fmpz_poly
from hypothesis import given
from hypothesis import strategies as st

from subcert.analysis import analyze
from subcert.analysis.region1d import Differences, criterion_region, norm_formula_for, region_1d, regions_1d
from subcert.exact.algebraic import RealAlgebraic, real_roots, simplest_between
from subcert.exact.balls import enclose, rational_bounds
from subcert.scheme import load_scheme

from .conftest import LITERATURE, PROOFS

DLG = load_scheme(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"))
HIDS = load_scheme(os.path.join(LITERATURE, "hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml"))


def _region(s, n, L):
    an = analyze(s, max_L=L, max_n=n)
    return criterion_region(an.norm(n, L)), an.norm(n, L)


def test_dyn_levin_gregory_C1_region_is_exact():
    reg, _ = _region(DLG, 2, 2)
    (iv,) = reg.intervals
    assert str(iv.lower) == "0" and str(iv.upper) == "(-1 + sqrt(5))/8"


def test_hassan_ternary_C2_region_is_exact():
    reg, _ = _region(HIDS, 3, 1)
    (iv,) = reg.intervals
    assert (str(iv.lower), str(iv.upper)) == ("1/15", "1/9")


def _check_endpoints(reg, formula, param):
    """Exact norms at rational points just inside and just outside every endpoint agree with the region."""
    for iv in reg.intervals:
        for end, inside_dir in ((iv.lower, 1), (iv.upper, -1)):
            if end is None or any(end == p for p in reg.poles):
                continue
            for k in (10**3, 10**6):
                lo, hi = rational_bounds(end.enclosure(80))
                for q in (hi + fmpq(1, k), lo - fmpq(1, k)):
                    v = formula.value({param: Fraction(int(q.p), int(q.q))})
                    assert (v < 1) == reg.contains(q), (str(end), q, v)


def test_endpoints_checked_from_both_sides_dlg():
    for n, L in ((1, 1), (1, 2), (2, 2)):
        reg, f = _region(DLG, n, L)
        _check_endpoints(reg, f, "w")


def test_endpoints_checked_from_both_sides_he_line():
    s = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")).at({"omega": Fraction(3, 1000)})
    for n in (1, 2, 3):
        reg, f = _region(s, n, 1)
        assert len(reg.intervals) == 1
        _check_endpoints(reg, f, "mu3")


@given(st.fractions(min_value=-1, max_value=1, max_denominator=97))
def test_membership_equals_exact_norm(w):
    reg, f = _region(DLG, 2, 2)
    assert reg.contains(fmpq(w.numerator, w.denominator)) == (f.value({"w": w}) < 1)


@given(st.lists(st.integers(-20, 20), min_size=2, max_size=6))
def test_real_roots_are_isolated_and_confirmed(coeffs):
    p = fmpz_poly(coeffs)
    if p.degree() < 1:
        return
    roots = real_roots(p)
    for a, b in zip(roots, roots[1:]):
        assert a < b
    for r in roots:
        if not r.is_rational():
            from subcert.exact.algebraic import eval_q
            assert eval_q(r.poly, r.lo) * eval_q(r.poly, r.hi) < 0
    # the number of real roots equals the number found by FLINT's complex root isolation with zero imaginary part
    distinct = sum(1 for f, _ in p.factor()[1] for c, _ in f.complex_roots() if c.imag == 0)
    assert len(roots) == distinct


def test_closed_forms_evaluate_back():
    for p in (fmpz_poly([-5, 0, 1]), fmpz_poly([-1, -4, 16]), fmpz_poly([1, -6, -3])):
        for r in real_roots(p):
            ball = enclose(str(r))
            lo, hi = rational_bounds(ball)
            assert r.cmp_rational(lo - fmpq(1, 10**20)) > 0 and r.cmp_rational(hi + fmpq(1, 10**20)) < 0


def test_simplest_between():
    assert simplest_between(fmpq(36721, 100000), fmpq(36722, 100000)) == fmpq(112, 305)
    assert simplest_between(fmpq(-1, 2), fmpq(1, 2)) == 0
    assert RealAlgebraic.rational(Fraction(1, 3)).rational_between(RealAlgebraic.rational(Fraction(1, 2))) == fmpq(2, 5)


@given(st.lists(st.integers(-30, 30), min_size=2, max_size=8),
       st.fractions(min_value=-3, max_value=3, max_denominator=20), st.fractions(min_value=0, max_value=3, max_denominator=20))
def test_descartes_bound_is_an_upper_bound(coeffs, lo, width):
    from subcert.analysis.region1d import _descartes_bound

    p = fmpz_poly(coeffs)
    if p.degree() < 1 or width == 0:
        return
    a, b = fmpq(lo.numerator, lo.denominator), fmpq((lo + width).numerator, (lo + width).denominator)
    # roots in (a, b) counted with multiplicity, from the factorisation
    inside = sum(e for f, e in p.factor()[1] for r in real_roots(f) if r.cmp_rational(a) > 0 and r.cmp_rational(b) < 0)
    bound = _descartes_bound(p, a, b)
    assert bound >= inside
    from subcert.exact.algebraic import eval_q
    if eval_q(p, a) != 0 and eval_q(p, b) != 0:
        assert (bound - inside) % 2 == 0  # Descartes: the excess is even (no roots at the ends)


@given(st.lists(st.integers(-40, 40), min_size=2, max_size=8),
       st.one_of(st.none(), st.fractions(min_value=-4, max_value=4, max_denominator=12)),
       st.one_of(st.none(), st.fractions(min_value=-4, max_value=4, max_denominator=12)))
def test_sturm_count_equals_isolated_roots(coeffs, lo, hi):
    from subcert.exact.algebraic import count_real_roots

    p = fmpz_poly(coeffs)
    if p.degree() < 1:
        return
    lo = None if lo is None else fmpq(lo.numerator, lo.denominator)
    hi = None if hi is None else fmpq(hi.numerator, hi.denominator)
    for f, _ in p.factor()[1]:
        want = sum(1 for r in real_roots(f)
                   if (lo is None or r.cmp_rational(lo) > 0) and (hi is None or r.cmp_rational(hi) < 0))
        assert count_real_roots(f, lo, hi) == want


@given(st.lists(st.integers(-10**6, 10**6), min_size=2, max_size=8))
def test_root_bound_holds_every_complex_root(coeffs):
    from flint import arb

    from subcert.analysis.region1d import _root_bound

    p = fmpz_poly(coeffs)
    if p.degree() < 1:
        return
    B = arb(_root_bound([p]))
    assert all(abs(c).upper() < B for c, _ in p.complex_roots())


@given(st.lists(st.integers(-30, 30), min_size=2, max_size=8), st.fractions(min_value=-3, max_value=3, max_denominator=20),
       st.booleans())
def test_ray_variations_bound_the_roots_on_the_ray(coeffs, x0, right):
    from subcert.analysis.region1d import _ray_variations

    p = fmpz_poly(coeffs)
    if p.degree() < 1:
        return
    e = RealAlgebraic.rational(Fraction(x0))
    a, b = (e, None) if right else (None, e)
    on_ray = sum(m for f, m in p.factor()[1] for r in real_roots(f)
                 if (r.cmp_rational(e.lo) > 0) == right and r.cmp_rational(e.lo) != 0)
    assert _ray_variations(p, a, b) >= on_ray


@given(st.lists(st.integers(-10**9, 10**9), min_size=2, max_size=8),
       st.fractions(min_value=-2, max_value=2, max_denominator=1000), st.fractions(min_value=0, max_value=1, max_denominator=1000))
def test_taylor_enclosure_contains_the_values(coeffs, lo, width):
    from flint import arb_poly

    from subcert.analysis.region1d import _cell_enclosure, _centered
    from subcert.exact.algebraic import eval_q

    p = fmpz_poly(coeffs)
    a, b = fmpq(lo.numerator, lo.denominator), fmpq((lo + width).numerator, (lo + width).denominator)
    lo_v, hi_v = rational_bounds(_centered(arb_poly(p), _cell_enclosure(a, b)))  # the ball's exact ends
    for t in (0, fmpq(1, 3), fmpq(1, 2), 1):
        assert lo_v <= eval_q(p, a + t * (b - a)) <= hi_v


def _he_line_formula(n, L):
    s = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")).at({"omega": Fraction(3, 1000)})
    return analyze(s, max_L=L, max_n=n).norm(n, L)


def test_quick_decisions_are_sound_both_ways():
    """An interval the enclosures call inside has norm < 1 at its rational points, one they call outside has
    norm > 1 there: both answers occur, and each is checked against the exact norm."""
    from subcert.analysis.region1d import _Formula

    f = _he_line_formula(2, 2)
    F = _Formula(f)
    (iv,) = criterion_region(f).intervals
    a = iv.lower.rational_between(iv.upper)
    b = RealAlgebraic.rational(a).rational_between(iv.upper)  # a < b, both inside
    inner = [(a + (b - a) * fmpq(k, 40), a + (b - a) * fmpq(k + 1, 40)) for k in range(40)]
    outer = [(fmpq(k, 100) - fmpq(1, 400), fmpq(k, 100) + fmpq(1, 400)) for k in range(-60, 60)]
    seen = set()
    for lo, hi in inner + outer:
        quick, _ = F.quick_decision(lo, hi)
        if quick is None:
            continue
        seen.add(quick)
        for t in (0, fmpq(1, 3), 1):
            q = lo + t * (hi - lo)
            v = f.value({"mu3": Fraction(int(q.p), int(q.q))})
            assert (v < 1) == quick, (q, v, quick)
    assert seen == {True, False}


def test_cells_counted_as_the_critical_points():
    """cells = 1 + the number of distinct real roots of the N_j and D in the window (isolated one by one)."""
    from subcert.analysis.region1d import _Formula, _factor_key

    for f, window in ((_he_line_formula(2, 2), (None, None)), (_he_line_formula(1, 2), (fmpq(-1, 2), fmpq(1, 2)))):
        F = _Formula(f)
        factors = {_factor_key(g): g for p in [F.D] + [nj for c in F.classes for nj in c] if p.degree() > 0
                   for g, _ in p.factor()[1]}
        lo, hi = window
        n_roots = sum(1 for g in factors.values() for r in real_roots(g)
                      if (lo is None or r.cmp_rational(lo) > 0) and (hi is None or r.cmp_rational(hi) < 0))
        assert criterion_region(f, window).cells == n_roots + 1


def test_endpoints_checked_from_both_sides_he_line_L2_and_window():
    for n in (1, 2, 3):
        f = _he_line_formula(n, 2)
        reg = criterion_region(f)
        assert len(reg.intervals) == 1
        _check_endpoints(reg, f, "mu3")
        # a window cutting the interval: the same ends inside it, the window's edge where it cuts
        iv = reg.intervals[0]
        mid = iv.lower.rational_between(iv.upper)
        cut = criterion_region(f, (mid, None))
        (civ,) = cut.intervals
        assert civ.edge_lower and civ.lower.lo == mid and civ.upper == iv.upper


def test_a_class_equal_to_one_on_a_whole_cell_is_outside():
    """Class sums |w| + |1 + w^2 - w| and (1 + w^2)/2 over D = 1 + w^2: the norm is exactly 1 for w > 0 and
    above 1 for w < 0, so the region is empty, on bounded and unbounded windows alike."""
    from subcert.analysis.norms import NormFormula, ResidueClass
    from subcert.exact.ratfunc import Ring

    ring = Ring(["w"])
    w = ring.gen("w")
    one = w ** 0
    f = NormFormula(1, 1, 2, ring, one + w ** 2, (ResidueClass((0,), (w, one + w ** 2 - w)),
                                                  ResidueClass((1,), ((one + w ** 2) / 2,))))
    for window in ((None, None), (fmpq(-1), fmpq(1)), (fmpq(0), None), (fmpq(1, 3), fmpq(5))):
        reg = criterion_region(f, window)
        assert reg.intervals == []
        for q in (fmpq(-1, 2), fmpq(1, 2), fmpq(3)):
            assert not reg.contains(q) and f.value({"w": Fraction(int(q.p), int(q.q))}) >= 1


def test_orders_sharing_their_difference_symbols_give_the_formulas_and_regions_made_alone():
    """regions_1d (the difference symbols and sigma_m's multiplicity shared between the orders, in any order) gives
    exactly what region_1d gives for each order alone, and analyze's formula for that n and L."""
    he = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")).at({"omega": Fraction(3, 1000)})
    for s, orders, L in ((he, [2, 0, 1], 1), (DLG, [1, 0], 2), (HIDS, [0, 2, 1], 1)):
        d = Differences(s)
        for n in orders:
            assert norm_formula_for(s, n, L, d) == norm_formula_for(s, n, L) == analyze(s, max_L=L).norm(n + 1, L)
        shared = list(regions_1d(s, orders, L, (None, None)))
        assert [n for n, _, _ in shared] == orders
        for n, reg, f in shared:
            alone, g = region_1d(s, n, L, (None, None))
            assert f == g and reg.cells == alone.cells and reg.poles == alone.poles
            assert [(str(a.lower), str(a.upper)) for a in reg.intervals] == \
                [(str(b.lower), str(b.upper)) for b in alone.intervals]
