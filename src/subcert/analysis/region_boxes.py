"""Certified two-parameter criterion regions by interval branch and bound.

For a norm formula with exactly two free parameters (p, q), the criterion region on a closed box W is

    R = {(p, q) in W : D(p, q) != 0 and max_c Σ_j |N_cj(p, q)| / |D(p, q)| < 1}.

``branch_and_bound`` covers W by axis-parallel closed boxes with exact (rational, dyadic after bisection)
bounds and sorts each one into exactly one of three lists:

* inside    — proved: D has no zero on the closed box and the norm is < 1 at every point of it (box ⊂ R);
* outside   — proved: D has no zero on the closed box and the norm is > 1 at every point of it (box ∩ R = ∅);
* undecided — nothing is claimed (the box meets the boundary of R or a pole of D, or the enclosures were too
  wide at the minimal width, or the search stopped first).

The boxes of the three lists have pairwise disjoint interiors and their union is W.

Method. Every polynomial is enclosed over a box by its Taylor form at the exact centre c with radii r:
f(c + h) = Σ_ij T_ij h_x^i h_y^j, where the coefficients T_ij(c) = Σ f_ab C(a,i) C(b,j) c_x^(a−i) c_y^(b−j)
are evaluated in arb from exact data (integer coefficients, the centre as arb(fmpq)), and each monomial
h_x^i h_y^j ranges over [0, r_x^i r_y^j] if i and j are both even and over [−r_x^i r_y^j, r_x^i r_y^j]
otherwise. Every operation is an arb operation, so each enclosure contains the exact range. With F the
numerators of a class whose enclosure excludes 0 (signs s_j) and s_D the sign of D (whose enclosure must
exclude 0), on the box

    |D| − Σ_j |N_j|  ∈  G(box) − Σ_(j∉F) |N_j|(box),      G = s_D D − Σ_(j∈F) s_j N_j  (one polynomial),

so the class is proved below 1 if  inf G − Σ_(j∉F) sup |N_j| > 0, and above 1 if  sup G − Σ_(j∉F) inf |N_j| < 0
(inf |N_j| = 0 when the ball contains 0). With F empty this is the plain test sup Σ_j |N_j| < inf |D|
(resp. inf Σ_j |N_j| > sup |D|), and it is never weaker: the Taylor coefficients of G are the signed sums of
those of D and the N_j. Facts proved on a box (signs of D and of the N_j, classes below 1) hold on its
sub-boxes, which inherit them and skip those enclosures. What every box of one depth shares (the centre powers
of a column or a row, a constant Taylor coefficient times its monomial range) is computed once per depth: the
same arb operations on the same inputs, so every ball is the one computed from scratch.
A box is inside when every class is below 1, outside when one class is above 1, and is bisected along its
longer side (the first parameter on a tie) otherwise, until its longer side is at most ``min_width``.

Search order and determinism. Boxes are processed breadth first, one depth at a time (all boxes of one depth
are congruent, so this is largest first), in fixed chunks of ``CHUNK`` boxes. Stopping rules are checked after
each chunk in chunk order, so the result does not depend on ``workers``; it depends on ``max_seconds`` only
when the time limit is hit (then ``partial`` is True).
"""

from __future__ import annotations

import time
from collections import Counter, deque
from dataclasses import dataclass, field
from fractions import Fraction
from math import comb
from typing import Callable, Sequence

from flint import arb, ctx, fmpq

from ..errors import InputError
from .norms import NormFormula, Terms, integer_form

Interval = tuple[Fraction, Fraction]
Box = tuple[Interval, Interval]

PREC = 128
CHUNK = 256  # boxes between two checks of the stopping rules
TASK_CHUNKS = 4  # chunks per task sent to a worker process
INSIDE, OUTSIDE, UNKNOWN = 1, -1, 0


# --------------------------------------------------------------------------------------------------------
# the result
# --------------------------------------------------------------------------------------------------------


