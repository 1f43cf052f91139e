"""Real algebraic numbers: an irreducible integer polynomial and an isolating interval with rational ends.

Root isolation is FLINT's (fmpz_poly.complex_roots, arb_fmpz_poly_complex_roots, which returns real roots
with imaginary part exactly zero); every real root is then confirmed by an exact sign change of the
polynomial at rational points, so nothing rests on a floating-point value. Comparisons refine the
isolating intervals by exact bisection.
"""

from __future__ import annotations

from functools import total_ordering
from math import gcd

from flint import arb, ctx, fmpq, fmpq_poly, fmpz, fmpz_poly

from .balls import rational_bounds
from .ratfunc import to_fmpq


def sign(x) -> int:
    return (x > 0) - (x < 0)


def eval_q(p: fmpz_poly, q: fmpq) -> fmpq:
    """p(q) exactly."""
    return fmpq_poly(p)(q)


def real_roots(p: fmpz_poly) -> list["RealAlgebraic"]:
    """All real roots of ``p`` (any integer polynomial), sorted increasingly, without multiplicity."""
    out: list[RealAlgebraic] = []
    if p.degree() <= 0:
        return out
    _, factors = p.factor()
    for f, _e in factors:
        out.extend(irreducible_real_roots(f))
    out.sort()
    return out


def count_real_roots(f: fmpz_poly, lo: fmpq | None = None, hi: fmpq | None = None) -> int:
    """The number of real roots of the irreducible integer polynomial ``f`` in the open interval (lo, hi)
    (None: unbounded), exactly (Sturm's theorem; f is squarefree and, of degree >= 2, has no rational root,
    so neither end is a root); 0 for an empty interval."""
    if f.degree() <= 0 or (lo is not None and hi is not None and not lo < hi):
        return 0
    if f.degree() == 1:
        r = fmpq(-f.coeffs()[0], f.coeffs()[1])
        return int((lo is None or lo < r) and (hi is None or r < hi))
    seq = [fmpq_poly(f), fmpq_poly(f).derivative()]
    while seq[-1].degree() > 0:
        seq.append(-(seq[-2] % seq[-1]))

    def variations(x, at_minus_infinity=False) -> int:
        if x is None:
            vals = [p.coeffs()[-1] * (-1 if at_minus_infinity and p.degree() % 2 else 1) for p in seq]
        else:
            vals = [p(x) for p in seq]
        signs = [v > 0 for v in vals if v != 0]
        return sum(1 for a, b in zip(signs, signs[1:]) if a != b)

    return variations(lo, True) - variations(hi)


def irreducible_real_roots(f: fmpz_poly) -> list["RealAlgebraic"]:
    """All real roots of the irreducible integer polynomial ``f``, sorted, with pairwise disjoint isolating
    intervals (what ``real_roots`` gives for each irreducible factor)."""
    if f.degree() == 1:
        a, b = f.coeffs()[1], f.coeffs()[0]
        r = fmpq(-b, a)
        return [RealAlgebraic(f, r, r)]
    prec = 64
    while True:
        old = ctx.prec
        ctx.prec = prec
        try:
            roots = f.complex_roots()
        finally:
            ctx.prec = old
        real, ambiguous = [], False
        for c, _m in roots:
            if c.imag == 0:
                real.append(c.real)
            elif c.imag.contains(0):
                ambiguous = True
        if not ambiguous:
            break
        prec *= 2
    out = []
    for x in real:
        lo, hi = rational_bounds(x)
        # exact confirmation: a sign change of f on [lo, hi] (f irreducible of degree >= 2: no rational root)
        if sign(eval_q(f, lo)) * sign(eval_q(f, hi)) >= 0:
            raise ArithmeticError("root isolation could not be confirmed exactly")
        out.append(RealAlgebraic(f, lo, hi))
    # isolating intervals of distinct roots must be disjoint: separate them by bisection
    out.sort(key=lambda r: r.lo)
    for i in range(len(out) - 1):
        while not out[i].hi < out[i + 1].lo:
            out[i].refine()
            out[i + 1].refine()
    return out


