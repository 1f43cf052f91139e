"""Exact two-parameter criterion regions by cylindrical algebraic decomposition (CAD) in the plane.

For a norm formula with exactly two free parameters (x, y) = ``f.ring.params`` and a closed box
W = [x0, x1] × [y0, y1] with rational corners, the criterion region is

    R = {(x, y) in W : D(x, y) != 0 and max_c Σ_j |N_cj(x, y)| / |D(x, y)| < 1}.

``exact_region`` decomposes W into finitely many cells (points, arcs, open 2-cells) on each of which the
truth value of "(x, y) ∈ R" is constant, and decides that truth value exactly on every cell it can.

Notation. For a class c write phi_c = Σ_j |N_cj| − |D| (continuous), R_c = {D != 0, phi_c < 0} and
R = ∩_c R_c. For a sign vector σ of (D, N_c1, N_c2, ...) put G_c^σ = σ_D D − Σ_j σ_j N_cj. At a point q with
D(q) != 0 and σ *compatible* with q (σ_j = sign N_cj(q) wherever N_cj(q) != 0), G_c^σ(q) = −phi_c(q): a zero
N_cj(q) makes its term vanish whatever σ_j is.

Method (projection = "reduced", the default).

1. Stage 1, one small decomposition per class. G_c depends only on the signs of D and of the numerators of
   class c, so for each class a cylindrical decomposition of {D, N_c1, N_c2, ..., window lines} alone is built
   (resultants only between polynomials that appear together in one max-term) and the sign vector σ of every
   one of its open 2-cells (sectors) is read exactly at a rational sample; Σ_c = these σ. The union of the
   open 2-cells of a decomposition is dense in the box, so every sign vector that holds on an open subset of
   the box is in Σ_c.
2. Stage 2, the final basis B = the irreducible factors over Z (fmpz_mpoly.factor, de-duplicated) of D and of
   every G_c^σ (c a class, σ in Σ_c), and the window lines — not the numerators. Factors with no real zero in
   the closed box are dropped (an exact test, ``_Cache.zero_free``: none on the four edges and none over the
   rational roots of lc_y·disc_y and between them; an irrational root keeps the factor). The decomposition of
   B uses the reduced McCallum projection of Brown (2001, "Improved projection for cylindrical algebraic
   decomposition", J. Symbolic Comput. 32): leading coefficients, discriminants and pairwise resultants in
   y. In the plane this projection is complete without a well-orientedness check: every member of B of
   positive y-degree is irreducible over Q hence primitive in y, so it is never nullified (p(α, y) ≡ 0 would
   make x − α divide every coefficient), and McCallum's delineability theorem (1988) then needs only that
   lc_y, disc_y and the pairwise resultants have no root in a column; distinct irreducible factors have
   nonzero discriminants and resultants, which is checked (ArithmeticError otherwise). A pairwise resultant
   is needed only where the two zero sets can meet: the decomposition is of the box, every factor's real
   y-roots are continuous and distinct over a column (its own lc_y and disc_y have no root there) and none
   crosses y0 or y1 (the window lines' resultants are in the projection), so two factors whose zero sets do
   not meet in the closed box keep the order of their sections over every column. For pairs whose resultant
   has degree bound >= SEPARATE_FROM (off by default) this is tested by rigorous arb enclosures of both zero
   sets on a 64 x 64 grid (natural and mean-value interval forms; ``_Cache.zero_cells``): if no cell of one
   touches a cell of the other, the resultant is skipped. Every cell of such a decomposition is connected
   and sign-invariant for its basis; the numerators need not be sign-invariant.
   B is not decomposed as a whole (its pairwise resultants grow with the square of its size: 136,000 at
   L = 3, C^0, unit window). Instead, for each class c, the decomposition of B_c = the factors of D and of
   the G_c^σ (σ in Σ_c) with the window lines (resultants only within B_c) is built and decided for class c
   alone (step 4 with the one class; Lemmas 1 and 2 hold for one class with B_c in place of B). It gives
   X_c, its critical values, and Bd_c, the members of B_c that carry a boundary arc of R_c: an interior
   arc of some column whose truth value for c differs from that of one of its two adjacent sectors.
3. Stage 3, the final decomposition: the basis B' = the factors of D, every Bd_c and the window lines, by
   the same projection, and its critical values joined with every X_c (built by merging groups of classes
   two by two, "Merges" below, which proves the same for each merge). Its cells over the open columns are
   sign-invariant for B' (not for all of B) and truth-invariant by Lemma 3; the stacks over rational
   critical values are cut at the zeros of every member of B (so Lemma 1 applies to them).

Lemma 1 (truth-invariance). Let C be a connected subset of the box on which every member of B is
sign-invariant and D != 0. Then each phi_c has one sign on C (hence "∈ R" has one truth value on C).
Proof. Z = {q ∈ C : phi_c(q) = 0} is closed in C. It is open in C: let q* ∈ Z be a limit of points q_n ∈ C − Z.
Near each q_n pick a point p_n of an open 2-cell of stage 1, so close to q_n that the signs of the N_cj that
are nonzero at q_n (or at q*) agree at p_n; passing to a subsequence, all p_n have one sign vector σ ∈ Σ_c,
compatible with every q_n and with q*. So G_c^σ(q_n) = −phi_c(q_n) != 0 and G_c^σ(q*) = −phi_c(q*) = 0. But the
factors of G_c^σ that have a zero in the box are members of B, sign-invariant on C: G_c^σ vanishes either
everywhere or nowhere on C, a contradiction. C being connected, Z = ∅ or Z = C; phi_c is continuous (D != 0), so
its sign is constant on C. If instead D ≡ 0 on C (D's factors are in B), no point of C is in R.
Lemma 2 (which classes can change across an arc). Let A be an arc of g ∈ B between two sectors of one column,
g no factor of D, and c a class such that g divides no G_c^σ (σ ∈ Σ_c). Then phi_c != 0 on A, so (A ∪ the two
sectors being connected, Lemma 1's argument) class c has the same truth value on both sectors and on A.
Proof: if phi_c(q) = 0 at q ∈ A, the argument of Lemma 1 gives a σ ∈ Σ_c with G_c^σ(q) = 0, so a factor
h ∈ B of G_c^σ vanishes at q, hence on all of A (sign-invariance), and an irreducible h vanishing on an arc
of g is g.

Lemma 3 (the final columns). Let (a, b) be a column of the final decomposition and c a class. Since X_c is
among the final critical values, (a, b) lies in one column of the decomposition of B_c, whose sections over
(a, b) are the k-th real roots in y of members of B_c, ordered and disjoint over (a, b). Call such a section a
boundary section if its polynomial is in Bd_c. Between two consecutive boundary sections (or a boundary
section and a window edge) the cells of B_c's decomposition are sectors and non-boundary arcs, and across a
non-boundary arc the truth value for c does not change (its arc and both sectors have one value): so R_c has
one truth value on that whole open band. Every boundary section is a section of the final decomposition (its
polynomial is in B'), and distinct final sections do not meet over (a, b). Hence a final sector lies in one
band; a final arc is a boundary section (one truth value, its own) or lies in one band. So every final cell
over (a, b) is truth-invariant for every class, hence for R; and crossing a final arc of a polynomial g, the
truth value for c can change only if g is in Bd_c or divides D (otherwise both adjacent sectors lie in one
band), and an arc of g not in Bd_c between two sectors inside R_c is inside R_c.

4. Deciding. Open 2-cells: the bottom sector of a column is evaluated for every class at a rational sample,
   exactly; going up, only the classes whose G_c has the crossed arc's polynomial as a factor (in the final
   decomposition: whose Bd_c has it, Lemma 3) are evaluated again (all of them after an arc of a factor of
   D), the others are carried over (Lemma 2). Arcs: an arc
   with an outside sector on one side is outside (where D != 0 the norm is continuous, so norm >= 1 on the
   sector gives norm >= 1 on the arc; where D = 0 the arc is not in R); an arc of a factor of D is outside; the
   others are evaluated at (rational x, real algebraic y), exactly, for the classes of Lemmas 2, 3 only (the sign
   of an integer polynomial at a real algebraic number: an arb enclosure over a narrowed isolating interval,
   an exact gcd test for zero when that does not settle it, then exact bisection until the enclosure
   excludes 0). Cells over a rational critical x (the window edges included): the whole stack is computed and
   every point and segment decided for every class (Lemma 1 applies to its segments). Cells over an irrational
   critical x (vertical segments of measure zero, no rational point on them) are not decided; they are listed
   (``undecided_lines``).

Method (projection = "full", the earlier algorithm, kept as an independent check). Stage 1 decomposes all
of D and the N_cj at once (all pairwise resultants); stage 2 decomposes D, every N_cj, the G_c of every
stage-1 sector and the window, so every final cell is sign-invariant for D and all N_cj as well, and every cell
is decided for every class. Both give the same region (tests/test_region2d_exact.py compares them point by
point); "reduced" needs far fewer polynomials, resultants and cells.

Equational constraints: the criterion is a conjunction of strict inequalities, so there are none to exploit.

Nothing rests on a float: real roots come from ``exact.algebraic.real_roots`` (arb isolation confirmed by
exact sign changes), comparisons refine isolating intervals exactly, and every decision is an exact sign.
Floats appear only in ``as_dict`` for display.

Merges (stage 3 in practice). Decomposing B' = D, ⋃ Bd_c and the window at once still needs the pairwise
resultants of every member of ⋃ Bd_c (hundreds at L = 3). So the classes are grouped: a group S of classes
has a decomposition on whose open-column cells R_S = ∩_{c in S} R_c is truth-invariant, its critical values
X_S and its boundary set Bd_S (as for one class: the polynomials with an interior arc whose truth value for
R_S differs from an adjacent sector's). Two groups S, T are merged into the decomposition of D, Bd_S ∪ Bd_T
and the window with X_S ∪ X_T among its critical values; Lemma 3 holds with R_S, Bd_S, X_S in place of R_c,
Bd_c, X_c (its proof uses only that S's cells are truth-invariant for R_S), so each of its cells is
truth-invariant for R_S and for R_T, hence for R_{S∪T}. Its cells are decided without evaluating the norm:
the S-column containing the new column is found (X_S is among its critical values), the band of a sector or
of an arc of a polynomial not in Bd_S is that of the nearest section below of a member of Bd_S (matched in
the S-column by polynomial and root index), whose truth value is that of S's sector just above it; an arc
of a member of Bd_S has the truth value of S's arc with the same polynomial and root index; the window edge
arcs those of S's edge arcs; and the same for T. Groups are merged two by two, starting from the single
classes (decided by evaluation, step 4 with one class), until one group holds every class; its
decomposition is the final one. The stacks over rational critical values are computed from B (all factors
of every G_c^σ), so Lemma 1 applies to their segments; going up a stack, only the classes one of whose G_c
factors vanishes at the point crossed are evaluated again (Lemma 2's argument on the line; all of them
after a zero of D), and a point is evaluated only between two inside segments (R is open).

Limits. Each decomposition computes the pairwise resultants of its basis (B_c for one class, D ∪ Bd_S ∪ Bd_T
for a merge), and the lifting costs columns × sections; the critical values accumulate up the merges (the
final decomposition has every X_c). The box branch-and-bound (region_boxes) has no such limit.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction

from flint import arb, arb_poly, ctx, fmpq, fmpq_mpoly_ctx, fmpq_poly, fmpz, fmpz_mpoly, fmpz_mpoly_ctx, fmpz_poly

from ..errors import InputError
from ..exact.algebraic import RealAlgebraic, real_roots, simplest_between
from ..exact.algebraic import sign as _sign
from ..exact.ratfunc import to_fmpq
from .norms import NormFormula, integer_form

# roles of a polynomial of the decomposition
DEN, NUM, CLASS, WINDOW = "denominator", "numerator", "class", "window"


# --------------------------------------------------------------------------------------------------------
# integer bivariate polynomials: conversions and exact evaluation
# --------------------------------------------------------------------------------------------------------


# id(p) -> (p, str(p)) for the polynomials of the decomposition under way (holding p keeps its id its own);
# emptied when exact_region returns
_KEYS: dict[int, tuple[fmpz_mpoly, str]] = {}


def _key(p: fmpz_mpoly) -> str:
    """The polynomial's string, its identity in every memo (printing a polynomial is costly: memoised)."""
    hit = _KEYS.get(id(p))
    if hit is not None and hit[0] is p:
        return hit[1]
    k = str(p)
    _KEYS[id(p)] = (p, k)
    return k


