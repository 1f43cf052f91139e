"""Exact rational helpers of the Hölder engine: simplest rationals, arb endpoints, integer-power comparisons, rational n-th roots.

Guarantees: every function is exact (or, for the arb helpers, returns rational endpoints that enclose the ball)."""

from __future__ import annotations

import time
from fractions import Fraction

from flint import arb, ctx, fmpq, fmpz

from ...errors import InputError


def clock() -> float:
    """The clock of every time budget of the engines (Hölder bounds, smoothness regions): CPU seconds of this
    process. A budget then buys the same work however busy the machine is, so a verdict does not depend on
    what else runs (a wall-clock budget made a loaded machine give other verdicts)."""
    return time.process_time()


def _q(x) -> fmpq:
    if isinstance(x, fmpq):
        return x
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    if isinstance(x, (int, fmpz)):
        return fmpq(x)
    raise InputError(f"mask coefficients must be exact rationals, got {x!r}")


def _F(x) -> Fraction:
    x = _q(x)
    return Fraction(int(x.p), int(x.q))


def _s(x) -> str:
    """The exact rational as "p/q" (or "p")."""
    x = _F(x)
    return str(x)


def _floor(x: Fraction) -> int:
    return x.numerator // x.denominator


def simplest_between(lo: Fraction, hi: Fraction) -> Fraction:
    """The rational with the least denominator in the closed interval [lo, hi] (lo ≤ hi), exactly."""
    if lo > hi:
        raise ValueError("empty interval")
    if lo <= 0 <= hi:
        return Fraction(0)
    if hi < 0:
        return -simplest_between(-hi, -lo)
    # the continued fraction: lo = a/b and hi = c/d share the terms f while floor(lo) = f < lo, hi < f + 1;
    # then [lo, hi] -> [1/(hi - f), 1/(lo - f)]; in integers (the same value as the recursion on fractions)
    a, b, c, d = lo.numerator, lo.denominator, hi.numerator, hi.denominator
    terms = []
    while True:
        f = a // b
        if f * b == a:
            terms.append(f)
            break
        if (f + 1) * d <= c:
            terms.append(f + 1)
            break
        terms.append(f)
        a, b, c, d = d, c - f * d, b, a - f * b
    p, q = terms[-1], 1
    for t in reversed(terms[:-1]):
        p, q = t * p + q, p
    return Fraction(p, q)


def _arb_to_bounds(x: arb) -> tuple[Fraction, Fraction]:
    """Exact rational endpoints [lo, hi] of the ball x (lo ≤ x ≤ hi for the value enclosed)."""
    out = []
    for e in (x.lower(), x.upper()):
        man, exp = e.man_exp()
        man, exp = int(man), int(exp)
        out.append(Fraction(man) * (Fraction(2) ** exp))
    return out[0], out[1]


def _arb_of(q: Fraction) -> arb:
    return arb(fmpq(q.numerator, q.denominator))


def _pow_sides(base: Fraction, n: int, m: int, t: int) -> tuple[fmpz, fmpz]:
    """(left, right) integers with base^n ≤ m^t ⇔ left ≤ right (base = p/q > 0): p^n and q^n m^t, the power
    of m moved to the left when t < 0. FLINT integers: with n up to 2^17 these have millions of bits, where
    Python's own multiplication was 30 times slower."""
    p, q = fmpz(base.numerator), fmpz(base.denominator)
    if t >= 0:
        return p**n, q**n * fmpz(m) ** t
    return p**n * fmpz(m) ** (-t), q**n


def _pow_le(base: Fraction, n: int, m: int, t: int) -> bool:
    """base^n ≤ m^t exactly (base > 0, n ≥ 0, t any integer), by integer arithmetic."""
    left, right = _pow_sides(base, n, m, t)
    return left <= right


def _pow_ge(base: Fraction, n: int, m: int, t: int) -> bool:
    """base^n ≥ m^t exactly (base > 0)."""
    left, right = _pow_sides(base, n, m, t)
    return left >= right


def _rational_root(x: Fraction, n: int, rel: Fraction, up: bool) -> Fraction:
    """A simple rational r with r^n ≥ x (``up``) or r^n ≤ x (x > 0), within the factor 1 ± rel of x^(1/n) when
    possible; the inequality is checked exactly (arb's enclosure of the root only proposes)."""
    if n == 1:
        if up:
            return simplest_between(x, x * (1 + rel))
        cand = simplest_between(x * (1 - rel), x)
        return cand if cand > 0 else x
    pr, qr = _int_root(x.numerator, n), _int_root(x.denominator, n)
    if pr is not None and qr is not None:  # x is a perfect n-th power
        return Fraction(pr, qr)
    old = ctx.prec
    ctx.prec = 128
    try:
        lo, hi = _arb_to_bounds(_arb_of(x).root(n))
    finally:
        ctx.prec = old
    if up:
        cand = simplest_between(hi, hi * (1 + rel))
        while cand**n < x:
            hi = hi * (1 + rel)
            cand = hi
        return cand
    cand = simplest_between(lo * (1 - rel), lo)
    while cand <= 0 or cand**n > x:  # never expected: arb's lower endpoint is below the root
        lo = lo * (1 - rel)
        cand = lo
    return cand


def _rational_root_below(x: Fraction, n: int, rel: Fraction) -> Fraction:
    """A simple rational r with r^n ≤ x (x > 0), r ≥ x^(1/n)(1 − rel) when possible; exact check."""
    return _rational_root(x, n, rel, up=False)


def _rational_root_above(x: Fraction, n: int, rel: Fraction) -> Fraction:
    """A simple rational r with r^n ≥ x (x > 0), r ≤ x^(1/n)(1 + rel); exact check."""
    return _rational_root(x, n, rel, up=True)


def _int_root(n: int, k: int) -> int | None:
    """The exact integer k-th root of n ≥ 0, or None."""
    if n < 0:
        return None
    r = int(fmpz(n).root(k))
    return r if r**k == n else None
