"""The safe expression parser: exact numbers, closed grammar, hostile input refused."""

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subcert.errors import InputError
from subcert.exact import expr
from subcert.exact.ratfunc import RatFunc, RatFuncAlgebra, Ring


@pytest.mark.parametrize("text,value", [
    ("0.3734", Fraction(3734, 10000)),
    ("3/8", Fraction(3, 8)),
    ("-2^-3", Fraction(-1, 8)),
    ("2**10", Fraction(1024)),
    ("1e-3", Fraction(1, 1000)),
    ("1.5E2", Fraction(150)),
    ("(1/2 - 1/3)*6", Fraction(1)),
    ("2^3^2", Fraction(512)),      # right-associative
    ("-z^2" .replace("z", "3"), Fraction(-9)),  # unary minus binds looser than ^
])
def test_constants_are_exact(text, value):
    assert expr.constant(text) == value


HOSTILE = [
    "__import__('os').system('touch pwned')",
    "().__class__.__bases__[0].__subclasses__()",
    "open('/etc/passwd').read()",
    "eval('1')",
    "lambda: 1",
    "z.__class__",
    "exec",
    "1; import os",
    "2**(10**100)",
    "9" * 10 + "^" + "9" * 10,
    "(" * 10_000 + "1" + ")" * 10_000,
    "-" * 10_000 + "1",
    "z[0]",
    "`ls`",
    "$(touch pwned)",
    "1 if 1 else 2",
    "f'{1}'",
    "sqrt",
    "x",
    "",
    "   ",
    "1 +",
    "(1",
    "1)",
    "2^(1/2)",
    "1/0",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_strings_are_refused(text, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ring = Ring(("w",))
    with pytest.raises(InputError):
        RatFunc.parse(ring, text)
    assert not (tmp_path / "pwned").exists()
    assert list(tmp_path.iterdir()) == []


def test_unknown_name_is_named():
    with pytest.raises(InputError, match="unknown name 'omega'"):
        RatFunc.parse(Ring(("w",)), "1 + omega")


def test_sqrt_refused_in_masks_but_parsed_as_tree():
    with pytest.raises(InputError, match="sqrt"):
        RatFunc.parse(Ring(()), "sqrt(5)")
    assert expr.has_sqrt(expr.parse("(sqrt(5)-1)/8"))


def test_symbol_with_negative_powers():
    ring = Ring(("w",))
    a = RatFunc.parse(ring, "-w*z^(-3) + (1/2+w)*z^-1 + 1")
    b = RatFunc.parse(ring, "(-w + (1/2+w)*z^2 + z^3)/z^3")
    assert a == b


polys = st.lists(st.tuples(st.integers(-50, 50), st.integers(1, 30), st.integers(0, 3), st.integers(0, 3)),
                 min_size=1, max_size=6)


@given(polys, polys)
def test_printing_round_trips(nums, dens):
    """str() of a rational function is read back by the safe parser to the same function."""
    ring = Ring(("w", "u"))
    w, u = RatFunc.parse(ring, "w"), RatFunc.parse(ring, "u")
    def build(terms):
        tot = RatFunc.const(ring, 0)
        for p, q, i, j in terms:
            tot = tot + RatFunc.const(ring, Fraction(p, q)) * w**i * u**j
        return tot
    n, d = build(nums), build(dens)
    if d.is_zero():
        d = RatFunc.const(ring, 1)
    f = n / d
    assert RatFunc.parse(ring, str(f)) == f


# ---- the value limits: exactly at a limit is accepted, one past it refused (both ways) -----------------

W = Ring(("w",))


@pytest.mark.parametrize("ok,bad", [
    ("(z^2)^1000", "(z^2)^1000*z"),                          # MAX_DEGREE, through a power
    ("(z^500*z^500)^2", "(z^500*z^500*z)^2"),
    ("z^1000*z^1000", "z^1000*z^1000*z"),                  # through a product
    ("1" * 1000, "1" * 1001),                               # MAX_DIGITS
    ("2^1000*2^1000*2^1000*2^999", "2^1000*2^1000*2^1000*2^1000"),  # MAX_BITS: 4000 bits, then 4001
    ("1/(2^1000*2^1000*2^1000*2^999)", "1/(2^1000*2^1000*2^1000*2^1000)"),
    ("(w*z)^1000*(w*z)^1000", "(w*z)^1000*(w*z)^1000*w"),
])
def test_value_limits_both_ways(ok, bad):
    RatFunc.parse(W, ok)
    with pytest.raises(InputError, match="too large|digits"):
        RatFunc.parse(W, bad)


def test_terms_limit_both_ways():
    # (1+z)^a (1+w)^b has (a+1)(b+1) terms
    RatFunc.parse(W, "(1+z)^315*(1+w)^315")  # 316^2 = 99,856 terms
    with pytest.raises(InputError, match="more than 100000 terms"):
        RatFunc.parse(W, "(1+z)^316*(1+w)^316")  # 317^2 = 100,489


def test_the_limits_of_constants_and_of_sympy_are_the_same():
    assert expr.constant("2^1000*2^1000*2^1000*2^999") == 2**3999
    for f in (expr.constant, expr.to_sympy):
        with pytest.raises(InputError, match="too large"):
            f("((2^1000)^1000)^1000")
    with pytest.raises(InputError, match="sqrt of a negative number"):
        expr.to_sympy("sqrt(-1)")


@pytest.mark.parametrize("text", ["１/2", "٣", "ǅ", "x²", "1\u00a0+ 1"])
def test_only_ascii_digits_names_and_spaces(text):
    with pytest.raises(InputError, match="unexpected character"):
        expr.parse(text, ["x", "ǅ"])


_small = st.recursive(
    st.sampled_from(["z", "w", "1", "2", "1/3", "7/2", "(1+z)", "(w-z)"]),
    lambda inner: st.tuples(inner, st.sampled_from(["+", "-", "*", "/"]), inner).map(lambda t: f"({t[0]}{t[1]}{t[2]})")
    | st.tuples(inner, st.integers(-3, 4)).map(lambda t: f"({t[0]})^{t[1]}"),
    max_leaves=6)


@settings(max_examples=300, derandomize=True)
@given(_small, _small, st.integers(-3, 4))
def test_size_bounds_are_upper_bounds(a_text, b_text, e):
    """The guard refuses by bounds computed from the operands: they must bound the true results, else a
    too-large value could slip through (and a bound that is not needed would refuse good input)."""
    alg = RatFuncAlgebra(W)
    try:
        a, b = RatFunc.parse(W, a_text), RatFunc.parse(W, b_text)
    except (InputError, Exception):
        return  # a division by zero among the random expressions
    sa, sb = alg.size(a), alg.size(b)

    def within(actual, bound):
        db = dict(bound.degs)
        return (all(d <= db.get(k, 0) for k, d in actual.degs) and actual.bits <= bound.bits
                and actual.terms <= bound.terms and (actual.poly or not bound.poly))

    assert within(alg.size(a * b), expr._mul_bound(sa, sb))
    assert within(alg.size(a + b), expr._add_bound(sa, sb))
    assert within(alg.size(a - b), expr._add_bound(sa, sb))
    if not (e < 0 and a.is_zero()):
        assert within(alg.size(a**e), expr._pow_bound(sa, e))
    if not b.is_zero():
        assert within(alg.size(a / b), expr._mul_bound(sa, sb, divide=True))
