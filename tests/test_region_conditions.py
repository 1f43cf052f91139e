"""The point_in_set conditions of region certificates (claims/kinds/region.py) are read from the printed
condition's parse tree in Q[vars](sqrt r), without SymPy: the same u, v, r as SymPy's expansion of lhs - rhs, and
the same refusals."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy as sp

from subcert.claims.conditions import parse_conditions
from subcert.claims.kinds.region import _condition_json

VARS = ["x", "y"]


def by_sympy(cond, vars):
    """The reference: lhs - rhs expanded by SymPy, split into u + v sqrt(r) (the former reader)."""
    lhs, rhs = cond.sides_sympy()
    e = sp.expand(lhs - rhs)
    by_name = {str(s): s for s in e.free_symbols}
    syms = [by_name.get(v, sp.Symbol(v)) for v in vars]
    rads = {p.base for p in e.atoms(sp.Pow) if p.exp == sp.Rational(1, 2) and p.base.is_Rational}
    S = sp.Symbol("__sqrt_r")
    r = rads.pop() if rads else None
    if r is not None:
        e = sp.expand(e.subs(sp.sqrt(r), S))
    u, v = {}, {}
    for exps, c in sp.Poly(e, *syms, S).terms():
        (v if exps[-1] else u)[tuple(int(x) for x in exps[:-1])] = Fraction(int(c.p), int(c.q))
    out = {"u": u, "relation": cond.op}
    if v:
        out["v"], out["r"] = v, Fraction(int(r.p), int(r.q))
    return out


@pytest.mark.parametrize("text", [
    "y > (1 + sqrt(5))/2 * x - 3", "y < 2*x + 1/3", "x > 1/4", "y >= (3 - sqrt(8))*(x - 1)",
    "y <= x^2 - 2*x*y + sqrt(1/2)", "(x - 1)*(y + 2) < 7/3", "y > sqrt(12)*x/5 - sqrt(3)", "x = 2*y",
    "y > (x + sqrt(5))^2", "y > sqrt(5)*x - sqrt(5)*x + 1",
])
def test_the_same_condition_as_sympy(text):
    (cond,) = parse_conditions(text, VARS)
    got = _condition_json(cond, VARS)
    want = by_sympy(cond, VARS)
    assert {k: ({e: c for e, c in v.items() if c} if isinstance(v, dict) else v) for k, v in got.items()} == want


def test_a_radical_denominator_is_rationalised():
    """x/(1 + sqrt 2) = x (sqrt 2 - 1) (SymPy's polynomial reader refused it)."""
    (cond,) = parse_conditions("y < x/(1 + sqrt(2))", VARS)
    assert _condition_json(cond, VARS) == {"u": {(0, 1): 1, (1, 0): 1}, "relation": "<", "v": {(1, 0): -1}, "r": 2}


@pytest.mark.parametrize("text", ["y > sqrt(2)*x + sqrt(3)", "y > 1/x", "y > sqrt(x)", "y > z", "x != 1"])
def test_refused(text):
    try:
        conds = parse_conditions(text, VARS)
    except Exception:  # noqa: BLE001 - the parser refuses it already
        return
    with pytest.raises(ValueError):
        for c in conds:
            _condition_json(c, VARS)