@total_ordering
class RealAlgebraic:
    """The unique root of the irreducible ``poly`` in [lo, hi] (lo == hi for a rational number).

    Guarantee: poly(lo) and poly(hi) have opposite signs when lo < hi, and poly has exactly one root there.
    """

    __slots__ = ("poly", "lo", "hi", "_q")

    def __init__(self, poly: fmpz_poly, lo: fmpq, hi: fmpq):
        if poly.leading_coefficient() < 0:
            poly = -poly
        self.poly, self.lo, self.hi = poly, to_fmpq(lo), to_fmpq(hi)
        self._q = None  # the polynomial over Q, built once for the exact bisection steps

    @classmethod
    def rational(cls, q) -> "RealAlgebraic":
        q = to_fmpq(q)
        return cls(fmpz_poly([-q.p, q.q]), q, q)

    @property
    def degree(self) -> int:
        return self.poly.degree()

    def is_rational(self) -> bool:
        return self.lo == self.hi

    def refine(self) -> None:
        """Halve the isolating interval (exactly)."""
        if self.lo == self.hi:
            return
        if self._q is None:
            self._q = fmpq_poly(self.poly)
        mid = (self.lo + self.hi) / 2
        v = self._q(mid)
        if v == 0:  # only possible for degree 1, handled as rational
            self.lo = self.hi = mid
        elif sign(v) == sign(self._q(self.lo)):
            self.lo = mid
        else:
            self.hi = mid

    def cmp_rational(self, q: fmpq) -> int:
        """sign(self − q), exactly."""
        q = to_fmpq(q)
        if self.lo == self.hi:
            return sign(self.lo - q)
        if eval_q(self.poly, q) == 0:
            return 0  # cannot happen for an irreducible poly of degree >= 2; kept for safety
        while self.lo <= q <= self.hi:
            self.refine()
        return 1 if q < self.lo else -1

    def __eq__(self, other) -> bool:
        if other is None:
            return False
        if not isinstance(other, RealAlgebraic):
            return self.cmp_rational(to_fmpq(other)) == 0
        if self.is_rational() or other.is_rational():
            if self.is_rational() and other.is_rational():
                return self.lo == other.lo
            return False
        if self.poly != other.poly:
            return False
        # same irreducible polynomial: equal iff the isolating intervals (of roots of one poly) overlap
        # once both isolate w.r.t. that poly's root set
        return _overlap_same_poly(self, other)

    def __hash__(self):
        return hash((str(self.poly),))

    def __lt__(self, other) -> bool:
        if not isinstance(other, RealAlgebraic):
            return self.cmp_rational(to_fmpq(other)) < 0
        if self == other:
            return False
        while True:
            if self.hi < other.lo:
                return True
            if other.hi < self.lo:
                return False
            self.refine()
            other.refine()

    def rational_between(self, other: "RealAlgebraic") -> fmpq:
        """The simplest rational (least denominator) strictly between the isolating intervals of self < other."""
        while not self.hi < other.lo:
            self.refine()
            other.refine()
        return simplest_between(self.hi, other.lo)

    def enclosure(self, prec: int = 128) -> arb:
        """A ball containing the number."""
        while self.hi - self.lo > fmpq(1, 2**prec) and not self.is_rational():
            self.refine()
        return arb(self.lo).union(arb(self.hi)) if self.lo != self.hi else arb(self.lo)

    def __float__(self) -> float:  # display only
        if self.is_rational():
            from fractions import Fraction

            return float(Fraction(int(self.lo.p), int(self.lo.q)))
        return float(self.enclosure(60).mid())

    def closed_form(self) -> str | None:
        """A radical expression for degree <= 2 (readable by the safe parser), else None."""
        if self.is_rational():
            return str(self.lo)
        if self.degree != 2:
            return None
        c0, c1, c2 = (int(x) for x in self.poly.coeffs())
        disc = c1 * c1 - 4 * c2 * c0
        # which root: compare with the vertex -c1/(2 c2)
        plus = self.cmp_rational(fmpq(-c1, 2 * c2)) > 0
        k, r = split_square(disc)
        g = gcd(gcd(abs(c1), k), abs(2 * c2))
        a, k, d = -c1 // g, k // g, 2 * c2 // g
        if d < 0:
            a, d, plus = -a, -d, not plus
        rad = f"sqrt({r})" if k == 1 else f"{k}*sqrt({r})"
        top = (f"{a} + {rad}" if plus else f"{a} - {rad}") if a else (rad if plus else f"-{rad}")
        if d == 1:
            return top
        return f"({top})/{d}"

    def __str__(self):
        cf = self.closed_form()
        return cf if cf is not None else f"root of {self.poly} in [{self.lo}, {self.hi}]"

    __repr__ = __str__

    def as_dict(self) -> dict:
        return {"exact": str(self), "minimal_polynomial": str(self.poly),
                "isolating_interval": [str(self.lo), str(self.hi)], "float": float(self)}


def simplest_between(a, b) -> fmpq:
    """The rational with the least denominator in the open interval (a, b), a < b rational (b None: +inf)."""
    from fractions import Fraction
    from math import floor

    def go(lo: Fraction, hi: Fraction | None) -> Fraction:
        n = floor(lo)
        if hi is None or n + 1 < hi:
            return Fraction(n + 1)
        return n + 1 / go(1 / (hi - n), None if lo == n else 1 / (lo - n))

    fa = Fraction(int(fmpq(a).p), int(fmpq(a).q))
    fb = None if b is None else Fraction(int(fmpq(b).p), int(fmpq(b).q))
    r = go(fa, fb)
    return fmpq(r.numerator, r.denominator)


def _overlap_same_poly(a: RealAlgebraic, b: RealAlgebraic) -> bool:
    for _ in range(10_000):
        if a.hi < b.lo or b.hi < a.lo:
            return False
        # both intervals isolate roots of the same polynomial: if each contains the other's interval
        # midpoint region, refine until containment or disjointness settles it
        if a.lo <= b.lo and b.hi <= a.hi or b.lo <= a.lo and a.hi <= b.hi:
            return True  # one isolating interval contains the other: the same (unique) root
        a.refine()
        b.refine()
    raise ArithmeticError("could not separate algebraic numbers")


def split_square(n: int) -> tuple[int, int]:
    """(k, r) with n = k^2 r and r square-free, k > 0 (for n > 0; FLINT's factorisation of n): the canonical
    radicand, so that equal square roots are written alike (sqrt(50) = 5 sqrt(2))."""
    if n <= 0:
        raise ValueError(f"split_square needs a positive integer, not {n}")
    k, r = 1, 1
    for p, e in fmpz(n).factor():
        k *= int(p) ** (e // 2)
        r *= int(p) ** (e % 2)
    return k, r
