"""The problem a certificate is about, read by the checker itself: the claims file and the scheme files.

Standard library only, nothing shared with subcert's readers. An expression is parsed, never evaluated as Python
(integers, exact decimals, allowed names, ``+ - * / ^ ** ( )``); a symbol must be a Laurent polynomial in z with
coefficients rational in the parameters. The mask derived here is exact.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from fractions import Fraction
from functools import reduce

from .kernel import Malformed, mp_add as p_add, mp_eval, mp_mul, qmul, qsign

MAX_EXPR = 20_000   # characters of one expression
MAX_POWER = 60      # an exponent in an expression
MAX_POLY = 5_000    # terms of a polynomial built while parsing

_TOKEN = re.compile(r"\s*(?:(\d+(?:\.\d+)?)|([A-Za-z_][A-Za-z_0-9]*)|(\*\*|[-+*/^()]))")


class Unreadable(Malformed):
    """A claims or scheme file the checker cannot read (so not a certificate of it, exit 2): ``key`` says where."""

    def __init__(self, key: str, why: str):
        self.key, self.why = key, why
        super().__init__(key, why)


def claim_digest(table: dict) -> str:
    """The SHA-256 of a claim's table serialised canonically (docs/certificates.md): binds its id and every field."""
    text = json.dumps(table, sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      default=lambda x: x.isoformat())
    return hashlib.sha256(text.encode("ascii")).hexdigest()


# ---- polynomials: {exponent tuple: Fraction}, the first exponent that of z (it may be negative) ------------

def p_mul(p: dict, q: dict) -> dict:
    """p q, refused (ValueError, reported as Unreadable) beyond MAX_POLY terms."""
    if len(out := mp_mul(p, q)) > MAX_POLY:
        raise ValueError(f"a polynomial of more than {MAX_POLY} terms (limit MAX_POLY)")
    return out


def const(c, n: int) -> dict:
    return {(0,) * n: Fraction(c)} if c else {}


class _Parser:
    """expr := term (('+'|'-') term)*;  term := unary (('*'|'/') unary)*;  unary := ('-'|'+') unary | power;
    power := atom (('^'|'**') unary)?;  atom := number | name | '(' expr ')'. The grammar only: a subclass
    gives the values and their exact operations (add, mul, div, neg, const, exponent, name)."""

    def __init__(self, text: str, names: list, key: str):
        if not isinstance(text, str) or len(text) > MAX_EXPR:
            raise Unreadable(key, f"expected an expression of at most {MAX_EXPR} characters")
        self.names, self.key, self.n, self.toks, pos = names, key, len(names), [], 0
        while text[pos:].strip():
            if not (mt := _TOKEN.match(text, pos)):
                raise Unreadable(key, f"unexpected character {text[pos:].strip()[0]!r} in an expression")
            self.toks.append(mt.group(1) or mt.group(2) or mt.group(3))
            pos = mt.end()
        self.toks.reverse()  # the next token last: take() pops it

    def parse(self):
        v = self.expr()
        if self.toks:
            raise Unreadable(self.key, f"unexpected {self.toks[-1]!r} in an expression")
        return v

    def take(self):
        if not self.toks:
            raise Unreadable(self.key, "the expression ends too early")
        return self.toks.pop()

    def accept(self, *ops):
        """The next token, taken, if it is one of ``ops``; else None (nothing taken)."""
        return self.toks.pop() if self.toks and self.toks[-1] in ops else None

    def expr(self):
        v = self.term()
        while op := self.accept("+", "-"):
            v = self.add(v, self.term(), 1 if op == "+" else -1)
        return v

    def term(self):
        v = self.unary()
        while op := self.accept("*", "/"):
            v = (self.mul if op == "*" else self.div)(v, self.unary())
        return v

    def unary(self):
        op = self.accept("-", "+")
        return self.power() if op is None else self.neg(self.unary(), -1 if op == "-" else 1)

    def power(self):
        v = self.atom()
        if not self.accept("^", "**"):
            return v
        x = self.exponent(self.unary())
        out = reduce(self.mul, [v] * abs(x), self.const(Fraction(1)))
        return self.div(self.const(Fraction(1)), out) if x < 0 else out

    def atom(self):
        t = self.take()
        if t == "(":
            v = self.expr()
            if self.take() != ")":
                raise Unreadable(self.key, "expected ')' in an expression")
            return v
        if not t[0].isdigit():
            return self.name(t)
        if len(t) > 1000:
            raise Unreadable(self.key, "a number of more than 1000 digits")
        whole, _, frac = t.partition(".")
        return self.const(Fraction(int(whole + frac), 10 ** len(frac)))

    def unknown(self, t):
        raise Unreadable(self.key, f"unknown name {t!r} in an expression (allowed: {', '.join(self.names)})")


