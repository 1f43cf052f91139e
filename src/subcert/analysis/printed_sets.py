"""Areas of printed sets bounded by straight lines, by an exact-in-structure 1-D integration.

A printed region such as "omega > -2 and L1(omega) < mu3 < L2(omega)" (L1, L2 affine, their coefficients
constants with square roots) is a finite union of convex polygons. On a window, the area of a convex piece is
∫ len(x) dx with len(x) the length of its vertical section: a piecewise-linear function whose breakpoints are
the abscissae where two of its lines (or a line and the window's top or bottom) cross, and whose jumps are its
bounds on x. Every breakpoint is enclosed by an arb ball; between balls len is linear, so the trapezoid rule is
exact there, and over a ball ∫ len is enclosed by (width)·len(ball). Nothing is decided by a float and no sign
of a breakpoint order needs to be exact: the result is an arb ball containing the true area whose radius is of
the order of 2^-prec. Unions of pieces are measured by inclusion–exclusion (intersections of convex pieces are
convex pieces). Sets that are not of this form are left to the quadtree (wedges.printed_areas).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from itertools import combinations
from typing import Sequence

from flint import arb, ctx, fmpq

from ..exact import expr as _expr
from ..exact.balls import rational_bounds
from .wedges import Span, Window, _bounds, wedge_area

PRECISIONS = (128, 512, 2048)  # working precisions tried in turn while a sign is not decided
MAX_BRANCHES = 8  # inclusion–exclusion over k branches costs 2^k − 1 convex pieces


class NotAffine(Exception):
    """A condition that is not an affine relation in the two coordinates (the quadtree must measure it)."""


class Undecided(Exception):
    """A sign needed to read or integrate a condition is not decided at the working precision."""


def _q(f: Fraction) -> fmpq:
    return fmpq(f.numerator, f.denominator)


def _add(a, b):
    return b if a is None else (a if b is None else a + b)


def _scale(a, s):
    return None if a is None else a * s


class _AffineAlgebra(_expr.Algebra):
    """Expression values as affine forms c + a·x + b·y with arb coefficients (None: structurally zero).

    Each coefficient ball contains the exact coefficient of the expression's affine form; a product of two
    non-constant forms, a division by one, a power of one (other than 0, 1) or another name is NotAffine."""

    def __init__(self, x: str, y: str):
        self.x, self.y = x, y

    def num(self, q):
        return (arb(fmpq(q.numerator, q.denominator)), None, None)

    def name(self, n):
        if n == self.x:
            return (arb(0), arb(1), None)
        if n == self.y:
            return (arb(0), None, arb(1))
        raise NotAffine(f"the name {n!r} is neither coordinate")

    def add(self, u, v):
        return tuple(_add(p, q) for p, q in zip(u, v))

    def neg(self, u):
        return tuple(_scale(p, -1) for p in u)

    def sub(self, u, v):
        return self.add(u, self.neg(v))

    @staticmethod
    def _const(u) -> bool:
        return u[1] is None and u[2] is None

    def mul(self, u, v):
        if self._const(u):
            u, v = v, u
        if not self._const(v):
            raise NotAffine("a product of two non-constant factors")
        return tuple(_scale(p, v[0]) for p in u)

    def div(self, u, v):
        if not self._const(v):
            raise NotAffine("a division by a non-constant")
        if v[0].contains(0):
            raise Undecided("a divisor whose sign is not decided")
        return tuple(None if p is None else p / v[0] for p in u)

    def pow(self, u, e):
        if e == 0:
            return (arb(1), None, None)
        if e == 1:
            return u
        if not self._const(u):
            raise NotAffine("a power of a non-constant")
        if e < 0 and u[0].contains(0):
            raise Undecided("a negative power of a constant whose sign is not decided")
        return (u[0] ** e, None, None)

    def sqrt(self, u):
        if not self._const(u):
            raise NotAffine("a square root of a non-constant")
        if not u[0] > 0:
            # a negative argument is an input error and a zero one is not decided by balls: the quadtree
            # (with the conditions' own evaluator) reports or handles both
            raise NotAffine("a square root of a constant not proved positive")
        return (u[0].sqrt(), None, None)


@dataclass
class Piece:
    """A convex set {x in every (lo, hi) of xs, y above every line of lower, below every line of upper}.

    Lines are (m, k) for y = m x + k; ends and coefficients are arb balls containing the exact values;
    ``null`` marks a piece proved to have measure zero (an equation)."""

    x_lower: list = field(default_factory=list)
    x_upper: list = field(default_factory=list)
    lower: list = field(default_factory=list)
    upper: list = field(default_factory=list)
    null: bool = False

    def meet(self, other: "Piece") -> "Piece":
        return Piece(self.x_lower + other.x_lower, self.x_upper + other.x_upper, self.lower + other.lower,
                     self.upper + other.upper, self.null or other.null)


def affine_form(tree: tuple, x: str, y: str) -> tuple:
    """(c, a, b): balls containing the coefficients of the expression as c + a·x + b·y (a or b None where
    the coordinate does not occur), at the current working precision. Raises NotAffine or Undecided."""
    return _expr.evaluate(tree, _AffineAlgebra(x, y))


def _relation(lhs, op: str, rhs, x: str, y: str, piece: Piece) -> bool:
    """Add the condition lhs OP rhs to piece; False if it is a constant proved false (the piece is empty).

    Raises NotAffine or Undecided."""
    alg = _AffineAlgebra(x, y)
    c, a, b = alg.sub(_expr.evaluate(lhs, alg), _expr.evaluate(rhs, alg))  # the condition is c + a x + b y OP 0
    # a ball of radius 0 at 0 is the exact coefficient 0 (e.g. "0*y", or "y - y")
    a, b = (None if v is None or v.is_zero() else v for v in (a, b))
    if a is None and b is None:  # a constant condition: decide it
        if c.contains(0):
            raise Undecided("a constant condition whose sign is not decided")
        s = 1 if c > 0 else -1
        return {"<": s < 0, ">": s > 0, "<=": s < 0, ">=": s > 0, "=": False, "!=": True}[op]
    if op == "!=":  # the complement of a line: a null set less, the measure is unchanged
        return True
    if op == "=":
        piece.null = True
        return True
    positive = op in (">", ">=")  # the condition is (c + a x + b y) > 0 if positive else < 0
    if b is not None:
        if b.contains(0):
            raise Undecided("the coefficient of the second coordinate has no decided sign")
        line = (-(a if a is not None else arb(0)) / b, -c / b)
        # c + a x + b y > 0  ⇔  y > m x + k when b > 0, y < m x + k when b < 0
        (piece.lower if positive == (b > 0) else piece.upper).append(line)
        return True
    if a.contains(0):
        raise Undecided("the coefficient of the first coordinate has no decided sign")
    (piece.x_lower if positive == (a > 0) else piece.x_upper).append(-c / a)
    return True


def read_branches(branches: Sequence[Sequence[tuple]], x: str, y: str) -> list[Piece] | None:
    """The printed union of conjunctions, each condition given as (lhs tree, op, rhs tree), as convex pieces
    (a branch proved empty is dropped), at the current working precision. Raises NotAffine or Undecided."""
    pieces = []
    for conds in branches:
        piece = Piece()
        if all(_relation(lhs, op, rhs, x, y, piece) for lhs, op, rhs in conds):
            pieces.append(piece)
    return pieces


def _len(piece: Piece, X: arb, w: Window) -> arb:
    """A ball containing the length of the vertical section of piece ∩ window at every abscissa in X."""
    inside = True
    for e in piece.x_lower:
        if X <= e:
            return arb(0)
        if not X > e:
            inside = False
    for e in piece.x_upper:
        if X >= e:
            return arb(0)
        if not X < e:
            inside = False
    top = arb(_q(w.y1))
    for m, k in piece.upper:
        top = top.min(m * X + k)
    bottom = arb(_q(w.y0))
    for m, k in piece.lower:
        bottom = bottom.max(m * X + k)
    length = (top - bottom).max(arb(0))
    return length if inside else length.union(arb(0))


def piece_area(piece: Piece, w: Window) -> arb:
    """A ball containing the area of piece ∩ window (working precision: the current one).

    Two lines that cannot be told apart on the window at this precision (e.g. the same printed line bounding
    two branches, from above in one and from below in the other) are merged: the second is replaced by the
    first, which moves every section length by at most 2ε (ε: a bound on their distance on the window), so
    the ball is widened by 2ε·(x1 − x0). Raises Undecided if such a pair is not within 2^-(prec/2)."""
    if piece.null:
        return arb(0)
    X0, X1 = _q(w.x0), _q(w.x1)
    win = arb(X0).union(arb(X1))
    close = fmpq(1, 2 ** (ctx.prec // 2))
    reps: list[tuple] = [(arb(0), arb(_q(w.y0))), (arb(0), arb(_q(w.y1)))]  # lines pairwise told apart
    slack = fmpq(0)  # an exact bound on how far merged lines may move a section length

    def rep(line):
        nonlocal slack
        m, k = line
        for r in reps:
            d = (m - r[0]) * win + (k - r[1])  # the difference of the two lines on the window
            if d.contains(0) and (m - r[0]).contains(0):
                lo, hi = rational_bounds(d)
                eps = max(abs(lo), abs(hi))
                if not eps < close:
                    raise Undecided("two lines neither cross at an enclosed point nor stay apart on the window")
                slack += 2 * eps
                return r
        reps.append(line)
        return line

    piece = Piece(piece.x_lower, piece.x_upper, [rep(ln) for ln in piece.lower], [rep(ln) for ln in piece.upper])
    balls = list(piece.x_lower) + list(piece.x_upper)
    for (m1, k1), (m2, k2) in combinations(reps, 2):
        dm = m1 - m2
        if dm.contains(0):
            if (dm * win + (k1 - k2)).contains(0):
                raise Undecided("two lines neither cross at an enclosed point nor stay apart on the window")
            continue  # parallel, or crossing only outside the window
        balls.append((k2 - k1) / dm)
    # Breakpoint balls, widened by a margin so that every gap end lies strictly outside them, clipped to
    # the window and merged where they overlap; the order is decided on exact rational ends.
    # (the margin dominates the rounding of a gap end to a ball at the working precision: 2^-prec relative)
    pad = max(fmpq(1), abs(X0), abs(X1)) / 2 ** (ctx.prec - 24)
    spans = []
    for b in balls:
        if not b.is_finite():
            raise Undecided("a breakpoint is not finite at this precision")
        lo, hi = rational_bounds(b)
        lo, hi = max(lo - pad, X0), min(hi + pad, X1)
        if lo < hi:
            spans.append((lo, hi))
    spans.sort()
    merged: list[list[fmpq]] = []
    for lo, hi in spans:
        if merged and lo <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    total = arb(0)
    at = X0
    for lo, hi in merged + [[X1, X1]]:
        if at < lo:  # no breakpoint in (at, lo): the section's length is linear there, trapezoid is exact
            a, b = arb(at), arb(lo)
            total += (b - a) * (_len(piece, a, w) + _len(piece, b, w)) / 2
        if lo < hi:
            a, b = arb(lo), arb(hi)
            total += (b - a) * _len(piece, a.union(b), w)
        at = max(at, hi)
    if slack != 0:
        bound = slack * (X1 - X0)
        total += arb(-bound).union(arb(bound))
    return total


def union_area(pieces: Sequence[Piece], w: Window) -> arb:
    """A ball containing the area of (∪ pieces) ∩ window, by inclusion–exclusion."""
    total = arb(0)
    for r in range(1, len(pieces) + 1):
        for group in combinations(pieces, r):
            meet = group[0]
            for p in group[1:]:
                meet = meet.meet(p)
            a = piece_area(meet, w)
            total = total + a if r % 2 else total - a
    return total


def wedge_piece(apex, side: int, span: Span) -> Piece:
    """The one-sided wedge side·(x − x*) > 0, (y − y*)/(x − x*) in span, as a convex piece (current precision)."""
    ax, ay = arb(_q(apex[0])), arb(_q(apex[1]))
    p = Piece()
    (p.x_lower if side > 0 else p.x_upper).append(ax)
    lo, hi = span
    # y = y* + t (x − x*): for x > x* a larger t is higher, for x < x* lower
    for end, is_lo in ((lo, True), (hi, False)):
        if end is None:
            continue
        t = end.enclosure(ctx.prec)
        (p.lower if is_lo == (side > 0) else p.upper).append((t, ay - t * ax))
    return p


def affine_printed_areas(branches: Sequence[Sequence[tuple]], x: str, y: str, apex, spans: Sequence[Span],
                         w: Window) -> dict | None:
    """Areas on the window of a printed set P given by affine conditions (a union of conjunctions of
    (lhs tree, op, rhs tree) in the coordinates x, y), of the certified double wedge C (slopes in spans
    through the apex), and of both differences, as rigorous bounds; the same keys as wedges.printed_areas.

    |P| and |P ∩ C| are 1-D integrations with enclosed breakpoints (exact up to the arb radius, about
    2^-prec); |C| is exact in t (wedge_area). None if P is not of this form or a needed sign is not decided
    up to the largest working precision (then the quadtree measures it)."""
    if len(branches) > MAX_BRANCHES:
        return None
    old = ctx.prec
    try:
        for prec in PRECISIONS:
            ctx.prec = prec
            try:
                pieces = read_branches(branches, x, y)
                p = union_area(pieces, w)
                c = i = arb(0)
                for side in (1, -1):
                    for sp in spans:
                        c += wedge_area(apex, side, sp, w, prec=prec)
                        wedge = wedge_piece(apex, side, sp)
                        i += union_area([q.meet(wedge) for q in pieces], w)
            except NotAffine:
                return None
            except (Undecided, ArithmeticError):
                continue
            break
        else:
            return None
    finally:
        ctx.prec = old
    (p_lo, p_hi), (c_lo, c_hi), (i_lo, i_hi) = (_fractions(v) for v in (p, c, i))
    zero = Fraction(0)
    p_lo, i_lo = max(p_lo, zero), max(i_lo, zero)
    i_hi = min(i_hi, c_hi, p_hi)
    return {"window": [[str(w.x0), str(w.x1)], [str(w.y0), str(w.y1)]], "window_area": str(w.area()),
            "method": "certified: exact in t; printed and intersection: lines read exactly from the printed "
                      "conditions, areas by 1-D integration of the piecewise-linear section length with arb-"
                      "enclosed breakpoints; all bounds rigorous",
            "printed": _bounds(p_lo, p_hi), "certified": _bounds(c_lo, c_hi),
            "certified_not_printed": _bounds(max(c_lo - i_hi, zero), c_hi - i_lo),
            "printed_not_certified": _bounds(max(p_lo - i_hi, zero), p_hi - i_lo)}


def _fractions(a: arb) -> tuple[Fraction, Fraction]:
    lo, hi = rational_bounds(a)
    return Fraction(int(lo.p), int(lo.q)), Fraction(int(hi.p), int(hi.q))
