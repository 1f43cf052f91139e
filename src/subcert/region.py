"""`subcert region`: the certified region of the norm criterion, in one parameter exactly, in two by boxes.

One computation (Region1D or BoxRegion), three views: JSON, a terminal summary, and a figure (PDF and PNG,
sized for a LaTeX column). Floats appear only in the views.
"""

from __future__ import annotations

import os
from fractions import Fraction

from .analysis import analyze
from .analysis import differences as D
from .analysis.region1d import Region1D, criterion_region
from .analysis.region2d import branch_and_bound
from .atomic import check_path, write_figure
from .errors import InputError
from .options import parse_window  # noqa: F401  (the claims readers import it from here)
from .scheme.model import Scheme


def _end(e, edge=None) -> dict | None:
    if e is None:
        return None
    d = {"exact": str(e), "float": float(e)}
    if edge:
        d["window_edge"] = True
    return d


def _formula(scheme: Scheme, n: int, L: int):
    """The exact norm formula of (1/m S_(n+1))^L, after checking that S_(n+1) exists and L >= 1."""
    if isinstance(L, bool) or not isinstance(L, int) or L < 1:
        raise InputError(f"L must be an integer of at least 1, got {L!r}", key="--L")
    _check_smoothness(scheme, n)
    return analyze(scheme, max_L=L, max_n=n + 1).norm(n + 1, L)


def region_1d(scheme: Scheme, n: int, L: int, window) -> tuple[Region1D, object]:
    """The exact region {p in window : ‖(1/m S_(n+1))^L‖∞ < 1} of a one-parameter family, with its formula."""
    f = _formula(scheme, n, L)
    return criterion_region(f, window), f


def region_1d_dict(reg: Region1D) -> dict:
    return {"param": reg.param, "smoothness": reg.n - 1, "L": reg.L,
            "window": [None if w is None else str(w) for w in reg.window],
            "intervals": [{"lower": _end(iv.lower, iv.edge_lower), "upper": _end(iv.upper, iv.edge_upper)}
                          for iv in reg.intervals],
            "poles": [_end(p) for p in reg.poles], "cells": reg.cells}


def region_2d(scheme: Scheme, n: int, L: int, box, *, workers=1, max_seconds=60.0, progress=None):
    f = _formula(scheme, n, L)
    return branch_and_bound(f, box, workers=workers, max_seconds=max_seconds, progress=progress,
                            target_undecided=Fraction(1, 1000)), f


def region_2d_exact(scheme: Scheme, n: int, L: int, box):
    """The exact two-parameter region (cylindrical algebraic decomposition) with its formula."""
    from .analysis.region2d_exact import exact_region

    f = _formula(scheme, n, L)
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


def text_2d_exact(r) -> str:
    d = r.as_dict()["counts"]
    (x0, x1), (y0, y1) = r.box
    bps = ", ".join(str(p) for p in r.boundary_polynomials()) or "none"
    return (f"exact region over {r.params[0]} in [{x0}, {x1}] x {r.params[1]} in [{y0}, {y1}]: "
            f"{d['columns']} columns, {d['sectors']} sectors ({d['inside_sectors']} inside); "
            f"boundary curves: {bps}")


def plot_2d_exact(r, path: str) -> list[str]:
    """The inside 2-cells of the exact decomposition, drawn from their exact sections (floats for the eye)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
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


def _check_smoothness(scheme: Scheme, n: int) -> None:
    if n < 0:
        raise InputError("--smoothness must be at least 0", key="--smoothness")
    k = D.sigma_multiplicity(D.cyclotomic_multiplicities(scheme.symbol, scheme.arity))
    if k < n + 1:
        raise InputError(f"C^{n} needs sigma_{scheme.arity}(z)^{n + 1} | a(z), but sigma_{scheme.arity}^{k} is the "
                         f"highest power dividing a(z) (generically); use --smoothness {max(k - 1, 0)} or less")


def text_1d(reg: Region1D) -> str:
    lines = [f"C^{reg.n - 1} by ||(1/m S_{reg.n})^{reg.L}||_inf < 1, exactly, for {reg.param} in:"]
    if not reg.intervals:
        lines.append("  (nowhere in the window)")
    for iv in reg.intervals:
        lo = "-inf" if iv.lower is None else f"{iv.lower}  (≈ {float(iv.lower):.12g})"
        hi = "+inf" if iv.upper is None else f"{iv.upper}  (≈ {float(iv.upper):.12g})"
        lines.append(f"  ({lo},\n   {hi})")
    if reg.poles:
        lines.append("the window contains poles of the family, where it is split: "
                     + ", ".join(f"{p} (≈ {float(p):.6g})" for p in reg.poles))
    return "\n".join(lines)


def text_2d(res) -> str:
    a = res.areas
    total = a["total"]
    (x0, x1), (y0, y1) = res.box
    return (f"boxes over {res.params[0]} in [{x0}, {x1}] x {res.params[1]} in [{y0}, {y1}]: "
            f"inside {float(a['inside_area']):.6g}, "
            f"outside {float(a['outside_area']):.6g}, undecided {float(a['undecided_area']):.6g} "
            f"({100 * float(a['undecided_area'] / total):.4f}% of the window)"
            + ("  [partial: stopped by the time limit]" if res.partial else ""))


def plot_1d(reg: Region1D, formula, path: str, window) -> list[str]:
    """The norm along the parameter (floats, for the eye) with the exact region shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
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