def _ydeg(p: fmpz_mpoly) -> int:
    return int(p.degrees()[1])


def _x_univariate(p: fmpz_mpoly) -> fmpz_poly:
    """p (free of y) as an integer polynomial in x."""
    # monoms/coeffs keep the coefficients as fmpz (no conversion to Python ints): several times faster
    ms = p.monoms()
    if not ms:
        return fmpz_poly([])
    out: list = [0] * (max(m[0] for m in ms) + 1)
    for (a, b), c in zip(ms, p.coeffs()):
        if b:
            raise ValueError("polynomial involves y")
        out[a] = c
    return fmpz_poly(out)


def _lc_y(p: fmpz_mpoly) -> fmpz_poly:
    """The leading coefficient of p in y, as an integer polynomial in x."""
    dy = _ydeg(p)
    d: dict[int, int] = {}
    for (a, b), c in p.to_dict().items():
        if b == dy:
            d[int(a)] = int(c)
    return fmpz_poly([d.get(i, 0) for i in range(max(d) + 1)])


class _Q:
    """The same polynomial over Q (fmpq_mpoly), for fast exact evaluation and substitution; built once."""

    __slots__ = ("q", "names")

    def __init__(self, p: fmpz_mpoly):
        names = p.context().names()
        qctx = fmpq_mpoly_ctx.get(names, "lex")
        self.q = qctx.from_dict({k: int(v) for k, v in p.to_dict().items()}) if not p.is_zero() else qctx.from_dict({})
        self.names = names

    def at(self, x: fmpq, y: fmpq) -> fmpq:
        return self.q(x, y) if not self.q.is_zero() else fmpq(0)

    def at_x(self, x: fmpq) -> fmpq_poly:
        """p(x, y) as a polynomial in y."""
        return _uni(self.q.subs({self.names[0]: x}), 1)

    def at_y(self, y: fmpq) -> fmpq_poly:
        """p(x, y) as a polynomial in x."""
        return _uni(self.q.subs({self.names[1]: y}), 0)


def _uni(q, var: int) -> fmpq_poly:
    d = {int(e[var]): c for e, c in q.to_dict().items()}
    if not d:
        return fmpq_poly([])
    return fmpq_poly([d.get(i, 0) for i in range(max(d) + 1)])


def _to_fmpz(q: fmpq_poly) -> fmpz_poly:
    """A positive multiple of q with integer coefficients (same roots, same signs)."""
    return q.numer()  # FLINT keeps the denominator positive


def sign_at(q: fmpq_poly, r: RealAlgebraic) -> int:
    """sign(q(r)), exactly, for a univariate rational polynomial q and a real algebraic number r.

    A nonzero sign is read off an arb enclosure of q over r's isolating interval (narrowed by exact
    bisection) that excludes 0; when the first enclosure does not, zero is decided by an exact gcd with the
    irreducible polynomial of r, and otherwise the bisection goes on until the enclosure excludes 0 (this
    terminates because q(r) != 0 and q is continuous)."""
    if q.is_zero():
        return 0
    if r.is_rational():
        return _sign(q(r.lo))
    if q.degree() <= 0:
        return _sign(q(0))
    zq = _to_fmpz(q)
    qa = arb_poly(zq)
    old = ctx.prec
    ctx.prec = 128
    try:
        # an arb enclosure of q over a narrow isolating interval first; the exact zero test (a gcd with the
        # irreducible polynomial of r) only when that does not settle the sign
        for step in range(100_000):
            v = qa(r.enclosure(48) if step == 0 else arb(r.lo).union(arb(r.hi)))
            if v > 0:
                return 1
            if v < 0:
                return -1
            if step == 0 and zq.gcd(r.poly).degree() > 0:
                return 0
            r.refine()
    finally:
        ctx.prec = old
    raise ArithmeticError("sign of a polynomial at an algebraic number not settled")  # pragma: no cover


def sign_at_point(p: "fmpz_mpoly | _Q", x, y) -> int:
    """sign(p(x, y)) exactly, for x, y each an fmpq or a RealAlgebraic, at least one of them rational."""
    qp = p if isinstance(p, _Q) else _Q(p)
    if isinstance(x, RealAlgebraic) and x.is_rational():
        x = x.lo
    if isinstance(y, RealAlgebraic) and y.is_rational():
        y = y.lo
    if not isinstance(x, RealAlgebraic):
        if not isinstance(y, RealAlgebraic):
            return _sign(qp.at(x, y))
        return sign_at(qp.at_x(x), y)
    if not isinstance(y, RealAlgebraic):
        return sign_at(qp.at_y(y), x)
    raise ValueError("both coordinates irrational: not supported")


