"""Printed bounds of the form y = (c0 + c1·√r + (c2 + c3·√r)·x)/d, read exactly.

Papers state parameter regions by such lines. Reading one: the printed expression (the safe parser) is
evaluated exactly in Q[x](√r) and split as a0 + a1 x + (b0 + b1 x)√r with rationals a_i, b_i and one integer
radicand r that is not a square; then equality of two such numbers is equality of the rational parts, exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd

from flint import fmpz_poly

from ..errors import InputError
from ..exact import expr as _expr
from ..exact.algebraic import RealAlgebraic, real_roots, split_square
from ..exact.sqrt_polys import SqrtPolys
from ..exact.ratfunc import to_fmpq


@dataclass(frozen=True)
class Line:
    """y = a0 + a1 x + (b0 + b1 x) √r (r = 1 means no radical: b0 = b1 = 0)."""

    a0: Fraction
    a1: Fraction
    b0: Fraction
    b1: Fraction
    r: int

    def at(self, x: Fraction) -> tuple[Fraction, Fraction]:
        """The value at a rational x as (rational part, coefficient of √r)."""
        return self.a0 + self.a1 * x, self.b0 + self.b1 * x

    def slope(self) -> RealAlgebraic:
        return quadratic_number(self.a1, self.b1, self.r)

    def value_float(self, x: float) -> float:  # proposals only
        return float(self.a0) + float(self.a1) * x + (float(self.b0) + float(self.b1) * x) * self.r ** 0.5

    def printed_form(self) -> tuple[int, int, int, int, int]:
        """(c0, c1, c2, c3, d) with y = (c0 + c1√r + (c2 + c3√r) x)/d, integers, gcd 1, d > 0."""
        den = 1
        for q in (self.a0, self.a1, self.b0, self.b1):
            den = den * q.denominator // gcd(den, q.denominator)
        c = [int(q * den) for q in (self.a0, self.b0, self.a1, self.b1)]
        g = gcd(gcd(gcd(c[0], c[1]), gcd(c[2], c[3])), den)
        return tuple(x // g for x in c) + (den // g,)

    def to_str(self, x: str) -> str:
        c0, c1, c2, c3, d = self.printed_form()
        rad = f"sqrt({self.r})"
        def mul(c, what):
            return what if c == 1 else f"-{what}" if c == -1 else f"{c}*{what}"
        terms = [f"{c0}", mul(c1, rad), mul(c2, x), mul(c3, f"{rad}*{x}")] if self.r != 1 else [f"{c0}", mul(c2, x)]
        body = " + ".join(terms).replace("+ -", "- ")
        return f"({body})/{d}"


def quadratic_number(a: Fraction, b: Fraction, r: int) -> RealAlgebraic:
    """a + b√r as a real algebraic number (exact; r not a square when b != 0)."""
    if b == 0 or r == 1:
        return RealAlgebraic.rational(a + (b if r == 1 else 0))
    # (X − a)^2 − b^2 r = X^2 − 2a X + a^2 − b^2 r, scaled to a primitive integer polynomial
    c2, c1, c0 = Fraction(1), -2 * a, a * a - b * b * r
    den = 1
    for q in (c0, c1, c2):
        den = den * q.denominator // gcd(den, q.denominator)
    co = [int(q * den) for q in (c0, c1, c2)]
    g = gcd(gcd(co[0], co[1]), co[2])
    poly = fmpz_poly([x // g for x in co])
    lo_root, hi_root = real_roots(poly)
    return hi_root if b > 0 else lo_root


def read_line(text: str, x: str, names) -> Line:
    """Read a printed bound (an expression in x, sqrt allowed) as a Line; InputError if it is not one."""
    return read_line_tree(_expr.parse(text, names), x, text)


def read_line_tree(tree: tuple, x: str, text: str | None = None) -> Line:
    """The Line of a parsed expression tree (InputError if it is not affine in x with one integer sqrt).

    Exact: the tree is evaluated in Q[x](√r) (exact.sqrt_polys: the square root of a rational q = a/b is
    k√r/b with a·b = k²r, r square-free); two different radicands, a square root of anything but a
    non-negative rational, a name other than x, or a divisor with x are refused."""
    text = text or "the bound"
    c, r = _expr.evaluate(tree, SqrtPolys([x], text, InputError, LINE_WHY))
    if any(i > 1 for i, _ in c):
        raise InputError(f"{text!r} is not affine in {x} (with one square root)")
    if not any(j for _, j in c):
        r = 1  # the radicals cancelled
    return Line(c.get((0, 0), Fraction(0)), c.get((1, 0), Fraction(0)), c.get((0, 1), Fraction(0)),
                c.get((1, 1), Fraction(0)), r)


# a printed bound's refusals, in the words of a bound (y = a line in x)
LINE_WHY = {"name": "may only involve {vars}", "radicand": "is not a line with one square root of an integer",
            "denominator": "is not affine in {vars} (with one square root)", "zero": "divides by zero",
            "negative": "takes a sqrt of a negative number"}


def line_through(apex_x: Fraction, apex_y: Fraction, slope: RealAlgebraic) -> Line:
    """The line y = apex_y + slope (x − apex_x) for a slope of degree <= 2, as a Line."""
    if slope.is_rational():
        s = Fraction(int(slope.lo.p), int(slope.lo.q))
        return Line(apex_y - s * apex_x, s, Fraction(0), Fraction(0), 1)
    c0, c1, c2 = (int(c) for c in slope.poly.coeffs())
    disc = c1 * c1 - 4 * c2 * c0
    # slope = (-c1 ± √disc)/(2 c2): rational part and coefficient of √disc
    a = Fraction(-c1, 2 * c2)  # c2 > 0: the polynomial of a RealAlgebraic has a positive leading coefficient
    sign = 1 if slope.cmp_rational(to_fmpq(a)) > 0 else -1
    k, r = split_square(disc)  # the square-free radicand
    b = Fraction(sign * k, 2 * c2)
    return Line(apex_y - a * apex_x, a, -b * apex_x, b, r)
