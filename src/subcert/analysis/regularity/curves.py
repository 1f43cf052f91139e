"""Families on grids: certified Hölder bounds at grid values, the best grid point. Nothing is claimed between grid points."""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Iterable, Mapping

from ...errors import InputError
from .engine import Progress, holder_exponent
from .results import GridBest, HolderResult


def holder_curve(scheme_family, param: str, values: Iterable, fixed: Mapping[str, Any] | None = None,
                 progress: Progress | None = None, **kw) -> list[tuple[Fraction, HolderResult]]:
    """[(value, holder_exponent(family at {param: value, **fixed}))] for each grid value, in order.

    Each entry carries its own guarantee (see holder_exponent); nothing is claimed between grid points.
    InputError if ``param`` is not a parameter of the family or a parameter is left unset.
    """
    fixed = dict(fixed or {})
    if param not in scheme_family.params:
        raise InputError(f"{param!r} is not a parameter of the family (parameters: {', '.join(scheme_family.params)})")
    values = [Fraction(v) for v in values]
    out = []
    for i, v in enumerate(values):
        member = scheme_family.at({**fixed, param: v})
        out.append((v, holder_exponent(member, **kw)))
        if progress:
            progress(i + 1, len(values))
    return out


def best_on_grid(scheme_family, param: str, values: Iterable, fixed: Mapping[str, Any] | None = None,
                 progress: Progress | None = None, **kw) -> GridBest:
    """The grid value p* with the largest certified lower bound L* of α, and what that proves.

    Certified: α(p*) ≥ L* and α(p_i) ≤ U_i at every other grid point. p* is the certified best of the grid
    exactly when L* > U_i for every i ≠ *; otherwise ``not_excluded`` lists the grid points that may be
    better. Nothing is claimed between grid points.
    """
    curve = holder_curve(scheme_family, param, values, fixed, progress=progress, **kw)
    return best_of(curve, param, fixed)


def best_of(curve: list[tuple[Fraction, HolderResult]], param: str, fixed: Mapping[str, Any] | None = None) -> GridBest:
    """best_on_grid's conclusion for already computed (value, result) pairs (e.g. the union of refined grids)."""
    conv = [(v, r) for v, r in curve if r.convergent and r.lower is not None]
    if not conv:
        return GridBest(param, None, None, False, [], "no grid point gives a convergent scheme", curve)
    v_best, r_best = max(conv, key=lambda t: t[1].lower)
    L = r_best.lower
    others = [(v, r) for v, r in curve if v != v_best]
    not_excl = [v for v, r in others if r.convergent and (r.upper is None or r.upper >= L)]
    fixed_s = ", ".join(f"{k} = {v}" for k, v in (fixed or {}).items())
    grid = f"the grid of {len(curve)} values of {param}" + (f" (with {fixed_s})" if fixed_s else "")
    if not not_excl:
        st = (f"on {grid}, alpha({param} = {v_best}) >= {L} (~{float(L):.7f}) and every other grid point p_i has "
              f"alpha(p_i) <= U_i < {L}; so {param} = {v_best} is the best grid point. Nothing is claimed between grid points.")
    else:
        st = (f"on {grid}, alpha({param} = {v_best}) >= {L} (~{float(L):.7f}); the grid points "
              f"{', '.join(str(v) for v in not_excl)} have upper bounds >= {L} and are not excluded. "
              "Nothing is claimed between grid points.")
    return GridBest(param, v_best, r_best, not not_excl, not_excl, st, curve)


def refined_curve(scheme_family, param: str, lo: Fraction, hi: Fraction, points: int, refine: int = 0,
                  fixed: Mapping[str, Any] | None = None, progress=None, **kw) -> tuple[GridBest, Fraction]:
    """Certified Hölder bounds on an equally spaced grid of ``points`` values of ``param`` in [lo, hi], then
    ``refine`` rounds, each a grid of the same size spanning the best point's two neighbours. Returns the
    conclusion over every point computed (best_of) and the last grid step. ``progress(i, n, round)``."""
    curve: dict = {}
    h = (hi - lo) / (points - 1)
    for rnd in range(refine + 1):
        h = (hi - lo) / (points - 1)
        grid = [lo + h * i for i in range(points)]
        best = best_on_grid(scheme_family, param, grid, fixed,
                            progress=(lambda i, n, r=rnd: progress(i, n, r)) if progress else None, **kw)
        curve.update(dict(best.curve))
        if best.value is None:
            break
        lo, hi = max(lo, best.value - h), min(hi, best.value + h)
    return best_of(sorted(curve.items()), param, fixed), h