@dataclass
class BoxRegion:
    """A certified cover of ``box`` by inside / outside / undecided closed boxes (see the module docstring).

    Guarantees: every point of every ``inside`` box lies in the criterion region (D ≠ 0 and norm < 1 there);
    no point of an ``outside`` box does (D ≠ 0 and norm > 1 there); ``undecided`` boxes carry no claim. The
    interiors are pairwise disjoint and the union is ``box``; the areas are exact and sum to ``total``.

    The box lists are materialised (as exact Fractions) on first access from the compact grid cells
    ``cells[kind] = [(kx, ky, i, j), ...]``: cell (i, j) at depth (kx, ky) is
    [x0 + i·wx/2^kx, x0 + (i+1)·wx/2^kx] × [y0 + j·wy/2^ky, y0 + (j+1)·wy/2^ky].
    """

    params: tuple[str, str]
    box: Box
    inside_area: Fraction = Fraction(0)
    outside_area: Fraction = Fraction(0)
    undecided_area: Fraction = Fraction(0)
    total: Fraction = Fraction(0)
    partial: bool = False
    stopped: str = "complete"  # "complete" | "target" | "time"
    n: int | None = None
    L: int | None = None
    min_width: Fraction = Fraction(0)
    boxes_evaluated: int = 0
    seconds: float = 0.0
    cells: dict[str, list[tuple[int, int, int, int]]] = field(default_factory=dict, repr=False)
    _lists: dict[str, list[Box]] = field(default_factory=dict, repr=False, compare=False)

    @property
    def inside(self) -> list[Box]:
        return self._boxes("inside")

    @property
    def outside(self) -> list[Box]:
        return self._boxes("outside")

    @property
    def undecided(self) -> list[Box]:
        return self._boxes("undecided")

    def _boxes(self, kind: str) -> list[Box]:
        if kind not in self._lists:
            self._lists[kind] = _cells_to_boxes(self.box, self.cells.get(kind, []))
        return self._lists[kind]

    def count(self, kind: str) -> int:
        """How many boxes of ``kind`` ("inside", "outside", "undecided") there are (none is built)."""
        return len(self.cells.get(kind, []))

    def every(self, kind: str, step: int) -> list[Box]:
        """The boxes of ``kind`` at positions 0, step, 2·step, ...: equal to ``getattr(self, kind)[::step]``,
        building only those boxes when the whole list has not been built."""
        if kind in self._lists:
            return self._lists[kind][::step]
        return _cells_to_boxes(self.box, self.cells.get(kind, [])[::step])

    @property
    def areas(self) -> dict[str, Fraction]:
        return {"inside_area": self.inside_area, "outside_area": self.outside_area,
                "undecided_area": self.undecided_area, "total": self.total}

    def undecided_fraction(self) -> Fraction:
        return self.undecided_area / self.total

    def classify(self, point) -> int | None:
        """1 if the point lies in an inside box, −1 in an outside box, None otherwise (undecided or outside W).

        A point on a shared edge of an inside and an outside box cannot exist (inside means norm < 1 on the
        closed box, outside norm > 1)."""
        x, y = Fraction(point[0]), Fraction(point[1])
        for code, boxes in ((INSIDE, self.inside), (OUTSIDE, self.outside)):
            for (x0, x1), (y0, y1) in boxes:
                if x0 <= x <= x1 and y0 <= y <= y1:
                    return code
        return None

    def as_dict(self, boxes: bool = True) -> dict:
        """JSON-ready: exact values as strings next to floats; the box lists unless ``boxes`` is False."""

        def q(v: Fraction) -> dict:
            return {"exact": str(v), "float": float(v)}

        def bx(b: Box) -> list:
            return [[str(b[0][0]), str(b[0][1])], [str(b[1][0]), str(b[1][1])]]

        out = {
            "params": list(self.params),
            "box": bx(self.box),
            "n": self.n,
            "L": self.L,
            "min_width": str(self.min_width),
            "partial": self.partial,
            "stopped": self.stopped,
            "areas": {k: q(v) for k, v in self.areas.items()},
            "fractions": {k: float(v / self.total) for k, v in self.areas.items() if k != "total"},
            "counts": {k: len(self.cells.get(k, [])) for k in ("inside", "outside", "undecided")},
            "boxes_evaluated": self.boxes_evaluated,
            "seconds": self.seconds,
        }
        if boxes:
            out["inside"] = [bx(b) for b in self.inside]
            out["outside"] = [bx(b) for b in self.outside]
            out["undecided"] = [bx(b) for b in self.undecided]
        return out


