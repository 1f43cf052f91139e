"""Printed conditions ("omega > -2", "(954048 - 48*sqrt(28263841) - ...)/1789568 < mu3"), read safely and
decided at exact rational points: exactly when no sqrt occurs, else by arb enclosures at rising precision.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property
from fractions import Fraction
from typing import Callable, Mapping

from flint import arb, ctx, fmpq

from ..errors import InputError
from ..exact import expr as _expr
from ..exact.balls import ArbAlgebra

_REL = re.compile(r"(<=|>=|!=|<|>|=)")
OPS = {"<": lambda d: d < 0, ">": lambda d: d > 0, "<=": lambda d: d <= 0, ">=": lambda d: d >= 0,
       "=": lambda d: d == 0, "!=": lambda d: d != 0}
MAX_PREC = 4096


class Undecided(Exception):
    """A condition whose truth at a point could not be decided (equality up to the precision limit)."""


@dataclass(frozen=True)
class Condition:
    """lhs OP rhs, both expression trees over the parameters (sqrt allowed)."""

    text: str
    lhs: tuple
    op: str
    rhs: tuple

    def holds_at(self, point: Mapping[str, Fraction]) -> bool:
        """Whether the condition holds at the rational point, rigorously (raises Undecided)."""
        if not (_expr.has_sqrt(self.lhs) or _expr.has_sqrt(self.rhs)):
            alg = ExactAt(point)
            return OPS[self.op](_expr.evaluate(self.lhs, alg) - _expr.evaluate(self.rhs, alg))
        prec = 128
        while prec <= MAX_PREC:
            old = ctx.prec
            ctx.prec = prec
            try:
                alg = _BallAt(point)
                d = _expr.evaluate(self.lhs, alg) - _expr.evaluate(self.rhs, alg)
            finally:
                ctx.prec = old
            if d > 0 or d < 0:
                return OPS[self.op](1 if d > 0 else -1)
            prec *= 4
        raise Undecided(f"cannot decide {self.text!r} at {dict(point)} (the two sides agree to {MAX_PREC} bits)")

    @cached_property
    def _compiled(self):
        return _compile(self.lhs)[0], _compile(self.rhs)[0]

    def on_box(self, balls: Mapping[str, arb]) -> bool | None:
        """True if the condition holds at every point of the box (names bound to balls covering it),
        False if at none, None if not decided by interval evaluation. Rigorous in both answers.

        The sides are compiled once (constants and constant subtrees enclosed once per precision), and
        evaluated with the same ball operations in the same order as an expression-tree walk, so the
        answers are those of interval evaluation of the tree."""
        lhs, rhs = self._compiled
        alg = _BallBox(balls)
        try:
            d = lhs(alg) - rhs(alg)
        except Undecided:
            return None
        if d > 0:
            return OPS[self.op](1)
        if d < 0:
            return OPS[self.op](-1)
        return None  # the sign of lhs − rhs changes (or is 0) on the box

    def sides_sympy(self):
        return _expr.to_sympy(self.lhs), _expr.to_sympy(self.rhs)


def _compile(tree: tuple) -> tuple[Callable, bool]:
    """(f, constant): f(algebra) is _expr.evaluate(tree, algebra), the same operations in the same order;
    for a subtree without names the value is computed once per algebra class and working precision
    (ctx.prec) and reused, which is sound for algebras whose constants do not depend on the point (the
    ball algebras here: the same ball as a fresh evaluation, since arb operations are deterministic)."""
    op = tree[0]
    if op == "num":
        q = tree[1]
        f, const = (lambda alg: alg.num(q)), True
    elif op == "name":
        n = tree[1]
        return (lambda alg: alg.name(n)), False
    elif op in ("neg", "sqrt", "pow"):
        g, const = _compile(tree[1])
        if op == "neg":
            f = lambda alg: alg.neg(g(alg))  # noqa: E731
        elif op == "sqrt":
            f = lambda alg: alg.sqrt(g(alg))  # noqa: E731
        else:
            e = tree[2]
            f = lambda alg: alg.pow(g(alg), e)  # noqa: E731
    else:
        parts = [(sym, *_compile(sub)) for sym, sub in tree[1]]
        const = all(c for _, _, c in parts)
        first_sign, first, _ = parts[0]
        rest = [(sym, g) for sym, g, _ in parts[1:]]
        if op == "sum":
            def f(alg):
                acc = first(alg)
                if first_sign == "-":
                    acc = alg.neg(acc)
                for sym, g in rest:
                    acc = alg.add(acc, g(alg)) if sym == "+" else alg.sub(acc, g(alg))
                return acc
        else:
            def f(alg):
                acc = first(alg)
                for sym, g in rest:
                    acc = alg.mul(acc, g(alg)) if sym == "*" else alg.div(acc, g(alg))
                return acc
    if not const:
        return f, False
    cache: dict = {}

    def once(alg):
        key = (type(alg), ctx.prec)
        v = cache.get(key)
        if v is None:  # a failure (Undecided, InputError) is not cached: it is raised again each time
            v = cache[key] = f(alg)
        return v
    return once, True


def parse_conditions(text: str, names) -> list[Condition]:
    """Parse "a < b" or a chain "a < b < c" into conditions; only ``names`` (and sqrt) are allowed."""
    if not isinstance(text, str):
        raise InputError("a condition must be a string")
    parts = _REL.split(text)
    if len(parts) < 3 or len(parts) % 2 == 0:
        raise InputError(f"expected a relation such as 'a < b' in {text!r}")
    trees = [_expr.parse(p, names) for p in parts[0::2]]
    ops = parts[1::2]
    return [Condition(text, trees[i], ops[i], trees[i + 1]) for i in range(len(ops))]


class ExactAt(_expr.Algebra):
    """Exact evaluation with the names bound to rationals (no sqrt)."""

    def __init__(self, point):
        self.point = point

    def num(self, q):
        return Fraction(q)

    def name(self, n):
        return Fraction(self.point[n])

    def div(self, a, b):
        if b == 0:
            raise InputError("division by zero in a condition")
        return a / b


class _BallAt(ArbAlgebra):
    """Arb balls with the names bound to rationals; an undecidable sign is Undecided, not an input error."""

    def __init__(self, point):
        self.point = point

    def name(self, n):
        v = Fraction(self.point[n])
        return arb(fmpq(v.numerator, v.denominator))

    def div(self, a, b):
        if b.contains(0):
            raise Undecided("division by a ball containing 0")
        return a / b

    def sqrt(self, a):
        if not (a < 0) and not (a >= 0):
            raise Undecided("sign of a sqrt argument not decided")
        return super().sqrt(a)


class _BallBox(_BallAt):
    """Arb balls with the names bound to balls (a box): interval evaluation."""

    def name(self, n):
        return self.point[n]
