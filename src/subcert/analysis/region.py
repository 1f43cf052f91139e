"""The certified region of the norm criterion ‖(1/m S_(n+1))^L‖∞ < 1 (a proof of C^n where it holds).

One parameter: the exact region, ``region_1d`` (analysis.region1d, where it lives, with ``norm_formula_for``:
`subcert region` without --box imports that module only, not the 2-D engines). Two parameters: certified boxes
(analysis.region_boxes) or the exact cylindrical decomposition (analysis.region2d_exact), and a check that the
two agree. Every function first checks that C^n can be asked of the scheme (σ_m(z)^(n+1) divides a(z)) and
that L >= 1; the views are in views/region_text.py and views/region_json.py, the figures in
report/region_figures.py.
"""

from __future__ import annotations

from fractions import Fraction

from ..scheme.model import Scheme
from .region1d import norm_formula_for, region_1d, regions_1d
from .region_boxes import branch_and_bound
from .region2d_exact import exact_region

__all__ = ["norm_formula_for", "region_1d", "regions_1d", "region_2d", "region_2d_exact", "agreement"]


def region_2d(scheme: Scheme, n: int, L: int, box, *, workers=1, max_seconds=60.0, progress=None):
    """Certified inside/outside boxes of the two-parameter region (branch and bound), with the formula."""
    f = norm_formula_for(scheme, n, L)
    return branch_and_bound(f, box, workers=workers, max_seconds=max_seconds, progress=progress,
                            target_undecided=Fraction(1, 1000)), f


def region_2d_exact(scheme: Scheme, n: int, L: int, box):
    """The exact two-parameter region (cylindrical algebraic decomposition) with its formula."""
    f = norm_formula_for(scheme, n, L)
    return exact_region(f, box), f


def agreement(exact, boxes, per_kind: int = 1000) -> dict:
    """Do the two independent 2-D methods agree? The corners and centre of each box the branch-and-bound
    proved inside (outside) must be inside (outside) the exact region: every box when there are at most
    ``per_kind`` of a kind, else ``per_kind`` boxes evenly spread over the list. Counts and the first
    disagreement."""
    checked, first = 0, None
    for boxes_, want in ((boxes.inside, True), (boxes.outside, False)):
        step = max(1, -(-len(boxes_) // per_kind))
        for (x0, x1), (y0, y1) in boxes_[::step]:
            for pt in ((x0, y0), (x0, y1), (x1, y0), (x1, y1), ((x0 + x1) / 2, (y0 + y1) / 2)):
                checked += 1
                if exact.contains(pt) != want and first is None:
                    first = [str(pt[0]), str(pt[1])]
    return {"points_checked": checked, "agree": first is None, "first_disagreement": first}