# --------------------------------------------------------------------------------------------------------
# the norm formula as integer polynomials in (x, y)
# --------------------------------------------------------------------------------------------------------


class _Formula2:
    """D and the class numerators scaled by one positive integer (the ratios are unchanged)."""

    def __init__(self, f: NormFormula):
        form = integer_form(f, 2)
        self.params = form.params
        self.ctx = fmpz_mpoly_ctx.get(self.params, "lex")
        self.D = self.ctx.from_dict(dict(form.den))
        self.distinct: list[fmpz_mpoly] = [self.ctx.from_dict(dict(t)) for t in form.numerators]
        self.classes: list[list[int]] = [list(row) for row in form.classes]  # indices into distinct, with repetition
        self.qD = _Q(self.D)
        self.qdistinct = [_Q(q) for q in self.distinct]
        self._uni_cache: dict[tuple[str, fmpq], list[fmpq_poly]] = {}

    def _univariate(self, var: str, v: fmpq) -> list[fmpq_poly]:
        """[D, N_0, N_1, ...] with x = v (var "x") or y = v (var "y") substituted; the last few are cached."""
        key = (var, v)
        hit = self._uni_cache.get(key)
        if hit is None:
            polys = [self.qD] + self.qdistinct
            hit = [q.at_x(v) for q in polys] if var == "x" else [q.at_y(v) for q in polys]
            if len(self._uni_cache) > 8:
                self._uni_cache.clear()
            self._uni_cache[key] = hit
        return hit

    def class_polys(self, x, y, rows: list[int]) -> list[fmpz_mpoly] | None:
        """G_c = s_D D − Σ_j s_j N_cj for c in ``rows``, with the signs at the rational (x, y) (exact); None at a
        pole (D = 0)."""
        sD = _sign(self.qD.at(x, y))
        if sD == 0:
            return None
        signs: dict[int, int] = {}
        out = []
        for c in rows:
            g = self.D * sD
            for i in self.classes[c]:
                s = signs.get(i)
                if s is None:
                    s = signs[i] = _sign(self.qdistinct[i].at(x, y))
                if s:
                    g = g - self.distinct[i] * s
            out.append(g)
        return out

    def class_status(self, x: fmpq, y: fmpq, rows: list[int]) -> list[bool] | None:
        """For c in ``rows``: whether Σ_j |N_cj| < |D| at the rational point (x, y), exactly; None at a pole."""
        d = abs(self.qD.at(x, y))
        if d == 0:
            return None
        vals: dict[int, fmpq] = {}
        out = []
        for c in rows:
            acc = fmpq(0)
            for i in self.classes[c]:
                v = vals.get(i)
                if v is None:
                    v = vals[i] = abs(self.qdistinct[i].at(x, y))
                acc += v
            out.append(acc < d)
        return out

    def inside(self, x, y, rows: list[int] | None = None) -> bool:
        """(x, y) ∈ R, exactly (D != 0 and every class sum < |D|); x, y rational or one of them algebraic.
        With ``rows``, only those classes are tested (D != 0 always is)."""
        rows = range(len(self.classes)) if rows is None else rows
        if isinstance(x, RealAlgebraic) and x.is_rational():
            x = x.lo
        if isinstance(y, RealAlgebraic) and y.is_rational():
            y = y.lo
        if not isinstance(x, RealAlgebraic) and not isinstance(y, RealAlgebraic):
            st = self.class_status(x, y, list(rows))
            return st is not None and all(st)
        # one coordinate algebraic: everything as univariate polynomials in that coordinate
        if isinstance(y, RealAlgebraic):
            alg, uni = y, self._univariate("x", x)
        else:
            alg, uni = x, self._univariate("y", y)
        sD = sign_at(uni[0], alg)
        if sD == 0:
            return False
        signs: dict[int, int] = {}
        for c in rows:
            g = uni[0] * sD
            for i in self.classes[c]:
                s = signs.get(i)
                if s is None:
                    s = signs[i] = sign_at(uni[1 + i], alg)
                if s:
                    g = g - uni[1 + i] * s
            if sign_at(g, alg) <= 0:
                return False
        return True


# --------------------------------------------------------------------------------------------------------
# the result
# --------------------------------------------------------------------------------------------------------


def _num_dict(v) -> dict:
    if isinstance(v, RealAlgebraic):
        return v.as_dict()
    v = to_fmpq(v)
    return {"exact": str(v), "float": float(Fraction(int(v.p), int(v.q)))}


@dataclass
class Section:
    """Over a column: the ``index``-th real root in y (0-based, increasing, counting all real roots) of the
    irreducible integer polynomial ``poly``(x, y). ``roles`` says where the polynomial comes from (denominator,
    numerator, class polynomial G_c, window edge); ``inside`` is the exact truth value of the criterion on the
    whole open arc; ``sample`` is the root over the column's sample x."""

    poly: fmpz_mpoly
    index: int
    roles: tuple[str, ...]
    inside: bool
    sample: RealAlgebraic
    qpoly: _Q | None = field(default=None, repr=False, compare=False)

    def at(self, xq: fmpq) -> RealAlgebraic:
        """The section's y over the rational xq (which must lie in the column), exactly."""
        if self.qpoly is None:
            self.qpoly = _Q(self.poly)
        roots = real_roots(_to_fmpz(self.qpoly.at_x(to_fmpq(xq))))
        return roots[self.index]

    def as_dict(self) -> dict:
        return {"polynomial": str(self.poly), "root_index": self.index, "roles": list(self.roles),
                "inside": self.inside, "y_at_sample_x": self.sample.as_dict()}


@dataclass
class Column:
    """The open strip lower < x < upper of the window, cut by ``sections`` (sorted by y; the first and the last
    are the window edges y = y0 and y = y1) into ``len(sections) − 1`` open sectors; ``sectors[k]`` (between
    sections k and k+1) is the exact truth value of the criterion on that whole open 2-cell, decided at the
    rational point ``samples[k]``."""

    lower: RealAlgebraic
    upper: RealAlgebraic
    sample_x: fmpq
    sections: list[Section]
    sectors: list[bool]
    samples: list[tuple[fmpq, fmpq]]
    # (id of a section polynomial, x) -> its real roots over x: points queried on one vertical line (the grid of
    # an agreement check) share them; the polynomials live as long as the column, so their ids stay theirs
    _roots: dict = field(default_factory=dict, repr=False, compare=False)

    def __getstate__(self):  # a copy (pickle, deepcopy) has new polynomial objects: the ids would not be theirs
        return {**self.__dict__, "_roots": {}}

    def locate(self, xq: fmpq, yq: fmpq) -> tuple[str, int]:
        """("sector", k) or ("section", k) for a rational point of the column's closed window strip."""
        # binary search: the sections are ordered in y over the whole column
        cache = self._roots

        def cmp(k: int) -> int:  # sign(section_k(xq) − yq)
            s = self.sections[k]
            if s.qpoly is None:
                s.qpoly = _Q(s.poly)
            key = (id(s.qpoly), int(xq.p), int(xq.q))  # sections of one polynomial share one _Q
            if key not in cache:
                cache[key] = real_roots(_to_fmpz(s.qpoly.at_x(xq)))
            return cache[key][s.index].cmp_rational(yq)

        lo, hi = 0, len(self.sections) - 1  # section lo is below or at yq, section hi above or at yq
        c = cmp(lo)
        if c >= 0:
            return ("section", lo) if c == 0 else ("sector", -1)
        c = cmp(hi)
        if c <= 0:
            return ("section", hi) if c == 0 else ("sector", hi)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            c = cmp(mid)
            if c == 0:
                return "section", mid
            if c < 0:
                lo = mid
            else:
                hi = mid
        return "sector", lo

    def as_dict(self) -> dict:
        return {"lower": _num_dict(self.lower), "upper": _num_dict(self.upper),
                "sample_x": str(self.sample_x),
                "sections": [s.as_dict() for s in self.sections],
                "sectors": [{"inside": v, "sample": [str(a), str(b)]} for v, (a, b) in zip(self.sectors, self.samples)]}


