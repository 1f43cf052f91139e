"""Polynomials over Q(√r), one integer radicand r: the exact fold of a parsed expression (exact.expr).

Printed bounds and printed conditions are written as u + v·√r with u, v polynomials in the parameters and one
radical, e.g. y = (3 + √8 x)/4 or 9/5 − √2 ω < μ3. :class:`SqrtPolys` evaluates the safe parser's tree in
Q[vars](√r) exactly: (√r)² = r, a divisor c + d√r free of the variables is inverted by its conjugate, the square
root of a rational q = a/b is k√r/b with a·b = k²r and r square-free (exact.algebraic.split_square), so equal
radicals are written alike. What has no such form (two different radicands, the square root of anything but a
non-negative rational, a name that is not a variable, a variable in a divisor, a zero divisor) raises the
algebra's error class with a message naming the printed text.
"""

from __future__ import annotations

from fractions import Fraction

from .algebraic import split_square
from .expr import Algebra

# why a value is refused; each message is completed by the printed text
WHY = {"name": "involves a name other than {vars}", "radicand": "is not u + v*sqrt(r) with one rational radicand",
       "denominator": "has a variable in a denominator", "zero": "divides by zero",
       "negative": "takes the square root of a negative number"}


class SqrtPolys(Algebra):
    """Values ({exponents over vars + (j,): q}, r): the sum of q·vars^e·(√r)^j (j in {0, 1}, no zero q), r = 1
    while no radical has occurred. ``error`` is raised, with ``why`` (WHY's keys) completed by the text, for
    what has no such form."""

    def __init__(self, vars: list[str], text: str, error: type[Exception] = ValueError, why: dict | None = None):
        self.vars, self.text, self.error, self.why = list(vars), text, error, {**WHY, **(why or {})}
        self.one = (0,) * (len(self.vars) + 1)

    def _refuse(self, why: str):
        raise self.error(f"{self.text!r} {self.why[why].format(vars=', '.join(self.vars))}")

    def num(self, q):
        return ({self.one: Fraction(q)} if q else {}), 1

    def name(self, n):
        if n not in self.vars:
            self._refuse("name")
        return {tuple(int(v == n) for v in self.vars) + (0,): Fraction(1)}, 1

    def _radicand(self, r1: int, r2: int) -> int:
        if r1 != 1 and r2 != 1 and r1 != r2:
            self._refuse("radicand")
        return max(r1, r2)

    def add(self, a, b):
        out = dict(a[0])
        for m, q in b[0].items():
            v = out.get(m, 0) + q
            if v:
                out[m] = v
            else:
                out.pop(m, None)
        return out, self._radicand(a[1], b[1])

    def neg(self, a):
        return {m: -q for m, q in a[0].items()}, a[1]

    def sub(self, a, b):
        return self.add(a, self.neg(b))

    def mul(self, a, b):
        r = self._radicand(a[1], b[1])
        out: dict = {}
        for ea, p in a[0].items():
            for eb, q in b[0].items():
                e = tuple(i + k for i, k in zip(ea[:-1], eb[:-1]))
                j = ea[-1] + eb[-1]
                m, v = (e + (0,), p * q * r) if j == 2 else (e + (j,), p * q)
                v += out.get(m, 0)
                if v:
                    out[m] = v
                else:
                    out.pop(m, None)
        return out, r

    def div(self, a, b):
        if any(any(e[:-1]) for e in b[0]):
            self._refuse("denominator")
        c, d = b[0].get(self.one, Fraction(0)), b[0].get(self.one[:-1] + (1,), Fraction(0))
        norm = c * c - d * d * b[1]  # (c + d√r)(c − d√r); nonzero unless c = d = 0, as r is not a square
        if norm == 0:
            self._refuse("zero")
        inv = {m: q / norm for m, q in ((self.one, c), (self.one[:-1] + (1,), -d)) if q}
        return self.mul(a, (inv, b[1]))

    def pow(self, a, e: int):
        out = self.num(Fraction(1))
        for _ in range(abs(e)):
            out = self.mul(out, a)
        return self.div(self.num(Fraction(1)), out) if e < 0 else out

    def sqrt(self, a):
        if a[1] != 1 or set(a[0]) - {self.one}:
            self._refuse("radicand")
        q = a[0].get(self.one, Fraction(0))
        if q < 0:
            self._refuse("negative")
        if q == 0:
            return {}, 1
        k, r = split_square(q.numerator * q.denominator)  # √(n/d) = √(n d)/d = k√r/d
        return {self.one[:-1] + (0 if r == 1 else 1,): Fraction(k, q.denominator)}, r
