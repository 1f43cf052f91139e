"""A safe parser for the expressions in scheme and claims files.

Files are data from strangers: this module never calls ``eval``, ``exec``, ``sympify`` or ``parse_expr``.
The grammar is small and closed::

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := ("+" | "-") unary | power
    power  := atom (("^" | "**") unary)?          # right-associative; exponents are integer constants
    atom   := NUMBER | NAME | "sqrt" "(" expr ")" | "(" expr ")"

NUMBER is an integer or a decimal of ASCII digits, read exactly ("0.3734" is 3734/10000; "1e-3" is 1/1000).
NAME is an ASCII identifier and must be ``z`` or a declared parameter. The parser builds a tree of tuples;
:func:`evaluate` folds it into any algebra (exact rational functions, SymPy expressions, constants), so the
same tree serves every view.

Limits (docs/scheme-format.md states them): an expression has at most MAX_LENGTH characters, nesting at
most MAX_DEPTH, every literal at most MAX_DIGITS digits, every exponent |e| <= MAX_EXPONENT. They bound the
text; the VALUES are bounded too, before FLINT computes them: every value :func:`evaluate` forms (each
sub-expression, each partial sum and product) has degree at most MAX_DEGREE in each variable, at most
MAX_TERMS terms, and, written as (integer polynomial)/(integer) over (integer polynomial)/(integer), no
integer of more than MAX_BITS bits. An
operation whose result could exceed four times these limits (a bound from the operands' sizes) is refused
without being computed; a result over the limits is refused. So ``((2^1000)^1000)^1000`` is an InputError,
never a GMP abort, and evaluation takes time about linear in the length of the text times the limits.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable

from ..errors import InputError

MAX_LENGTH = 200_000  # characters in one expression
MAX_DEPTH = 100  # nesting of parentheses, unary operators and powers (keeps recursion shallow)
MAX_EXPONENT = 1_000  # |e| in a^e: a larger power is not a mask, and could exhaust memory
MAX_DIGITS = 1_000  # digits of one number literal (Python refuses int/str conversions past 4,300)
MAX_DEGREE = 2_000  # degree of any value in each variable
MAX_TERMS = 100_000  # terms of any value (numerator and denominator together)
MAX_BITS = 4_000  # bits of any integer of a value written as (integer polynomial)/(integer) over (the same)
_SLACK = 4  # an operation is attempted when the bound on its result is within _SLACK times the limits

_TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\*\*|[-+*/^(),])
    """,
    re.VERBOSE | re.ASCII,  # ASCII only: "１" (fullwidth) is not a digit here, "ǅ" not a name
)