@dataclass
class Stack:
    """The cells on the vertical line x = ``x`` (a rational critical value or a window edge), within
    [y0, y1]: ``points`` (y-values, sorted, the window corners included) with their truth values, and the
    open segments between consecutive points with theirs (``segments[k]`` between points k and k+1)."""

    x: fmpq
    points: list[RealAlgebraic]
    point_inside: list[bool]
    segments: list[bool]
    segment_samples: list[fmpq]

    def locate(self, yq: fmpq) -> bool:
        for k, p in enumerate(self.points):
            c = p.cmp_rational(yq)
            if c == 0:
                return self.point_inside[k]
            if c > 0:
                return self.segments[k - 1]
        raise ValueError("outside the window")  # pragma: no cover

    def as_dict(self) -> dict:
        return {"x": str(self.x),
                "points": [{"y": p.as_dict(), "inside": v} for p, v in zip(self.points, self.point_inside)],
                "segments": [{"inside": v, "sample_y": str(s)} for v, s in zip(self.segments, self.segment_samples)]}


@dataclass
class ExactRegion2D:
    """The exact criterion region on a closed box, as a cylindrical algebraic decomposition.

    Guarantees. ``critical`` is the sorted list of the exact x-values (window edges included) at which the
    decomposition changes. ``columns[i]`` covers critical[i] < x < critical[i+1] and every one of its open
    sectors and arcs has the recorded exact truth value of "(x, y) ∈ R" at every point (not only at the
    sample). ``stacks`` decide every cell on the vertical lines over the rational critical values.
    ``undecided_lines`` are the irrational critical values: the line x = α carries no claim (it contains no
    rational point and has measure zero). Hence ``contains`` decides every rational point of the box.
    """

    params: tuple[str, str]
    box: tuple[tuple[fmpq, fmpq], tuple[fmpq, fmpq]]
    n: int
    L: int
    critical: list[RealAlgebraic]
    columns: list[Column]
    stacks: dict[str, Stack]
    undecided_lines: list[RealAlgebraic]
    polynomials: dict[str, tuple[fmpz_mpoly, tuple[str, ...]]]
    stage1_count: int = 0
    seconds: float = 0.0
    projection: str = "reduced"
    dropped: int = 0
    resultants: int = 0
    skipped: int = 0
    phases: dict[str, float] = field(default_factory=dict)
    _formula: _Formula2 | None = field(default=None, repr=False)

    # -- queries ------------------------------------------------------------------------------------------

    def locate(self, point) -> tuple:
        """The cell of a rational point of the box: ("stack", x) for a point on the vertical line over a rational
        critical value, else ("column", i, "sector" | "section", k). InputError outside the box."""
        xq, yq = _rational(point[0]), _rational(point[1])
        (x0, x1), (y0, y1) = self.box
        if not (x0 <= xq <= x1 and y0 <= yq <= y1):
            raise InputError(f"point ({xq}, {yq}) outside the box")
        for i, c in enumerate(self.critical):
            s = c.cmp_rational(xq)
            if s == 0:
                return ("stack", str(xq))
            if s > 0:
                col = self.columns[i - 1]
                return ("column", i - 1) + col.locate(xq, yq)
        raise AssertionError("unreachable")  # pragma: no cover

    def contains(self, point) -> bool:
        """Exactly whether the rational point (x, y) of the box lies in R (D != 0 and norm < 1), read off the
        decomposition (no evaluation of the norm at the point). Points on arcs and vertical lines are decided
        too (by the cell's exact truth value). InputError for a point outside the box."""
        cell = self.locate(point)
        if cell[0] == "stack":
            return self.stacks[cell[1]].locate(_rational(point[1]))
        _, i, kind, k = cell
        col = self.columns[i]
        return col.sectors[k] if kind == "sector" else col.sections[k].inside

    def boundary_polynomials(self) -> list[fmpz_mpoly]:
        """The defining polynomials of the arcs on the boundary of R inside the open box: arcs whose two
        adjacent sectors differ, or an arc outside R between two inside sectors. Every boundary point of R in
        the open box off the finitely many critical vertical lines lies on one of these arcs."""
        seen: dict[str, fmpz_mpoly] = {}
        for col in self.columns:
            for k in range(1, len(col.sections) - 1):
                below, above = col.sectors[k - 1], col.sectors[k]
                if below != above or (below and not col.sections[k].inside):
                    p = col.sections[k].poly
                    seen.setdefault(_key(p), p)
        return list(seen.values())

    def inside_cells(self) -> list[tuple[int, int]]:
        """(column index, sector index) of every inside open 2-cell."""
        return [(i, k) for i, col in enumerate(self.columns) for k, v in enumerate(col.sectors) if v]

    # -- output -------------------------------------------------------------------------------------------

    def as_dict(self) -> dict:
        """JSON-ready: exact numbers as strings (algebraic numbers with minimal polynomial and isolating
        interval, closed form for degree <= 2) next to floats for display."""
        (x0, x1), (y0, y1) = self.box
        return {
            "method": "cylindrical algebraic decomposition (exact)",
            "params": list(self.params),
            "box": [[str(x0), str(x1)], [str(y0), str(y1)]],
            "n": self.n,
            "L": self.L,
            "critical_x": [c.as_dict() for c in self.critical],
            "columns": [c.as_dict() for c in self.columns],
            "stacks": [s.as_dict() for s in self.stacks.values()],
            "undecided_lines": [c.as_dict() for c in self.undecided_lines],
            "boundary_polynomials": [str(p) for p in self.boundary_polynomials()],
            "polynomials": [{"polynomial": k, "roles": list(r)} for k, (_, r) in self.polynomials.items()],
            "projection": self.projection,
            "counts": {"polynomials": len(self.polynomials), "stage1_polynomials": self.stage1_count,
                       "dropped_zero_free": self.dropped, "resultants": self.resultants,
                       "resultants_skipped_apart": self.skipped,
                       "columns": len(self.columns), "sectors": sum(len(c.sectors) for c in self.columns),
                       "inside_sectors": len(self.inside_cells())},
            "seconds": self.seconds,
            "phase_cpu_seconds": dict(self.phases),
            "note": ("every cell's truth value is exact; the vertical lines over irrational critical values "
                     "(undecided_lines) carry no claim"),
        }


def _rational(v) -> fmpq:
    if isinstance(v, float) or isinstance(v, bool):
        raise InputError(f"coordinates must be exact rationals, not {type(v).__name__}")
    return to_fmpq(v)


# --------------------------------------------------------------------------------------------------------
# the decomposition
# --------------------------------------------------------------------------------------------------------


