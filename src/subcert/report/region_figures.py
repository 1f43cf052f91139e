"""Pictures of certified regions, and of printed regions against them (they prove nothing; floats only).

The criterion regions of `subcert region --plot` (plot_1d, plot_2d, plot_2d_exact) and the figures of the
certificate report. Every figure is written as PDF and PNG with no dates in the metadata (deterministic bytes).

For a pencil family (effective.py) the certified criterion region is a band t in (t_lo, t_hi) of the
invariant t = (y − y*)/(x − x*); the printed set is drawn in the same (x, t) coordinates, so a reader sees at
once whether the print lies inside the band (confirmed) or leaves it (the witness region). Floats only:
the verdicts are in the audit, exactly.
"""

from __future__ import annotations

import os
from fractions import Fraction
from typing import Sequence

import numpy as np

from ..analysis.region1d import Region1D
from ..atomic import check_path, write_figure
from ..exact import expr as _expr
from .figures import pyplot


class _Floats(_expr.Algebra):
    """numpy evaluation of a printed expression (display only: nan where a sqrt argument is negative)."""

    def __init__(self, names):
        self.names = names

    def num(self, q):
        return float(q)

    def name(self, n):
        return self.names[n]

    def div(self, a, b):
        with np.errstate(divide="ignore", invalid="ignore"):
            return a / b

    def sqrt(self, a):
        with np.errstate(invalid="ignore"):
            return np.sqrt(a)


_OPS = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}


def printed_mask(branches, names: dict) -> np.ndarray:
    """Where a union of conjunctions of printed conditions holds on a grid (floats; display only)."""
    alg = _Floats(names)
    out = None
    for conds in branches:
        m = None
        for c in conds:
            lhs, rhs = _expr.evaluate(c.lhs, alg), _expr.evaluate(c.rhs, alg)
            with np.errstate(invalid="ignore"):
                v = _OPS.get(c.op, np.less)(lhs, rhs)
            m = v if m is None else (m & v)
        out = m if out is None else (out | m)
    return out


def pencil_region_figure(path: str, params: Sequence[str], apex, branches, certified: Sequence[tuple],
                         invariant: str, title: str, window=(-10.0, 10.0)) -> list[str]:
    """Draw the printed set and the certified band in the coordinates (x, t): PDF and PNG at ``path``."""
    plt = pyplot()

    x, y = params
    ax0, ay0 = float(apex[0]), float(apex[1])
    ends = [float(e) for iv in certified for e in iv if e is not None]
    lo, hi = (min(ends), max(ends)) if ends else (-1.0, 1.0)
    w = max(hi - lo, 1e-9)
    t0, t1 = lo - 3 * w, hi + 3 * w
    xs = np.linspace(window[0], window[1], 801)
    ts = np.linspace(t0, t1, 601)
    X, T = np.meshgrid(xs, ts)
    Y = ay0 + T * (X - ax0)
    inside = printed_mask(branches, {x: X, y: Y})
    fig, ax = plt.subplots(figsize=(3.4, 2.6))
    for a, b in certified:
        ax.axhspan(t0 if a is None else float(a), t1 if b is None else float(b), color="tab:green", alpha=0.35, lw=0,
                   label="certified (exact ends)")
    ax.contourf(X, T, inside.astype(float), levels=[0.5, 1.5], colors=["tab:red"], alpha=0.35)
    ax.contour(X, T, inside.astype(float), levels=[0.5], colors=["tab:red"], linewidths=0.6)
    ax.plot([], [], color="tab:red", lw=4, alpha=0.35, label="printed")
    ax.axvline(ax0, color="gray", lw=0.5, ls=":")
    ax.set_xlim(window)
    ax.set_ylim(t0, t1)
    ax.set_xlabel(x)
    ax.set_ylabel("t = " + invariant, fontsize=6)
    ax.set_title(title, fontsize=7)
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax.legend(uniq.values(), uniq.keys(), fontsize=6, loc="upper right")
    fig.tight_layout()
    return _save(fig, path)  # creates the folder, or names it in an OutputError


def holder_curve_figure(best, name: str, path: str) -> list[str]:
    """Certified lower and upper bounds of the Hölder exponent along a grid (floats for the eye; the bounds
    themselves are exact rationals in the results), the best grid point marked: PDF and PNG at ``path``."""
    plt = pyplot()

    pts = [(float(v), h.lower_float, h.upper_float) for v, h in best.curve if h.convergent and h.upper is not None]
    fig, ax = plt.subplots(figsize=(3.4, 2.4))
    if pts:
        xs, lo, up = zip(*pts)
        ax.fill_between(xs, lo, up, color="tab:blue", alpha=0.3, lw=0)
        ax.plot(xs, lo, lw=0.8, color="tab:blue", marker=".", ms=2, label=r"certified bounds of $\alpha$")
        ax.plot(xs, up, lw=0.8, color="tab:blue")
        for n in range(0, int(max(up)) + 1):
            ax.axhline(n, color="gray", lw=0.4, ls=":")
    if best.value is not None:
        ax.plot([float(best.value)], [best.result.lower_float], "o", ms=3, color="tab:red", label="best grid point")
    ax.set_xlabel(name)
    ax.set_ylabel(r"Hölder exponent $\alpha$")
    ax.legend(fontsize=6)
    fig.tight_layout()
    return _save(fig, path)  # creates the folder, or names it in an OutputError