def tokenize(text: str) -> list[tuple[str, str, int]]:
    """Split ``text`` into (kind, value, position) tokens; raise InputError on any other character."""
    if not isinstance(text, str):
        raise InputError(f"expected an expression string, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise InputError(f"expression longer than {MAX_LENGTH} characters")
    tokens = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise InputError(f"unexpected character {text[pos]!r} at position {pos} in expression {_clip(text)!r}")
        kind = m.lastgroup
        if kind != "ws":
            tokens.append((kind, m.group(), pos))
        pos = m.end()
    return tokens


def clip(text: str, n: int = 60) -> str:
    """``text`` with its whitespace collapsed, cut to ``n`` characters (for error messages: a stranger's
    100,000-character expression is not repeated back in full)."""
    text = " ".join(text.split())
    return text if len(text) <= n else text[: n - 1] + "…"


_clip = clip


def parse_number(lexeme: str) -> Fraction:
    """The exact rational a decimal lexeme denotes (no binary floating point is involved).

    Raises InputError for a literal with more than MAX_DIGITS digits, a decimal exponent beyond
    MAX_EXPONENT, or a value whose numerator or denominator has more than MAX_BITS bits."""
    mant, _, exp = lexeme.lower().partition("e")
    digits = len(mant) - ("." in mant)
    if digits > MAX_DIGITS:
        raise InputError(f"a number with {digits} digits (at most {MAX_DIGITS})")
    if exp:
        if len(exp.lstrip("+-").lstrip("0")) > 6:  # int() of a huge exponent is itself the danger
            raise InputError(f"exponent of {_clip(lexeme)!r} is out of range")
        e = int(exp)
        if abs(e) > MAX_EXPONENT:
            raise InputError(f"exponent of {_clip(lexeme)!r} is out of range")
    value = Fraction(mant)  # Fraction("0.3734") == 3734/10000 exactly
    if exp:
        value *= Fraction(10) ** e
    if max(abs(value.numerator).bit_length(), value.denominator.bit_length()) > MAX_BITS:
        raise InputError(f"the number {_clip(lexeme)!r} has more than {MAX_BITS} bits")
    return value


class _Parser:
    def __init__(self, text: str, names: frozenset[str]):
        self.text = text
        self.tokens = tokenize(text)
        self.i = 0
        self.names = names
        self.depth = 0

    def error(self, what: str) -> InputError:
        if self.i < len(self.tokens):
            _, val, pos = self.tokens[self.i]
            return InputError(f"{what} at {val!r} (position {pos}) in expression {_clip(self.text)!r}")
        return InputError(f"{what} at the end of expression {_clip(self.text)!r}")

    def peek(self) -> str | None:
        return self.tokens[self.i][1] if self.i < len(self.tokens) else None

    def take(self, value: str | None = None) -> tuple[str, str, int]:
        if self.i >= len(self.tokens):
            raise self.error("unexpected end")
        tok = self.tokens[self.i]
        if value is not None and tok[1] != value:
            raise self.error(f"expected {value!r}")
        self.i += 1
        return tok

    def enter(self):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(f"expression nested deeper than {MAX_DEPTH}")

    def parse(self):
        if not self.tokens:
            raise InputError("empty expression")
        tree = self.expr()
        if self.i != len(self.tokens):
            raise self.error("unexpected token")
        return tree

    # Sums and products are flat n-ary nodes, so a long sum does not make a deep tree.
    def expr(self):
        items = [("+", self.term())]
        while self.peek() in ("+", "-"):
            op = self.take()[1]
            items.append((op, self.term()))
        return items[0][1] if len(items) == 1 else ("sum", tuple(items))

    def term(self):
        items = [("*", self.unary())]
        while self.peek() in ("*", "/"):
            op = self.take()[1]
            items.append((op, self.unary()))
        return items[0][1] if len(items) == 1 else ("prod", tuple(items))

    def unary(self):
        if self.peek() in ("+", "-"):
            op = self.take()[1]
            self.enter()
            inner = self.unary()
            self.depth -= 1
            return inner if op == "+" else ("neg", inner)
        return self.power()

    def power(self):
        base = self.atom()
        if self.peek() in ("^", "**"):
            self.take()
            self.enter()
            exp_tree = self.unary()
            self.depth -= 1
            try:
                e = evaluate(exp_tree, CONSTANTS)
            except InputError as err:
                raise self.error(f"bad exponent ({err.reason})") from None
            if e.denominator != 1:
                raise self.error(f"exponent {_clip(str(e))} is not an integer")
            if abs(e) > MAX_EXPONENT:
                raise self.error(f"exponent {_clip(str(e))} exceeds {MAX_EXPONENT} in absolute value")
            return ("pow", base, int(e))
        return base

    def atom(self):
        kind, val, _ = self.take()
        if kind == "num":
            return ("num", parse_number(val))
        if kind == "name":
            if val == "sqrt":
                self.take("(")
                self.enter()
                inner = self.expr()
                self.depth -= 1
                self.take(")")
                return ("sqrt", inner)
            if self.peek() == "(":
                self.i -= 1
                raise self.error(f"{val!r} is not a function (only sqrt is)")
            if val not in self.names:
                self.i -= 1
                allowed = ", ".join(sorted(self.names)) or "none"
                raise self.error(f"unknown name {val!r} (allowed: {allowed})")
            return ("name", val)
        if val == "(":
            self.enter()
            inner = self.expr()
            self.depth -= 1
            self.take(")")
            return inner
        self.i -= 1
        raise self.error("expected a number, a name or '('")


def parse(text: str, names: Iterable[str] = ()) -> tuple:
    """Parse ``text`` into an expression tree, allowing only the names in ``names`` (plus ``sqrt``).

    Guarantees: no Python is evaluated; the result is a tree of tuples ``(op, ...)`` with ops
    num, name, neg, sum (((sign, tree), ...)), prod (((op, tree), ...), op in "*" "/"),
    pow (integer exponent with |e| <= MAX_EXPONENT), sqrt; its depth is at most about 3·MAX_DEPTH.
    Raises InputError naming the offending token for anything else.
    """
    return _Parser(text, frozenset(names)).parse()


def _children(tree: tuple) -> list[tuple]:
    op = tree[0]
    if op in ("num", "name"):
        return []
    if op in ("sum", "prod"):
        return [t for _, t in tree[1]]
    return [tree[1]]  # neg, sqrt, pow


def names_in(tree: tuple) -> set[str]:
    """The names occurring in an expression tree."""
    if tree[0] == "name":
        return {tree[1]}
    return set().union(*(names_in(t) for t in _children(tree)))


def has_sqrt(tree: tuple) -> bool:
    """Whether the tree contains sqrt."""
    return tree[0] == "sqrt" or any(has_sqrt(t) for t in _children(tree))


@dataclass(frozen=True)
class Size:
    """An upper bound on the size of a value: degree in each variable (``degs``, name -> degree, absent means
    0); ``bits``, of the largest integer when its numerator and its denominator are each written as (integer
    polynomial)/(integer); number of terms (numerator, and denominator unless it is 1); whether the value is a
    polynomial (a constant denominator)."""

    degs: tuple[tuple[str, int], ...] = ()
    bits: int = 1
    terms: int = 1
    poly: bool = True

    def over(self, factor: int = 1) -> str | None:
        """What exceeds ``factor`` times the limits (a phrase for the error message), or None."""
        for name, d in self.degs:
            if d > factor * MAX_DEGREE:
                return f"degree above {MAX_DEGREE} in {name}"
        if self.terms > factor * MAX_TERMS:
            return f"more than {MAX_TERMS} terms"
        if self.bits > factor * MAX_BITS:
            return f"coefficients of more than {MAX_BITS} bits"
        return None


def _merge(a: Size, b: Size, f) -> tuple[tuple[str, int], ...]:
    da, db = dict(a.degs), dict(b.degs)
    return tuple(sorted((k, f(da.get(k, 0), db.get(k, 0))) for k in set(da) | set(db)))


def _dense(degs) -> int:
    """The number of monomials with these degrees, the most terms a polynomial can have (capped)."""
    n = 1
    for _, d in degs:
        n *= d + 1
        if n > 10 * _SLACK * MAX_TERMS:
            break
    return n


def _mul_bound(a: Size, b: Size, *, divide: bool = False) -> Size:
    """Bounds a·b (or a/b): (n_a/d_a)(n_b/d_b) multiplies numerators and denominators."""
    if divide and b.poly and not b.degs:  # by a rational constant p/q: (Z/D)/(p/q) = Zq/(Dp), nothing to reduce
        return Size(a.degs, a.bits + b.bits, a.terms, a.poly)
    return _cross_bound(a, b, a.poly and b.poly and not divide)


def _cross_bound(a: Size, b: Size, poly: bool) -> Size:
    """Bounds n_a·n_b over d_a·d_b, reduced unless ``poly`` (both denominators constant)."""
    degs = _merge(a, b, lambda x, y: x + y)
    bits = a.bits + b.bits + max(1, min(a.terms, b.terms)).bit_length() + 1
    # terms count the denominator unless it is 1: count it always, +1 each, where one may appear
    terms = a.terms * b.terms if poly else (a.terms + 1) * (b.terms + 1)
    if not poly:
        bits = _reduced_bits(bits, degs)
    return Size(degs, bits, min(terms, 2 * _dense(degs) + 1), poly)


def _reduced_bits(bits: int, degs) -> int:
    """Bits after a fraction is reduced: the denominator made monic (its leading coefficient moves into the
    numerator: at most doubling) and a common factor divided out (a factor's coefficients can exceed the
    polynomial's by 2^degree, Mignotte's bound)."""
    return 2 * bits + sum(d for _, d in degs) + 1


def _add_bound(a: Size, b: Size) -> Size:
    if a.poly and b.poly:
        return Size(_merge(a, b, max), a.bits + b.bits + 1, a.terms + b.terms, True)
    m = _cross_bound(a, b, False)  # a/b + c/d = (ad + bc)/bd, then reduced
    return Size(m.degs, m.bits + 1, 2 * m.terms, False)


def _pow_bound(a: Size, e: int) -> Size:
    """Bounds a^e; e < 0 inverts (numerator and denominator swap: a denominator 1 becomes a term)."""
    if e == 0:
        return Size()
    n = abs(e)
    degs = tuple((k, d * n) for k, d in a.degs)
    bits = a.bits * n + n * max(1, a.terms).bit_length()
    if a.terms <= 1 or n <= 1:
        terms = a.terms
    elif n * math.log2(a.terms) > math.log2(10 * _SLACK * MAX_TERMS):
        terms = 2 * _dense(degs)
    else:
        terms = min(a.terms**n, 2 * _dense(degs))
    if e < 0:
        return Size(degs, _reduced_bits(bits, degs), (terms + 1) * 2 if not a.poly else terms + 1, False)
    return Size(degs, bits, terms, a.poly)


class Algebra:
    """What :func:`evaluate` needs of a target: constants, names and the field operations; and, to bound the
    sizes of values, :meth:`size` (None: the algebra's values are bounded by :data:`SIZES`, a dry run)."""

    def num(self, q: Fraction) -> Any: ...
    def name(self, n: str) -> Any: ...
    def add(self, a, b): return a + b
    def sub(self, a, b): return a - b
    def mul(self, a, b): return a * b
    def div(self, a, b): return a / b
    def neg(self, a): return -a
    def pow(self, a, e: int): return a**e
    def sqrt(self, a): raise InputError("sqrt is not allowed here")
    def size(self, a) -> Size | None: return None


def _fraction_bits(q: Fraction) -> int:
    return max(abs(q.numerator).bit_length(), q.denominator.bit_length(), 1)


class _Constants(Algebra):
    def num(self, q):
        return q

    def name(self, n):
        raise InputError(f"{n!r} is not a constant")

    def div(self, a, b):
        if b == 0:
            raise InputError("division by zero in a constant expression")
        return a / b

    def pow(self, a, e):
        if a == 0 and e < 0:
            raise InputError("division by zero in a constant expression")
        return a**e

    def size(self, a):
        return Size((), _fraction_bits(a), 1, True)


class _Sizes(Algebra):
    """The sizes only (an upper bound, never a value): a dry run for algebras that cannot measure their own
    values (SymPy). sqrt(a) is bounded by a."""

    def num(self, q):
        return Size((), _fraction_bits(q), 1, True)

    def name(self, n):
        return Size(((n, 1),), 1, 1, True)

    def add(self, a, b): return _add_bound(a, b)
    def sub(self, a, b): return _add_bound(a, b)
    def mul(self, a, b): return _mul_bound(a, b)
    def div(self, a, b): return _mul_bound(a, b, divide=True)
    def neg(self, a): return a
    def pow(self, a, e): return _pow_bound(a, e)
    def sqrt(self, a): return Size(a.degs, a.bits, a.terms, a.poly)
    def size(self, a): return a


CONSTANTS = _Constants()
SIZES = _Sizes()


class _Sized:
    """:func:`evaluate`'s guard: refuses an operation whose bounded result exceeds _SLACK times the limits
    before it is computed, and a computed value over the limits.

    A value's size is its bound when the bound is within the limits (the bounds are upper bounds, so the
    value is too: nothing to measure); only a value whose bound exceeds a limit is measured exactly, by
    ``algebra.size``. So the guard costs O(1) per operation on small values."""

    def __init__(self, algebra: Algebra):
        self.a = algebra
        self.sized = algebra.size(algebra.num(Fraction(0))) is not None
        self.memo: dict[int, tuple[Any, Size | None]] = {}  # id -> (value, size bound)

    def known(self, v, size: Size | None):
        if self.sized:
            self.memo[id(v)] = (v, size)  # holding v keeps its id from being reused during this evaluation
        return v

    def size(self, v) -> Size | None:
        if not self.sized:
            return None
        hit = self.memo.get(id(v))
        if hit is not None and hit[0] is v:
            return hit[1]
        return self._measure(v)

    def _measure(self, v) -> Size:
        s = self.a.size(v)
        self.known(v, s)
        return s

    def check(self, v, what: str):
        """``v``, measured exactly, if it is within the limits."""
        if self.sized:
            why = self._measure(v).over()
            if why:
                raise InputError(f"the value of {what} is too large ({why})")
        return v

    def result(self, v, bound: Size | None, what: str):
        if bound is not None and bound.over() is None:
            return self.known(v, bound)
        return self.check(v, what)

    def leaf(self, v, size: Size, what: str):
        why = size.over()
        if why:
            raise InputError(f"the value of {what} is too large ({why})")
        return self.known(v, size)

    def before(self, bound: Size, what: str) -> None:
        why = bound.over(_SLACK)
        if why:
            raise InputError(f"the value of {what} would be too large ({why})")

    def binary(self, op: str, x, y, what: str):
        bound = None
        if self.sized:
            sx, sy = self.size(x), self.size(y)
            bound = _add_bound(sx, sy) if op in ("add", "sub") else _mul_bound(sx, sy, divide=op == "div")
            self.before(bound, what)
        return self.result(getattr(self.a, op)(x, y), bound, what)

    def pow(self, x, e: int, what: str):
        bound = None
        if self.sized:
            bound = _pow_bound(self.size(x), e)
            self.before(bound, what)
        return self.result(self.a.pow(x, e), bound, what)

    def neg(self, x):
        return self.known(self.a.neg(x), self.size(x))


def _balanced(values: list, combine):
    """values[0] ∘ values[1] ∘ ... combined as a balanced tree: n values of size s cost about n·s·log n, where
    a left fold costs n²·s (a long sum or product stays about linear in its length)."""
    while len(values) > 1:
        values = [combine(values[i], values[i + 1]) if i + 1 < len(values) else values[i]
                  for i in range(0, len(values), 2)]
    return values[0]


def evaluate(tree: tuple, algebra: Algebra):
    """Fold an expression tree into ``algebra`` (exact: the algebra's operations are the only arithmetic).

    Guarantees: every value formed, each sub-expression and each partial sum or product, is within the
    limits of the module docstring (measured by ``algebra.size``; for an algebra without one, bounded
    beforehand by a dry run in :data:`SIZES`), else InputError before the offending operation is computed.
    Sums and products are folded as balanced trees (equal values: the operations are those of a field)."""
    g = _Sized(algebra)
    if g.sized:
        return _fold(tree, g)
    _dry_run(tree)
    return _plain(tree, algebra)


@functools.lru_cache(maxsize=4096)
def _dry_run(tree: tuple) -> None:
    """Raises InputError if a value of ``tree`` could exceed the limits (bounds only; cached: a printed
    condition is evaluated at many points)."""
    _fold(tree, _Sized(SIZES))


def _plain(tree: tuple, algebra: Algebra):
    """The fold without measuring (after a dry run has bounded every value)."""
    op = tree[0]
    if op == "num":
        return algebra.num(tree[1])
    if op == "name":
        return algebra.name(tree[1])
    if op == "neg":
        return algebra.neg(_plain(tree[1], algebra))
    if op == "sqrt":
        return algebra.sqrt(_plain(tree[1], algebra))
    if op == "pow":
        return algebra.pow(_plain(tree[1], algebra), tree[2])
    items = tree[1]
    if op == "sum":
        vals = [algebra.neg(v) if sym == "-" else v
                for sym, v in ((sym, _plain(sub, algebra)) for sym, sub in items)]
        return _balanced(vals, algebra.add)
    vals = [(sym, _plain(sub, algebra)) for sym, sub in items]
    top = _balanced([v for sym, v in vals if sym == "*"], algebra.mul)
    under = [v for sym, v in vals if sym == "/"]
    return top if not under else algebra.div(top, _balanced(under, algebra.mul))


def _what(tree: tuple) -> str:
    return {"pow": "a power", "sum": "a sum", "prod": "a product"}.get(tree[0], "an expression")


def _fold(tree: tuple, g: _Sized):
    algebra = g.a
    op = tree[0]
    if op == "num":
        q = tree[1]
        return g.leaf(algebra.num(q), Size((), _fraction_bits(q), 1, True), "a number")
    if op == "name":
        return g.leaf(algebra.name(tree[1]), Size(((tree[1], 1),), 1, 1, True), "a name")
    if op == "neg":
        return g.neg(_fold(tree[1], g))
    if op == "sqrt":
        return g.check(algebra.sqrt(_fold(tree[1], g)), "a square root")
    if op == "pow":
        return g.pow(_fold(tree[1], g), tree[2], f"a power ^{tree[2]}")
    items = tree[1]
    what = _what(tree)
    if op == "sum":
        vals = [g.neg(v) if sym == "-" else v for sym, v in ((sym, _fold(sub, g)) for sym, sub in items)]
        return _balanced(vals, lambda x, y: g.binary("add", x, y, what))
    # a product: a*b/c*d = (a*b*d)/c in a field; division by zero is division by the product of the divisors
    vals = [(sym, _fold(sub, g)) for sym, sub in items]
    top = _balanced([v for sym, v in vals if sym == "*"], lambda x, y: g.binary("mul", x, y, what))
    under = [v for sym, v in vals if sym == "/"]
    if not under:
        return top
    return g.binary("div", top, _balanced(under, lambda x, y: g.binary("mul", x, y, what)), what)


def constant(text: str) -> Fraction:
    """The exact rational value of a constant expression such as "3/8", "-0.25" or "2^-3"."""
    return evaluate(parse(text), CONSTANTS)


class SympyAlgebra(Algebra):
    """SymPy expressions, for LaTeX printing and for claims that need radicals. Names become real Symbols."""

    def __init__(self):
        import sympy

        self.sp = sympy
        self.symbols: dict[str, Any] = {}

    def num(self, q):
        return self.sp.Rational(q.numerator, q.denominator)

    def name(self, n):
        if n not in self.symbols:
            self.symbols[n] = self.sp.Symbol(n, real=True)
        return self.symbols[n]

    def div(self, a, b):
        if b == 0:
            raise InputError("division by zero")
        return a / b

    def sqrt(self, a):
        if a.is_number and a.is_negative:  # a real expression only: no complex value may reach a comparison
            raise InputError("sqrt of a negative number")
        return self.sp.sqrt(a)


def to_sympy(text_or_tree, names: Iterable[str] = ()):
    """A SymPy expression for an expression string (parsed safely) or tree."""
    tree = parse(text_or_tree, names) if isinstance(text_or_tree, str) else text_or_tree
    return evaluate(tree, SympyAlgebra())
