"""Producer side of the certificates: one builder per step kind, from exact data, and a deterministic writer.

Every builder takes exact Python data (int, fractions.Fraction, flint fmpz/fmpq, or sequences of them;
polynomials as coefficient lists lowest degree first, or flint fmpq_poly/fmpz_poly), computes what the step
states with FLINT, and returns the step as a plain dict of strings and ints. A builder raises ValueError
when the statement it is asked to certify is false (so a producer never writes a failing step).
The checker (``check.py``) shares no code with this module. docs/certificates.md describes the format.
Layering (tests/test_layering.py): this module imports only flint, the standard library and subcert.exact (and
the package version), so that it sits below the claims layer, whose kind modules build their steps with it.

A mask is a coefficient list, or a :class:`Family` (coefficients N_i/D, polynomials in parameters) together
with a rational ``point``. Builders of the negatable kinds (value, norm, polynomial identity, family value)
take ``expect="fails"`` to certify that the stated relation is FALSE (the builder checks that it is);
:func:`with_role` labels a step "proof", "witness" or "correction"; :func:`certificate` enforces the verdict
rules of the checker.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import tomllib
from fractions import Fraction
from itertools import product
from math import isqrt
from typing import Iterable, Mapping, Sequence

import flint
from flint import fmpq, fmpq_mat, fmpq_mpoly, fmpq_mpoly_ctx, fmpq_poly, fmpz_mpoly, fmpz_poly

from .. import __version__
from ..exact.algebraic import real_roots, simplest_between, split_square

FORMAT = "subcert-certificate/1"
NEGATABLE = ("norm", "value", "polynomial_identity", "family_value", "holder_claim", "holder_order", "boundary_line",
             "no_solution", "effective_parameters", "class_sum", "design_solution", "limit_values")


# ---- exact data to JSON ----------------------------------------------------------------------------------

def q(x) -> fmpq:
    """An exact rational as fmpq (floats are refused: they are never exact data here)."""
    if isinstance(x, float):
        raise TypeError("a float is not exact data; pass a Fraction, an int or an fmpq")
    if isinstance(x, fmpq):
        return x
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    if isinstance(x, str):
        f = Fraction(x)
        return fmpq(f.numerator, f.denominator)
    return fmpq(int(x))


def num(x) -> str:
    """The canonical string of an exact rational: 'p' or 'p/q' in lowest terms, q > 0."""
    v = q(x)
    return str(int(v.p)) if v.q == 1 else f"{int(v.p)}/{int(v.q)}"


def coeffs(p) -> list[fmpq]:
    """Coefficients, lowest degree first, trailing zeros dropped."""
    if isinstance(p, (fmpq_poly, fmpz_poly)):
        return [q(c) for c in fmpq_poly(p).coeffs()]
    out = [q(c) for c in p]
    while out and out[-1] == 0:
        out.pop()
    return out


def poly_json(p) -> list[str]:
    return [num(c) for c in coeffs(p)]


def mpoly_json(terms) -> list:
    """A multivariate polynomial: a dict {exponent tuple: coefficient} or an fmpq_mpoly -> [[c, [e..]], ...]
    (sorted by exponents, zero terms dropped)."""
    if hasattr(terms, "to_dict"):
        terms = terms.to_dict()
    return [[num(c), [int(e) for e in exps]] for exps, c in sorted(terms.items(), key=lambda t: tuple(t[0]))
            if q(c) != 0]


def quad_json(x):
    """A rational, or (u, v, r) meaning u + v·sqrt(r) -> the checker's {"u", "v", "r"}."""
    if isinstance(x, tuple):
        u, v, r = x
        return {"u": num(u), "v": num(v), "r": num(r)}
    return num(x)


def _sigma_pow(m: int, n: int) -> fmpq_poly:
    return fmpq_poly([1] * m) ** n


def _mask(mask) -> fmpq_poly:
    p = fmpq_poly(coeffs(mask))
    if p == 0:
        raise ValueError("the zero mask")
    return p


# ---- parametric families ----------------------------------------------------------------------------------

def exponents_over(p, vars) -> dict:
    """{exponent tuple over ``vars``: fmpq coefficient} of an fmpq_mpoly/fmpz_mpoly of any context in which no
    other variable occurs (e.g. a Laurent ring with z); ValueError otherwise."""
    names, out = p.context().names(), {}
    for e, c in p.to_dict().items():
        d = dict(zip(names, (int(x) for x in e)))
        if any(k and n not in vars for n, k in d.items()):
            raise ValueError(f"{p} involves a variable outside {list(vars)}")
        out[tuple(d.get(v, 0) for v in vars)] = q(c)
    return out


def _mp(p, vars: tuple, ctx) -> fmpq_mpoly:
    """``p`` as an fmpq_mpoly over ``vars``: an fmpq_mpoly/fmpz_mpoly over any context in which no other
    variable occurs (e.g. a Laurent ring with z), a dict {exponent tuple over vars: coefficient}, or a
    rational constant."""
    if isinstance(p, (fmpq_mpoly, fmpz_mpoly)):
        return ctx.from_dict(exponents_over(p, vars))
    if isinstance(p, dict):
        return ctx.from_dict({tuple(int(x) for x in e): q(c) for e, c in p.items()})
    return ctx.constant(q(p))


class Family:
    """A parametric mask a_i = numerators[i] / denominator (i = 0..s), polynomials over ``vars``
    (fmpq_mpoly, dicts or constants; see :func:`_mp`). The Laurent shift is kept separately by the caller."""

    def __init__(self, vars: Sequence[str], numerators: Sequence, denominator=1):
        self.vars = tuple(vars)
        if not self.vars:
            raise ValueError("a family needs at least one variable")
        self.ctx = fmpq_mpoly_ctx.get(self.vars, "lex")
        self.numerators = [_mp(c, self.vars, self.ctx) for c in numerators]
        self.denominator = _mp(denominator, self.vars, self.ctx)
        if self.denominator == 0 or not self.numerators:
            raise ValueError("a family needs coefficients and a nonzero denominator")

    def at(self, point: Mapping) -> list[fmpq]:
        """The numeric mask at a rational point {name: value}; ValueError at a pole."""
        pt = [q(point[v]) for v in self.vars]
        d = self.denominator(*pt)
        if d == 0:
            raise ValueError(f"the denominator vanishes at {dict(point)}")
        return [c(*pt) / d for c in self.numerators]

    def json(self) -> dict:
        return {"vars": list(self.vars), "numerators": [mpoly_json(c) for c in self.numerators],
                "denominator": mpoly_json(self.denominator)}

    def univariate(self) -> tuple[list[fmpq_poly], fmpq_poly]:
        """(numerators, denominator) as fmpq_poly, for a family in one variable."""
        if len(self.vars) != 1:
            raise ValueError("not a one-parameter family")
        return [fmpq_poly(_upoly(c)) for c in self.numerators], fmpq_poly(_upoly(self.denominator))


def _upoly(c: fmpq_mpoly) -> list[fmpq]:
    d = {int(e[0]): q(x) for e, x in c.to_dict().items()}
    return [d.get(i, fmpq(0)) for i in range(max(d) + 1)] if d else []


def family_from_laurent(symbol) -> tuple[Family, int]:
    """(Family, shift) of a subcert Laurent symbol z^shift · N(z, params)/D(params) (exact.laurent.Laurent):
    the family's a_i is the coefficient of z^(shift + i)."""
    ring = symbol.ring
    first, last = symbol.support()
    groups = symbol.coefficient_dicts()
    ctx = fmpq_mpoly_ctx.get(tuple(ring.params), "lex")
    nums = [ctx.from_dict({tuple(int(x) for x in e[1:]): q(c) for e, c in groups.get(i, {}).items()})
            for i in range(first, last + 1)]
    return Family(ring.params, nums, _mp(symbol.den, tuple(ring.params), ctx)), first


def _mask_fields(mask, point) -> tuple[list[fmpq], dict]:
    """(numeric coefficients, the step's mask fields): {"mask"} or {"family", "point"}."""
    if isinstance(mask, Family):
        if point is None:
            raise ValueError("a family needs a point")
        a = mask.at(point)
        return a, {"family": mask.json(), "point": {v: num(point[v]) for v in mask.vars}}
    if point is not None:
        raise ValueError("a point needs a Family")
    a = coeffs(mask)
    return a, {"mask": [num(c) for c in a]}


def _expect(expect: str) -> None:
    if expect not in ("holds", "fails"):
        raise ValueError("expect must be 'holds' or 'fails'")


def with_role(step: dict, role: str) -> dict:
    """A copy of ``step`` labelled "proof", "witness" or "correction" (a correction must not expect 'fails')."""
    if role not in ("proof", "witness", "correction"):
        raise ValueError(f"unknown role {role!r}")
    if role == "correction" and step.get("expect") == "fails":
        raise ValueError("a correction step must hold")
    return {**step, "role": role}


# ---- step builders ------------------------------------------------------------------------------------------

def divides_step(mask, m: int, n: int, point=None) -> dict:
    """σ_m^n divides the mask (a_0..a_s; a Laurent shift is irrelevant): mask = σ_m^n · quotient.
    ``mask`` may be a Family evaluated at the rational ``point`` (as may every numeric builder's)."""
    a, fields = _mask_fields(mask, point)
    quo, rem = divmod(_mask(a), _sigma_pow(m, n))
    if rem != 0:
        raise ValueError(f"sigma_{m}^{n} does not divide the mask")
    return {"kind": "divides", "m": m, "n": n, **fields, "quotient": poly_json(quo)}


def not_divides_step(mask, m: int, n: int, point=None) -> dict:
    """σ_m^n does not divide the mask: mask = σ_m^n · quotient + remainder, remainder ≠ 0 of lower degree."""
    a, fields = _mask_fields(mask, point)
    quo, rem = divmod(_mask(a), _sigma_pow(m, n))
    if rem == 0:
        raise ValueError(f"sigma_{m}^{n} divides the mask")
    return {"kind": "not_divides", "m": m, "n": n, **fields, "quotient": poly_json(quo),
            "remainder": poly_json(rem)}


