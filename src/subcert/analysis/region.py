"""The certified region of the norm criterion ‖(1/m S_(n+1))^L‖∞ < 1 (a proof of C^n where it holds).

One parameter: the exact region, ``region_1d`` (analysis.region1d, where it lives, with ``norm_formula_for``:
`subcert region` without --box imports that module only, not the 2-D engines). Two parameters: certified boxes
(analysis.region_boxes) or the exact cylindrical decomposition (analysis.region2d_exact), and a check that the
two agree (``agreement``, which locates its points in the decomposition with a ``PointLocator``). Every function
first checks that C^n can be asked of the scheme (σ_m(z)^(n+1) divides a(z)) and that L >= 1; the views are in
views/region_text.py and views/region_json.py, the figures in report/region_figures.py.
"""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq, fmpq_poly

from ..exact.algebraic import real_roots
from ..exact.ratfunc import to_fmpq
from ..scheme.model import Scheme
from .region1d import norm_formula_for, region_1d, regions_1d
from .region2d_exact import Column, ExactRegion2D, exact_region
from .region_boxes import BoxRegion, branch_and_bound

__all__ = ["norm_formula_for", "region_1d", "regions_1d", "region_2d", "region_2d_exact", "agreement",
           "PointLocator"]


def region_2d(scheme: Scheme, n: int, L: int, box, *, workers=1, max_seconds=60.0, progress=None):
    """Certified inside/outside boxes of the two-parameter region (branch and bound), with the formula."""
    f = norm_formula_for(scheme, n, L)
    return branch_and_bound(f, box, workers=workers, max_seconds=max_seconds, progress=progress,
                            target_undecided=Fraction(1, 1000)), f


def region_2d_exact(scheme: Scheme, n: int, L: int, box):
    """The exact two-parameter region (cylindrical algebraic decomposition) with its formula."""
    f = norm_formula_for(scheme, n, L)
    return exact_region(f, box), f


def _sign(v) -> int:
    return (v > 0) - (v < 0)