class _Cache:
    """Memo of one decomposition's expensive exact pieces, keyed by the polynomials' strings: the Q-forms,
    the factorisations over Z, the discriminants and pairwise resultants in y, the zero-free-in-box tests and
    the real roots of the univariate projection factors. Everything stored is exact, so sharing it between the
    per-class stage-1 decompositions and the final one changes nothing but the time."""

    def __init__(self, box, yname: str):
        self.box = box
        self.yname = yname
        self.q: dict[str, _Q] = {}
        self.factors: dict[str, list[fmpz_mpoly]] = {}
        self.disc: dict[str, fmpz_poly] = {}
        self.res: dict[tuple[str, str], fmpz_poly] = {}
        self.free: dict[str, bool] = {}
        self.roots: dict[str, list[RealAlgebraic]] = {}
        self.xfactors: dict[str, list[tuple[fmpz_poly, int]]] = {}
        self.yroots: dict[tuple[str, fmpq], list[RealAlgebraic]] = {}
        self.cells: dict[str, frozenset[tuple[int, int]]] = {}
        self.halo: dict[str, frozenset[tuple[int, int]]] = {}
        self.resultants = 0  # how many resultants were computed (for the counts)
        self.skipped = 0  # pairs whose zero sets are proved apart in the box (no resultant needed)

    def qpoly(self, k: str, p: fmpz_mpoly) -> _Q:
        hit = self.q.get(k)
        if hit is None:
            hit = self.q[k] = _Q(p)
        return hit

    def factor(self, p: fmpz_mpoly) -> list[fmpz_mpoly]:
        """The distinct irreducible non-constant factors of p over Z, primitive, positive leading coefficient."""
        k = _key(p)
        hit = self.factors.get(k)
        if hit is None:
            hit = []
            for f, _e in p.factor()[1]:
                if f.is_constant():
                    continue
                hit.append(-f if f.leading_coefficient() < 0 else f)
            self.factors[k] = hit
        return hit

    def factor_x(self, q: fmpz_poly) -> list[tuple[fmpz_poly, int]]:
        """The irreducible factors over Z of the univariate q (positive leading coefficients), with
        multiplicities; the projections of the per-class decompositions share many of them."""
        k = str(q)
        hit = self.xfactors.get(k)
        if hit is None:
            hit = self.xfactors[k] = [(-f if f.leading_coefficient() < 0 else f, e) for f, e in q.factor()[1]]
        return hit

    def discriminant(self, k: str, p: fmpz_mpoly) -> fmpz_poly:
        hit = self.disc.get(k)
        if hit is None:
            hit = self.disc[k] = _x_univariate(p.discriminant(self.yname))
        return hit

    def resultant(self, k: str, p: fmpz_mpoly, k2: str, q: fmpz_mpoly) -> fmpz_poly | None:
        """res_y(p, q) as an integer polynomial in x, or None when the zero sets of p and q are proved not to
        meet in the closed box (then no x in the box is a common root's abscissa, and the pair cannot change
        the order of the sections there; see ``zero_cells``)."""
        key = (k, k2) if k < k2 else (k2, k)
        if key in self.res:
            return self.res[key]
        if SEPARATE_FROM is not None and _resultant_size(p, q) >= SEPARATE_FROM and not self.may_meet(k, p, k2, q):
            self.skipped += 1
            self.res[key] = None
            return None
        if _ydeg(q) == 1 and q.degrees()[0] == 0:
            p, q, k, k2 = q, p, k2, k
        if _ydeg(p) == 1 and p.degrees()[0] == 0:
            # a horizontal line a y + b: res_y = ± a^deg_y(q) q(x, −b/a), the same roots without a resultant
            d = p.to_dict()
            hit = _to_fmpz(self.qpoly(k2, q).at_y(-fmpq(int(d.get((0, 0), 0)), int(d[(0, 1)]))))
        else:
            hit = _x_univariate(p.resultant(q, self.yname))
        self.resultants += 1
        self.res[key] = hit
        return hit

    def zero_cells(self, k: str, p: fmpz_mpoly) -> frozenset[tuple[int, int]]:
        """The cells (i, j) of the 2^ZDEPTH x 2^ZDEPTH grid of the box on which an arb (interval) evaluation of
        p does not exclude 0, found by quadtree subdivision. Every real zero of p in the closed box lies in one
        of these closed cells (interval arithmetic encloses every value), so this is a rigorous outer
        enclosure of the zero set; an empty set proves p zero-free on the box."""
        hit = self.cells.get(k)
        if hit is None:
            hit = self.cells[k] = _zero_cells(p, self.box)
        return hit

    def may_meet(self, k: str, p: fmpz_mpoly, k2: str, q: fmpz_mpoly) -> bool:
        """False only if the zero sets of p and q in the closed box are disjoint: no cell of p's enclosure
        touches (shares a point with) a cell of q's enclosure."""
        cq = self.zero_cells(k2, q)
        if not cq:
            return False
        halo = self.halo.get(k)
        if halo is None:
            halo = self.halo[k] = frozenset((i + a, j + b) for i, j in self.zero_cells(k, p)
                                            for a in (-1, 0, 1) for b in (-1, 0, 1))
        return not halo.isdisjoint(cq)

    def roots_at(self, k: str, q: _Q, xs: fmpq) -> list[RealAlgebraic]:
        """The real roots in y of the polynomial ``k`` over the rational x = xs, sorted. The decompositions of
        the merges share many sample abscissae (the dyadic sample of a column is also that of the
        sub-column containing it), hence this memo."""
        key = (k, xs)
        hit = self.yroots.get(key)
        if hit is None:
            hit = self.yroots[key] = real_roots(_to_fmpz(q.at_x(xs)))
        return hit

    def roots_in(self, f: fmpz_poly, x0: fmpq, x1: fmpq) -> list[RealAlgebraic]:
        """The real roots of the integer polynomial f in the open interval (x0, x1), sorted."""
        k = str(f)
        hit = self.roots.get(k)
        if hit is None:
            hit = self.roots[k] = [r for r in real_roots(f) if r.cmp_rational(x0) > 0 and r.cmp_rational(x1) < 0]
        return hit

    def zero_free(self, k: str, p: fmpz_mpoly) -> bool:
        """True only if the irreducible p has no real zero in the closed box (exact; False when unsure).

        Why it suffices: on an open x-interval free of the real roots of lc_y(p)·disc_y(p) the real y-roots of
        p are continuous, distinct and finite in number; with no zero of p on the four edges none of them
        enters or leaves [y0, y1] there, so their number in the box strip is the one at a rational sample of
        the interval. The lines over the (rational) roots of lc_y·disc_y are checked directly; an irrational
        root gives False (an isolated real point of p could sit there)."""
        hit = self.free.get(k)
        if hit is None:
            hit = self.free[k] = _zero_free(p, self.qpoly(k, p), self)
        return hit


ZDEPTH = 6  # the zero-set enclosures live on a 64 x 64 grid of the box
# the resultant of two factors whose zero-set enclosures do not touch is skipped when its degree bound is at
# least this; None: never tested. Off by default: on the paper's family (many lines through one point, several
# per factor) the enclosures of almost all pairs touch (L = 3, C^2, unit window: 0 of 47,895 pairs skipped),
# so the enclosures only cost time there; a family with well separated curves can turn it on
SEPARATE_FROM: int | None = None


def _resultant_size(p: fmpz_mpoly, q: fmpz_mpoly) -> int:
    """The degree bound deg_x(p) deg_y(q) + deg_x(q) deg_y(p) of res_y(p, q)."""
    (ap, bp), (aq, bq) = p.degrees(), q.degrees()
    return int(ap) * int(bq) + int(aq) * int(bp)


def _arb_coeffs(p: fmpz_mpoly) -> list[arb_poly]:
    """p as a list of arb polynomials in x, the coefficients of y^0, y^1, ..."""
    coeffs: list[dict[int, int]] = [dict() for _ in range(_ydeg(p) + 1)]
    for (a, b), c in p.to_dict().items():
        coeffs[int(b)][int(a)] = int(c)
    return [arb_poly([d.get(i, 0) for i in range(max(d) + 1)] if d else [0]) for d in coeffs]


def _zero_cells(p: fmpz_mpoly, box) -> frozenset[tuple[int, int]]:
    (x0, x1), (y0, y1) = box
    names = p.context().names()
    cp = _arb_coeffs(p)
    cdx = _arb_coeffs(p.derivative(names[0]))
    cdy = _arb_coeffs(p.derivative(names[1]))
    n = 2 ** ZDEPTH
    out: set[tuple[int, int]] = set()

    def at(c: list[arb_poly], bx: arb, by: arb) -> arb:
        return arb_poly([q(bx) for q in c])(by)

    def go(i: int, j: int, size: int) -> None:
        # the cell [i, i + size] x [j, j + size] in grid units; the natural interval extension, and for small
        # cells also the mean-value form p(m) + p_x(B)(x − m_x) + p_y(B)(y − m_y) (both enclose p on B)
        xl, xh = x0 + (x1 - x0) * fmpq(i, n), x0 + (x1 - x0) * fmpq(i + size, n)
        yl, yh = y0 + (y1 - y0) * fmpq(j, n), y0 + (y1 - y0) * fmpq(j + size, n)
        bx, by = arb(xl).union(arb(xh)), arb(yl).union(arb(yh))
        v = at(cp, bx, by)
        if v > 0 or v < 0:
            return
        if size <= 4:
            mx, my = arb((xl + xh) / 2), arb((yl + yh) / 2)
            rx, ry = bx - mx, by - my
            w = at(cp, mx, my) + at(cdx, bx, by) * rx + at(cdy, bx, by) * ry
            if w > 0 or w < 0:
                return
        if size == 1:
            out.add((i, j))
            return
        h = size // 2
        for a in (0, h):
            for b in (0, h):
                go(i + a, j + b, h)

    go(0, 0, n)
    return frozenset(out)


def _has_root_in(u: fmpq_poly, lo: fmpq, hi: fmpq) -> bool:
    """Whether the univariate rational polynomial u has a real root in [lo, hi] (u = 0 counts as a root)."""
    if u.is_zero():
        return True
    if u.degree() <= 0:
        return False
    return any(r.cmp_rational(lo) >= 0 and r.cmp_rational(hi) <= 0 for r in real_roots(_to_fmpz(u)))