def value_step(quantity: str, mask, m: int, k: int | None = None, shift: int = 0, *, value=None,
               expect: str = "holds", point=None) -> dict:
    """A named exact quantity of the mask a(z) = z^shift Σ_i mask[i] z^i: 'mask_at_one' a(1),
    'derivative_at_one' a^(k)(1), 'sum_rule' [Σ_j a_{mj+r} for r = 0..m−1], 'tau' a'(1)/m.
    ``value`` (optional with expect='holds': then it must be the quantity) is the stated value; with
    expect='fails' it is required and must differ from the quantity, which is written as "actual"."""
    _expect(expect)
    a, fields = _mask_fields(mask, point)
    if not a:
        raise ValueError("the zero mask")

    def derivative(k):
        tot = fmpq(0)
        for i, c in enumerate(a):
            f = 1
            for t in range(k):
                f *= i + shift - t
            tot += c * f
        return tot

    step = {"kind": "value", "quantity": quantity, **fields, "m": m, "shift": shift}
    if quantity == "sum_rule":
        got = [num(sum((c for i, c in enumerate(a) if (i + shift) % m == r), fmpq(0))) for r in range(m)]
    elif quantity == "mask_at_one":
        got = num(derivative(0))
    elif quantity == "derivative_at_one":
        if k is None:
            raise ValueError("derivative_at_one needs k")
        step["k"], got = k, num(derivative(k))
    elif quantity == "tau":
        got = num(derivative(1) / m)
    else:
        raise ValueError(f"unknown quantity {quantity!r}")
    stated = got if value is None else [num(v) for v in value] if quantity == "sum_rule" else num(value)
    if expect == "fails":
        if value is None or stated == got:
            raise ValueError(f"{quantity} is {got}: the stated value {value} is not false")
        step.update(expect="fails", actual=got)
    elif stated != got:
        raise ValueError(f"{quantity} is {got}, not {stated}")
    step["value"] = stated
    return step


def norm_value(mask, m: int, n: int, L: int) -> fmpq:
    """‖(1/m S_n)^L‖∞ exactly (FLINT), for a numeric mask divisible by σ_m^n."""
    quo, rem = divmod(_mask(mask), _sigma_pow(m, n))
    if rem != 0:
        raise ValueError(f"sigma_{m}^{n} does not divide the mask")
    an = quo * m**n
    c = fmpq_poly([1])
    for l in range(L):
        k = m**l
        up = [fmpq(0)] * (an.degree() * k + 1)
        for i, x in enumerate(an.coeffs()):
            up[i * k] = x
        c *= fmpq_poly(up)
    M = m**L
    sums = [fmpq(0)] * M
    for i, x in enumerate(c.coeffs()):
        sums[i % M] += abs(fmpq(x))
    return max(sums) / M


_REL = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, "=": lambda a, b: a == b,
        ">=": lambda a, b: a >= b, ">": lambda a, b: a > b}


def norm_step(mask, m: int, n: int, L: int, relation: str, bound, *, expect: str = "holds", point=None) -> dict:
    """‖(1/m S_n)^L‖∞ = value, and value <relation> bound (e.g. '<', 1 for the criterion); with
    expect='fails', value is still the norm but NOT value <relation> bound (a refutation at a point)."""
    _expect(expect)
    a, fields = _mask_fields(mask, point)
    value = norm_value(a, m, n, L)
    if _REL[relation](value, q(bound)) != (expect == "holds"):
        raise ValueError(f"the norm {value} is {'not ' if expect == 'holds' else ''}{relation} {bound}")
    step = {"kind": "norm", **fields, "m": m, "n": n, "L": L, "value": num(value), "relation": relation,
            "bound": num(bound)}
    return step if expect == "holds" else {**step, "expect": "fails"}


def polynomial_identity_step(vars: Sequence[str], lhs, rhs, *, expect: str = "holds") -> dict:
    """Σ_i Π_j lhs[i][j] = Σ_i Π_j rhs[i][j] as polynomials in ``vars`` (each factor an fmpq_mpoly or a dict
    {exponent tuple: coefficient}). Verified with FLINT before writing; with expect='fails', the two sides
    must differ."""
    _expect(expect)
    ctx = flint.fmpq_mpoly_ctx.get(tuple(vars), "lex") if vars else flint.fmpq_mpoly_ctx.get(("_",), "lex")
    nv = max(len(vars), 1)

    def expand(side):
        tot = ctx.from_dict({})
        for prod_ in side:
            acc = ctx.from_dict({(0,) * nv: 1})
            for f in prod_:
                d = f.to_dict() if hasattr(f, "to_dict") else f
                acc *= ctx.from_dict({tuple(e) + (0,) * (nv - len(e)): q(c) for e, c in d.items()})
            tot += acc
        return tot

    if (expand(lhs) == expand(rhs)) != (expect == "holds"):
        raise ValueError("the two sides differ" if expect == "holds" else "the two sides are equal")
    side = lambda s: [[mpoly_json(f) for f in prod_] for prod_ in s]  # noqa: E731
    step = {"kind": "polynomial_identity", "vars": list(vars), "lhs": side(lhs), "rhs": side(rhs)}
    return step if expect == "holds" else {**step, "expect": "fails"}


def _mp_eval(p, pt) -> fmpq:
    d = p.to_dict() if hasattr(p, "to_dict") else p
    tot = fmpq(0)
    for e, c in d.items():
        t = q(c)
        for x, k in zip(pt, e):
            t *= x ** int(k)
        tot += t
    return tot


# ---- identities over a parametric family ------------------------------------------------------------------

def _zdiv_sigma(A: list, m: int, n: int) -> list:
    """The quotient of Σ_i A[i] z^i (coefficients fmpq_mpoly) by σ_m^n; ValueError unless exact."""
    A = list(A)
    for _ in range(n):
        while A and A[-1] == 0:
            A.pop()
        if len(A) < m:
            raise ValueError(f"sigma_{m}^{n} does not divide the family")
        Q = [None] * (len(A) - m + 1)
        for i in range(len(A) - 1, m - 2, -1):
            c = Q[i - m + 1] = A[i]
            for t in range(m):
                A[i - m + 1 + t] = A[i - m + 1 + t] - c
        if any(x != 0 for x in A[: m - 1]):
            raise ValueError(f"sigma_{m}^{n} does not divide the family")
        A = Q
    return A


def family_divides_step(family: Family, m: int, n: int) -> dict:
    """σ_m^n divides Σ_i N_i z^i in Q[params][z] (so σ_m^n | a(z) for every parameter value off the poles)."""
    _zdiv_sigma(family.numerators, m, n)
    return {"kind": "family_divides", "m": m, "n": n, "family": family.json()}


def _ratfunc(x, vars, ctx) -> tuple[fmpq_mpoly, fmpq_mpoly]:
    """A rational function given as (numerator, denominator), an object with .num/.den, or a polynomial."""
    if isinstance(x, tuple):
        n, d = x
    elif hasattr(x, "num") and hasattr(x, "den"):
        n, d = x.num, x.den
    else:
        n, d = x, 1
    n, d = _mp(n, vars, ctx), _mp(d, vars, ctx)
    if d == 0:
        raise ValueError("a zero denominator")
    return n, d


def family_terms(x, family: Family) -> tuple[fmpq_mpoly, fmpq_mpoly]:
    """A rational function in the parameters of ``family`` (as :func:`_ratfunc` takes it) as (numerator,
    denominator) polynomials of the family's ring: the form of a printed term of :func:`class_sum_step`."""
    return _ratfunc(x, family.vars, family.ctx)


def family_quantity(quantity: str, family: Family, m: int, k: int | None = None, residue: int | None = None,
                    shift: int = 0) -> tuple[fmpq_mpoly, fmpq_mpoly]:
    """(N, D), the quantity of the family as a rational function in lowest terms (what family_value states)."""
    nums, den = family.numerators, family.denominator
    top = family.ctx.constant(0)
    if quantity == "sum_rule":
        if residue is None or not 0 <= residue < m:
            raise ValueError("sum_rule needs a residue in 0..m-1")
        for i, c in enumerate(nums):
            if (i + shift) % m == residue:
                top += c
    elif quantity in ("mask_at_one", "derivative_at_one", "tau"):
        if quantity == "derivative_at_one" and k is None:
            raise ValueError("derivative_at_one needs k")
        kk = k if quantity == "derivative_at_one" else int(quantity == "tau")
        for i, c in enumerate(nums):
            f = 1
            for t in range(kk):
                f *= i + shift - t
            top += c * f
        den = den * m if quantity == "tau" else den
    else:
        raise ValueError(f"unknown quantity {quantity!r}")
    g = top.gcd(den) if top != 0 else den
    top, den = top / g, den / g  # exact division (gcd); normalise the denominator's leading coefficient
    lc = den.leading_coefficient()
    return top / lc, den / lc


def _quantity_step(kind: str, quantity: str, family: Family, m: int, shift: int, vn, vd, k, residue) -> dict:
    """The fields a family_value or no_solution step shares: the quantity of the family and the stated value
    vn/vd (k for derivative_at_one, the residue for sum_rule)."""
    step = {"kind": kind, "quantity": quantity, "family": family.json(), "m": m, "shift": shift,
            "value": {"numerator": mpoly_json(vn), "denominator": mpoly_json(vd)}}
    if quantity == "derivative_at_one":
        step["k"] = k
    if quantity == "sum_rule":
        step["residue"] = residue
    return step


def family_value_step(quantity: str, family: Family, m: int, value=None, *, k: int | None = None,
                      residue: int | None = None, shift: int = 0, expect: str = "holds") -> dict:
    """The quantity ('mask_at_one', 'derivative_at_one' (k), 'tau', 'sum_rule' (residue r: the sum of the a_i
    with i + shift ≡ r mod m)) of the family equals ``value`` identically in the parameters (value: a
    polynomial, (num, den) or an object with .num/.den; default: the quantity itself). With expect='fails'
    the stated value must differ identically."""
    _expect(expect)
    N, D = family_quantity(quantity, family, m, k, residue, shift)
    if value is None:
        if expect == "fails":
            raise ValueError("expect='fails' needs the (false) stated value")
        vn, vd = N, D
    else:
        vn, vd = _ratfunc(value, family.vars, family.ctx)
    if (N * vd == vn * D) != (expect == "holds"):
        raise ValueError(f"{quantity} is {N}/({D}), {'not' if expect == 'holds' else 'equal to'} the stated value")
    step = _quantity_step("family_value", quantity, family, m, shift, vn, vd, k, residue)
    return step if expect == "holds" else {**step, "expect": "fails"}


