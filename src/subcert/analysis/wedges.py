"""Areas of wedges through an apex, clipped to a rectangle: how much of a window a t-region covers.

A two-parameter family that is a pencil (effective.py) carries its criterion region as a set T of values
of t = (y − y*)/(x − x*); in the (x, y) plane that is the double wedge of the lines through the apex
(x*, y*) with slopes in T. A printed region made of one-sided wedges (x > x* with t in (a, b), say) is
compared with it exactly in t (the region claim kind, claims/kinds/region.py); this module measures the
difference as an area on a bounded window, with a rigorous arb enclosure. Interval ends are exact
(RealAlgebraic) or None for ±∞.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

from flint import arb, ctx, fmpq

from ..exact.algebraic import RealAlgebraic
from ..exact.balls import rational_bounds

End = RealAlgebraic | None  # None: −∞ as a lower end, +∞ as an upper end
Span = tuple[End, End]


@dataclass(frozen=True)
class Window:
    x0: Fraction
    x1: Fraction
    y0: Fraction
    y1: Fraction

    def area(self) -> Fraction:
        return (self.x1 - self.x0) * (self.y1 - self.y0)


def _lt(a: End, b: End, a_is_lower: bool, b_is_lower: bool) -> bool:
    """a < b for ends where None is −∞ (a lower end) or +∞ (an upper end)."""
    if a is None:
        return a_is_lower and not (b is None and b_is_lower)
    if b is None:
        return not b_is_lower
    return a < b


def minus(spans: Sequence[Span], holes: Sequence[Span]) -> list[Span]:
    """The open intervals of (∪ spans) ∖ (∪ holes), up to finitely many points; decided exactly."""
    out = []
    for span in spans:
        pieces = [span]
        for hlo, hhi in holes:
            nxt = []
            for lo, hi in pieces:
                if _lt(lo, hlo, True, True):  # a part below the hole: (lo, min(hi, hlo))
                    top = hi if not _lt(hlo, hi, True, False) else hlo
                    nxt.append((lo, top))
                if _lt(hhi, hi, False, False):  # a part above the hole: (max(lo, hhi), hi)
                    bottom = lo if _lt(hhi, lo, False, True) else hhi
                    nxt.append((bottom, hi))
            pieces = [(a, b) for a, b in nxt if _lt(a, b, True, False)]
        out.extend(pieces)
    return out


def _clamped_integral(s: arb | None, sign: int, y: arb, lo: arb, hi: arb, U: arb) -> arb:
    """∫_0^U (clamp(y + s u, lo, hi) − lo) du for a slope s (None: s = sign·∞); an enclosure.

    The integrand is continuous in s, so where a ball s straddles a change of formula the union of the
    candidate formulas encloses the value."""
    if s is None:
        return (hi - lo) * U if sign > 0 else arb(0)
    top, bottom = hi - y, y - lo  # room above and below the apex height (both >= 0)
    cands = []
    if not (s * U > top) and not (s * U < -bottom):  # may stay inside [lo, hi] over the whole range
        cands.append(bottom * U + s * U * U / 2)
    if s * U > top or (s * U).overlaps(top):  # may reach the top at u* = top/s < U
        if s > 0:
            u = top / s
            cands.append(bottom * u + s * u * u / 2 + (hi - lo) * (U - u))
    if s * U < -bottom or (s * U).overlaps(-bottom):  # may reach the bottom at u* = bottom/(−s) < U
        if s < 0:
            u = bottom / (-s)
            cands.append(bottom * u + s * u * u / 2)
    if not cands:
        raise ArithmeticError("slope ball too wide to decide its clipping; raise the precision")
    out = cands[0]
    for c in cands[1:]:
        out = out.union(c)
    return out


def _arb(q: Fraction) -> arb:
    return arb(fmpq(q.numerator, q.denominator))


def _slope(e: End, prec: int) -> arb | None:
    return None if e is None else e.enclosure(prec)


def wedge_area(apex: tuple[Fraction, Fraction], side: int, span: Span, w: Window, prec: int = 128) -> arb:
    """A ball containing the area of {(x, y) in the window : side·(x − x*) > 0, (y − y*)/(x − x*) in span}.

    Requires the apex inside the window (ValueError otherwise)."""
    ax, ay = apex
    if not (w.x0 < ax < w.x1 and w.y0 < ay < w.y1):
        raise ValueError("the apex of the pencil lies outside the window")
    old = ctx.prec
    ctx.prec = prec
    try:
        y, lo, hi = _arb(ay), _arb(w.y0), _arb(w.y1)
        lo_t, hi_t = _slope(span[0], prec), _slope(span[1], prec)
        if side > 0:  # x = x* + u: y = y* + t u, increasing in t
            U = _arb(w.x1 - ax)
            return _clamped_integral(hi_t, 1, y, lo, hi, U) - _clamped_integral(lo_t, -1, y, lo, hi, U)
        # x = x* − u: y = y* − t u, decreasing in t: the slope in u is −t
        U = _arb(ax - w.x0)
        neg = lambda b: None if b is None else -b  # noqa: E731
        return _clamped_integral(neg(lo_t), 1, y, lo, hi, U) - _clamped_integral(neg(hi_t), -1, y, lo, hi, U)
    finally:
        ctx.prec = old


def area_dict(a: arb) -> dict:
    """Exact rational bounds of an area enclosure, and a float for people."""
    lo, hi = rational_bounds(a)
    lo = max(lo, 0)
    return {"lower": _short(lo, False), "upper": _short(hi, True), "float": round(float(a.mid()), 9)}


def _short(q, up: bool) -> str:
    """A rational with a short decimal denominator on the safe side of q (a bound stays a bound)."""
    from math import ceil, floor

    f = Fraction(int(q.p), int(q.q))
    scaled = f * 10**12
    k = ceil(scaled) if up else floor(scaled)
    return str(Fraction(k, 10**12))


def compare_on_window(apex, certified: Sequence[Span], claimed: dict[int, list[Span]], w: Window) -> dict:
    """Areas on the window of the certified double wedge, of the printed one-sided wedges, and of both
    differences (certified ∖ printed: how conservative the print is; printed ∖ certified: what it over-claims).
    Every number is an enclosure with rational bounds."""
    def total(per_side: dict[int, list[Span]]) -> arb:
        s = arb(0)
        for side, spans in per_side.items():
            for sp in spans:
                s += wedge_area(apex, side, sp, w)
        return s

    cert = {1: list(certified), -1: list(certified)}
    printed = {1: claimed.get(1, []), -1: claimed.get(-1, [])}
    missing = {side: minus(cert[side], printed[side]) for side in (1, -1)}
    over = {side: minus(printed[side], cert[side]) for side in (1, -1)}
    a_cert, a_print, a_miss, a_over = total(cert), total(printed), total(missing), total(over)
    out = {"window": [[str(w.x0), str(w.x1)], [str(w.y0), str(w.y1)]], "window_area": str(w.area()),
           "certified": area_dict(a_cert), "printed": area_dict(a_print),
           "certified_not_printed": area_dict(a_miss), "printed_not_certified": area_dict(a_over)}
    if a_cert > 0:
        out["printed_over_certified"] = round(float((a_print - a_over).mid()) / float(a_cert.mid()), 6)
    return out


# ------------------------------------------------------------------------- areas of general printed sets
Box = tuple[Fraction, Fraction, Fraction, Fraction]  # lower and upper ends of two coordinates


def _ball(a: Fraction, b: Fraction) -> arb:
    return _arb(a).union(_arb(b))


def quadtree_measure(decide, root: Box, weight, *, max_depth: int = 11, max_boxes: int = 60000) -> tuple[Fraction, Fraction]:
    """Rigorous bounds (lo, hi) on the measure of a set inside ``root``.

    ``decide(box)`` returns True (the whole closed box is in the set, proved), False (no point of it is,
    proved) or None; ``weight(box)`` is the exact measure of a box. Undecided boxes are split breadth-first
    down to ``max_depth`` levels or until a level would exceed ``max_boxes``; lo is the exact measure of
    the boxes proved inside, hi adds the undecided remainder."""
    lo = hi = Fraction(0)
    level, depth = [root], 0
    while level:
        last = depth >= max_depth or 4 * len(level) > max_boxes
        nxt = []
        for box in level:
            d = decide(box)
            if d is None and not last:
                a0, a1, b0, b1 = box
                am, bm = (a0 + a1) / 2, (b0 + b1) / 2
                nxt += [(a0, am, b0, bm), (am, a1, b0, bm), (a0, am, bm, b1), (am, a1, bm, b1)]
            elif d is not False:
                wgt = weight(box)
                hi += wgt
                if d is True:
                    lo += wgt
        level, depth = nxt, depth + 1
    return lo, hi


def _tri(sure: bool, surely_not: bool):
    """An arb comparison as True / False / None (arb answers False both for 'no' and 'not decided')."""
    return True if sure else (False if surely_not else None)


def _and(*answers):
    if any(a is False for a in answers):
        return False
    return True if all(a is True for a in answers) else None


def printed_areas(in_printed, apex, spans: Sequence[Span], w: Window, *, max_depth: int = 11) -> dict:
    """Areas on the window of a printed set P (any shape; ``in_printed(xball, yball)`` → True/False/None,
    rigorous) and of the certified double wedge C, and of both differences, with rigorous bounds.

    |C| is exact in t (wedge_area); |P| by a quadtree in (x, y); |P ∩ C| by a quadtree in the coordinates
    (u, t) of the wedge itself (x = x* ± u, y = y* ± t u, area element u du dt), so thin wedges cost no
    more than wide ones; then |C ∖ P| = |C| − |P ∩ C| and |P ∖ C| = |P| − |P ∩ C|."""
    ax, ay = apex
    Y0, Y1 = _arb(w.y0), _arb(w.y1)
    X, Y = _arb(ax), _arb(ay)
    area = lambda b: (b[1] - b[0]) * (b[3] - b[2])  # noqa: E731
    p_lo, p_hi = quadtree_measure(lambda b: in_printed(_ball(b[0], b[1]), _ball(b[2], b[3])),
                                  (w.x0, w.x1, w.y0, w.y1), area, max_depth=max_depth)
    c = arb(0)
    i_lo, i_hi = Fraction(0), Fraction(0)
    for side in (1, -1):
        U = (w.x1 - ax) if side > 0 else (ax - w.x0)
        for sp in spans:
            c += wedge_area(apex, side, sp, w)
            t0, t1 = _outer(sp[0], -1, w, apex), _outer(sp[1], 1, w, apex)
            ends = tuple(None if e is None else e.enclosure(160) for e in sp)  # enclosed once per span

            def decide(b, side=side, ends=ends):
                u, t = _ball(b[0], b[1]), _ball(b[2], b[3])
                x = X + side * u
                y = Y + side * t * u
                return _and(in_printed(x, y), _tri(y >= Y0, y < Y0), _tri(y <= Y1, y > Y1), *_span_test(ends, t))

            lo, hi = quadtree_measure(decide, (Fraction(0), U, t0, t1),
                                      lambda b: (b[1] ** 2 - b[0] ** 2) / 2 * (b[3] - b[2]), max_depth=max_depth)
            i_lo, i_hi = i_lo + lo, i_hi + hi
            for e in sp:  # an unbounded end: the rays steeper than the cut, all inside a thin strip
                if e is None:
                    i_hi += (w.y1 - w.y0) * min(w.x1 - ax, ax - w.x0) / 4096
    c_lo, c_hi = rational_bounds(c)
    c_lo, c_hi = Fraction(int(c_lo.p), int(c_lo.q)), Fraction(int(c_hi.p), int(c_hi.q))
    i_hi = min(i_hi, c_hi, p_hi)
    return {"window": [[str(w.x0), str(w.x1)], [str(w.y0), str(w.y1)]], "window_area": str(w.area()),
            "method": "certified: exact in t; printed: quadtree of boxes decided by arb interval evaluation; "
                      "intersection: quadtree in the wedge's coordinates (u, t); all bounds rigorous",
            "printed": _bounds(p_lo, p_hi), "certified": _bounds(c_lo, c_hi),
            "certified_not_printed": _bounds(max(c_lo - i_hi, Fraction(0)), c_hi - i_lo),
            "printed_not_certified": _bounds(max(p_lo - i_hi, Fraction(0)), p_hi - i_lo)}


def _outer(e: End, direction: int, w: Window, apex) -> Fraction:
    """A rational end of the t-domain of the quadtree containing the span; ±∞ becomes the slope that
    already leaves the window (beyond it every ray exits through the top or bottom edge at once)."""
    if e is None:
        dx = min(w.x1 - apex[0], apex[0] - w.x0)
        steep = (w.y1 - w.y0) / dx * 4096  # at u >= dx/4096 the ray is outside the window
        return direction * steep
    lo, hi = rational_bounds(e.enclosure(160))
    q = hi if direction > 0 else lo
    return Fraction(int(q.p), int(q.q))


def _span_test(ends: tuple[arb | None, arb | None], t: arb):
    """t in the open span, decided on the ball t of a box's t-range (ends: enclosures, None for ±∞, which
    is always satisfied)."""
    lo, hi = ends
    return (True if lo is None else _tri(t > lo, t < lo),
            True if hi is None else _tri(t < hi, t > hi))


def _bounds(a: Fraction, b: Fraction) -> dict:
    return {"lower": _short(_q(a), False), "upper": _short(_q(b), True), "float": round(float((a + b) / 2), 6)}


def _q(f: Fraction):
    return fmpq(f.numerator, f.denominator)