def _zero_free(p: fmpz_mpoly, q: _Q, cache: _Cache) -> bool:
    (x0, x1), (y0, y1) = cache.box
    if _ydeg(p) == 0:
        return not _has_root_in(fmpq_poly(_x_univariate(p)), x0, x1)
    for xe in (x0, x1):
        if _has_root_in(q.at_x(xe), y0, y1):
            return False
    for ye in (y0, y1):
        if _has_root_in(q.at_y(ye), x0, x1):
            return False
    crit = _lc_y(p)
    if _ydeg(p) > 1:
        crit = crit * cache.discriminant(_key(p), p)
    roots = cache.roots_in(crit, x0, x1) if crit.degree() > 0 else []
    if any(not r.is_rational() for r in roots):
        return False
    ends = [x0] + [r.lo for r in roots] + [x1]
    for c in ends[1:-1]:
        if _has_root_in(q.at_x(c), y0, y1):
            return False
    for a, b in zip(ends[:-1], ends[1:]):
        if _has_root_in(q.at_x(simplest_between(a, b)), y0, y1):
            return False
    return True


class _Basis:
    """A set of irreducible integer polynomials in (x, y), each with its roles and (for class polynomials) the
    classes c whose G_c has it as a factor. With ``prune``, factors without a real zero in the box are left
    out (they have one sign on the whole box, so no cell needs them); window lines are always kept."""

    def __init__(self, cache: _Cache, prune: bool):
        self.cache = cache
        self.prune = prune
        self.polys: dict[str, fmpz_mpoly] = {}
        self.roles: dict[str, set[str]] = {}
        self.classes_of: dict[str, set[int]] = {}
        self.q: dict[str, _Q] = {}
        self.dropped: set[str] = set()

    def add(self, p: fmpz_mpoly, role: str, cls: int | None = None) -> bool:
        """Add the irreducible factors of p (non-constant); True if something new was added."""
        if p.is_zero() or p.is_constant():
            return False
        new = False
        for f in self.cache.factor(p):
            k = _key(f)
            if k not in self.polys:
                if self.prune and role != WINDOW and self.cache.zero_free(k, f):
                    self.dropped.add(k)
                    continue
                self.polys[k] = f
                self.q[k] = self.cache.qpoly(k, f)
                self.roles[k] = set()
                self.classes_of[k] = set()
                new = True
            self.roles[k].add(role)
            if cls is not None:
                self.classes_of[k].add(cls)
        return new

    def y_polys(self) -> list[tuple[str, fmpz_mpoly]]:
        return [(k, p) for k, p in self.polys.items() if _ydeg(p) > 0]

    def projection(self) -> list[fmpz_poly]:
        """Univariate polynomials in x whose real roots contain every x where the stack structure can change:
        the reduced McCallum projection (Brown 2001) of the basis, i.e. the y-free members, and of the members
        of positive y-degree their leading coefficients, discriminants and pairwise resultants in y."""
        c = self.cache
        out = []
        ys = self.y_polys()
        for k, p in self.polys.items():
            if _ydeg(p) == 0:
                out.append(_x_univariate(p))
        for k, p in ys:
            out.append(_lc_y(p))
            if _ydeg(p) > 1:
                out.append(c.discriminant(k, p))
        for i, (k, p) in enumerate(ys):
            for k2, q in ys[i + 1:]:
                r = c.resultant(k, p, k2, q)
                if r is not None:
                    out.append(r)
        return out


def _projection_factors(basis: _Basis, into: dict[str, fmpz_poly] | None = None) -> dict[str, fmpz_poly]:
    """The distinct irreducible factors over Z (positive leading coefficient) of the projection polynomials of
    ``basis``, keyed by their strings; added to ``into`` when given."""
    factors: dict[str, fmpz_poly] = {} if into is None else into
    for q in basis.projection():
        if q.is_zero():
            # cannot happen for distinct irreducible factors (resultants and discriminants are nonzero)
            raise ArithmeticError("a projection polynomial vanishes identically")
        if q.degree() <= 0:
            continue
        for f, _e in basis.cache.factor_x(q):
            factors.setdefault(str(f), f)
    return factors


def _roots_of(factors: dict[str, fmpz_poly], cache: "_Cache", x0: fmpq, x1: fmpq) -> list[RealAlgebraic]:
    """Sorted real roots in the open interval (x0, x1) of distinct irreducible polynomials (so no root repeats:
    distinct irreducible polynomials have no common root)."""
    out = []
    for f in factors.values():
        out.extend(cache.roots_in(f, x0, x1))
    out.sort()
    return out


def _critical_values(basis: _Basis, x0: fmpq, x1: fmpq) -> list[RealAlgebraic]:
    """Sorted distinct real roots in the open interval (x0, x1) of the projection polynomials."""
    return _roots_of(_projection_factors(basis), basis.cache, x0, x1)


def _dyadic_between(lo: fmpq, hi: fmpq) -> fmpq:
    """The dyadic rational m / 2^k strictly between lo < hi with the least k (then the least m): a sample with
    a small denominator, found by integer floors (faster than the simplest rational by continued fractions)."""
    if lo < 0 < hi:
        return fmpq(0)
    k, scale = 0, fmpz(1)
    while True:
        m = (lo * scale).floor() + 1
        v = fmpq(m, scale)
        if v < hi:
            return v
        k += 1
        scale *= 2


def _between(a: RealAlgebraic, b: RealAlgebraic) -> fmpq:
    """A rational with a small denominator strictly between a < b (separating their isolating intervals
    exactly first)."""
    while not a.hi < b.lo:
        a.refine()
        b.refine()
    return _dyadic_between(a.hi, b.lo)


def _column_sections(basis: _Basis, xs: fmpq, y0: fmpq, y1: fmpq) -> list[tuple[RealAlgebraic, str, int]]:
    """(root, polynomial key, root index) for every real y-root in [y0, y1] over x = xs, sorted by root."""
    out = []
    for k, p in basis.y_polys():
        roots = basis.cache.roots_at(k, basis.q[k], xs)
        for idx, r in enumerate(roots):
            if r.cmp_rational(y0) >= 0 and r.cmp_rational(y1) <= 0:
                out.append((r, k, idx))
    out.sort(key=lambda t: t[0])
    return out


def _build_columns(basis: _Basis, F: _Formula2, crit_all: list[RealAlgebraic], y0: fmpq, y1: fmpq,
                   reduced: bool, rows: list[int] | None = None) -> list[Column]:
    """The columns of the final decomposition with every sector and arc decided exactly.

    ``reduced`` (the basis holds D's factors, the class polynomials' factors and the window lines, not the
    numerators): a sector's per-class truth values are carried over from the sector below across an arc whose
    polynomial is no factor of D and belongs to no G_c of that class (Lemma 2 of the module docstring: such a
    class condition cannot change across it), and only the other classes are evaluated at the new sample; an
    arc between two inside sectors is evaluated only for the classes its polynomial belongs to. Otherwise every
    sector and every such arc is evaluated for every class. With ``rows``, only those classes make the
    criterion (the decomposition of one class's region R_c)."""
    cols = []
    every = list(range(len(F.classes))) if rows is None else list(rows)
    for a, b in zip(crit_all[:-1], crit_all[1:]):
        xs = _between(a, b)
        secs = _column_sections(basis, xs, y0, y1)
        sections, sectors, samples = [], [], []
        for r, k, idx in secs:
            sections.append(Section(basis.polys[k], idx, tuple(sorted(basis.roles[k])), False, r, basis.q[k]))
        status: list[bool] | None = None
        for j, (s_lo, s_hi) in enumerate(zip(sections[:-1], sections[1:])):
            ys = _between(s_lo.sample, s_hi.sample)
            samples.append((xs, ys))
            if not reduced:
                sectors.append(F.inside(xs, ys, rows))
                continue
            k = _key(s_lo.poly)
            if status is None or DEN in basis.roles[k]:
                fresh = F.class_status(xs, ys, every)
                status = None if fresh is None else dict(zip(every, fresh))
            else:
                todo = sorted(c for c in basis.classes_of[k] if c in status)
                if todo:
                    fresh = F.class_status(xs, ys, todo)
                    if fresh is None:  # cannot happen: D's factors are sections, so D != 0 in a sector
                        raise AssertionError("a pole inside a sector")
                    for c, v in zip(todo, fresh):
                        status[c] = v
            if status is None:
                raise AssertionError("a pole inside a sector")
            sectors.append(all(status.values()))
        # an arc is inside only if the sectors on both of its sides are (an interior arc) or its one side is
        # (a window edge): where D != 0 the norm is continuous, so norm >= 1 on an adjacent open sector
        # gives norm >= 1 on the arc, and where D = 0 the arc is not in R anyway. Only those arcs are decided.
        for k, sec in enumerate(sections):
            below = sectors[k - 1] if k > 0 else True
            above = sectors[k] if k < len(sectors) else True
            if not (below and above):
                continue
            if not reduced:
                sec.inside = F.inside(xs, sec.sample, rows)
                continue
            key = _key(sec.poly)
            if DEN in basis.roles[key]:
                sec.inside = False  # D vanishes on the whole arc
            else:
                todo = sorted(c for c in basis.classes_of[key] if rows is None or c in rows)
                sec.inside = F.inside(xs, sec.sample, todo) if todo else True
        cols.append(Column(a, b, xs, sections, sectors, samples))
    return cols