def reparametrisation_step(family: Family, reduced: Family, t) -> dict:
    """a_i(params) = c_i(t(params)) identically for every i: ``reduced`` is a family in one variable and
    t = P/Q (a pair, an object with .num/.den, or a polynomial) over the family's variables. Checked as
    a_i · Q^d E(P/Q) = Q^d c_i(P/Q) · D with d the largest degree in t (exact, FLINT)."""
    if len(reduced.vars) != 1:
        raise ValueError("the reduced family must have one variable")
    if len(family.numerators) != len(reduced.numerators):
        raise ValueError("the two families have different support lengths")
    P, Q = _ratfunc(t, family.vars, family.ctx)
    polys = [fmpq_poly(_upoly(c)) for c in reduced.numerators + [reduced.denominator]]
    d = max((p.degree() for p in polys), default=0)
    PQ = [P**i * Q ** (d - i) for i in range(d + 1)]
    hom = lambda p: sum((fmpq(p[i]) * PQ[i] for i in range(p.degree() + 1)), family.ctx.constant(0))  # noqa: E731
    Eh = hom(polys[-1])
    if Eh == 0:
        raise ValueError("the reduced denominator vanishes identically at t = P/Q")
    for i, (a, c) in enumerate(zip(family.numerators, polys[:-1])):
        if a * Eh != hom(c) * family.denominator:
            raise ValueError(f"coefficient {i} differs after the substitution")
    return {"kind": "reparametrisation", "family": family.json(), "reduced": reduced.json(),
            "t": {"numerator": mpoly_json(P), "denominator": mpoly_json(Q)}}


def wedge_step(vars: Sequence[str], apex: Sequence, side: int, t_interval: Sequence, bounds=None) -> dict:
    """The branch {side·(x − x*) > 0, the bounds on y} is the one-sided wedge {side·(x − x*) > 0,
    t = (y − y*)/(x − x*) in (lo, hi)}. ``bounds`` is [(kind, (a0, a1, b0, b1, r)), ...], kind 'lower' or
    'upper' in y, each line y = a0 + a1 x + (b0 + b1 x)·sqrt(r) (the printed lines; each must pass through
    the apex with the slope of its end); by default the two lines through the apex with slopes lo and hi.
    t_interval ends: rationals, (u, v, r) or Quad or degree-≤2 RealAlgebraic; radicands are made canonical."""
    xs, ys = q(apex[0]), q(apex[1])
    if side not in (1, -1):
        raise ValueError("side must be 1 (x > x*) or -1 (x < x*)")
    lo, hi = (Quad.of(e).canonical() for e in t_interval)
    if not lo.bounds(256)[1] < hi.bounds(256)[0]:
        raise ValueError("the t-interval is empty (or its ends are too close to tell)")
    if bounds is None:  # lower in t is lower in y for x > x*
        bounds = [("lower" if (e is lo) == (side == 1) else "upper", (ys - e.u * xs, e.u, -e.v * xs, e.v, e.r))
                  for e in (lo, hi)]
    out, seen = [], set()
    for kind_, (a0, a1, b0, b1, r) in bounds:
        a0, a1, b0, b1, r = q(a0), q(a1), q(b0), q(b1), q(r)
        c = Quad(a1, b1, r).canonical()
        if b1 != 0 and r != 0 and c.v == 0:  # sqrt(r) is rational: a rational line
            a0, a1, b0, b1, r = a0 + b0 * (c.u - a1) / b1, c.u, fmpq(0), fmpq(0), fmpq(0)
        elif b1 != 0 and r != 0:  # b1 sqrt(r) = c.v sqrt(c.r): rewrite with the canonical radicand
            k = c.v / b1
            b0, b1, r = b0 * k, c.v, c.r
        if kind_ not in ("lower", "upper"):
            raise ValueError(f"unknown bound kind {kind_!r}")
        if a0 + a1 * xs != ys or b0 + b1 * xs != 0:
            raise ValueError(f"the {kind_} bound does not pass through the apex")
        low_t = (kind_ == "lower") == (side == 1)
        if Quad(a1, b1, r).cmp_quad(lo if low_t else hi) != 0:
            raise ValueError(f"the {kind_} bound's slope is not the {'lower' if low_t else 'upper'} end")
        seen.add(low_t)
        out.append({"kind": kind_, "line": {"a0": num(a0), "a1": num(a1), "b0": num(b0), "b1": num(b1),
                                            "r": num(r)}})
    if seen != {True, False}:
        raise ValueError("the bounds do not give both ends of the t-interval")
    return {"kind": "wedge", "vars": list(vars), "apex": [num(xs), num(ys)], "side": side, "bounds": out,
            "t_interval": [lo.json(), hi.json()]}


# ---- transition matrices, spectral and polytope bounds ------------------------------------------------------

def difference_mask(mask, m: int, k: int) -> list[fmpq]:
    """Coefficients of (m z/σ_m)^k a(z)/m (shifts dropped); σ_m^k must divide a exactly and σ_m^(k+1) not."""
    quo, rem = divmod(_mask(mask), _sigma_pow(m, k))
    if rem != 0 or divmod(quo, fmpq_poly([1] * m))[1] == 0:
        raise ValueError(f"k = {k} is not the exact multiplicity of sigma_{m} in the mask")
    return coeffs(quo * fmpq(m) ** (k - 1))


def transition_matrices(mask, m: int, k: int, size: int, offset: int = 0) -> list[list[list[fmpq]]]:
    """(T_e)_{ij} = d_{m i − j + e + offset}, i, j = 0..size−1, e = 0..m−1, d the difference mask
    (d_t = 0 outside 0..len(d)−1)."""
    d = difference_mask(mask, m, k)
    at = lambda t: d[t] if 0 <= t < len(d) else fmpq(0)  # noqa: E731
    return [[[at(m * i - j + e + offset) for j in range(size)] for i in range(size)] for e in range(m)]


def _matrices_json(T):
    return [[[num(x) for x in row] for row in Te] for Te in T]