class _PolyParser(_Parser):
    """Values (N, D), polynomials over the names, D free of z (a division by z^k P(params) multiplies N by z^-k)."""

    def add(self, v, w, c):
        return (p_add(v[0], w[0], c), v[1]) if v[1] == w[1] else \
            (p_add(p_mul(v[0], w[1]), p_mul(w[0], v[1]), c), p_mul(v[1], w[1]))

    def mul(self, v, w):
        return p_mul(v[0], w[0]), p_mul(v[1], w[1])

    def div(self, v, w):
        """v / w: w's numerator must be z^k times a polynomial free of z."""
        num, den = w
        if not num:
            raise Unreadable(self.key, "division by zero in an expression")
        k = min(e[0] for e in num)
        if any(e[0] != k for e in num):
            raise Unreadable(self.key, "a denominator holds z other than as a monomial factor "
                                       "(the symbol must be a Laurent polynomial in z)")
        zk = {(-k,) + (0,) * (self.n - 1): Fraction(1)}
        rest = {(0,) + e[1:]: c for e, c in num.items()}
        return p_mul(p_mul(v[0], den), zk), p_mul(v[1], rest)

    def neg(self, v, c):
        return ({e: c * a for e, a in v[0].items()}, v[1])

    def const(self, x):
        return const(x, self.n), const(1, self.n)

    def exponent(self, e) -> int:
        num, den = e
        if set(num) - {(0,) * self.n} or set(den) != {(0,) * self.n}:
            raise Unreadable(self.key, "an exponent must be an integer constant")
        x = num.get((0,) * self.n, Fraction(0)) / den[(0,) * self.n]
        if x.denominator != 1 or abs(x) > MAX_POWER:
            raise Unreadable(self.key, f"an exponent must be an integer of at most {MAX_POWER} in size")
        return int(x)

    def name(self, t):
        if t not in self.names:
            self.unknown(t)
        i = self.names.index(t)
        return {tuple(int(j == i) for j in range(self.n)): Fraction(1)}, const(1, self.n)


def parse_expr(text, names: list, key: str) -> tuple:
    """(N, D): the expression as a quotient of polynomials over ``names`` (N may have negative powers of
    names[0] when that is z; D never holds names[0])."""
    if isinstance(text, int) and not isinstance(text, bool):
        text = str(text)
    try:
        return _PolyParser(text, names, key).parse()
    except ValueError as exc:
        raise Unreadable(key, str(exc)) from None


def constant(text, key: str) -> Fraction:
    """A rational constant written as an expression (e.g. "1/16", "0.1", "-3")."""
    num, den = parse_expr(text, ["z"], key)
    if set(num) - {(0,)}:
        raise Unreadable(key, "expected a constant")
    return num.get((0,), Fraction(0)) / den[(0,)]


# ---- schemes -------------------------------------------------------------------------------------------------

def _strip(coeffs: list, first: int, zero=lambda c: not c[0]) -> tuple:
    """(coeffs, first) without the zero coefficients (numerators, by default) at either end."""
    while coeffs and zero(coeffs[0]):
        coeffs, first = coeffs[1:], first + 1
    while coeffs and zero(coeffs[-1]):
        coeffs = coeffs[:-1]
    return coeffs, first