def plot_2d_exact(r, path: str) -> list[str]:
    """The inside 2-cells of the exact decomposition, drawn from their exact sections (floats for the eye)."""
    plt = pyplot()
    from flint import fmpq

    fig, ax = plt.subplots(figsize=(3.4, 3.0))
    for col in r.columns:
        inner = col.lower.rational_between(col.upper)  # a rational inside the column
        a, b = float(col.lower), float(col.upper)
        xs = [a + (b - a) * (i + 0.5) / 24 for i in range(24)]
        xq = [fmpq(Fraction(x).limit_denominator(10**6).numerator, Fraction(x).limit_denominator(10**6).denominator)
              for x in xs]
        xq = [q if col.lower < q < col.upper else inner for q in xq]
        for k, inside in enumerate(col.sectors):
            if not inside:
                continue
            low = [float(col.sections[k].at(q)) for q in xq]
            up = [float(col.sections[k + 1].at(q)) for q in xq]
            ax.fill_between([float(q.p) / float(q.q) for q in xq], low, up, color="tab:green", lw=0)
    return _save_box_figure(fig, ax, r.box, r.params, path)


def plot_1d(reg: Region1D, formula, path: str, window) -> list[str]:
    """The norm along the parameter (floats, for the eye) with the exact region shaded."""
    plt = pyplot()

    ends = [float(e) for iv in reg.intervals for e in (iv.lower, iv.upper) if e is not None]
    lo = float(window[0]) if window[0] is not None else (min(ends) - 0.5 * (max(ends) - min(ends) + 1) if ends else -1)
    hi = float(window[1]) if window[1] is not None else (max(ends) + 0.5 * (max(ends) - min(ends) + 1) if ends else 1)
    xs, ys = [], []
    for i in range(401):
        x = lo + (hi - lo) * i / 400
        try:
            v = float(formula.value({reg.param: Fraction(x).limit_denominator(10**9)}))
        except Exception:  # a pole: leave a gap
            v = float("nan")
        xs.append(x)
        ys.append(v)
    fig, ax = plt.subplots(figsize=(3.4, 2.4))
    ax.plot(xs, ys, lw=1, color="black", label="norm")
    ax.axhline(1, color="gray", lw=0.6, ls="--")
    for iv in reg.intervals:
        a = lo if iv.lower is None else float(iv.lower)
        b = hi if iv.upper is None else float(iv.upper)
        ax.axvspan(a, b, color="tab:green", alpha=0.25, lw=0)
    ax.set_yscale("log")
    ax.set_xlabel(reg.param)
    ax.set_ylabel(rf"$\|(\frac{{1}}{{m}}S_{reg.n})^{reg.L}\|_\infty$")
    ax.set_xlim(lo, hi)
    fig.tight_layout()
    return _save(fig, path)


def plot_2d(res, path: str) -> list[str]:
    plt = pyplot()
    from matplotlib.collections import PolyCollection

    fig, ax = plt.subplots(figsize=(3.4, 3.0))
    for boxes, color in ((res.outside, "#e8e8e8"), (res.inside, "tab:green"), (res.undecided, "tab:red")):
        polys = [[(float(x0), float(y0)), (float(x1), float(y0)), (float(x1), float(y1)), (float(x0), float(y1))]
                 for (x0, x1), (y0, y1) in boxes]
        # rasterised: a window has ~10^5 boxes, far too many vector paths for a LaTeX figure
        ax.add_collection(PolyCollection(polys, facecolors=color, edgecolors="none", rasterized=True))
    return _save_box_figure(fig, ax, res.box, res.params, path)


def _save_box_figure(fig, ax, box, params, path: str) -> list[str]:
    """A two-parameter figure: the axes span the box, labelled by the parameters; then saved."""
    (x0, x1), (y0, y1) = box
    ax.set_xlim(float(x0), float(x1))
    ax.set_ylim(float(y0), float(y1))
    ax.set_xlabel(params[0])
    ax.set_ylabel(params[1])
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path: str) -> list[str]:
    import matplotlib.pyplot as plt

    stem = os.path.splitext(check_path(path))[0]
    out = []
    try:
        for ext in (".pdf", ".png"):
            # deterministic files: no creation dates in the metadata
            meta = {"CreationDate": None} if ext == ".pdf" else {"Software": None}
            out.append(write_figure(fig, stem + ext, dpi=200, metadata=meta))
    finally:
        plt.close(fig)
    return out