def canonical_size(mask, m: int, k: int) -> int:
    """N = max(1, ceil(s/(m − 1))), s the degree of the difference mask of the mask from its first nonzero
    coefficient: the only size (with offset 0) the checker accepts for transition matrices."""
    a = [fmpq(c) for c in coeffs(_mask(mask))]
    while a and a[0] == 0:
        a = a[1:]
    s = len(difference_mask(a, m, k)) - 1
    return max(1, -(-s // (m - 1)))


def _matrix_base(kind, mask, m, k, size, offset):
    a = list(coeffs(_mask(mask)))
    if a and a[0] == 0 or offset != 0 or size != canonical_size(mask, m, k):
        raise ValueError(f"transition matrices must be the canonical ones: the mask from its first nonzero "
                         f"coefficient, offset 0, size {canonical_size(mask, m, k)} (got size {size}, "
                         f"offset {offset})")
    T = transition_matrices(mask, m, k, size, offset)
    return T, {"kind": kind, "m": m, "k": k, "mask": poly_json(mask), "size": size, "offset": offset,
               "matrices": _matrices_json(T)}


def _alpha_ok(m, k, rho, alpha, upper: bool) -> bool:
    a = Fraction(num(alpha))
    lhs = Fraction(m) ** ((k - 1) * a.denominator - a.numerator)
    rhs = Fraction(num(rho)) ** a.denominator
    return lhs <= rhs if upper else rhs <= lhs


def spectral_lower_step(mask, m: int, k: int, size: int, offset: int, product_: Sequence[int], rho,
                        bracket: tuple | None = None, alpha_upper=None) -> dict:
    """ρ(T_{e1}⋯T_{eℓ}) ≥ rho^ℓ, so the joint spectral radius is ≥ rho (and α ≤ alpha_upper if given).
    Without ``bracket``, one is found around the real eigenvalue of largest modulus (which must exist)."""
    T, step = _matrix_base("spectral_lower", mask, m, k, size, offset)
    P = fmpq_mat(T[product_[0]])
    for e in product_[1:]:
        P = P * fmpq_mat(T[e])
    chi = P.charpoly()
    rho = q(rho)
    target = rho ** len(product_)
    if bracket is None:
        bracket = _bracket_largest_real_root(chi, target)
    x0, x1 = q(bracket[0]), q(bracket[1])
    if not (x0 < x1 and (x0 > 0 or x1 < 0) and chi(x0) * chi(x1) <= 0 and min(abs(x0), abs(x1)) >= target):
        raise ValueError("the bracket does not prove the spectral lower bound")
    if alpha_upper is not None and not _alpha_ok(m, k, rho, alpha_upper, True):
        raise ValueError(f"rho >= {rho} does not give alpha <= {alpha_upper}")
    step.update({"product": list(product_), "bracket": [num(x0), num(x1)], "rho": num(rho)})
    if alpha_upper is not None:
        step["alpha_upper"] = num(alpha_upper)
    return step


def _bracket_largest_real_root(chi, target: fmpq) -> tuple[fmpq, fmpq]:
    roots = real_roots(chi.numer())
    if not roots:
        raise ValueError("the product has no real eigenvalue")
    best = max(roots, key=lambda r: abs(float(r)))
    if best.is_rational():
        return (best.lo, best.lo + 1) if best.lo > 0 else (best.lo - 1, best.lo)
    for _ in range(200):
        if (best.lo > 0 or best.hi < 0) and min(abs(best.lo), abs(best.hi)) >= target:
            return best.lo, best.hi
        best.refine()
    raise ValueError("no bracket proves the requested lower bound")


def polytope_upper_step(mask, m: int, k: int, size: int, offset: int, rho, vertices, coefficients=None,
                        alpha_lower=None) -> dict:
    """T_e P ⊆ rho·P for every e, P = absolutely convex hull of ``vertices`` (which must span Q^size), so the
    joint spectral radius is ≤ rho (and α ≥ alpha_lower if given). ``coefficients[e][j]`` (optional) are
    coefficients c with T_e v_j ≈ rho Σ_t c_t v_t; by default each image is written in the basis."""
    T, step = _matrix_base("polytope_upper", mask, m, k, size, offset)
    rho = q(rho)
    V = [[q(x) for x in v] for v in vertices]
    K, N = len(V), size
    basis = _basis(V, N)
    B = fmpq_mat([[V[b][i] for b in basis] for i in range(N)])  # columns = basis vertices
    Binv = B.inv()
    beta = [[Binv[t, i] for t in range(N)] for i in range(N)]  # e_i = Σ_t beta[i][t] v_{basis[t]}
    coef = []
    for e in range(m):
        ce = []
        for j in range(K):
            img = [sum((T[e][i][t] * V[j][t] for t in range(N)), fmpq(0)) for i in range(N)]
            if coefficients is not None:
                c = [q(x) for x in coefficients[e][j]]
            else:
                c = [fmpq(0)] * K
            res = [img[i] - rho * sum((c[t] * V[t][i] for t in range(K)), fmpq(0)) for i in range(N)]
            w = list(c)
            for t in range(N):
                w[basis[t]] += sum((res[i] * beta[i][t] for i in range(N)), fmpq(0)) / rho
            if sum((abs(x) for x in w), fmpq(0)) > 1:
                raise ValueError(f"T_{e} v_{j} is not shown to lie in rho * P")
            ce.append([num(x) for x in (c if coefficients is not None else w)])
        coef.append(ce)
    if alpha_lower is not None and not _alpha_ok(m, k, rho, alpha_lower, False):
        raise ValueError(f"rho <= {rho} does not give alpha >= {alpha_lower}")
    step.update({"rho": num(rho), "vertices": [[num(x) for x in v] for v in V], "basis": basis,
                 "beta": [[num(x) for x in row] for row in beta], "coefficients": coef})
    if alpha_lower is not None:
        step["alpha_lower"] = num(alpha_lower)
    return step


def _basis(V, N) -> list[int]:
    """Indices of N linearly independent vectors among V (greedy, in order)."""
    chosen: list[int] = []
    for i in range(len(V)):
        trial = chosen + [i]
        if fmpq_mat([V[t] for t in trial]).rank() == len(trial):
            chosen = trial
        if len(chosen) == N:
            return chosen
    raise ValueError("the vertices do not span the space")


def norms_upper_step(mask, m: int, k: int, size: int, offset: int, length: int, rho, alpha_lower=None) -> dict:
    """max over all products of ``length`` matrices of ‖·‖∞ ≤ rho^length, so the JSR is ≤ rho."""
    T, step = _matrix_base("norms_upper", mask, m, k, size, offset)
    mats = [fmpq_mat(t) for t in T]
    level = [fmpq_mat(size, size, [int(i == j) for i in range(size) for j in range(size)])]
    for _ in range(length):
        level = [P * t for P in level for t in mats]
    value = max(max(sum((abs(P[i, j]) for j in range(size)), fmpq(0)) for i in range(size)) for P in level)
    rho = q(rho)
    if value > rho**length:
        raise ValueError(f"the largest norm {value} exceeds rho^{length}")
    if alpha_lower is not None and not _alpha_ok(m, k, rho, alpha_lower, False):
        raise ValueError(f"rho <= {rho} does not give alpha >= {alpha_lower}")
    step.update({"length": length, "value": num(value), "rho": num(rho)})
    if alpha_lower is not None:
        step["alpha_lower"] = num(alpha_lower)
    return step


# ---- Hölder claims and comparisons ----------------------------------------------------------------------------

ALPHA_FIELD = {"spectral_lower": "alpha_upper", "polytope_upper": "alpha_lower", "norms_upper": "alpha_lower"}


def _lstrip0(a) -> list[fmpq]:
    a = list(a)
    while a and a[0] == 0:
        a.pop(0)
    return a


def _alpha_interval(mask, point, m: int, bounds: Sequence[dict]) -> tuple[dict, fmpq | None, fmpq | None]:
    """(the mask fields, lo, hi): lo <= α <= hi from built bound steps (spectral_lower with alpha_upper,
    polytope_upper / norms_upper with alpha_lower) about this mask (up to leading zeros)."""
    a, fields = _mask_fields(mask, point)
    if not bounds:
        raise ValueError("a Hölder statement needs at least one bound step")
    lo = hi = None
    for b in bounds:
        name = ALPHA_FIELD.get(b.get("kind"))
        if name is None or name not in b:
            raise ValueError(f"a bound step must be spectral_lower with alpha_upper or polytope_upper/norms_upper "
                             f"with alpha_lower, not {b.get('kind')}")
        if b["m"] != m or _lstrip0(q(x) for x in b["mask"]) != _lstrip0(coeffs(a)):
            raise ValueError("a bound step is about another mask or arity")
        v = q(b[name])
        if name == "alpha_upper":
            hi = v if hi is None else min(hi, v)
        else:
            lo = v if lo is None else max(lo, v)
    return fields, lo, hi


def holder_claim_step(mask, m: int, claim: str, bound, bounds: Sequence[dict], *, expect: str = "holds",
                      point=None) -> dict:
    """The claim on α = k − 1 − log_m ρ of ``mask`` (a Family with ``point`` allowed): "C^n" (bound n; proved by
    α > n, refuted by α < n), "alpha >" or "alpha >=" ``bound``, decided by the given bound steps (their
    alpha_lower proves it; with expect="fails", their alpha_upper refutes it). ValueError if they do not."""
    _expect(expect)
    if claim not in ("C^n", "alpha >", "alpha >="):
        raise ValueError(f"unknown Hölder claim {claim!r}")
    b = q(bound)
    if claim == "C^n" and (b.q != 1 or b < 0):
        raise ValueError("C^n needs an integer n >= 0")
    fields, lo, hi = _alpha_interval(mask, point, m, bounds)
    proved = lo is not None and (lo >= b if claim == "alpha >=" else lo > b)
    refuted = hi is not None and (hi <= b if claim == "alpha >" else hi < b)
    if (proved, refuted) != ((True, False) if expect == "holds" else (False, True)):
        raise ValueError(f"the bounds {lo} <= alpha <= {hi} do not {'prove' if expect == 'holds' else 'refute'} "
                         f"{claim} {b}")
    step = {"kind": "holder_claim", "m": m, "claim": claim, "bound": num(b), **fields, "bounds": list(bounds)}
    return step if expect == "holds" else {**step, "expect": "fails"}


def holder_order_step(m: int, relation: str, first, second, *, expect: str = "holds") -> dict:
    """α(first) ``relation`` α(second) (relation ">" or ">="), each side (mask, point, bound steps): proved by
    lo(first) relation hi(second); with expect="fails" refuted by hi(first) < lo(second) (<= for ">")."""
    _expect(expect)
    if relation not in (">", ">="):
        raise ValueError("relation must be '>' or '>='")
    (f1, lo1, hi1), (f2, lo2, hi2) = (_alpha_interval(mk, pt, m, bs) for mk, pt, bs in (first, second))
    proved = lo1 is not None and hi2 is not None and _REL[relation](lo1, hi2)
    refuted = hi1 is not None and lo2 is not None and (hi1 <= lo2 if relation == ">" else hi1 < lo2)
    if (proved, refuted) != ((True, False) if expect == "holds" else (False, True)):
        raise ValueError(f"the bounds do not {'prove' if expect == 'holds' else 'refute'} the order")
    step = {"kind": "holder_order", "m": m, "relation": relation, "first": {**f1, "bounds": list(first[2])},
            "second": {**f2, "bounds": list(second[2])}}
    return step if expect == "holds" else {**step, "expect": "fails"}


# ---- the basic limit function on the lattice (1/T)Z, and refinement rules ---------------------------------------

def _coefficient_polys(mask):
    """(ctx or None, [N_i], D): a Family's numerators and denominator, or a numeric mask's coefficients."""
    if isinstance(mask, Family):
        return mask.ctx, list(mask.numerators), mask.denominator
    return None, coeffs(mask), fmpq(1)


def _lattice(m: int, tau: fmpq, first: int, last: int) -> tuple[int, list[int]]:
    T = int(tau.q)
    lo, hi = (first - tau) * T / (m - 1), (last - tau) * T / (m - 1)
    return T, [j for j in range(int(lo) - 1, int(hi) + 2) if lo < j < hi]


def limit_values_step(mask, m: int, values: Mapping, *, shift: int = 0, rank_point=None,
                      interpolatory: str | None = None, expect: str = "holds") -> dict:
    """v(x) = ``values[x]`` (0 where not given) at the points x of (1/T)Z strictly inside the support of φ
    satisfies the refinement equation v(x) = Σ_k a_k v(m x − k + τ), the partition of unity and (if given)
    v(n) = δ_(n,0) with τ ∈ Z ("primal") or Z + 1/2 ("dual"), or ("no") v(n) ≠ δ_(n,0) at an integer n at the rank
    point; the eigenvalue 1 of the lattice matrix has
    geometric multiplicity 1 at ``rank_point`` (a family; default: a small point found here). ``mask`` is a
    numeric mask (values rationals) or a Family (values rational functions: (num, den), .num/.den objects or
    polynomials); the first coefficient is that of z^shift. With expect='fails' (``interpolatory`` required) all
    but the interpolation holds and, at the rank point, τ is not of that kind or v(n) ≠ δ_(n,0) at an integer n
    (for "no": v(n) = δ_(n,0) at every integer n, identically).
    ValueError when any of it is false."""
    _expect(expect)
    if expect == "fails" and interpolatory is None:
        raise ValueError("expect='fails' needs the (false) kind of interpolation")
    ctx, N, D = _coefficient_polys(mask)
    if N[0] == 0 or N[-1] == 0:
        raise ValueError("the end coefficients must not vanish")
    top = sum((c * (i + shift) for i, c in enumerate(N)), N[0] * 0)
    if ctx is None:
        tau = top / m
    else:
        tau = fmpq(0) if top == 0 else q(top.leading_coefficient()) / (m * q(D.leading_coefficient()))
        if top != D * (m * tau):
            raise ValueError("tau depends on the parameters")
    T, window = _lattice(m, tau, shift, shift + len(N) - 1)
    tT = int(tau * T)
    if any((q(x) * T).q != 1 or int(q(x) * T) not in window for x in values):
        raise ValueError("a value is not at a point of (1/T)Z strictly inside the support")
    if ctx is None:
        P = {int(q(x) * T): q(v) for x, v in values.items()}
        E = fmpq(1)
    else:
        rats = {int(q(x) * T): _ratfunc(v, mask.vars, ctx) for x, v in values.items()}
        E = ctx.constant(1)
        for n_, d_ in rats.values():
            E = E * d_ / E.gcd(d_)
        E = E / E.leading_coefficient()
        P = {j: n_ * (E / d_) for j, (n_, d_) in rats.items()}
    zero = N[0] * 0
    at = lambda j: P.get(j, zero)  # noqa: E731
    for j in window:
        rhs = sum((c * at(m * j + tT - (shift + i) * T) for i, c in enumerate(N)), zero)
        if at(j) * D != rhs:
            raise ValueError(f"the refinement equation fails at x = {fmpq(j, T)}")
    for r in range(T):
        if sum((at(j) for j in window if j % T == r), zero) != E:
            raise ValueError(f"the values at {fmpq(r, T)} + Z do not sum to 1")
    pts = [rank_point] if rank_point is not None or ctx is None else \
        [{v: fmpq(3 + 2 * i + j, 7 + 3 * j + i) for j, v in enumerate(mask.vars)} for i in range(8)]
    for pt in pts:
        x = [q(pt[v]) for v in mask.vars] if ctx is not None else []
        d, e = (_mp_eval(D, x), _mp_eval(E, x)) if ctx is not None else (fmpq(1), fmpq(1))
        if d == 0 or e == 0:
            continue
        a = [(_mp_eval(c, x) if ctx is not None else c) / d for c in N]
        pos = {j: c for c, j in enumerate(window)}
        M = [[fmpq(-int(r == c)) for c in range(len(window))] for r in range(len(window))]
        for r, j in enumerate(window):
            for i, c in enumerate(a):
                if m * j + tT - (shift + i) * T in pos:
                    M[r][pos[m * j + tT - (shift + i) * T]] += c
        if fmpq_mat(M).rank() == len(window) - 1:
            rank_point = pt
            break
    else:
        raise ValueError("the eigenvalue 1 is not simple at the rank point(s)")
    if interpolatory is not None:
        if interpolatory not in ("primal", "dual", "no"):
            raise ValueError(f"interpolatory must be 'primal', 'dual' or 'no', not {interpolatory!r}")
        x = [q(rank_point[v]) for v in mask.vars] if ctx is not None else []
        ev = (lambda p: _mp_eval(p, x)) if ctx is not None else (lambda p: p)  # noqa: E731
        diffs = [at(j) - (E if j == 0 else zero) for j in window if j % T == 0]
        if interpolatory == "no":  # the statement: phi(n) != delta_(n,0) at an integer n (at the rank point)
            if expect == "holds" and 0 in window and all(ev(d) == 0 for d in diffs):
                raise ValueError("phi(n) = delta(n, 0) at the rank point")
            if expect == "fails" and (0 not in window or any(d != 0 for d in diffs)):
                raise ValueError("phi(n) is not delta(n, 0) identically")
        else:
            if expect == "holds" and (tau - (0 if interpolatory == "primal" else fmpq(1, 2))).q != 1:
                raise ValueError(f"tau = {tau} does not fit {interpolatory!r}")
            if expect == "holds" and (any(d != 0 for d in diffs) or 0 not in window):
                raise ValueError("phi(n) is not delta(n, 0)")
            if expect == "fails" and (tau - (0 if interpolatory == "primal" else fmpq(1, 2))).q == 1 \
                    and 0 in window and all(ev(d) == 0 for d in diffs):
                raise ValueError(f"phi is {interpolatory} interpolatory (at the rank point)")
    jvals = lambda p: mpoly_json(p) if ctx is not None else num(p)  # noqa: E731
    step = {"kind": "limit_values", "m": m, "shift": shift, "tau": num(tau),
            "values": [[num(fmpq(j, T)), jvals(P[j])] for j in sorted(P) if P[j] != 0]}
    if ctx is not None:
        step.update(family=mask.json(), denominator=mpoly_json(E),
                    rank_point={v: num(rank_point[v]) for v in mask.vars})
    else:
        step["mask"] = [num(c) for c in N]
    if interpolatory is not None:
        step["interpolatory"] = interpolatory
    return step if expect == "holds" else {**step, "expect": "fails"}


def _substitute(p: fmpq_mpoly, rels: Mapping, ctx) -> fmpq_mpoly:
    """Π_i Q_i^(d_i) · p(x_i = P_i/Q_i) (d_i = deg_(x_i) p) for rels {name: (P, Q)} over ctx: zero iff p vanishes."""
    names = ctx.names()
    idx = {names.index(v): pq for v, pq in rels.items()}
    deg = {i: max((int(e[i]) for e in p.to_dict()), default=0) for i in idx}
    out = ctx.constant(0)
    for e, c in p.to_dict().items():
        t = ctx.from_dict({tuple(0 if i in idx else int(x) for i, x in enumerate(e)): c})
        for i, (P, Q) in idx.items():
            t *= P ** int(e[i]) * Q ** (deg[i] - int(e[i]))
        out += t
    return out


def design_solution_step(vars: Sequence[str], m: int, tau, shift: int, ansatz, values: Mapping, relations: Mapping,
                         *, eliminate: Mapping | None = None, expect: str = "holds") -> dict:
    """The printed family ``relations`` {var: rational function over the other vars} solves the design problem:
    with a(z) = z^shift · Σ_products Π factors (``ansatz``: [[factor, ...], ...], polynomials over (z, *vars)),
    ``eliminate`` {var: polynomial} substituted into it, and v = ``values`` {x: polynomial} (0 at the other
    points of the window), every eigen-equation v_j − Σ_k a_k v_(m j + τT − kT) and every sum rule
    Σ_(k ≡ r) a_k − 1 vanishes identically once the relations are substituted (expect='fails': some does not).
    ValueError otherwise. The checker recomputes all of it from these data (docs/certificates.md)."""
    _expect(expect)
    vars, zvars, eliminate = tuple(vars), ("z",) + tuple(vars), dict(eliminate or {})
    ctx, zctx = fmpq_mpoly_ctx.get(vars, "lex"), fmpq_mpoly_ctx.get(zvars, "lex")
    elim = {v: _ratfunc(e, vars, ctx) for v, e in eliminate.items()}
    if any(not d.is_constant() for _, d in elim.values()):
        raise ValueError("an eliminated variable needs a polynomial expression")
    elim = {v: (n_ / d, ctx.constant(1)) for v, (n_, d) in elim.items()}
    rels = {v: _ratfunc(e, vars, ctx) for v, e in relations.items()}
    used = lambda ps: {vars[i] for p_ in ps for e in p_.to_dict() for i, k in enumerate(e) if k}  # noqa: E731
    banned = set(elim) | set(rels)  # eliminations first (they may use related variables), then the relations
    if set(elim) & set(rels) or not banned <= set(vars) or used(p_ for pq in elim.values() for p_ in pq) & set(elim) \
            or used(p_ for pq in rels.values() for p_ in pq) & banned:
        raise ValueError("the substitutions are not var = expression in the other variables")
    A = zctx.constant(0)
    for prod_ in ansatz:
        acc = zctx.constant(1)
        for f in prod_:
            acc *= _mp(f, zvars, zctx)
        A += acc
    coef: dict = {}
    for e, c in A.to_dict().items():
        coef.setdefault(int(e[0]) + shift, {})[tuple(int(x) for x in e[1:])] = q(c)
    a = {k: _substitute(ctx.from_dict(d), elim, ctx) for k, d in sorted(coef.items())}
    a = {k: c for k, c in a.items() if c != 0}
    if not a:
        raise ValueError("the ansatz vanishes identically")
    tau = q(tau)
    T, window = _lattice(m, tau, min(a), max(a))
    v = {int(q(x) * T): _mp(p_, vars, ctx) for x, p_ in values.items()}
    if used(v.values()) & set(elim):
        raise ValueError("a value uses an eliminated variable")
    if len(v) != len(values) or any((q(x) * T).q != 1 or int(q(x) * T) not in window for x in values):
        raise ValueError("a value is not at a point of (1/T)Z strictly inside the support")
    zero, tT = ctx.constant(0), int(tau * T)
    eqs = [v.get(j, zero) - sum((c * v.get(m * j + tT - k * T, zero) for k, c in a.items()), zero) for j in window]
    eqs += [sum((c for k, c in a.items() if (k - r) % m == 0), zero) - 1 for r in range(m)]
    solves = all(_substitute(e, rels, ctx) == 0 for e in eqs)
    if solves != (expect == "holds"):
        raise ValueError("the family does not solve the design equations" if expect == "holds" else
                         "the family solves every design equation")
    rf = lambda pq: {"numerator": mpoly_json(pq[0]), "denominator": mpoly_json(pq[1])}  # noqa: E731
    step = {"kind": "design_solution", "vars": list(vars), "m": m, "tau": num(tau), "shift": shift,
            "ansatz": [[mpoly_json(_mp(f, zvars, zctx)) for f in prod_] for prod_ in ansatz],
            "values": [[num(fmpq(j, T)), mpoly_json(v[j])] for j in sorted(v)],
            "relations": [[k, rf(pq)] for k, pq in rels.items()]}
    if eliminate:
        step["eliminate"] = [[k, rf(_ratfunc(e, vars, ctx))] for k, e in eliminate.items()]
    return step if expect == "holds" else {**step, "expect": "fails"}


# ---- numbers u + v sqrt(r) (writer side) --------------------------------------------------------------------

class Quad:
    """u + v·sqrt(r) with rational u, v and r ≥ 0, with exact signs and rational enclosures."""

    def __init__(self, u, v=0, r=0):
        self.u, self.v, self.r = q(u), q(v), q(r)
        if self.r < 0:
            raise ValueError("negative radicand")

    @classmethod
    def of(cls, x) -> "Quad":
        """From a Quad, (u, v, r), a rational, or a RealAlgebraic of degree <= 2 (an exact region end)."""
        if isinstance(x, Quad):
            return x
        if isinstance(x, tuple):
            return cls(*x)
        if hasattr(x, "poly") and hasattr(x, "is_rational"):
            return cls.from_algebraic(x)
        return cls(x)

    @classmethod
    def from_algebraic(cls, x) -> "Quad":
        """The real algebraic number x (subcert.exact.algebraic.RealAlgebraic) of degree <= 2 as u + v·sqrt(r),
        r the discriminant with small square factors pulled out (ValueError for degree > 2)."""
        if x.is_rational():
            return cls(x.lo)
        if x.degree > 2:
            raise ValueError(f"{x} has degree {x.degree} > 2")
        if x.degree == 1:
            c0, c1 = (int(c) for c in x.poly.coeffs())
            return cls(fmpq(-c0, c1))
        c0, c1, c2 = (int(c) for c in x.poly.coeffs())
        for sgn in (1, -1):
            cand = cls(fmpq(-c1, 2 * c2), fmpq(sgn, 2 * c2), c1 * c1 - 4 * c0 * c2).canonical()
            if cand.cmp(x.lo) > 0 and cand.cmp(x.hi) < 0:
                return cand
        raise ArithmeticError(f"no root of {x.poly} in its isolating interval")

    def canonical(self) -> "Quad":
        """The same number with the radicand a square-free integer (v = 0 when the
        number is rational)."""

        if self.v == 0 or self.r == 0:
            return Quad(self.u)
        n, d = int(self.r.p), int(self.r.q)  # sqrt(n/d) = sqrt(n d)/d
        k, r = split_square(n * d)
        if isqrt(r) ** 2 == r:
            return Quad(self.u + self.v * k * isqrt(r) / fmpq(d))
        return Quad(self.u, self.v * k / fmpq(d), r)

    def cmp_quad(self, other: "Quad") -> int:
        """sign(self − other); both irrational parts must use the same radicand (see canonical)."""
        if self.v != 0 and self.r != 0 and other.v != 0 and other.r != 0 and self.r != other.r:
            raise ValueError("different radicands")
        r = self.r if self.v != 0 and self.r != 0 else other.r
        return Quad(self.u - other.u, (self.v if self.r != 0 else 0) - (other.v if other.r != 0 else 0), r).sign()

    def sign(self) -> int:
        u, v, r = self.u, self.v, self.r
        su = (u > 0) - (u < 0)
        sv = ((v > 0) - (v < 0)) if r != 0 else 0
        if sv == 0 or su == sv:
            return su or sv
        if su == 0:
            return sv
        d = u * u - v * v * r
        return su if d > 0 else (sv if d < 0 else 0)

    def cmp(self, x) -> int:
        """sign(self − x), x rational."""
        return Quad(self.u - q(x), self.v, self.r).sign()

    def is_rational(self) -> bool:
        return self.v == 0 or self.r == 0 or isqrt(int(self.r.p * self.r.q)) ** 2 == int(self.r.p * self.r.q)

    def bounds(self, bits: int) -> tuple[fmpq, fmpq]:
        """Rationals lo ≤ self ≤ hi, hi − lo ≤ |v|·2^−bits/den(r) roughly."""
        if self.v == 0 or self.r == 0:
            return self.u, self.u
        p, d = int(self.r.p), int(self.r.q)
        s = isqrt(p * d * 4**bits)
        lo, hi = fmpq(s, d * 2**bits), fmpq(s + 1, d * 2**bits)
        if s * s == p * d * 4**bits:
            hi = lo
        a, b = self.u + self.v * lo, self.u + self.v * hi
        return (a, b) if a <= b else (b, a)

    def eval_sign(self, p: fmpq_poly) -> int:
        u, v = fmpq(0), fmpq(0)
        for c in reversed(p.coeffs()):
            u, v = u * self.u + v * self.v * self.r + c, u * self.v + v * self.u
        return Quad(u, v, self.r).sign()

    def json(self):
        return num(self.u) if self.v == 0 or self.r == 0 else {"u": num(self.u), "v": num(self.v), "r": num(self.r)}


# ---- the 1-D region proof -------------------------------------------------------------------------------------

def criterion_polys(mask_polys, den, m: int, n: int, L: int):
    """(D, {residue r: [N_e for e ≡ r mod m^L, N_e ≠ 0, increasing e]}) as fmpq_poly in p: the coefficients
    c_e = N_e(p)/D(p) of Π_l a^(n)(z^(m^l))/m with a^(n) = m^n a/σ_m^n, a_i = mask_polys[i](p)/den(p)."""
    A = [fmpq_poly(coeffs(c)) for c in mask_polys]
    for _ in range(n):
        while A and A[-1] == 0:
            A.pop()
        if len(A) < m:
            raise ValueError(f"sigma_{m}^{n} does not divide the mask")
        Q = [fmpq_poly([])] * (len(A) - m + 1)
        for i in range(len(A) - 1, m - 2, -1):
            c = A[i]
            Q[i - m + 1] = c
            for t in range(m):
                A[i - m + 1 + t] = A[i - m + 1 + t] - c
        if any(x != 0 for x in A[: m - 1]):
            raise ValueError(f"sigma_{m}^{n} does not divide the mask")
        A = Q
    A = [c * m**n for c in A]
    C = [fmpq_poly([1])]
    for l in range(L):
        k = m**l
        out = [fmpq_poly([])] * (len(C) + (len(A) - 1) * k)
        for i, x in enumerate(C):
            if x != 0:
                for j, y in enumerate(A):
                    if y != 0:
                        out[i + j * k] = out[i + j * k] + x * y
        C = out
    M = m**L
    classes: dict[int, list] = {r: [] for r in range(M)}
    for e, c in enumerate(C):
        if c != 0:
            classes[e % M].append(c)
    D = fmpq_poly(coeffs(den)) ** L * M
    return D, classes


def _roots_in(p: fmpq_poly, lo: Quad, hi: Quad, cache: dict) -> list:
    """The distinct real roots (RealAlgebraic) of p strictly inside (lo, hi); ``cache`` keeps all real roots
    of each polynomial."""

    key = str(p)
    if key not in cache:
        cache[key] = real_roots(p.numer()) if p.degree() > 0 else []
    return [r for r in cache[key] if _inside(r, lo, hi)]


def _side(r, x: Quad) -> int:
    """sign(r − x) for a RealAlgebraic r and x = u + v sqrt(r)."""
    if x.is_rational() or r.is_rational():
        if x.is_rational():
            lo, _ = x.bounds(0)
            return r.cmp_rational(lo)
        return -x.cmp(r.lo)
    if x.eval_sign(fmpq_poly(r.poly)) == 0 and x.cmp(r.lo) > 0 and x.cmp(r.hi) < 0:
        return 0  # x is a root of r's irreducible polynomial inside r's isolating interval: x = r
    for bits in range(8, 4000, 8):
        xl, xh = x.bounds(bits)
        if r.hi < xl:
            return -1
        if r.lo > xh:
            return 1
        r.refine()
    raise ArithmeticError("could not compare")


def _inside(r, lo: Quad, hi: Quad) -> bool:
    return _side(r, lo) > 0 and _side(r, hi) < 0


def _rational_inside(a: Quad, b: Quad) -> fmpq:
    """A simple rational strictly inside (a, b), a < b."""
    for bits in range(4, 4000, 4):
        _, ah = a.bounds(bits)
        bl, _ = b.bounds(bits)
        if ah < bl:
            x = simplest_between(ah, bl) if (ah != bl) else ah
            if a.cmp(x) < 0 and b.cmp(x) > 0:
                return x
    raise ArithmeticError("empty interval")


def _positive_on(p: fmpq_poly, a: Quad, b: Quad, x: fmpq, cache) -> bool:
    return p(x) > 0 and not _roots_in(p, a, b, cache)


class CriterionFails(ValueError):
    """The criterion Σ|c_j| < 1 does not hold on the whole requested interval (``where`` tells where)."""


def criterion_interval_step(mask_polys, m: int, n: int, L: int, lo, hi, den=(1,), param: str = "p",
                            max_refinements: int = 12) -> dict:
    """The 'criterion_on_interval' step: ‖(1/m S_n)^L‖∞(p) < 1 for every p in the open interval (lo, hi).

    ``mask_polys[i]`` is the numerator of the coefficient of z^i (as a polynomial in p), ``den`` the common
    denominator (or ``mask_polys`` is a one-variable Family, which gives both and the name); lo, hi are
    rationals, (u, v, r) = u + v·sqrt(r), Quads or RealAlgebraic numbers of degree <= 2. Breakpoints are
    placed at the rational real roots of the coefficient numerators N_e and tightly around each irrational
    one, so that a term is 'free' ('?') only in the tiny cell around its own root; all cells are verified
    here exactly (FLINT root isolation) before the step is returned. Raises CriterionFails if the criterion fails somewhere in
    (lo, hi) (a pole, a point where the norm is ≥ 1), or if no proof was found after refinement.
    """
    if isinstance(mask_polys, Family):
        if len(mask_polys.vars) == 1 and param == "p":
            param = mask_polys.vars[0]
        mask_polys, den = mask_polys.univariate()
    lo, hi = Quad.of(lo), Quad.of(hi)
    D, classes = criterion_polys(mask_polys, den, m, n, L)
    cache: dict = {}
    if _roots_in(D, lo, hi, cache):
        raise CriterionFails("the denominator vanishes inside the interval")
    distinct: dict[str, fmpq_poly] = {}
    for terms in classes.values():
        for t in terms:
            if t.degree() > 0:
                t = t / t.leading_coefficient()
                distinct[str(t)] = t
    roots = []
    for t in distinct.values():
        for r in _roots_in(t, lo, hi, cache):
            if not any(r == s for s in roots):
                roots.append(r)
    roots.sort()
    for i in range(len(roots) - 1):  # disjoint isolating intervals
        while not roots[i].hi < roots[i + 1].lo:
            roots[i].refine()
            roots[i + 1].refine()
    width = None
    for attempt in range(max_refinements):
        bps = _breakpoints(roots, lo, hi, attempt)
        try:
            return _criterion_step(mask_polys, den, m, n, L, lo, hi, D, classes, bps, param, cache)
        except _FreeSlack:
            width = attempt
            continue
    raise CriterionFails(f"no proof found after {width} refinements (the criterion may fail near a root)")


class _FreeSlack(Exception):
    pass


def _breakpoints(roots, lo: Quad, hi: Quad, attempt: int) -> list[fmpq]:
    """Rational breakpoints: each rational root itself; around each irrational root r, simple rationals
    x− < r < x+ at distance at most w ≈ (hi − lo)/2^(8 + 3·attempt) from r, containing no other root."""
    out: list[fmpq] = []
    for i, r in enumerate(roots):
        if r.is_rational():
            out.append(r.lo)
            continue
        span = hi.bounds(16)[1] - lo.bounds(16)[0]
        w = span / 2 ** (8 + 3 * attempt)
        while r.hi - r.lo > w / 4:
            r.refine()
        left = out[-1] if out else lo.bounds(64)[1]
        right = roots[i + 1].lo if i + 1 < len(roots) else hi.bounds(64)[0]
        while not (left < r.lo and r.hi < right):
            r.refine()
            left = out[-1] if out else lo.bounds(200)[1]
            right = roots[i + 1].lo if i + 1 < len(roots) else hi.bounds(200)[0]
        a = simplest_between(max(left, r.lo - w), r.lo) if max(left, r.lo - w) < r.lo else r.lo
        b = simplest_between(r.hi, min(right, r.hi + w)) if r.hi < min(right, r.hi + w) else r.hi
        out += [a, b]
    return out


def _criterion_step(mask_polys, den, m, n, L, lo, hi, D, classes, bps, param, cache) -> dict:
    ends = [lo] + [Quad(x) for x in bps] + [hi]
    cells = []
    for i in range(len(ends) - 1):
        a, b = ends[i], ends[i + 1]
        x = _rational_inside(a, b)
        sD = 1 if D(x) > 0 else -1
        if not _positive_on(D * sD, a, b, x, cache):
            raise CriterionFails(f"the denominator vanishes in cell {i}")
        signs = []
        for r in sorted(classes):
            chars, base, free = [], D * sD, []
            for t in classes[r]:
                if _roots_in(t, a, b, cache):
                    chars.append("?")
                    free.append(t)
                else:
                    s = 1 if t(x) > 0 else -1
                    chars.append("+" if s > 0 else "-")
                    base = base - t * s
            for ts in product((1, -1), repeat=len(free)):
                h = base
                for t, tj in zip(free, ts):
                    h = h - t * tj
                if not _positive_on(h, a, b, x, cache):
                    if free:
                        raise _FreeSlack()
                    raise CriterionFails(f"the norm reaches 1 in the cell between {_show(a)} and {_show(b)} "
                                         f"(residue {r})")
            signs.append("".join(chars))
        cells.append({"sample": num(x), "signs": signs})
    for x in bps:
        d = abs(D(x))
        for r, terms in classes.items():
            if not sum((abs(t(x)) for t in terms), fmpq(0)) < d:
                raise CriterionFails(f"the norm is >= 1 at p = {x} (residue {r})")
    return {"kind": "criterion_on_interval", "param": param, "m": m, "n": n, "L": L,
            "mask": [poly_json(c) for c in mask_polys], "den": poly_json(den),
            "interval": [lo.json(), hi.json()], "breakpoints": [num(x) for x in bps], "cells": cells}


def _show(x: Quad) -> str:
    j = x.json()
    return j if isinstance(j, str) else f"{j['u']} + {j['v']}*sqrt({j['r']})"


# ---- boundaries, solutions, divisibility everywhere, parameter counts ------------------------------------------

def criterion_fails_step(mask_polys, m: int, n: int, L: int, lo, hi, den=(1,), param: str = "p") -> dict:
    """'criterion_fails_on_interval': ‖(1/m S_n)^L‖∞(p) > 1 for every p in the open interval (lo, hi), shown by
    one residue class r with Σ_j s_j N_j − |D| > 0 on the interval (signs s_j taken at a sample). ValueError when
    no residue shows it on the whole interval."""
    if isinstance(mask_polys, Family):
        if len(mask_polys.vars) == 1 and param == "p":
            param = mask_polys.vars[0]
        mask_polys, den = mask_polys.univariate()
    lo, hi = Quad.of(lo).canonical(), Quad.of(hi).canonical()
    D, classes = criterion_polys(mask_polys, den, m, n, L)
    x = _rational_inside(lo, hi)
    sD = 1 if D(x) > 0 else -1
    cache: dict = {}
    if D(x) == 0 or not _positive_on(D * sD, lo, hi, x, cache):
        raise ValueError("the denominator vanishes in the interval")
    for r in sorted(classes):
        signs = "".join("+" if t(x) >= 0 else "-" for t in classes[r])
        h = -sD * D
        for t, ch in zip(classes[r], signs):
            h = h + (t if ch == "+" else -t)
        if _positive_on(h, lo, hi, x, cache):
            return {"kind": "criterion_fails_on_interval", "param": param, "m": m, "n": n, "L": L,
                    "mask": [poly_json(c) for c in mask_polys], "den": poly_json(den),
                    "interval": [lo.json(), hi.json()], "residue": r, "signs": signs, "sample": num(x)}
    raise ValueError("no residue class exceeds 1 on the whole interval")


def criterion_fails_beside(mask_polys, m: int, n: int, L: int, end, direction: int, den=(1,), width=fmpq(1, 64)):
    """A criterion_fails_on_interval step on (end − w, end) (direction −1) or (end, end + w) (direction 1), the
    largest w = width/2^k that works (ValueError after 40 halvings)."""
    e = Quad.of(end).canonical()
    for k in range(40):
        w = q(width) / 2**k
        lo_, hi_ = e.bounds(64)
        other = simplest_between(lo_ - w, lo_ - w / 2) if direction < 0 else simplest_between(hi_ + w / 2, hi_ + w)
        try:
            return criterion_fails_step(mask_polys, m, n, L, *((other, e) if direction < 0 else (e, other)), den=den)
        except ValueError:
            continue
    raise ValueError("the criterion does not fail beside the end")


def _line_json(line) -> tuple[dict, Quad, tuple]:
    a0, a1, b0, b1, r = (q(c) for c in line)
    c = Quad(a1, b1, r).canonical()
    if b1 != 0 and r != 0 and c.v != 0:  # the canonical radicand (as the wedge builder does)
        k = c.v / b1
        b0, b1, r = b0 * k, c.v, c.r
    elif b1 != 0 and r != 0:
        a0, a1, b0, b1, r = a0 + b0 * (c.u - a1) / b1, c.u, fmpq(0), fmpq(0), fmpq(0)
    return ({"a0": num(a0), "a1": num(a1), "b0": num(b0), "b1": num(b1), "r": num(r)}, Quad(a1, b1, r),
            (a0, a1, b0, b1, r))


def boundary_line_step(vars: Sequence[str], apex: Sequence, side: int, line, steps: Sequence[dict], *, x=None,
                       expect: str = "holds") -> dict:
    """'boundary_line': every point of the branch {y = line(x), side·(x − x*) > 0} is a boundary point of the
    criterion set pulled back through t = (y − y*)/(x − x*). ``line`` = (a0, a1, b0, b1, r); ``steps`` are built
    criterion_on_interval / criterion_fails_on_interval steps about one family in t. Holds: the line passes through
    the apex and its slope ends a holding interval and, on the other side, a failing one. expect='fails' (with
    ``x``): t at the point (x, line(x)) lies strictly inside one of the intervals. ValueError otherwise."""
    _expect(expect)
    xs, ys = q(apex[0]), q(apex[1])
    lj, slope, (a0, a1, b0, b1, r) = _line_json(line)
    through = a0 + a1 * xs == ys and b0 + b1 * xs == 0
    ivs = [(st["kind"] == "criterion_on_interval", *(Quad.of(_quad_of_json(e)) for e in st["interval"]))
           for st in steps]
    proved = through and any(h and not g and (slope.cmp_quad(a) == 0 == slope.cmp_quad(d)
                                              or slope.cmp_quad(b) == 0 == slope.cmp_quad(c))
                             for h, a, b in ivs for g, c, d in ivs)
    refuted = False
    if x is not None:
        x0 = q(x)
        if side * (x0 - xs) <= 0:
            raise ValueError("x is not on the branch")
        t0 = Quad((a0 + a1 * x0 - ys) / (x0 - xs), (b0 + b1 * x0) / (x0 - xs), r)
        refuted = any(a.cmp_quad(t0) < 0 < b.cmp_quad(t0) for _, a, b in ivs)
    if (proved, refuted) != ((True, False) if expect == "holds" else (False, True)):
        raise ValueError(f"the steps do not {'prove' if expect == 'holds' else 'refute'} the boundary line")
    step = {"kind": "boundary_line", "vars": list(vars), "apex": [num(xs), num(ys)], "side": side, "line": lj,
            "steps": list(steps)}
    if x is not None:
        step["x"] = num(x)
    return step if expect == "holds" else {**step, "expect": "fails"}


def _quad_of_json(e):
    return q(e) if isinstance(e, str) else (q(e["u"]), q(e["v"]), q(e["r"]))


def _qmp(p: fmpq_mpoly, pt: Sequence[Quad], r) -> Quad:
    tot = Quad(0, 0, r)
    for e, c in p.to_dict().items():
        t = Quad(q(c), 0, r)
        for x, k in zip(pt, e):
            for _ in range(int(k)):
                t = Quad(t.u * x.u + t.v * x.v * r, t.u * x.v + t.v * x.u, r)
        tot = Quad(tot.u + t.u, tot.v + t.v, r)
    return tot


def no_solution_step(quantity: str, family: Family, m: int, value, *, k=None, residue=None, shift: int = 0,
                     point: Mapping | None = None, expect: str = "holds") -> dict:
    """'no_solution': quantity(family) = value has no real solution where the denominators do not vanish.
    Holds (one-variable family): the cross-multiplied equation has no real root. expect='fails': ``point``
    {name: rational or (u, v, r)} (one radicand) solves it exactly, with the denominators nonzero there."""
    _expect(expect)
    family_quantity(quantity, family, m, k, residue, shift)  # validates the quantity and its fields
    top = family.ctx.constant(0)
    if quantity == "sum_rule":
        for i, c in enumerate(family.numerators):
            if (i + shift) % m == residue:
                top += c
        B = family.denominator
    else:
        kk = k if quantity == "derivative_at_one" else int(quantity == "tau")
        for i, c in enumerate(family.numerators):
            f = 1
            for t in range(kk):
                f *= i + shift - t
            top += c * f
        B = family.denominator * (m if quantity == "tau" else 1)
    vn, vd = _ratfunc(value, family.vars, family.ctx)
    Fq = top * vd - vn * B
    if Fq == 0:
        raise ValueError("the equation holds identically")
    step = _quantity_step("no_solution", quantity, family, m, shift, vn, vd, k, residue)
    if expect == "holds":
        if len(family.vars) != 1 or point is not None:
            raise ValueError("a proof of no solution needs a one-variable family and no point")
        if real_roots(fmpq_poly(_upoly(Fq)).numer()):
            raise ValueError("the equation has a real solution")
        return step
    if point is None:
        raise ValueError("expect='fails' needs a solving point")
    pts = [Quad.of(point[v]) for v in family.vars]
    rads = {p.r for p in pts if p.v != 0 and p.r != 0}
    if len(rads) > 1:
        raise ValueError("the point's coordinates use several radicands")
    r = rads.pop() if rads else fmpq(0)
    if _qmp(B, pts, r).sign() == 0 or _qmp(vd, pts, r).sign() == 0 or _qmp(Fq, pts, r).sign() != 0:
        raise ValueError("the point does not solve the equation where it is defined")
    step["point"] = {v: p.json() for v, p in zip(family.vars, pts)}
    return {**step, "expect": "fails"}


def nowhere_divides_step(family: Family, m: int, n: int, fix: Mapping | None = None) -> dict:
    """'nowhere_divides': with the variables in ``fix`` set to rationals and one variable p left, σ_m^n does not
    divide Σ_i N_i z^i at any real p: the remainder's coefficients (polynomials in p) have no common real zero."""

    fix = dict(fix or {})
    free = [v for v in family.vars if v not in fix]
    if len(free) != 1 or set(fix) - set(family.vars):
        raise ValueError("fix must leave exactly one free variable")
    i = family.vars.index(free[0])
    def restrict(c) -> fmpq_poly:
        d: dict = {}
        for e, a in c.to_dict().items():
            t = q(a)
            for j, (v, kk) in enumerate(zip(family.vars, e)):
                if j != i:
                    t *= q(fix[v]) ** int(kk)
            d[int(e[i])] = d.get(int(e[i]), fmpq(0)) + t
        return fmpq_poly([d.get(j, 0) for j in range(max(d) + 1)]) if d else fmpq_poly([])

    polys = [restrict(c) for c in family.numerators]
    S = _sigma_pow(m, n).coeffs()
    A, dg = list(polys), len(S) - 1
    for j in range(len(A) - 1, dg - 1, -1):
        c = A[j]
        if c != 0:
            for t, st in enumerate(S):
                A[j - dg + t] = A[j - dg + t] - c * st
    rem = [p for p in A[:dg] if p != 0]
    if not rem:
        raise ValueError(f"sigma_{m}^{n} divides identically")
    g = rem[0]
    for p in rem[1:]:
        g = g.gcd(p)
    Dp = restrict(family.denominator)
    while g.gcd(Dp).degree() > 0:  # zeros of D are not parameter values of the family
        g = g / g.gcd(Dp)
    if g.degree() > 0 and real_roots(g.numer()):
        raise ValueError("the remainder's coefficients have a common real zero where D does not vanish")
    step = {"kind": "nowhere_divides", "m": m, "n": n, "family": family.json()}
    if fix:
        step["fix"] = {v: num(x) for v, x in fix.items()}
    return step


def effective_parameters_step(family: Family, count: int, *, point: Mapping | None = None, rows=None, cols=None,
                              reduced: Family | None = None, t=None, expect: str = "holds") -> dict:
    """'effective_parameters': the family depends on at least ``count`` parameters (generic Jacobian rank).
    Holds: the count×count minor (rows, cols) of ∂a_i/∂v_j at the rational ``point`` is nonzero. expect='fails'
    (count >= 2): ``reduced`` (one variable) and t with a_i = c_i(t) identically (a reparametrisation)."""
    _expect(expect)
    step = {"kind": "effective_parameters", "family": family.json(), "count": count}
    if expect == "holds":
        x = [q(point[v]) for v in family.vars]
        D = family.denominator
        if D(*x) == 0:
            raise ValueError("the denominator vanishes at the point")
        M = [[(family.numerators[i].derivative(family.vars[j])(*x) * D(*x)
               - family.numerators[i](*x) * D.derivative(family.vars[j])(*x)) / D(*x) ** 2 for j in cols]
             for i in rows]
        if len(rows) != count or len(cols) != count or fmpq_mat(M).rank() != count:
            raise ValueError("the Jacobian minor vanishes at the point")
        step.update(point={v: num(point[v]) for v in family.vars}, rows=list(rows), cols=list(cols))
        return step
    if count < 2 or reduced is None:
        raise ValueError("a refutation needs count >= 2 and a reparametrisation")
    rep = reparametrisation_step(family, reduced, t)
    step.update(reduced=rep["reduced"], t=rep["t"])
    return {**step, "expect": "fails"}


def exact_classes(family: Family, m: int, n: int, L: int):
    """({residue: [N_e, ...]}, Dn): the coefficients c_e = N_e/Dn of Π_l a^(n)(z^(m^l))/m^L, Dn = m^L D^L."""
    qs = [c * m**n for c in _zdiv_sigma(family.numerators, m, n)]
    C = [family.ctx.constant(1)]
    for l in range(L):
        out = [family.ctx.constant(0)] * (len(C) + (len(qs) - 1) * m**l)
        for i, c in enumerate(C):
            for j, d in enumerate(qs):
                if c != 0 and d != 0:
                    out[i + j * m**l] += c * d
        C = out
    classes: dict = {r: [] for r in range(m**L)}
    for e, c in enumerate(C):
        if c != 0:
            classes[e % m**L].append(c)
    return classes, family.denominator**L * m**L


def class_sum_step(family: Family, m: int, n: int, L: int, terms: Sequence, *, point: Mapping | None = None,
                   expect: str = "holds") -> dict:
    """'class_sum': the printed sum Σ_k w_k |P_k/Q_k| (``terms`` [(w, P, Q)], w > 0) is one of the residue-class sums
    of ‖(1/m S_n)^L‖∞ of the family, identically (holds: a residue and a term-by-term match are found here).
    expect='fails': at the rational ``point`` it equals none of the class sums there."""
    _expect(expect)
    T = [(q(w), _mp(P, family.vars, family.ctx), _mp(Q, family.vars, family.ctx)) for w, P, Q in terms]
    step = {"kind": "class_sum", "family": family.json(), "m": m, "n": n, "L": L,
            "terms": [[num(w), mpoly_json(P), mpoly_json(Q)] for w, P, Q in T]}
    if expect == "fails":
        x = [q(point[v]) for v in family.vars]
        a = family.at(point)
        got = sum((w * abs(P(*x) / Q(*x)) for w, P, Q in T), fmpq(0))
        an = _mask(a)
        quo, rem = divmod(an, _sigma_pow(m, n))
        c = fmpq_poly([1])
        for l in range(L):
            up = [fmpq(0)] * (quo.degree() * m**l + 1)
            for i, v in enumerate(quo.coeffs()):
                up[i * m**l] = v * m**n
            c *= fmpq_poly(up)
        sums = [fmpq(0)] * m**L
        for i, v in enumerate(c.coeffs()):
            sums[i % m**L] += abs(fmpq(v)) / m**L
        if rem != 0 or got in sums:
            raise ValueError("the printed sum equals a class sum at the point (or sigma does not divide)")
        return {**step, "point": {v: num(point[v]) for v in family.vars}, "expect": "fails"}
    classes, Dn = exact_classes(family, m, n, L)
    for r, exact in classes.items():
        match, tot = [], [fmpq(0)] * len(T)
        for Nj in exact:
            for k, (w, P, Q) in enumerate(T):
                lhs, rhs = Nj * Q, P * Dn
                if rhs == 0:
                    continue
                lam = q(lhs.leading_coefficient()) / q(rhs.leading_coefficient())
                if tot[k] + abs(lam) <= w and lhs == rhs * lam:
                    match.append([k, num(lam)])
                    tot[k] += abs(lam)
                    break
            else:
                break
        if len(match) == len(exact) and tot == [w for w, _, _ in T]:
            return {**step, "residue": r, "match": match}
    raise ValueError("the printed sum is no residue-class sum")


# ---- certificates -------------------------------------------------------------------------------------------

def sha256_file(path: str) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def inputs(paths: Iterable[str], root: str | None = None) -> list[dict]:
    """[{path (relative to root, '/' separated), sha256}] for the input files, in the given order."""
    out = []
    for p in paths:
        rel = os.path.relpath(p, root) if root else p
        out.append({"path": rel.replace(os.sep, "/"), "sha256": sha256_file(p)})
    return out


def tool_versions() -> dict:
    v = sys.version_info
    return {"subcert": __version__, "python-flint": flint.__version__, "python": f"{v.major}.{v.minor}.{v.micro}"}


def claim_sha256(claims_path: str, claim_id: str) -> str:
    """The binding of an audit-claim certificate to its claim (docs/certificates.md): the SHA-256 of the claim's
    table in the claims file, as ``tomllib`` reads it, serialised as canonical JSON (sorted keys, separators
    ``(",", ":")``, ASCII, dates and times as ISO text). ValueError unless exactly one table has this id."""
    with open(claims_path, "rb") as fh:
        data = tomllib.load(fh)
    found = [c for c in data.get("claim", []) if isinstance(c, dict) and c.get("id") == claim_id]
    if len(found) != 1:
        raise ValueError(f"{claims_path}: {len(found)} claims with id {claim_id!r}")
    text = json.dumps(found[0], sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      default=lambda x: x.isoformat())
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def subject(kind: str, id: str, statement: str, verdict: str, claims: str | None = None) -> dict:
    """The subject object; with ``claims`` (the claims file of an audit-claim certificate) bound to the claim
    ``id`` of that file by ``claim_sha256``, which the checker requires and recomputes."""
    out = {"kind": kind, "id": id, "statement": statement, "verdict": verdict}
    if claims is not None:
        out["claim_sha256"] = claim_sha256(claims, id)
    return out


def verdict_problem(verdict: str, steps: list[dict]) -> str | None:
    """Why the steps do not support the verdict (the checker's rules), or None: confirmed/holds and undetermined
    have no step with expect='fails' (or a refuting holder_interval witness); refuted/fails have one; corrected also
    has a step with role='correction'."""
    for s in steps:
        if s.get("expect", "holds") == "fails" and (s["kind"] not in NEGATABLE or s.get("role") == "correction"):
            raise ValueError(f"a {s['kind']} step{' with role correction' * (s.get('role') == 'correction')} "
                             "cannot expect 'fails'")
    # as in the checker: a holder_interval witness with verdict "above" (it holds: not C^n on its piece) refutes
    fails = any(s.get("expect") == "fails" or (s["kind"] == "holder_interval" and s.get("verdict") == "above"
                                               and s.get("role") == "witness") for s in steps)
    if verdict in ("confirmed", "holds", "undetermined") and fails:
        return "a step expects its statement to fail"
    if verdict in ("refuted", "fails", "corrected") and not fails:
        return "no step has expect='fails'"
    if verdict == "corrected" and not any(s.get("role") == "correction" for s in steps):
        return "no step has role='correction'"
    return None


def certificate(subject: dict, inputs: list[dict], steps: list[dict]) -> dict:
    """The certificate object (format subcert-certificate/1). It holds iff every step holds. No step: an
    undetermined verdict (nothing computed), or a claim whose verdict the checker derives from the problem itself
    (then it is that computation alone that proves or refutes)."""
    if not steps and subject["verdict"] != "undetermined" and subject["kind"] != "audit-claim":
        raise ValueError("a certificate needs at least one step")
    problem = verdict_problem(subject["verdict"], steps) if steps else None
    if problem:
        raise ValueError(f"verdict {subject['verdict']!r}: {problem}")
    return {"format": FORMAT, "subject": dict(subject), "inputs": list(inputs), "tool": tool_versions(),
            "steps": list(steps)}


def dumps(cert: dict) -> str:
    """The canonical bytes: sorted keys, one-space indent, ASCII, a final newline (no timestamps anywhere)."""
    _no_floats(cert, "")
    return json.dumps(cert, sort_keys=True, indent=1, ensure_ascii=True) + "\n"


def _no_floats(x, key):
    if isinstance(x, float):
        raise TypeError(f"a float at {key or '(top)'}: only keys named 'display' may hold floats")
    if isinstance(x, dict):
        for k, v in x.items():
            if k != "display":
                _no_floats(v, f"{key}.{k}")
    elif isinstance(x, (list, tuple)):
        for i, v in enumerate(x):
            _no_floats(v, f"{key}[{i}]")


def write_certificate(path: str, cert: dict) -> None:
    """Write atomically (a temporary file in the same folder, then rename)."""
    text = dumps(cert)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".cert-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