class PointLocator:
    """``contains`` of an ExactRegion2D for many rational points, with the same answers, faster.

    Guarantee: ``PointLocator(r).contains(p) == r.contains(p)`` for every rational point p of the box (the
    same InputError outside it); nothing is approximated. The cell is found as ``r.locate`` finds it — the
    column by exact comparisons with the critical values, then a binary search over the column's sections,
    whose order holds over the whole column — and read off the decomposition; points on the vertical lines over
    rational critical values are passed to ``r.contains``. What is faster is one comparison sign(s(x) − y) of a
    section s (the ``index``-th distinct real root in y of the irreducible s.poly(x, y)) with a rational y:

    * the y-coefficients of s.poly at x are computed once per (polynomial, x), from s.poly written as
      Σ_b c_b(x) y^b (the c_b built once per polynomial);
    * degree 1 in y: the root −c_0/c_1 is rational and compared exactly;
    * degree 2, g = a y² + b y + c: with Δ = b² − 4ac, the number of distinct real roots is 0, 1 or 2; the one
      root −b/(2a) (Δ = 0) is rational; for two, the exact sign of a·g(y) says whether y lies strictly
      between them (< 0), on one (= 0) or outside both (> 0), and comparing y with the vertex −b/(2a) says
      which one, or on which side (exact rational arithmetic, no root isolated);
    * higher degree: the real roots of s.poly(x, y) are isolated once per (polynomial, x), as ``Column.locate``
      does, and y is compared with the section's root by ``cmp_rational`` (exact refinement).

    Answers are memoised per point, so a point shared by several boxes is located once, and the column per x.
    """

    def __init__(self, region: ExactRegion2D):
        self.region = region
        self._coeffs: dict[int, list[fmpq_poly]] = {}  # id(section polynomial) -> [c_0(x), c_1(x), ...]
        self._keep: list = []  # the polynomials whose ids key _coeffs, alive as long as the locator
        self._at: dict[tuple[int, int], dict[int, list[fmpq]]] = {}  # x -> id -> [c_0(x), c_1(x), ...] at x
        self._roots: dict[tuple[int, int, int], list] = {}  # (id, x) -> real roots (degree > 2 only)
        self._memo: dict = {}
        self._column: dict[tuple[int, int], int] = {}  # x -> index i of the first critical value >= x

    # -- one comparison -----------------------------------------------------------------------------------

    def _y_coefficients(self, poly, xq: fmpq, at: dict[int, list[fmpq]]) -> list[fmpq]:
        """[c_0(xq), ..., c_d(xq)] with c_d(xq) != 0 (empty if poly(xq, y) = 0); ``at`` is the memo of xq."""
        pid = id(poly)
        hit = at.get(pid)
        if hit is None:
            cs = self._coeffs.get(pid)
            if cs is None:
                by: dict[int, dict[int, int]] = {}
                for (a, b), c in poly.to_dict().items():
                    by.setdefault(int(b), {})[int(a)] = int(c)
                top = max(by, default=-1)
                cs = [fmpq_poly([by[b].get(i, 0) for i in range(max(by[b]) + 1)]) if b in by else fmpq_poly([])
                      for b in range(top + 1)]
                self._coeffs[pid] = cs
                self._keep.append(poly)
            hit = [c(xq) for c in cs]
            while hit and hit[-1] == 0:
                hit.pop()
            at[pid] = hit
        return hit

    def section_cmp(self, section, xq: fmpq, yq: fmpq, at: dict | None = None) -> int:
        """sign(section(xq) − yq), exactly, for a rational xq of the section's column (``at``: the memo of
        the y-coefficients at xq, a fresh one if None)."""
        if at is None:
            at = self._at.setdefault((int(xq.p), int(xq.q)), {})
        g = self._y_coefficients(section.poly, xq, at)
        k = section.index
        if len(g) == 2:
            if k == 0:
                return _sign(-g[0] / g[1] - yq)
        elif len(g) == 3:
            c, b, a = g
            disc = b * b - 4 * a * c
            vertex = -b / (2 * a)
            if disc == 0 and k == 0:
                return _sign(vertex - yq)
            if disc > 0 and k <= 1:
                s = _sign(a * ((a * yq + b) * yq + c))
                side = _sign(yq - vertex)  # != 0 when s >= 0 (the vertex lies strictly between the roots)
                if s < 0:  # r0 < yq < r1
                    return -1 if k == 0 else 1
                if s == 0:  # yq is r0 (left of the vertex) or r1
                    if side < 0:
                        return 0 if k == 0 else 1
                    return -1 if k == 0 else 0
                # outside [r0, r1]: both roots on one side of yq
                return 1 if side < 0 else -1
        return self._cmp_isolated(section, xq, yq, g)

    def _cmp_isolated(self, section, xq: fmpq, yq: fmpq, g: list[fmpq]) -> int:
        """The general comparison (any degree), as Column.locate makes it: the real roots of g (the section's
        polynomial at xq) isolated once per (polynomial, xq), then compared with yq exactly."""
        key = (id(section.poly), int(xq.p), int(xq.q))
        roots = self._roots.get(key)
        if roots is None:
            roots = self._roots[key] = real_roots(fmpq_poly(g or [0]).numer())
        return roots[section.index].cmp_rational(yq)

    # -- one point ----------------------------------------------------------------------------------------

    def _in_column(self, col: Column, xq: fmpq, yq: fmpq) -> bool:
        """Column.locate's binary search with ``section_cmp``, then the cell's truth value."""
        sections, sc = col.sections, self.section_cmp
        at = self._at.setdefault((int(xq.p), int(xq.q)), {})

        def cmp(k: int) -> int:
            return sc(sections[k], xq, yq, at)

        lo, hi = 0, len(col.sections) - 1
        c = cmp(lo)
        if c >= 0:
            return col.sections[lo].inside if c == 0 else col.sectors[-1]
        c = cmp(hi)
        if c <= 0:
            return col.sections[hi].inside if c == 0 else col.sectors[hi]
        while hi - lo > 1:
            mid = (lo + hi) // 2
            c = cmp(mid)
            if c == 0:
                return col.sections[mid].inside
            if c < 0:
                lo = mid
            else:
                hi = mid
        return col.sectors[lo]

    def contains(self, point) -> bool:
        """Exactly ``region.contains(point)`` (see the class docstring)."""
        r = self.region
        try:
            xq, yq = to_fmpq(point[0]), to_fmpq(point[1])
        except TypeError:
            return r.contains(point)  # its InputError (a float is no exact rational)
        key = (int(xq.p), int(xq.q), int(yq.p), int(yq.q))
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        (x0, x1), (y0, y1) = r.box
        if not (x0 <= xq <= x1 and y0 <= yq <= y1):
            return r.contains(point)  # its InputError
        crit = r.critical  # sorted, crit[0] = x0 <= xq <= x1 = crit[-1]
        xkey = key[:2]
        i = self._column.get(xkey)
        if i is None:
            lo, hi = 0, len(crit) - 1  # the first critical value >= xq is in crit[lo + 1 .. hi] or is crit[0]
            if crit[0].cmp_rational(xq) >= 0:
                hi = 0
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if crit[mid].cmp_rational(xq) >= 0:
                    hi = mid
                else:
                    lo = mid
            i = self._column[xkey] = hi
        if crit[i].cmp_rational(xq) == 0:
            hit = r.contains((xq, yq))  # on a vertical line over a rational critical value: its stack
        else:
            hit = self._in_column(r.columns[i - 1], xq, yq)
        self._memo[key] = hit
        return hit


def agreement(exact, boxes, per_kind: int = 1000) -> dict:
    """Do the two independent 2-D methods agree? The corners and centre of each box the branch-and-bound
    proved inside (outside) must be inside (outside) the exact region: every box when there are at most
    ``per_kind`` of a kind, else ``per_kind`` boxes evenly spread over the list. Counts and the first
    disagreement. An ExactRegion2D is queried through a PointLocator (the same answers as its ``contains``);
    of a BoxRegion only the boxes checked are built."""
    where = PointLocator(exact) if isinstance(exact, ExactRegion2D) else exact
    checked, first = 0, None
    for kind, want in (("inside", True), ("outside", False)):
        if isinstance(boxes, BoxRegion):
            step = max(1, -(-boxes.count(kind) // per_kind))
            picked = boxes.every(kind, step)
        else:
            boxes_ = getattr(boxes, kind)
            step = max(1, -(-len(boxes_) // per_kind))
            picked = boxes_[::step]
        for (x0, x1), (y0, y1) in picked:
            for pt in ((x0, y0), (x0, y1), (x1, y0), (x1, y1), ((x0 + x1) / 2, (y0 + y1) / 2)):
                checked += 1
                if where.contains(pt) != want and first is None:
                    first = [str(pt[0]), str(pt[1])]
    return {"points_checked": checked, "agree": first is None, "first_disagreement": first}