class Scheme:
    """A scheme file read exactly: ``name``, arity ``m``, ``params``, and the mask as ``first`` (the exponent
    of the first coefficient) and ``coeffs`` = [(N_j, D_j)] over the params (no leading or trailing zero)."""

    def __init__(self, data: dict, key: str):
        if not isinstance(data, dict) or not isinstance(data.get("arity"), int) or data["arity"] < 2:
            raise Unreadable(f"{key}: arity", "expected an integer >= 2")
        self.name, self.m, self.params = str(data.get("name", "")), data["arity"], list(data.get("parameters", []))
        if not all(isinstance(p, str) and re.fullmatch(r"[A-Za-z_]\w*", p) and p != "z" for p in self.params):
            raise Unreadable(f"{key}: parameters", "expected a list of names other than z")
        if "symbol" in data:
            num, den = parse_expr(data["symbol"], ["z"] + self.params, f"{key}: symbol")
            den = {e[1:]: c for e, c in den.items()}
            if not num:
                raise Unreadable(f"{key}: symbol", "the zero symbol")
            lo, hi = min(e[0] for e in num), max(e[0] for e in num)
            coeffs = [({e[1:]: c for e, c in num.items() if e[0] == j}, den) for j in range(lo, hi + 1)]
        elif isinstance(data.get("mask"), dict) and isinstance(data["mask"].get("coefficients"), list):
            lo, coeffs = data["mask"].get("first", 0), []
            if not isinstance(lo, int):
                raise Unreadable(f"{key}: mask.first", "expected an integer")
            for i, c in enumerate(data["mask"]["coefficients"]):
                nm, dn = parse_expr(c, ["z"] + self.params, f"{key}: mask.coefficients[{i}]")
                if any(e[0] for e in list(nm) + list(dn)):
                    raise Unreadable(f"{key}: mask.coefficients[{i}]", "z in a coefficient")
                coeffs.append(({e[1:]: v for e, v in nm.items()}, {e[1:]: v for e, v in dn.items()}))
        else:
            raise Unreadable(key, "expected a symbol or a [mask] table")
        coeffs, lo = _strip(coeffs, lo)
        if not coeffs:
            raise Unreadable(key, "the zero mask")
        self.first, self.coeffs, self.n = lo, coeffs, len(self.params)

    @classmethod
    def of_family(cls, vs: list, nums: list, den: dict) -> "Scheme":
        """The mask N_i/D over vs (a_i at exponent i), as a Scheme of no name and arity 0 (for comparisons)."""
        self = cls.__new__(cls)
        self.name, self.m, self.params, self.n = "", 0, list(vs), len(vs)
        self.coeffs, self.first = _strip([(p, den) for p in nums], 0)
        return self

    def restrict(self, point: dict) -> "Scheme":
        """The scheme with the parameters of ``point`` (a part of them) replaced by their exact values."""
        keep = [i for i, p in enumerate(self.params) if p not in point]
        xs = [point.get(p) for p in self.params]

        def sub(p):
            out: dict = {}
            for e, c in p.items():
                f = tuple(e[i] for i in keep)
                out[f] = out.get(f, 0) + c * math.prod(x ** e[i] for i, x in enumerate(xs) if x is not None)
            return {f: c for f, c in out.items() if c}
        coeffs = [(sub(nm), sub(dn)) for nm, dn in self.coeffs]
        if any(not d for _, d in coeffs):
            raise Unreadable("at", "a denominator of the scheme vanishes at the claim's point")
        out = Scheme.of_family([self.params[i] for i in keep], [], {})
        out.first, out.coeffs = self.first, coeffs
        return out

    def at(self, point: dict) -> tuple:
        """(first, [a_j]) exact at ``point`` {param: Fraction}; None where a denominator vanishes."""
        xs = [point[p] for p in self.params]
        values = [(mp_eval(nm, xs), mp_eval(dn, xs)) for nm, dn in self.coeffs]
        if any(not d for _, d in values):
            return None
        return _strip([nm / dn for nm, dn in values], self.first, lambda c: not c)[::-1]

    def same_family(self, vs: list, nums: list, den: dict, shift: int | None) -> str | None:
        """Why the family N_i/D over ``vs`` (a_i at exponent i + shift; shift None: up to a power of z) is
        not this scheme's mask, or None when every coefficient agrees identically as a rational function."""
        if sorted(vs) != sorted(self.params):
            return f"its variables {vs} are not the scheme's parameters {self.params}"
        perm = [vs.index(p) for p in self.params]
        # in the scheme's order of variables, with integer coefficients (the same ratios): cheaper products
        *nums, den = _integral([{tuple(e[j] for j in perm): c for e, c in p.items()} for p in nums + [den]])
        nums, lead = _strip(nums, 0, lambda c: not c)
        if shift is not None and shift + lead != self.first:
            return f"its first coefficient has exponent {shift + lead}, the scheme's {self.first}"
        if len(nums) != len(self.coeffs):
            return f"it has {len(nums)} coefficients, the scheme {len(self.coeffs)}"
        for i, (p, (q, d)) in enumerate(zip(nums, self.coeffs)):
            q, d = _integral([q, d])
            if p_add(p_mul(p, d), p_mul(q, den), -1):
                return f"its coefficient {i} differs from the scheme's"
        return None