def _stack(basis: _Basis, F: _Formula2, c: fmpq, y0: fmpq, y1: fmpq, reduced: bool = False) -> Stack:
    """The cells on the line x = c cut at the zeros in [y0, y1] of every member of ``basis`` (B, or the full
    basis): each open segment is sign-invariant for the basis, so truth-invariant (Lemma 1). ``reduced`` (B
    holds D's factors and every G_c's, not the numerators): going up, only the classes whose G_c has a factor
    vanishing at the point just crossed are evaluated again (all after a zero of D), the others are carried
    over (Lemma 2's argument on the connected union of the two segments and the point, where such a phi_c
    has no zero); a point is evaluated only if both its segments are inside (R is open), and then only for
    those classes."""
    found: list[tuple[RealAlgebraic, str]] = []
    for k, p in basis.polys.items():
        q = basis.q[k].at_x(c)
        if q.is_zero() or q.degree() <= 0:
            continue  # vanishes on the whole line x = c, or has no root on it
        for r in real_roots(_to_fmpz(q)):
            if r.cmp_rational(y0) >= 0 and r.cmp_rational(y1) <= 0:
                found.append((r, k))
    # sorted, then equal neighbours merged (equal real algebraic numbers compare equal exactly: the same
    # minimal polynomial and overlapping isolating intervals, or the same rational)
    found.sort(key=lambda t: t[0])
    roots: list[RealAlgebraic] = []
    keys: list[set[str]] = []
    for r, k in found:
        if not roots or not roots[-1] == r:
            roots.append(r)
            keys.append(set())
        keys[-1].add(k)
    pts = roots
    every = list(range(len(F.classes)))

    def crossing(j: int) -> list[int] | None:
        """The classes to evaluate again after the point j (None: all of them)."""
        if not reduced or any(DEN in basis.roles[k] for k in keys[j]):
            return None
        return sorted({cl for k in keys[j] for cl in basis.classes_of[k]})

    segs, samples = [], []
    status: dict[int, bool] | None = None
    for j, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
        ys = _between(a, b)
        samples.append(ys)
        todo = None if status is None else crossing(j)
        rows = every if todo is None else todo
        fresh = F.class_status(c, ys, rows) if rows else []
        if fresh is None:  # a zero of D on a segment: cannot happen, D's factors are in the basis
            raise AssertionError("a pole inside a segment")
        if todo is None:
            status = {}
        status.update(zip(rows, fresh))
        segs.append(all(status.values()))
    # R is open (D != 0 and the class sums < |D| are open conditions, the norm being continuous where D != 0),
    # so a point of R has its adjacent segments on the line in R: a point next to an outside segment is
    # outside, and only the others are evaluated
    point_inside = []
    for j, r in enumerate(pts):
        below = segs[j - 1] if j > 0 else True
        above = segs[j] if j < len(segs) else True
        if not (below and above):
            point_inside.append(False)
            continue
        todo = crossing(j) if 0 < j < len(pts) - 1 else None
        point_inside.append(F.inside(c, r, todo) if todo is None or todo else True)
    return Stack(c, pts, point_inside, segs, samples)


def _sector_class_polys(basis: _Basis, F: _Formula2, rows: list[int], crit: list[RealAlgebraic], x0: fmpq,
                        x1: fmpq, y0: fmpq, y1: fmpq, out: dict[tuple[int, str], tuple[int, fmpz_mpoly]]) -> None:
    """Add to ``out`` the class polynomials G_c (c in ``rows``) of every open sector of the decomposition of
    ``basis`` (signs of D and of the N_cj read exactly at the sector's rational sample)."""
    ends = [RealAlgebraic.rational(x0)] + crit + [RealAlgebraic.rational(x1)]
    for a, b in zip(ends[:-1], ends[1:]):
        xs = _between(a, b)
        secs = _column_sections(basis, xs, y0, y1)
        for (r1, _, _), (r2, _, _) in zip(secs[:-1], secs[1:]):
            G = F.class_polys(xs, _between(r1, r2), rows)
            if G is None:  # cannot happen: D is in the basis, so it has no zero in an open sector
                raise AssertionError("a pole inside a sector")
            for c, g in zip(rows, G):
                out.setdefault((c, _key(g)), (c, g))


def _boundary_keys(cols: list[Column]) -> set[str]:
    """The keys of the polynomials that carry a boundary arc in the decided columns ``cols``: an interior arc
    whose truth value differs from that of one of its two adjacent sectors."""
    out: set[str] = set()
    for col in cols:
        for k in range(1, len(col.sections) - 1):
            below, above = col.sectors[k - 1], col.sectors[k]
            if below != above or (below and not col.sections[k].inside):
                out.add(_key(col.sections[k].poly))
    return out


@dataclass
class _Group:
    """A set of classes S with what the decomposition of R_S = ∩_{c in S} R_c left: the keys of Bd_S (its
    boundary polynomials) and the irreducible factors of its projection (whose roots in (x0, x1) are X_S)."""

    rows: list[int]
    boundary: set[str]
    xfactors: dict[str, fmpz_poly]
    ends: list[RealAlgebraic] = field(default_factory=list)  # its critical values with the window ends
    cols: list[Column] = field(default_factory=list)  # its decided columns
    where: dict = field(default_factory=dict)  # column index -> {(polynomial key, root index): section index}


def _merged_columns(basis: _Basis, ends: list[RealAlgebraic], parts: list[_Group], y0: fmpq,
                    y1: fmpq) -> list[Column]:
    """The columns of the decomposition of ``basis`` (which holds D's factors, the window and every part's
    Bd) over ``ends`` (which hold every part's critical values), decided by reading each part's truth value
    off its own decomposition (Lemma 3): the part's column containing the new column; for a sector or a
    non-boundary arc, the band it lies in (the nearest section below of a member of the part's Bd, matched by
    polynomial and root index) gives the part's sector just above that section (or its bottom sector); an arc
    of a member of the part's Bd has the truth value of the part's arc of the same polynomial and root index;
    the window edges that of the part's edge arcs. A cell is inside iff it is inside for every part. No norm
    is evaluated."""
    cols = []
    at = [0] * len(parts)
    for a, b in zip(ends[:-1], ends[1:]):
        xs = _between(a, b)
        secs = _column_sections(basis, xs, y0, y1)
        sections = [Section(basis.polys[k], idx, tuple(sorted(basis.roles[k])), True, r, basis.q[k])
                    for r, k, idx in secs]
        samples = [(xs, _between(lo.sample, hi.sample)) for lo, hi in zip(sections[:-1], sections[1:])]
        sectors = [True] * len(samples)
        m = len(sections)
        for pi, part in enumerate(parts):
            while part.ends[at[pi] + 1].cmp_rational(xs) < 0:
                at[pi] += 1
            pcol = part.cols[at[pi]]
            where = part.where.get(at[pi])
            if where is None:
                where = part.where[at[pi]] = {(_key(sec.poly), sec.index): j for j, sec in enumerate(pcol.sections)}
            band = pcol.sectors[0]
            for j, (r, k, idx) in enumerate(secs):
                if j == 0:
                    arc = pcol.sections[0].inside
                elif j == m - 1:
                    arc = pcol.sections[-1].inside
                elif k in part.boundary:
                    pj = where.get((k, idx))
                    if pj is None:  # cannot happen: the part's column contains this one (Lemma 3)
                        raise AssertionError("a boundary section missing from its part's column")
                    arc = pcol.sections[pj].inside
                    band = pcol.sectors[pj]
                else:
                    arc = band
                if DEN in basis.roles[k]:
                    arc = False
                if not arc:
                    sections[j].inside = False
                if j < m - 1 and not band:
                    sectors[j] = False
        cols.append(Column(a, b, xs, sections, sectors, samples))
    return cols


