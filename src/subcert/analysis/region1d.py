"""Exact one-parameter regions of the norm criterion: {p : ‖(1/m S_n)^L‖∞(p) < 1} as open intervals.

Method (no enumeration of sign patterns): the real roots of every coefficient numerator N_j and of the
denominator D (the critical points) cut the window into open cells on which every sign is constant (read
off exactly at a rational sample point). On a cell, each residue-class sum is one rational function
Σ_j s_j N_j / (s_D D), and the class condition is G_c = s_D D − Σ_j s_j N_j > 0.

Most of the window is settled without its critical points: beyond Fujiwara's bound on all of them there
is one cell on each side; in between, a span [u, v] (rational ends) is settled at once when arb enclosures
of |D| and of every |N_j| over it (Taylor forms at the span's midpoint: the coefficients cancel heavily at
the points that matter, so Horner on a ball would be far too wide) prove every class below |D| (inside: no
pole, and the span's points inside) or one class above |D| (outside); else it is halved. Only a span left
open whose enclosures leave at most a few factors that may vanish on it has those factors' roots isolated;
it is cut at them into cells, decided as runs (all at once by the same enclosures, else halved down to
single cells). The number of cells is counted exactly (Sturm) all the same.

A single cell left open: enclosures of the remaining G_c over it, then over halves of it (widest first:
a different class may prove each piece outside); what stays open lies near a boundary point, and only the
classes open there have their roots isolated (on an unbounded cell: Descartes on the ray). The pieces
between those cuts are decided exactly at rational points. Every endpoint is a real algebraic number
(minimal polynomial and isolating interval). A cut point between two inside pieces is inside iff no class
polynomial still open there vanishes at it (an exact gcd with its minimal polynomial).

For a scheme: ``region_1d`` (one order), ``regions_1d`` (several, sharing the difference symbols) and
``norm_formula_for`` check that S_(n+1) exists and L >= 1, then build the formula; `subcert region` without
--box imports this module, not the 2-D engines of analysis.region.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from flint import arb, arb_poly, fmpq, fmpq_poly, fmpz_poly

from ..errors import InputError
from ..exact.algebraic import RealAlgebraic, count_real_roots, eval_q, irreducible_real_roots, real_roots
from ..exact.algebraic import sign as _sign
from ..exact.laurent import Laurent
from ..exact.ratfunc import to_fmpq
from ..scheme.model import Scheme
from . import differences as D
from .norms import NormFormula, Terms, common_denominator, integer_form, integer_terms, norm_formula


@dataclass
class Interval:
    """An open interval (lower, upper); None means unbounded; ``edge_*`` marks a window edge."""

    lower: RealAlgebraic | None
    upper: RealAlgebraic | None
    edge_lower: bool = False
    edge_upper: bool = False

    def contains_rational(self, q: fmpq) -> bool:
        return ((self.lower is None or self.lower.cmp_rational(q) < 0)
                and (self.upper is None or self.upper.cmp_rational(q) > 0))


@dataclass
class Region1D:
    """The exact criterion region on a window: a sorted list of disjoint maximal open intervals."""

    param: str
    n: int
    L: int
    window: tuple[fmpq | None, fmpq | None]
    intervals: list[Interval] = field(default_factory=list)
    poles: list[RealAlgebraic] = field(default_factory=list)
    cells: int = 0

    def contains(self, q) -> bool:
        q = fmpq(q)
        return any(iv.contains_rational(q) for iv in self.intervals)


class _Formula:
    """The norm formula as integer polynomials in the one free parameter."""

    def __init__(self, f: NormFormula):
        form = integer_form(f, 1)
        self.param = form.params[0]
        self.D = _fmpz_poly(form.den)
        distinct = [_fmpz_poly(t) for t in form.numerators]
        self.classes = [[distinct[i] for i in row] for row in form.classes]
        # the same polynomials as arb polynomials, for cheap rigorous enclosures over a cell; each distinct
        # numerator once (the classes index into them)
        self.D_arb = arb_poly(self.D)
        self.distinct_arb = [arb_poly(nj) for nj in distinct]
        self.class_rows = [tuple(row) for row in form.classes]
        # and over Q, for the exact signs at sample points (eval_q would convert them at every call)
        self.D_q = fmpq_poly(self.D)
        self.distinct_q = [fmpq_poly(nj) for nj in distinct]
        self.witness = -1  # the last class found above |D| on a whole piece

    def quick_decision(self, lo: fmpq, hi: fmpq, classes: list[int] | None = None,
                       at: tuple[arb_poly, arb] | None = None) -> tuple[bool | None, list[int]]:
        """From enclosures of |D| and every |N_j| over [lo, hi]: (True, []) if every class sum is < |D| on it,
        (False, []) if one class sum is > |D| on it, else (None, the classes not proved below |D|).
        Sign changes of the N_j inside [lo, hi] do not matter (the bounds are on |N_j|). With ``classes``,
        only those are looked at: the others must be known to be below |D| on [lo, hi] already. ``at``: the
        Taylor point of [lo, hi] (``_taylor_point(_cell_enclosure(lo, hi))``) when the caller has made it."""
        classes = list(range(len(self.class_rows))) if classes is None else classes
        at = _taylor_point(_cell_enclosure(lo, hi)) if at is None else at
        d = self.D_arb(at[0])(at[1])
        if d.contains(0):
            return None, classes
        d_lo, d_hi = abs(d).lower(), abs(d).upper()
        # one enclosure per distinct numerator, on demand: upper and lower bounds of |N_j|
        bounds: dict[int, tuple[arb, arb]] = {}

        def sums(c: int) -> tuple[arb, arb]:
            hi_s = lo_s = _ZERO
            for i in self.class_rows[c]:
                if i not in bounds:
                    v = self.distinct_arb[i](at[0])(at[1])
                    a = abs(v)
                    bounds[i] = (a.upper(), _ZERO if v.contains(0) else a.lower())
                hi_s += bounds[i][0]
                lo_s += bounds[i][1]
            return hi_s, lo_s

        # the class that last proved a piece outside is tried first (neighbouring pieces share it)
        if self.witness in classes and sums(self.witness)[1] > d_hi:
            return False, []
        open_classes = []
        for c in classes:
            hi_s, lo_s = sums(c)
            if lo_s > d_hi:
                self.witness = c
                return False, []
            if not hi_s < d_lo:
                open_classes.append(c)
        return (True, []) if not open_classes else (None, open_classes)


_ZERO = arb(0)
_UNIT = arb(0, 1)  # the ball [-1, 1]


def _centered(p: arb_poly, ball: arb) -> arb:
    """A ball containing p(y) for every y in ``ball``: the Taylor form at the ball's midpoint (p(m + h) expanded
    in h, then evaluated at h in [-r, r]), far tighter than Horner on the ball when the coefficients of p
    cancel at the point."""
    shift, h = _taylor_point(ball)
    return p(shift)(h)


def _taylor_point(ball: arb) -> tuple[arb_poly, arb]:
    """(m + h as a polynomial in h, the ball [-r, r]) for the ball m ± r: ``p(shift)(h)`` is ``_centered(p, ball)``
    (the same operations), with the two built once for the many polynomials enclosed over one ball."""
    return arb_poly([ball.mid(), 1]), _UNIT * ball.rad()


def integer_poly(poly) -> fmpz_poly:
    """d·poly (a one-parameter polynomial free of z, d the lcm of its coefficient denominators) as an integer
    polynomial in the parameter: the same roots and signs."""
    return _fmpz_poly(integer_terms(poly, common_denominator([poly])))


def _fmpz_poly(terms: Terms) -> fmpz_poly:
    coeffs = {e[0]: c for e, c in terms}
    return fmpz_poly([coeffs.get(i, 0) for i in range(max(coeffs) + 1)]) if coeffs else fmpz_poly([])


def _factor_key(f: fmpz_poly) -> str:
    return str(f if f.leading_coefficient() > 0 else -f)


def _cell_enclosure(lo: fmpq, hi: fmpq) -> arb:
    return arb(lo).union(arb(hi))


class Differences:
    """The difference symbols a^(n) of one scheme, each made from the highest one below it made already
    (a^(n) = (m z / σ_m(z))^(n−j) a^(j): the same exact symbol as from a(z) itself), and the multiplicity of
    σ_m in a(z), found once: what the norm formulas of several orders share."""

    def __init__(self, scheme: Scheme):
        self.scheme = scheme
        self._symbols: dict[int, Laurent] = {0: scheme.symbol}
        self._k: int | None = None

    def sigma_multiplicity(self) -> int:
        """k with σ_m^k ‖ a(z) generically."""
        if self._k is None:
            s = self.scheme
            self._k = D.sigma_multiplicity(D.cyclotomic_multiplicities(s.symbol, s.arity))
        return self._k

    def symbol(self, n: int) -> Laurent:
        """a^(n)(z) (DomainError when σ_m^n does not divide a(z))."""
        if n not in self._symbols:
            j = max(i for i in self._symbols if i < n)
            self._symbols[n] = D.difference_symbol(self._symbols[j], self.scheme.arity, n - j)
        return self._symbols[n]


def norm_formula_for(scheme: Scheme, n: int, L: int, differences: Differences | None = None) -> NormFormula:
    """The exact norm formula of (1/m S_(n+1))^L, after checking that S_(n+1) exists and L >= 1 (the formula of
    analyze.difference_norms for that L, without those of the smaller L). ``differences``: shared with the other
    orders of the same scheme (default: made for this call)."""
    if isinstance(L, bool) or not isinstance(L, int) or L < 1:
        raise InputError(f"L must be an integer of at least 1, got {L!r}", key="--L")
    d = Differences(scheme) if differences is None else differences
    _check_smoothness(scheme, n, d)
    m = scheme.arity
    b = d.symbol(n + 1).scale(fmpq(1, m))
    return norm_formula(D.iterated_symbols(b, m, L)[-1], n + 1, L, m)


def _check_smoothness(scheme: Scheme, n: int, d: Differences) -> None:
    if n < 0:
        raise InputError("--smoothness must be at least 0", key="--smoothness")
    k = d.sigma_multiplicity()
    if k < n + 1:
        raise InputError(f"C^{n} needs sigma_{scheme.arity}(z)^{n + 1} | a(z), but sigma_{scheme.arity}^{k} is the "
                         f"highest power dividing a(z) (generically); use --smoothness {max(k - 1, 0)} or less")


def region_1d(scheme: Scheme, n: int, L: int, window) -> tuple[Region1D, NormFormula]:
    """The exact region {p in window : ‖(1/m S_(n+1))^L‖∞ < 1} of a one-parameter family, with its formula."""
    f = norm_formula_for(scheme, n, L)
    return criterion_region(f, window), f


def regions_1d(scheme: Scheme, orders, L: int, window):
    """(n, region, formula) for each order n in turn, as ``region_1d`` gives them, lazily (an error at one order
    comes after the results of the orders before it), the difference symbols shared between the orders."""
    d = Differences(scheme)
    for n in orders:
        f = norm_formula_for(scheme, n, L, d)
        yield n, criterion_region(f, window), f


def criterion_region(formula: NormFormula, window: tuple[fmpq | None, fmpq | None] = (None, None)) -> Region1D:
    """The exact set {p in window : the norm formula < 1, D(p) != 0} as maximal open intervals.

    Guarantee: every interval endpoint is exact (a real algebraic number or a window edge); a rational
    point lies in the returned set iff the exact norm there is < 1 (and it is not a pole).
    """
    F = _Formula(formula)
    lo_w, hi_w = (None if window[0] is None else to_fmpq(window[0]), None if window[1] is None else to_fmpq(window[1]))
    if lo_w is not None and hi_w is not None and not lo_w < hi_w:
        raise InputError(f"empty window [{lo_w}, {hi_w}]")

    # 1. critical points: real roots of the irreducible factors of every N_j and of D
    factors: dict[str, fmpz_poly] = {}
    pole_keys: set[str] = set()
    for p, is_den in [(F.D, True)] + [(nj, False) for c in F.classes for nj in c]:
        if p.degree() <= 0:
            continue
        for f, _ in p.factor()[1]:
            key = _factor_key(f)
            factors.setdefault(key, f)
            if is_den:
                pole_keys.add(key)
    # the cells are counted exactly (Sturm); only the poles and the roots near points that enclosures do not
    # settle are isolated
    count = 1 + sum(count_real_roots(f, lo_w, hi_w) for f in factors.values())
    crit = _Critical(factors)
    poles = [r for key in pole_keys for r in crit.roots(key) if _in_open_window(r, lo_w, hi_w)]
    poles = [r for r, _ in _sorted_roots([(r, True) for r in poles])]

    # 2. decide the window: beyond a bound on every critical point, one cell on each side; between, halves
    # of the bounded part settled at once by enclosures, down to runs of cells between few critical points
    B = _root_bound(factors.values())
    ends: list[RealAlgebraic | None] = [None if lo_w is None else RealAlgebraic.rational(lo_w)]
    if lo_w is None and (hi_w is None or -B < hi_w):
        ends.append(RealAlgebraic.rational(-B))
    if hi_w is None and (lo_w is None or B > lo_w):
        ends.append(RealAlgebraic.rational(B))
    ends.append(None if hi_w is None else RealAlgebraic.rational(hi_w))
    # each piece carries the class polynomials still open on its cell: at the piece's right end r the norm
    # is < 1 iff none of them vanishes at r (continuity; the other classes are proved below 1 up to r)
    pieces: list[tuple[RealAlgebraic | None, RealAlgebraic | None, bool, list]] = []
    for a, b in zip(ends[:-1], ends[1:]):
        if a is None or b is None:
            pieces.extend(_decide_cell(F, a, b))  # no critical point beyond the bound
        else:
            pieces.extend(_decide_span(F, crit, a, b, None, list(crit.factors), 0))
    # 3. merge adjacent inside pieces through a common point that is itself inside (and not a pole)
    region = Region1D(F.param, formula.n, formula.L, (lo_w, hi_w), poles=poles, cells=count)
    pole_set = poles
    cur, cur_open = None, []
    for a, b, inside, open_g in pieces:
        if not inside:
            if cur is not None:
                region.intervals.append(cur)
                cur = None
            continue
        if cur is not None and cur.upper is not None and a is not None and cur.upper == a \
                and not any(p == a for p in pole_set) and not any(_vanishes_at(g, a) for g in cur_open):
            cur.upper, cur_open = b, open_g
            continue
        if cur is not None:
            region.intervals.append(cur)
        cur, cur_open = Interval(a, b), open_g
    if cur is not None:
        region.intervals.append(cur)
    for iv in region.intervals:
        iv.edge_lower = iv.lower is not None and lo_w is not None and iv.lower.is_rational() and iv.lower.lo == lo_w
        iv.edge_upper = iv.upper is not None and hi_w is not None and iv.upper.is_rational() and iv.upper.lo == hi_w
    return region


def _sorted_roots(crit: list[tuple[RealAlgebraic, bool]]) -> list[tuple[RealAlgebraic, bool]]:
    """Sorted by the root: by the isolating intervals' lower ends when these are pairwise disjoint (the order
    is then that of the roots, and no comparison refines them), else by exact comparisons."""
    crit = sorted(crit, key=lambda x: x[0].lo)
    if any(not x[0].hi < y[0].lo for x, y in zip(crit, crit[1:])):
        crit.sort(key=lambda x: x[0])
    return crit


def _root_bound(polys) -> fmpq:
    """An integer B with |r| < B for every complex root r of every polynomial: Fujiwara's bound
    2 max_i |c_(d-i)/c_d|^(1/i) (with c_0/2 for i = d), its arb enclosure rounded up, plus one."""
    B = arb(1)
    for f in polys:
        c = f.coeffs()
        d = len(c) - 1
        for i in range(1, d + 1):
            if c[d - i] != 0:
                ratio = arb(fmpq(abs(c[d - i]), abs(c[d]) * (2 if i == d else 1)))
                B = max(B, 2 * ratio ** (arb(1) / i), key=lambda x: x.upper())
    return fmpq(int(B.upper().ceil().unique_fmpz()) + 1)


class _Critical:
    """The irreducible factors of the N_j and of D, their real roots isolated on demand (once each)."""

    def __init__(self, factors: dict[str, fmpz_poly]):
        self.factors = list(factors)
        self.polys = factors
        self.arb = {k: arb_poly(f) for k, f in factors.items()}
        self._roots: dict[str, list[RealAlgebraic]] = {}

    def roots(self, key: str) -> list[RealAlgebraic]:
        if key not in self._roots:
            self._roots[key] = irreducible_real_roots(self.polys[key])
        return self._roots[key]


_FEW_FACTORS = 4  # a span whose critical points come from at most this many factors is cut into its cells
_MAX_HALVINGS = 48
_FILTER_EVERY = 8


def _decide_span(F: _Formula, crit: _Critical, u: RealAlgebraic, v: RealAlgebraic, classes: list[int] | None,
                 keys: list[str], depth: int) -> list[tuple]:
    """Pieces covering the open span (u, v) between rational points u < v: at once when enclosures over [u, v]
    settle it (every class below |D|: inside, no pole; one class above |D|: outside), else its halves; a
    span with critical points of few factors only (``keys``: the factors that may vanish on it) is cut at
    them into cells, decided as runs. ``classes``: those not yet proved below |D| on [u, v] (None: all)."""
    shift, h = _taylor_point(_cell_enclosure(u.lo, v.hi))  # made once: the enclosures and the filter share it
    quick, still = F.quick_decision(u.lo, v.hi, classes, (shift, h))
    if quick is not None:
        return [(u, v, quick, [])]
    if depth % _FILTER_EVERY == 0 or len(keys) <= _FEW_FACTORS:
        # (every few halvings only: the factors that may vanish on the parent span are a valid superset)
        keys = [k for k in keys if crit.arb[k](shift)(h).contains(0)]  # the others keep their sign here
    if len(keys) > _FEW_FACTORS and depth < _MAX_HALVINGS:
        m = RealAlgebraic.rational((u.lo + v.lo) / 2)
        return (_decide_span(F, crit, u, m, still, keys, depth + 1)
                + _decide_span(F, crit, m, v, still, keys, depth + 1))
    inner = [(r, True) for k in keys for r in crit.roots(k) if r.cmp_rational(u.lo) > 0 and r.cmp_rational(v.lo) < 0]
    bounds = [u] + [r for r, _ in _sorted_roots(inner)] + [v]
    return _decide_run(F, bounds, 0, len(bounds) - 1, still)


def _in_open_window(r: RealAlgebraic, lo, hi) -> bool:
    return (lo is None or r.cmp_rational(lo) > 0) and (hi is None or r.cmp_rational(hi) < 0)


def _sample(a: RealAlgebraic | None, b: RealAlgebraic | None) -> fmpq:
    """A rational strictly inside (a, b), a < b. Between two isolating intervals: the intervals are refined
    exactly as ``a.rational_between(b)`` refines them (until a.hi < b.lo), then their gap's midpoint is taken,
    a rational in (a.hi, b.lo) like the simplest one but without the continued-fraction search (which of them
    it is cannot matter: every sign read at the sample is constant on the cell)."""
    if a is None and b is None:
        return fmpq(0)
    if a is None:
        return b.lo - 1
    if b is None:
        return a.hi + 1
    if a.is_rational() and b.is_rational():
        return (a.lo + b.lo) / 2
    while not a.hi < b.lo:
        a.refine()
        b.refine()
    return (a.hi + b.lo) / 2


def _class_polys(F: _Formula, q: fmpq, which: list[int] | None = None) -> list[fmpz_poly]:
    """G_c = s_D D − Σ_j s_j N_j for each class (or the classes in ``which``), signs read exactly at q."""
    sD = _sign(F.D_q(q))
    signs: dict[int, int] = {}  # sign of each distinct numerator at q, read once
    out = []
    for c in (range(len(F.classes)) if which is None else which):
        g = F.D * sD
        for nj, i in zip(F.classes[c], F.class_rows[c]):
            if i not in signs:
                signs[i] = _sign(F.distinct_q[i](q))
            if signs[i]:
                g = g - nj * signs[i]
        out.append(g)
    return out


def _decide_run(F: _Formula, bounds: list, i: int, k: int, classes: list[int] | None = None) -> list[tuple]:
    """Pieces covering the cells between the bounded ends bounds[i] < bounds[k]: the whole run at once when
    enclosures over [bounds[i], bounds[k]] settle it (every class below |D|: inside, with no pole and every
    critical point in it inside; one class above |D|: outside), else each half in turn, down to single cells.
    ``classes``: the classes not yet proved below |D| on the run (None: all)."""
    if k - i == 1:
        return _decide_cell(F, bounds[i], bounds[k], classes)
    quick, still = F.quick_decision(bounds[i].lo, bounds[k].hi, classes)
    if quick is not None:
        return [(bounds[i], bounds[k], quick, [])]
    mid = (i + k) // 2
    return _decide_run(F, bounds, i, mid, still) + _decide_run(F, bounds, mid, k, still)


_HALVING_BUDGET = 64  # enclosures of the class polynomials on halves of one cell before roots are isolated


def _halves(G: list[arb_poly], lo: fmpq, hi: fmpq, budget: int) -> list[tuple]:
    """[lo, hi] cut by halving (widest pieces first) into pieces (status, open): status True when every
    polynomial of G is > 0 on the piece, False when one of them is < 0 there (enclosures), None when
    ``budget`` enclosures did not settle it, with ``open`` the indices into G not proved > 0 on it.
    (Outside needs no single class above 1 on the whole cell: a different class may witness each piece.)"""
    queue, out = [(lo, hi, list(range(len(G))))], []
    while queue and budget > 0:
        budget -= 1
        x, y, idx = queue.pop(0)
        shift, h = _taylor_point(_cell_enclosure(x, y))
        still = []
        for i in idx:
            v = G[i](shift)(h)
            if v < 0:
                out.append((False, []))
                break
            if not v > 0:
                still.append(i)
        else:
            if not still:
                out.append((True, []))
            else:
                mid = (x + y) / 2
                queue += [(x, mid, still), (mid, y, still)]
    return out + [(None, idx) for _, _, idx in queue]


def _decide_cell(F: _Formula, a, b, classes: list[int] | None = None) -> list[tuple]:
    """[(lo, hi, inside, open classes)] covering the open cell (a, b), on which every N_j and D has constant
    sign; ``classes``: those not yet proved below |D| on the closed cell (None: all)."""
    q = _sample(a, b)
    which = at = None
    if a is not None and b is not None:
        # cheapest first: enclosures of |D| and of every |N_j| over the cell; only the classes this leaves open
        # are built as polynomials (classes proved below 1 on the whole cell need no further look)
        at = _taylor_point(_cell_enclosure(a.lo, b.hi))  # the cell's Taylor point, for every enclosure below
        quick, which = F.quick_decision(a.lo, b.hi, classes, at)
        if quick is not None:
            return [(a, b, quick, [])]
    G = _class_polys(F, q, which)
    if any(g.is_zero() for g in G):
        return [(a, b, False, [])]  # a class sum equal to |D| all over the cell: the norm is 1 there, not < 1
    # rigorous enclosures over the cell first (bounded cells only)
    if at is not None:
        shift, h = at
        undecided = []
        for g in G:
            v = arb_poly(g)(shift)(h)  # _eval_arb(g, ball), the Taylor point built once
            if v < 0:
                return [(a, b, False, [])]
            if not v > 0:
                undecided.append(g)
        if not undecided:
            return [(a, b, True, [])]
        # the class polynomials have no pole: halves of the cell settle it, or leave small pieces near its
        # boundary points; only the classes open on those can vanish in the cell where it matters (a root
        # elsewhere lies where the cell is settled: inside none, outside it only splits an outside piece)
        pieces = _halves([arb_poly(g) for g in undecided], a.lo, b.hi, _HALVING_BUDGET)
        status = {st for st, _ in pieces}
        if len(status) == 1 and None not in status:
            return [(a, b, status.pop(), [])]
        if None in status:
            keep = sorted({i for st, idx in pieces if st is None for i in idx})
            undecided = [undecided[i] for i in keep]
    else:
        # an unbounded cell: a class polynomial without a root there (Descartes on the ray) keeps its sign at q
        undecided = []
        for g in G:
            if _ray_variations(g, a, b) > 0:
                undecided.append(g)
            elif eval_q(g, q) < 0:
                return [(a, b, False, [])]
        if not undecided:
            return [(a, b, True, [])]
    if a is not None and b is not None:
        # a class whose polynomial keeps one sign on every eighth of the cell has no root there
        still = []
        for g in undecided:
            s = _sign_on(g, a.lo, b.hi)
            if s < 0:
                return [(a, b, False, [])]
            if s == 0 and _descartes_bound(g, a.lo, b.hi) > 0:
                still.append(g)  # (no sign variation: no root in the cell, and g > 0 at the sample decides it)
            elif s == 0 and eval_q(g, q) < 0:
                return [(a, b, False, [])]
        undecided = still
        if not undecided:
            return [(a, b, True, [])]
    cuts: list[RealAlgebraic] = []
    for g in undecided:
        if g.degree() <= 0:
            continue
        for r in real_roots(g):
            if (a is None or r > a) and (b is None or r < b):
                if not any(r == c for c in cuts):
                    cuts.append(r)
    cuts.sort()
    bounds = [a] + cuts + [b]
    out = []
    for x, y in zip(bounds[:-1], bounds[1:]):
        s = _sample(x, y)
        inside = all(eval_q(g, s) > 0 for g in G)
        if out and out[-1][2] == inside and inside is False:
            out[-1] = (out[-1][0], y, False, [])
        else:
            out.append((x, y, inside, undecided))
    return out


def _sign_on(g: fmpz_poly, lo: fmpq, hi: fmpq, pieces: int = 8) -> int:
    """+1 or −1 if g keeps that sign on all of [lo, hi] (proved by arb enclosures of g on ``pieces`` equal
    sub-intervals), 0 when that does not settle it."""
    ga = arb_poly(g)
    step = (hi - lo) / pieces
    sign = 0
    for k in range(pieces):
        v = _centered(ga, _cell_enclosure(lo + k * step, lo + (k + 1) * step))
        s = 1 if v > 0 else -1 if v < 0 else 0
        if s == 0 or (sign and s != sign):
            return 0
        sign = s
    return sign


def _descartes_bound(g: fmpz_poly, lo: fmpq, hi: fmpq) -> int:
    """An upper bound (Descartes' rule of signs after the Möbius map x -> (lo + hi x)/(1 + x)) on the number
    of roots of g in the open interval (lo, hi), exact; 0 proves that g has no root there."""
    d = g.degree()
    if d <= 0:
        return 0
    # (1 + x)^d g((lo + hi x)/(1 + x)) = x^d R(1 + 1/x) with h(y) = g(lo + (hi - lo) y) and R(y) = y^d h(1/y):
    # reverse, shift by 1, reverse (the same polynomial as the sum of c_k (lo + hi x)^k (1 + x)^(d - k))
    h = fmpq_poly(g)(fmpq_poly([lo, hi - lo]))
    rev = fmpq_poly(list(reversed(h.coeffs())))
    shifted = rev(fmpq_poly([1, 1]))
    cs = shifted.coeffs() + [fmpq(0)] * (d + 1 - len(shifted.coeffs()))
    total = cs[::-1]
    signs = [x > 0 for x in total if x != 0]
    return sum(1 for u, v in zip(signs, signs[1:]) if u != v)


def _ray_variations(g: fmpz_poly, a: RealAlgebraic | None, b: RealAlgebraic | None) -> int:
    """An upper bound (Descartes' rule of signs) on the number of roots of g on the ray (a, +inf) (b None) or
    (-inf, b) (a None), exact; 0 proves that g has no root there. The whole line (both None): the degree."""
    if a is None and b is None:
        return g.degree()
    # roots x of g on the ray are roots t > 0 of g(a.lo + t), or of g(b.hi - t)
    shift = fmpq_poly([a.lo, 1]) if b is None else fmpq_poly([b.hi, -1])
    signs = [x > 0 for x in fmpq_poly(g)(shift).coeffs() if x != 0]
    return sum(1 for u, v in zip(signs, signs[1:]) if u != v)


def _vanishes_at(g: fmpz_poly, r: RealAlgebraic) -> bool:
    """g(r) == 0, exactly: a rational evaluation, or a common factor with r's irreducible polynomial."""
    if r.is_rational():
        return eval_q(g, r.lo) == 0
    return g.gcd(r.poly).degree() > 0


def _eval_arb(p: fmpz_poly, x: arb) -> arb:
    """A ball containing p(y) for every y in the ball x."""
    return _centered(arb_poly(p), x)