def _integral(polys: list) -> list:
    """The polynomials times the lcm of their coefficients' denominators, with int coefficients (same ratios)."""
    lcm = math.lcm(1, *(Fraction(c).denominator for p in polys for c in p.values()))
    return [{e: int(c * lcm) for e, c in p.items()} for p in polys]


# ---- numbers of Q(sqrt r) and printed conditions -------------------------------------------------------------

class _QParser(_Parser):
    """The grammar plus sqrt(constant) at a rational point: values (u, v) = u + v·sqrt(r), one radicand ``self.r``."""

    def __init__(self, text, point: dict, key: str):
        super().__init__(text, list(point) + ["sqrt"], key)
        self.point, self.r = point, Fraction(0)

    def add(self, v, w, c):
        return (v[0] + c * w[0], v[1] + c * w[1])

    def mul(self, v, w):
        return qmul(v, w, self.r)

    def div(self, v, w):
        if not (d := w[0] * w[0] - w[1] * w[1] * self.r):
            raise Unreadable(self.key, "division by zero in an expression")
        return self.mul(v, (w[0] / d, -w[1] / d))

    def neg(self, v, c):
        return (c * v[0], c * v[1])

    def const(self, x):
        return (x, Fraction(0))

    def exponent(self, e) -> int:
        if e[1] or e[0].denominator != 1 or not 0 <= e[0] <= MAX_POWER:
            raise Unreadable(self.key, f"an exponent must be an integer in 0..{MAX_POWER}")
        return int(e[0])

    def name(self, t):
        if t in self.point:
            return (Fraction(self.point[t]), Fraction(0))
        if t != "sqrt":
            self.unknown(t)
        if self.take() != "(":
            raise Unreadable(self.key, "expected sqrt(...)")
        x = self.expr()
        if self.take() != ")" or x[1] or x[0] < 0:
            raise Unreadable(self.key, "sqrt of a nonnegative rational constant only")
        ra, rb = math.isqrt(x[0].numerator), math.isqrt(x[0].denominator)
        if ra * ra == x[0].numerator and rb * rb == x[0].denominator:
            return (Fraction(ra, rb), Fraction(0))
        if self.r and self.r != x[0]:
            raise Unreadable(self.key, "at most one radicand per expression")
        self.r = x[0]
        return (Fraction(0), Fraction(1))


def qvalue(text, point: dict, key: str) -> tuple:
    """(u, v, r): the expression's exact value u + v·sqrt(r) at the rational ``point``."""
    p = _QParser(str(text), point, key)
    u, v = p.parse()
    return u, v, p.r


_REL = re.compile(r"(<=|>=|!=|<|>|=)")


def condition_holds(text, point: dict, key: str) -> bool:
    """Whether the printed condition (a chain "a < w < b" is two conditions) holds at ``point``, exactly."""
    if len(parts := _REL.split(str(text))) < 3:  # lhs, REL, rhs, REL, rhs, ...
        raise Unreadable(key, f"expected a condition 'lhs REL rhs', got {text!r}")
    for a, rel, b in zip(parts[::2], parts[1::2], parts[2::2]):
        x, y = qvalue(a, point, key), qvalue(b, point, key)
        if x[1] and y[1] and x[2] != y[2]:
            raise Unreadable(key, "two radicands in one condition")
        s = qsign(x[0] - y[0], x[1] - y[1], x[2] or y[2])
        if not {"<": s < 0, "<=": s <= 0, "=": s == 0, "!=": s != 0, ">=": s >= 0, ">": s > 0}[rel]:
            return False
    return True


def interval_of(conditions: list, param: str, key: str, relations: tuple = ("<", ">")) -> tuple | None:
    """(lo, hi) as (u, v, r) triples when the conditions are exactly one lower and one upper bound on ``param``
    (chains allowed, ends free of it), each with one of ``relations`` (their strictness is the caller's), else None."""
    lo = hi = None
    for c in conditions:
        if len(parts := [p.strip() for p in _REL.split(str(c))]) < 3:
            return None
        for a, rel, b in zip(parts[::2], parts[1::2], parts[2::2]):
            if rel not in relations:
                return None
            if rel in (">", ">="):
                a, b = b, a
            try:  # an end with the parameter in it is not an end: qvalue refuses the name
                if a == param and hi is None:
                    hi = qvalue(b, {}, key)
                elif b == param and lo is None:
                    lo = qvalue(a, {}, key)
                else:
                    return None
            except Unreadable:
                return None
    return (lo, hi) if lo is not None and hi is not None else None
