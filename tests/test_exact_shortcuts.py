"""The exact shortcuts of the smoothness search give the values of the plain definitions: the simplest
rational between two bounds (integer continued fraction) and the tail bound Σ_{r≥1} |p_r| δ^r (FLINT)."""

from fractions import Fraction

from flint import fmpq, fmpq_poly
from hypothesis import given
from hypothesis import strategies as st

from subcert.analysis.regularity import simplest_between
from subcert.analysis.smoothness import _tail


def _simplest_by_recursion(lo: Fraction, hi: Fraction) -> Fraction:
    if lo <= 0 <= hi:
        return Fraction(0)
    if hi < 0:
        return -_simplest_by_recursion(-hi, -lo)
    f = lo.numerator // lo.denominator
    if f == lo or f + 1 <= hi:
        return Fraction(f) if f == lo else Fraction(f + 1)
    return f + 1 / _simplest_by_recursion(1 / (hi - f), 1 / (lo - f))


rationals = st.fractions(max_denominator=10**12).filter(lambda q: abs(q) < 10**9)


@given(rationals, st.fractions(min_value=0, max_denominator=10**15).filter(lambda w: w < 10**6))
def test_simplest_between_is_the_continued_fraction_recursion(lo, width):
    hi = lo + width
    got = simplest_between(lo, hi)
    assert type(got) is Fraction and lo <= got <= hi
    assert got == _simplest_by_recursion(lo, hi)
    assert simplest_between(lo, lo) == lo


def test_simplest_between_examples():
    assert simplest_between(Fraction(36721, 100000), Fraction(36722, 100000)) == Fraction(112, 305)
    assert simplest_between(Fraction(-1, 2), Fraction(1, 3)) == 0
    assert simplest_between(Fraction(-7, 3), Fraction(-9, 4)) == Fraction(-7, 3)
    assert simplest_between(Fraction(5), Fraction(6)) == 5


@given(st.lists(st.fractions(max_denominator=10**6).filter(lambda q: abs(q) < 10**9), max_size=12),
       st.fractions(min_value=0, max_value=10, max_denominator=10**9))
def test_tail_is_the_sum_of_absolute_terms(coeffs, delta):
    p = fmpq_poly([fmpq(c.numerator, c.denominator) for c in coeffs])
    cs = [Fraction(int(x.p), int(x.q)) for x in p.coeffs()]
    want = sum((abs(c) * delta**r for r, c in enumerate(cs) if r >= 1), Fraction(0))
    got = _tail(p, delta)
    assert type(got) is Fraction and got == want