def _cells_to_boxes(box: Box, cells) -> list[Box]:
    """Exact boxes of grid cells (kx, ky, i, j); equal bounds share one Fraction."""
    (x0, x1), (y0, y1) = box
    wx, wy = x1 - x0, y1 - y0
    xs: dict[tuple[int, int], Fraction] = {}
    ys: dict[tuple[int, int], Fraction] = {}

    def coord(cache, o, w, k, i):
        v = cache.get((k, i))
        if v is None:
            # o + i·w/2^k, reduced to the coarsest depth that represents it (so shared edges share keys)
            while k and i % 2 == 0:
                k, i = k - 1, i // 2
            v = cache.get((k, i))
            if v is None:
                v = cache[(k, i)] = o + w * Fraction(i, 2**k)
        return v

    out = []
    for kx, ky, i, j in cells:
        out.append(((coord(xs, x0, wx, kx, i), coord(xs, x0, wx, kx, i + 1)),
                    (coord(ys, y0, wy, ky, j), coord(ys, y0, wy, ky, j + 1))))
    return out


# --------------------------------------------------------------------------------------------------------
# plain data (picklable) and the arb evaluator built from it
# --------------------------------------------------------------------------------------------------------

Poly = tuple[tuple[int, int, int], ...]  # ((a, b, integer coefficient), ...) for Σ c x^a y^b


@dataclass(frozen=True)
class PlainFormula:
    """The norm formula as integers only: D and the distinct numerators scaled by one positive integer (so
    every ratio Σ|N_j|/|D| is unchanged); a class is a tuple of (numerator index, multiplicity)."""

    den: Poly
    polys: tuple[Poly, ...]
    classes: tuple[tuple[tuple[int, int], ...], ...]


def plain_formula(f: NormFormula) -> PlainFormula:
    """Integer data of ``f`` (two free parameters; numerators free of z), exactly."""
    form = integer_form(f, 2)

    def conv(terms: Terms) -> Poly:
        return tuple((a, b, c) for (a, b), c in terms)

    classes = tuple(tuple(sorted(Counter(row).items())) for row in form.classes)
    return PlainFormula(conv(form.den), tuple(conv(t) for t in form.numerators), classes)


class _TaylorPoly:
    """Precomputed Taylor-form data of one integer polynomial: for each (i, j), the constant part of T_ij
    and the terms coef · c_x^k c_y^l (coef = f_ab C(a, i) C(b, j), k = a − i, l = b − j) as arb; ``plan`` is
    the same as ((i, j), constant, terms), for ``Evaluator._enclose``."""

    __slots__ = ("coeffs", "dx", "dy", "plan")

    def __init__(self, poly: Poly):
        acc: dict[tuple[int, int], dict[tuple[int, int], int]] = {}
        for a, b, c in poly:
            for i in range(a + 1):
                for j in range(b + 1):
                    d = acc.setdefault((i, j), {})
                    key = (a - i, b - j)
                    d[key] = d.get(key, 0) + c * comb(a, i) * comb(b, j)
        self.coeffs = []
        for (i, j), d in sorted(acc.items()):
            const = arb(d.pop((0, 0), 0))
            terms = tuple((arb(v), kl) for kl, v in sorted(d.items()) if v)
            self.coeffs.append((i, j, const, terms))
        self.dx = max((a for a, _, _ in poly), default=0)
        self.dy = max((b for _, b, _ in poly), default=0)
        self.plan = tuple(((i, j), const, terms) for i, j, const, terms in self.coeffs)


