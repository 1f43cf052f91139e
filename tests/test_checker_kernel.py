"""The checker's arithmetic (certify/kernel.py) against FLINT and exact oracles built here."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from flint import fmpq, fmpq_mat, fmpq_poly
from hypothesis import given, settings
from hypothesis import strategies as st

from subcert.certify import check as C
from subcert.certify import kernel as K
from subcert.certify.problem import condition_holds, qvalue

small = st.integers(-6, 6)


def fpoly(p):
    return fmpq_poly([fmpq(c.numerator, c.denominator) for c in map(F, p)])


def as_fractions(p: fmpq_poly) -> list:
    return [F(int(c.p), int(c.q)) for c in p.coeffs()]


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 5).flatmap(lambda n: st.lists(st.lists(small, min_size=n, max_size=n), min_size=n, max_size=n)))
def test_rank_det_charpoly_match_flint(rows):
    A = [[F(x) for x in r] for r in rows]
    M = fmpq_mat(len(A), len(A), [fmpq(x) for r in rows for x in r])
    rank, det = K.echelon(A)
    assert rank == M.rank()
    assert det == F(int(M.det().p), int(M.det().q))
    want = [M.charpoly()(t) for t in range(len(A) + 1)]  # N + 1 values: the whole characteristic polynomial
    assert [K.char_at(A, F(t)) for t in range(len(A) + 1)] == [F(int(v.p), int(v.q)) for v in want]


@settings(max_examples=60, deadline=None)
@given(st.lists(small, min_size=1, max_size=6), st.integers(2, 4), st.integers(1, 3))
def test_iterated_symbol_matches_flint(a, m, L):
    a = [F(x) for x in a]
    want = fmpq_poly([1])
    for l in range(L):
        up = [0] * ((len(a) - 1) * m**l + 1)
        for i, c in enumerate(a):
            up[i * m**l] = c
        want *= fpoly(up)
    got = K.trim(K.iterate(a, m, L, F(1), lambda x, y: x + y, lambda x, y: x * y))
    assert got == as_fractions(want)


@settings(max_examples=60, deadline=None)
@given(st.lists(small, min_size=1, max_size=6), st.integers(2, 4), st.integers(0, 3))
def test_sigma_division(q, m, n):
    q = K.trim([F(x) for x in q])
    if not q:
        return
    sig = fmpq_poly([1] * m)
    a = as_fractions(fpoly(q) * sig**n)
    assert K.divide_sigma(a, m, n) == q
    assert K.divide_sigma([[x] if x else [] for x in a], m, n) == \
        [[x] if x else [] for x in q]
    if n:
        bad = K.add(a, [F(1)])  # a + 1 is not divisible by sigma_m (its value at a primitive m-th root is 1)
        with pytest.raises(K.Fails):
            K.divide_sigma(bad, m, n)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-5, 5), min_size=1, max_size=4, unique=True), st.booleans())
def test_root_counting_is_exact(roots, square_factor):
    """p = Π (x − r_i) (x² + 1), with a squared factor or not: Sturm counts the distinct real roots in
    intervals with rational and quadratic ends."""
    K.reset_work()
    p = fmpq_poly([1, 0, 1])
    for r in roots:
        p *= fmpq_poly([-r, 1]) ** (2 if square_factor else 1)
    P = as_fractions(p)
    assert K.real_root_count(P) == len(roots)
    for lo, hi in ((F(-1, 2), F(7, 3)), (F(-6), F(0)), (F(1, 3), F(1, 2))):
        assert K.roots_in(P, K.rational(lo), K.rational(hi)) == sum(lo < r < hi for r in roots)
    s2 = (F(0), F(1), F(2))  # sqrt(2) as an end: roots in (-sqrt 2, sqrt 2) are -1, 0, 1
    neg = (F(0), F(-1), F(2))
    assert K.roots_in(P, neg, s2) == sum(-1 <= r <= 1 for r in roots)


def test_qsign_and_quadratic_conditions():
    assert K.qsign(F(-7, 5), F(1), F(2)) == 1       # sqrt 2 > 1.4
    assert K.qsign(F(-3, 2), F(1), F(2)) == -1      # sqrt 2 < 1.5
    assert K.qsign(F(-2), F(1), F(4)) == 0          # sqrt 4 = 2
    assert qvalue("sqrt(2)*sqrt(2) + 1/3", {}, "k") == (F(7, 3), F(0), F(2))
    assert qvalue("sqrt(9/4)", {}, "k") == (F(3, 2), F(0), F(0))
    assert condition_holds("1 + sqrt(2) < w", {"w": F(24143, 10000)}, "k")
    assert not condition_holds("1 + sqrt(2) < w", {"w": F(24142, 10000)}, "k")
    assert condition_holds("w^2 - 2 < 0 < w", {"w": F(141, 100)}, "k")


def test_join_and_the_checker_reexports():
    assert K.join([(F(1), F(2)), (F(0), F(1)), (F(3), F(4), 9)]) == [[F(0), F(2)], [F(3), F(4)]]
    assert C.Malformed is K.Malformed and C.Fails is K.Fails and C.Refuted is K.Refuted
    with pytest.raises(K.Malformed, match="MAX_DIGITS"):
        K.num("1" * (K.MAX_DIGITS + 1), "k")
    with pytest.raises(K.Malformed):
        K.num("1/0", "k")