def _decompose_group(parts: list[_Group], polys: dict[str, tuple[fmpz_mpoly, set[str]]], F: _Formula2,
                     cache: _Cache, windows, x0: fmpq, x1: fmpq, y0: fmpq, y1: fmpq) -> tuple[_Basis, list, list]:
    """The decomposition of the basis D, the window lines and every part's Bd (or, for a single class given by
    its G_c polynomials, of B_c), its critical values joined with every part's X; its columns decided for the
    classes of all parts, a class's truth value recomputed only after an arc of a factor of D or of a member
    of its part's Bd (Lemma 3). Returns (basis, sorted critical values with the window ends, columns)."""
    basis = _Basis(cache, prune=True)
    basis.add(F.D, DEN)
    for w in windows:
        basis.add(w, WINDOW)
    xfactors: dict[str, fmpz_poly] = {}
    rows: list[int] = []
    for part in parts:
        rows += part.rows
        xfactors.update(part.xfactors)
        for k in sorted(part.boundary):
            p, roles = polys[k]
            for role in sorted(roles):
                basis.add(p, role)
    for part in parts:
        for k in part.boundary:
            if k in basis.classes_of:
                basis.classes_of[k].update(part.rows)
    _projection_factors(basis, xfactors)
    ends = [RealAlgebraic.rational(x0)] + _roots_of(xfactors, cache, x0, x1) + [RealAlgebraic.rational(x1)]
    if len(parts) == 1 and not parts[0].cols:  # one class: decided by evaluation (Lemmas 1, 2)
        return basis, ends, _build_columns(basis, F, ends, y0, y1, True, rows), xfactors
    return basis, ends, _merged_columns(basis, ends, parts, y0, y1), xfactors


def _reduced_stage2(F: _Formula2, cache: _Cache, windows, found: dict, every: list[int], x0: fmpq, x1: fmpq,
                    y0: fmpq, y1: fmpq, phases: dict[str, float], c0: float):
    """Stages 2 and 3 of the reduced projection (module docstring): one decomposition per class of B_c (D, the
    factors of its G_c^σ, the window), which gives Bd_c and X_c; then groups of classes merged two by two,
    each merge the decomposition of D, the two groups' Bd and the window with both groups' X among its
    critical values, until one group holds every class: its decomposition is the final one.
    Returns (the final basis, its sorted critical values with the window ends, its columns, the union basis
    B of every B_c for the stacks)."""
    union = _Basis(cache, prune=True)
    union.add(F.D, DEN)
    for w in windows:
        union.add(w, WINDOW)
    per_class: dict[int, list[fmpz_mpoly]] = {c: [] for c in every}
    for c, g in found.values():
        per_class[c].append(g)
        union.add(g, CLASS, c)
    polys = {k: (p, union.roles[k]) for k, p in union.polys.items()}
    groups: list[_Group] = []
    for c in every:
        # a single class: its part is "Bd = every factor of its G_c" (B_c), decided by Lemmas 1 and 2
        keys = {_key(f) for g in per_class[c] for f in cache.factor(g)} & set(union.polys)
        basis, ends, cols, xf = _decompose_group([_Group([c], keys, {})], polys, F, cache, windows, x0, x1, y0, y1)
        groups.append(_Group([c], _boundary_keys(cols), xf, ends, cols))
    phases["classes"] = time.process_time() - c0 - sum(phases.values())
    while True:
        merged: list[_Group] = []
        for i in range(0, len(groups), 2):
            pair = groups[i:i + 2]
            if len(pair) == 1 and len(groups) > 1:
                merged.append(pair[0])  # the odd one waits for the next round
                continue
            basis, ends, cols, xf = _decompose_group(pair, polys, F, cache, windows, x0, x1, y0, y1)
            merged.append(_Group([c for g in pair for c in g.rows], _boundary_keys(cols), xf, ends, cols))
        groups = merged
        if len(groups) == 1:
            break
    basis.dropped = union.dropped
    phases["merges"] = time.process_time() - c0 - sum(phases.values())
    return basis, ends, cols, union


PROJECTIONS = ("reduced", "full")


def exact_region(f: NormFormula, box, projection: str = "reduced") -> ExactRegion2D:
    """The exact criterion region of the two-parameter norm formula ``f`` on the closed box
    ((x0, x1), (y0, y1)) (exact rational bounds, x = f.ring.params[0], y = f.ring.params[1]).

    Guarantee: the result is a cylindrical decomposition of the box into cells on each of which the
    criterion "D != 0 and max_c Σ_j |N_cj| / |D| < 1" has one truth value, and every recorded truth value is
    exact (decided by exact arithmetic at a sample point of the cell, which suffices by truth-invariance; see
    the module docstring). Cells on vertical lines over irrational critical values are listed, undecided.
    ``projection`` = "reduced" (default: per-class stage 1, final basis without the numerators, factors
    without zeros in the box dropped) or "full" (every polynomial and every pairwise resultant, sign-invariant
    for all of them; slower, kept as an independent check). Both give the same region.
    """
    if projection not in PROJECTIONS:
        raise InputError(f"projection must be one of {', '.join(PROJECTIONS)}, not {projection!r}")
    reduced = projection == "reduced"
    try:
        return _exact_region(f, box, projection, reduced)
    finally:
        _KEYS.clear()


def _exact_region(f: NormFormula, box, projection: str, reduced: bool) -> ExactRegion2D:
    t0, c0 = time.monotonic(), time.process_time()
    F = _Formula2(f)
    (x0, x1), (y0, y1) = box
    x0, x1, y0, y1 = map(_rational, (x0, x1, y0, y1))
    if not (x0 < x1 and y0 < y1):
        raise InputError(f"empty box {box}")
    xg, yg = F.ctx.gens()
    cache = _Cache(((x0, x1), (y0, y1)), F.params[1])
    windows = (xg * int(x0.q) - int(x0.p), xg * int(x1.q) - int(x1.p), yg * int(y0.q) - int(y0.p),
               yg * int(y1.q) - int(y1.p))

    def start(rows: list[int]) -> _Basis:
        basis = _Basis(cache, prune=reduced)
        basis.add(F.D, DEN)
        for i in sorted({i for c in rows for i in F.classes[c]}):
            basis.add(F.distinct[i], NUM)
        for w in windows:
            basis.add(w, WINDOW)
        return basis

    # stage 1: the class polynomials of every stage-1 sector; reduced: one small decomposition per class (its
    # G_c depends only on the signs of D and of that class's numerators), else one of everything
    found: dict[tuple[int, str], tuple[int, fmpz_mpoly]] = {}
    every = list(range(len(F.classes)))
    stage1_keys: set[str] = set()
    phases: dict[str, float] = {}
    for rows in ([[c] for c in every] if reduced else [every]):
        basis = start(rows)
        stage1_keys.update(basis.polys)
        _sector_class_polys(basis, F, rows, _critical_values(basis, x0, x1), x0, x1, y0, y1, found)
    phases["stage1"] = time.process_time() - c0
    if reduced:
        basis, ends, columns, stack_basis = _reduced_stage2(F, cache, windows, found, every, x0, x1, y0, y1,
                                                            phases, c0)
    else:
        # stage 2: the decomposition of D, every numerator, the class polynomials and the window
        basis = _Basis(cache, prune=False)
        basis.add(F.D, DEN)
        for q in F.distinct:
            basis.add(q, NUM)
        for w in windows:
            basis.add(w, WINDOW)
        for c, g in found.values():
            basis.add(g, CLASS, c)
        crit = _critical_values(basis, x0, x1)
        stack_basis = basis
        phases["projection"] = time.process_time() - c0 - sum(phases.values())
        ends = [RealAlgebraic.rational(x0)] + crit + [RealAlgebraic.rational(x1)]
        columns = _build_columns(basis, F, ends, y0, y1, reduced)
        phases["columns"] = time.process_time() - c0 - sum(phases.values())
    stacks: dict[str, Stack] = {}
    undecided = []
    for c in ends:
        if c.is_rational():
            stacks[str(c.lo)] = _stack(stack_basis, F, c.lo, y0, y1, reduced)
        else:
            undecided.append(c)
    phases["stacks"] = time.process_time() - c0 - sum(phases.values())
    polys = {k: (p, tuple(sorted(basis.roles[k]))) for k, p in basis.polys.items()}
    return ExactRegion2D(params=F.params, box=((x0, x1), (y0, y1)), n=f.n, L=f.L, critical=ends,
                         columns=columns, stacks=stacks, undecided_lines=undecided, polynomials=polys,
                         stage1_count=len(stage1_keys), seconds=time.monotonic() - t0, _formula=F,
                         projection=projection, dropped=len(basis.dropped), resultants=cache.resultants,
                         skipped=cache.skipped, phases=phases)