class Evaluator:
    """Rigorous class tests over boxes for one PlainFormula and one window (each chunk call sets ctx.prec).

    A box carries a *state*: facts proved on an enclosing box, hence true on it — the sign of D and of
    numerators that have no zero there, and the classes already proved < 1 there. Bits 0..C−1: class c
    settled; then two bits per polynomial k (k = 0 for D, k = 1 + index for numerators): 0 unknown,
    1 positive, 2 negative on the box."""

    def __init__(self, plain: PlainFormula, window: tuple[tuple[int, int, int, int], tuple[int, int, int, int]]):
        self.plain = plain
        (a0, b0, a1, b1), (c0, d0, c1, d1) = window
        self.x0, self.wx = fmpq(a0, b0), fmpq(a1, b1) - fmpq(a0, b0)
        self.y0, self.wy = fmpq(c0, d0), fmpq(c1, d1) - fmpq(c0, d0)
        self.nc = len(plain.classes)
        old = ctx.prec
        ctx.prec = PREC
        try:
            self.den = _TaylorPoly(plain.den)
            self.polys = [_TaylorPoly(p) for p in plain.polys]
        finally:
            ctx.prec = old
        self.dx = max([self.den.dx] + [p.dx for p in self.polys])
        self.dy = max([self.den.dy] + [p.dy for p in self.polys])
        # centre monomials c_x^k c_y^l (k + l > 0) that any Taylor coefficient needs; the signed
        # combinations of _signed_poly have no other monomials
        self.monomials = sorted({kl for tp in [self.den] + self.polys for _, _, _, terms in tp.coeffs
                                 for _, kl in terms})
        self._g: dict[tuple, _TaylorPoly] = {}
        self._q: dict[tuple[int, int], dict] = {}
        self._zero = arb(0)
        # per depth (kx, ky) and precision, computed once and reused (the same arb operations on the same inputs give the same
        # balls): the centre powers of each column i and each row j, and of each polynomial the products
        # T_ij · Q[(i, j)] of its Taylor coefficients that are constants (free of the centre)
        self._depth: tuple[int, int, int] | None = None
        self._px: dict[int, list] = {}
        self._py: dict[int, list] = {}
        self._fixed: dict[int, list] = {}

    # -- one box ------------------------------------------------------------------------------------------

    def _ranges(self, kx: int, ky: int) -> dict:
        """Monomial ranges Q[(a, b)] ⊇ {h_x^a h_y^b : |h_x| ≤ r_x, |h_y| ≤ r_y} for the half widths at depth
        (kx, ky): [0, r_x^a r_y^b] if a, b are both even, [−r_x^a r_y^b, r_x^a r_y^b] otherwise."""
        Q = self._q.get((kx, ky))
        if Q is None:
            rx = arb(self.wx / (2 ** (kx + 1)))
            ry = arb(self.wy / (2 ** (ky + 1)))
            rxp, ryp = [arb(1)], [arb(1)]
            for _ in range(self.dx):
                rxp.append(rxp[-1] * rx)
            for _ in range(self.dy):
                ryp.append(ryp[-1] * ry)
            zero = arb(0)
            Q = {}
            for a in range(self.dx + 1):
                for b in range(self.dy + 1):
                    m = rxp[a] * ryp[b]
                    Q[(a, b)] = m.union(zero) if (a % 2 == 0 and b % 2 == 0) else m.union(-m)
            self._q[(kx, ky)] = Q
        return Q

    def _setup(self, kx: int, ky: int, i: int, j: int) -> None:
        """Centre powers P[(k, l)] ∋ c_x^k c_y^l for the box (i, j) at depth (kx, ky), i.e.
        x in [x0 + i wx/2^kx, x0 + (i+1) wx/2^kx], y likewise; c is its exact centre. The powers of c_x (c_y)
        are computed once per column i (row j) of a depth."""
        if self._depth != (kx, ky, ctx.prec):
            self._depth = (kx, ky, ctx.prec)
            self._px, self._py, self._fixed = {}, {}, {}
        px = self._px.get(i)
        if px is None:
            cx = arb(self.x0 + self.wx * fmpq(2 * i + 1, 2 ** (kx + 1)))  # ball containing the exact centre
            px = [None, cx]
            for _ in range(self.dx - 1):
                px.append(px[-1] * cx)
            self._px[i] = px
        py = self._py.get(j)
        if py is None:
            cy = arb(self.y0 + self.wy * fmpq(2 * j + 1, 2 ** (ky + 1)))
            py = [None, cy]
            for _ in range(self.dy - 1):
                py.append(py[-1] * cy)
            self._py[j] = py
        P = {}
        for k, l in self.monomials:
            P[(k, l)] = px[k] if l == 0 else py[l] if k == 0 else px[k] * py[l]
        self.P = P
        self.Q = self._ranges(kx, ky)

    def _enclose(self, tp: _TaylorPoly) -> arb:
        """A ball containing f(x, y) for every (x, y) of the current box (Taylor form at the centre):
        acc = Σ_ij T_ij · Q[(i, j)] (T_00 alone), each T_ij = const + Σ coef · P[kl] summed in its terms' order.
        A T_ij without terms is a constant, so its product with Q[(i, j)] is the same for every box of a depth
        and is made once per (polynomial, depth); every box's ball is the one of the plain sum."""
        P, Q = self.P, self.Q
        fixed = self._fixed.get(id(tp))
        if fixed is None:
            fixed = self._fixed[id(tp)] = [const * Q[ij] if not terms and ij != (0, 0) else None
                                           for ij, const, terms in tp.plan]
        acc = None  # arb(0) + v = v exactly when v is the result of an arb operation at this precision
        for (ij, const, terms), f in zip(tp.plan, fixed):
            if f is not None:
                v = f
            else:
                t = const
                for c, kl in terms:
                    t = t + c * P[kl]
                if ij != (0, 0):
                    v = t * Q[ij]
                elif terms:
                    v = t
                else:
                    v = arb(0) + t  # an integer constant may have more bits than the precision: rounded as before
            acc = v if acc is None else acc + v
        return arb(0) if acc is None else acc

    def _signed_poly(self, c: int, sD: int, signs: tuple[tuple[int, int], ...]) -> _TaylorPoly:
        """s_D D − Σ mult_j s_j N_j over the sign-fixed numerators of class c (cached by sign pattern)."""
        key = (c, sD, signs)
        tp = self._g.get(key)
        if tp is None:
            acc: dict[tuple[int, int], int] = {}
            for a, b, v in self.plain.den:
                acc[(a, b)] = acc.get((a, b), 0) + sD * v
            mult = dict(self.plain.classes[c])
            for idx, s in signs:
                for a, b, v in self.plain.polys[idx]:
                    acc[(a, b)] = acc.get((a, b), 0) - s * mult[idx] * v
            tp = _TaylorPoly(tuple(sorted((a, b, v) for (a, b), v in acc.items() if v)))
            self._g[key] = tp
        return tp

    def decide(self, kx: int, ky: int, i: int, j: int, state: int = 0) -> tuple[int, int]:
        """(verdict, state) for the closed box (i, j) at depth (kx, ky), given facts ``state`` proved on an
        enclosing box. INSIDE: D ≠ 0 and the norm < 1 on the whole box, proved; OUTSIDE: D ≠ 0 and the
        norm > 1 on the whole box, proved; UNKNOWN otherwise. The returned state adds what was proved here."""
        self._setup(kx, ky, i, j)
        nc = self.nc
        sbits = (state >> nc) & 3
        if sbits == 0:
            D = self._enclose(self.den)
            if D.contains(self._zero):
                return UNKNOWN, state
            sbits = 1 if D > 0 else 2
            state |= sbits << nc
        sD = 1 if sbits == 1 else -1
        cache: dict[int, arb] = {}
        verdict = INSIDE
        zero = self._zero
        for c, members in enumerate(self.plain.classes):
            if state >> c & 1:
                continue  # proved < 1 on an enclosing box
            fixed = []
            u_hi = u_lo = zero
            loose = False  # some numerator of the class without a sign on the box
            for idx, mult in members:
                shift = nc + 2 * (idx + 1)
                b = (state >> shift) & 3
                if b == 0:
                    e = cache.get(idx)
                    if e is None:
                        e = cache[idx] = self._enclose(self.polys[idx])
                    if e.contains(zero):
                        loose = True
                        u_hi = u_hi + mult * e.abs_upper()
                        u_lo = u_lo + mult * e.abs_lower()
                        continue
                    b = 1 if e > 0 else 2
                    state |= b << shift
                fixed.append((idx, 1 if b == 1 else -1))
            # |D| − Σ_j |N_j| ∈ G(box) − Σ_unfixed |N_j|,  G = s_D D − Σ_fixed s_j N_j
            G = self._enclose(self._signed_poly(c, sD, tuple(fixed)))
            # G − 0 is G exactly (G's midpoint has at most the precision's bits), so with every sign fixed
            # the tests are made on G itself
            if (G - u_hi if loose else G) > 0:
                state |= 1 << c
                continue
            if (G - u_lo if loose else G) < 0:
                return OUTSIDE, state
            verdict = UNKNOWN
        return verdict, state

    def decide_chunk(self, kx: int, ky: int, cells: Sequence[tuple[int, int, int]]) -> list[tuple[int, int]]:
        old = ctx.prec
        ctx.prec = PREC
        try:
            return [self.decide(kx, ky, i, j, st) for i, j, st in cells]
        finally:
            ctx.prec = old


