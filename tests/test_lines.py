"""Printed bounds y = a0 + a1 x + (b0 + b1 x)√r read exactly (claims.lines.read_line), against SymPy.

The reader evaluates the safe parser's tree in Q[x](√r) itself; the oracle here is SymPy's expand and Poly on
the same tree (what the reader did before): on every generated line both give the same Line, and what the
oracle refuses the reader refuses."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from subcert.claims.lines import Line, read_line
from subcert.errors import InputError
from subcert.exact import expr as _expr


def sympy_line(text: str, x: str) -> Line:
    """The oracle: SymPy's normal form of the expression, split by Poly in x and √r."""
    e = _expr.to_sympy(_expr.parse(text, [x]))
    X = sp.Symbol(x, real=True)
    rads = {int(p.base) for p in e.atoms(sp.Pow) if p.exp == sp.Rational(1, 2) and p.base.is_Integer}
    assert len(rads) <= 1 and not (e.free_symbols - {X})
    r = rads.pop() if rads else 1
    s = sp.Symbol("s")
    e = sp.expand(sp.radsimp(e))
    poly = sp.Poly(sp.rem(sp.expand(e.subs(sp.sqrt(r), s)), s**2 - r, s) if r != 1 else e, X, s)
    assert poly.degree(X) <= 1 and poly.degree(s) <= 1
    co = {m: Fraction(int(sp.fraction(c)[0]), int(sp.fraction(c)[1])) for m, c in poly.terms()}
    z = Fraction(0)
    return Line(co.get((0, 0), z), co.get((1, 0), z), co.get((0, 1), z), co.get((1, 1), z), r if co.get((0, 1)) or co.get((1, 1)) else 1)


q = st.fractions(min_value=-20, max_value=20, max_denominator=12)


def _num(v: Fraction) -> str:
    return f"({v.numerator}/{v.denominator})"


@st.composite
def lines(draw):
    """A printed line in several shapes: sums, a common divisor with a radical, a square, a rationalised
    quotient; squares inside the radicand (sqrt(8) = 2 sqrt(2))."""
    r = draw(st.sampled_from([2, 3, 5, 6, 7, 8, 12, 18, 50]))
    a, b, c, d = (draw(q) for _ in range(4))
    e, f = draw(q), draw(q.filter(lambda v: v != 0))
    shape = draw(st.integers(0, 3))
    if shape == 0:
        return f"{_num(a)} + {_num(b)}*sqrt({r}) + ({_num(c)} + {_num(d)}*sqrt({r}))*x"
    if shape == 1:
        return f"({_num(a)} + {_num(b)}*sqrt({r}) - {_num(c)}*x)/({_num(f)} + {_num(e)}*sqrt({r}))"
    if shape == 2:
        return f"({_num(a)}*x + sqrt({r}))^2 - {_num(a * a)}*x^2 + {_num(e)}*x"
    return f"{_num(f)}*x/(2 - sqrt(3)) + sqrt({_num(Fraction(3 * r * r, 4))})"


@settings(max_examples=40, deadline=None)
@given(lines())
def test_the_reader_is_sympys_normal_form(text):
    assert read_line(text, "x", ["x"]) == sympy_line(text, "x")


@pytest.mark.parametrize("text", ["x^2", "sqrt(2) + sqrt(3)*x", "sqrt(x)", "1/x", "sqrt(1 + sqrt(2))", "w + x",
                                  "sqrt(-2)", "1/(sqrt(2) - sqrt(2))", "x*x/x - x + x^2"])
def test_what_is_not_a_line_with_one_integer_radical_is_refused(text):
    with pytest.raises(InputError):
        read_line(text, "x", ["x", "w"])


def test_exact_examples():
    assert read_line("(1 + sqrt(8))/4*x - 3/2", "x", ["x"]) == Line(Fraction(-3, 2), Fraction(1, 4), Fraction(0),
                                                                     Fraction(1, 2), 2)
    assert read_line("1/(1 + sqrt(2))", "x", ["x"]) == Line(Fraction(-1), Fraction(0), Fraction(1), Fraction(0), 2)
    assert read_line("sqrt(2) - sqrt(2) + x", "x", ["x"]) == Line(Fraction(0), Fraction(1), Fraction(0), Fraction(0), 1)