# worker-process state ------------------------------------------------------------------------------------

_WORKER: Evaluator | None = None


def _init_worker(plain: PlainFormula, window) -> None:
    global _WORKER
    _WORKER = Evaluator(plain, window)


def _worker_task(kx: int, ky: int, chunks: list[list[tuple[int, int, int]]]) -> list[list[tuple[int, int]]]:
    assert _WORKER is not None
    return [_WORKER.decide_chunk(kx, ky, cells) for cells in chunks]


# --------------------------------------------------------------------------------------------------------
# the search
# --------------------------------------------------------------------------------------------------------


def _frac(v) -> Fraction:
    if isinstance(v, float) or isinstance(v, bool):
        raise InputError(f"box bounds must be exact rationals, not {type(v).__name__}")
    if isinstance(v, fmpq):
        return Fraction(int(v.p), int(v.q))
    return Fraction(v)


def branch_and_bound(f: NormFormula, box: Box, *, min_width=Fraction(1, 2**12), max_seconds: float | None = 60.0,
                     workers: int = 1, target_undecided=None,
                     progress: Callable[[float], None] | None = None) -> BoxRegion:
    """Cover ``box`` = ((p0, p1), (q0, q1)) by certified inside / outside / undecided boxes for the norm
    formula ``f`` (exactly two free parameters, in the order of ``f.ring.params``).

    Guarantee (independent of every option): each inside box is a closed box on which D ≠ 0 and
    max_c Σ_j |N_cj| / |D| < 1 at every point (so the criterion ‖(1/m S_n)^L‖∞ < 1 holds on the whole box);
    each outside box is a closed box on which D ≠ 0 and the norm is > 1 at every point. Undecided boxes
    (longer side ≤ ``min_width``, or not reached) carry no claim.

    Stopping: when every box is decided or at the minimal width ("complete"); after a chunk at which the
    undecided area (including boxes not yet processed) is < ``target_undecided`` × area ("target"); or
    after ``max_seconds`` ("time", ``partial`` = True). Except for the time limit the result is a function
    of (f, box, min_width, target_undecided) alone — in particular independent of ``workers``.
    ``progress`` is called after each chunk with the decided fraction of the area (a float).
    """
    t_start = time.monotonic()
    plain = plain_formula(f)
    (x0, x1), (y0, y1) = box
    x0, x1, y0, y1 = map(_frac, (x0, x1, y0, y1))
    if not (x0 < x1 and y0 < y1):
        raise InputError(f"empty box {box}")
    min_width = _frac(min_width)
    if min_width <= 0:
        raise InputError("min_width must be positive")
    target = None if target_undecided is None else _frac(target_undecided)
    window = ((x0.numerator, x0.denominator, x1.numerator, x1.denominator),
              (y0.numerator, y0.denominator, y1.numerator, y1.denominator))
    wx, wy = x1 - x0, y1 - y0
    total = wx * wy

    # decided cells (kx, ky, i, j) by kind; exact areas
    inside: list[tuple[int, int, int, int]] = []
    outside: list[tuple[int, int, int, int]] = []
    undecided: list[tuple[int, int, int, int]] = []
    areas = {"in": Fraction(0), "out": Fraction(0), "und": Fraction(0)}
    kx = ky = 0
    current: list[tuple[int, int, int]] = [(0, 0, 0)]  # (i, j, state) at depth (kx, ky)
    evaluated = 0
    stopped = "complete"

    pool = None
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor  # here: a serial search loads no multiprocessing

        pool = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker, initargs=(plain, window))
        local = None
    else:
        local = Evaluator(plain, window)

    def cell_area(kx_, ky_):
        return total / (2 ** (kx_ + ky_))

    try:
        while current:
            side_x, side_y = wx / 2**kx, wy / 2**ky
            can_split = max(side_x, side_y) > min_width
            split_x = side_x >= side_y
            nkx, nky = (kx + 1, ky) if split_x else (kx, ky + 1)
            a_cur, a_next = cell_area(kx, ky), cell_area(nkx, nky)
            chunks = [current[s:s + CHUNK] for s in range(0, len(current), CHUNK)]
            nxt: list[tuple[int, int, int]] = []
            remaining = len(current)
            # with a pool: tasks of TASK_CHUNKS chunks, at most 2 per worker in flight; the stopping rules
            # are still checked chunk by chunk, in order, so the result does not depend on ``workers``
            tasks = [chunks[s:s + TASK_CHUNKS] for s in range(0, len(chunks), TASK_CHUNKS)]
            futures = deque()
            ready: deque = deque()
            submitted = 0

            def next_codes():
                nonlocal submitted
                if pool is None:
                    return local.decide_chunk(kx, ky, chunks[ci])
                if not ready:
                    while submitted < len(tasks) and len(futures) < 2 * workers:
                        futures.append(pool.submit(_worker_task, kx, ky, tasks[submitted]))
                        submitted += 1
                    ready.extend(futures.popleft().result())
                    while submitted < len(tasks) and len(futures) < 2 * workers:
                        futures.append(pool.submit(_worker_task, kx, ky, tasks[submitted]))
                        submitted += 1
                return ready.popleft()

            stop = False
            for ci, chunk in enumerate(chunks):
                codes = next_codes()
                evaluated += len(chunk)
                remaining -= len(chunk)
                n_in = n_out = n_und = 0
                for (i, j, _), (code, st) in zip(chunk, codes):
                    if code == INSIDE:
                        inside.append((kx, ky, i, j))
                        n_in += 1
                    elif code == OUTSIDE:
                        outside.append((kx, ky, i, j))
                        n_out += 1
                    elif not can_split:
                        undecided.append((kx, ky, i, j))
                        n_und += 1
                    elif split_x:
                        nxt.extend(((2 * i, j, st), (2 * i + 1, j, st)))
                    else:
                        nxt.extend(((i, 2 * j, st), (i, 2 * j + 1, st)))
                areas["in"] += n_in * a_cur
                areas["out"] += n_out * a_cur
                areas["und"] += n_und * a_cur
                pending = remaining * a_cur + len(nxt) * a_next + areas["und"]
                if progress is not None:
                    progress(float(1 - pending / total))
                if target is not None and pending < target * total and (remaining or nxt):
                    stopped, stop = "target", True
                elif max_seconds is not None and time.monotonic() - t_start > max_seconds and (remaining or nxt):
                    stopped, stop = "time", True
                if stop:
                    rest = [c for ch in chunks[ci + 1:] for c in ch]
                    undecided.extend((kx, ky, i, j) for i, j, _ in rest)
                    undecided.extend((nkx, nky, i, j) for i, j, _ in nxt)
                    areas["und"] += len(rest) * a_cur + len(nxt) * a_next
                    break
            for fu in futures:
                fu.cancel()
            if stop:
                break
            current, kx, ky = nxt, nkx, nky
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)

    reg = BoxRegion(params=tuple(f.ring.params), box=((x0, x1), (y0, y1)),
                    cells={"inside": inside, "outside": outside, "undecided": undecided},
                    inside_area=areas["in"], outside_area=areas["out"], undecided_area=areas["und"], total=total,
                    partial=stopped == "time", stopped=stopped, n=f.n, L=f.L, min_width=min_width,
                    boxes_evaluated=evaluated, seconds=time.monotonic() - t_start)
    assert reg.inside_area + reg.outside_area + reg.undecided_area == total
    return reg
