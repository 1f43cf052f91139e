"""The paper's figures regenerated: limit curves against the control polygon, the basic limit function φ and
its derivatives. Subdivision is exact (FLINT rationals); floats appear only when drawing.

``make_figures(scheme, out_dir, params_list, steps=3)`` writes, for every parameter point,
``limit-<slug>.pdf/.png`` (k steps of a closed control polygon), ``phi-<slug>.pdf/.png`` (φ from the delta
sequence) and ``phi-d<r>-<slug>.pdf/.png`` for the derivatives r = 1.. that the norm criterion certifies
(C^r proved at that point with L ≤ 3), up to ``derivatives``. Files are byte-identical across runs: Agg
backend, no dates or software names in the metadata, a fixed SVG hash salt, fixed sizes (3.2 in wide).
"""

from __future__ import annotations

import math
import os
from fractions import Fraction
from typing import Any, Mapping, Sequence

from flint import fmpq

from ..analysis import analyze
from ..atomic import make_folder, safe_filename, write_figure
from ..exact import expr as _expr
from ..exact.ratfunc import to_fraction
from ..scheme.model import Scheme

WIDTH_IN = 3.2
DPI = 200
# A closed, non-convex control polygon (the paper does not print its polygon).
DEFAULT_POLYGON = ((0, 0), (4, 0), (5, 3), (3, 5), (2, 2), (0, 4), (-1, 2))

# The parameter values of He et al. (2025), Section 3.3 / Figures 1 and 2(c): omega = 0.003 and mu3 in the
# printed C^0, C^1, C^2 ranges — 0.37 (C^0, not C^1 by the L = 1 criterion), 0.375 (C^1, not C^2) and 0.3734
# (C^2, the paper's Figure 2(c)). The paper does not print the mu3 of Figure 1; these are chosen inside the
# audit's exact intervals.
HE2025_SECTION_3_3 = (
    ("C0", {"omega": "0.003", "mu3": "0.37"}),
    ("C1", {"omega": "0.003", "mu3": "0.375"}),
    ("C2", {"omega": "0.003", "mu3": "0.3734"}),
)


def _mask(scheme: Scheme) -> tuple[int, list[fmpq]]:
    first, _ = scheme.support()
    return first, [c.constant_value() for c in scheme.mask()]


def subdivide_closed(scheme: Scheme, points: Sequence[Sequence[Any]], steps: int) -> list[tuple[fmpq, ...]]:
    """``steps`` rounds of p_i ← Σ_j a_(i−mj) p_j on a closed polygon (indices mod its length), exactly.

    ``scheme`` must have no free parameters; points are exact (ints, Fractions, strings)."""
    first, a = _mask(scheme)
    m = scheme.arity
    pts = [tuple(fmpq(to_fraction(_q(c)).numerator, to_fraction(_q(c)).denominator) for c in p) for p in points]
    last = first + len(a) - 1
    for _ in range(steps):
        n = len(pts)
        dim = len(pts[0])
        new = []
        for i in range(m * n):
            acc = [fmpq(0)] * dim
            for j in range(-((last - i) // m), (i - first) // m + 1):  # first <= i - m j <= last
                c = a[i - m * j - first]
                if c != 0:
                    pj = pts[j % n]
                    for d in range(dim):
                        acc[d] += c * pj[d]
            new.append(tuple(acc))
        pts = new
    return pts


def basic_limit_values(scheme: Scheme, steps: int) -> tuple[list[Fraction], list[fmpq]]:
    """(x_i, p^k_i): ``steps`` rounds from the delta sequence, exactly, with p^k_i attached to
    x_i = (i − τ(m^k − 1)/(m − 1))/m^k (the convention φ(x) = Σ a_k φ(mx − k + τ), τ = a'(1)/m), so
    that p^k_i → φ(x_i) as k → ∞ for a convergent scheme."""
    first, a = _mask(scheme)
    m = scheme.arity
    vals = {0: fmpq(1)}
    for _ in range(steps):
        lo, hi = min(vals), max(vals)
        new = {}
        for i in range(m * lo + first, m * hi + first + len(a)):
            acc = fmpq(0)
            for j in range(-((first + len(a) - 1 - i) // m), (i - first) // m + 1):
                v = vals.get(j)
                if v is not None:
                    acc += a[i - m * j - first] * v
            new[i] = acc
        vals = new
    tau = to_fraction(scheme.symbol.derivative_at_one(1).constant_value()) / m
    M = m**steps
    shift = tau * (M - 1) / (m - 1)
    idx = sorted(vals)
    return [(Fraction(i) - shift) / M for i in idx], [vals[i] for i in idx]


def divided_differences(xs: list[Fraction], ys: list[fmpq], order: int, scale: int) -> tuple[list[Fraction], list[fmpq]]:
    """``order`` rounds of (y_(i+1) − y_i)·scale at the midpoints (scale = m^k, the lattice spacing⁻¹)."""
    for _ in range(order):
        ys = [(ys[i + 1] - ys[i]) * scale for i in range(len(ys) - 1)]
        xs = [(xs[i] + xs[i + 1]) / 2 for i in range(len(xs) - 1)]
    return xs, ys


def _q(v) -> Fraction:
    if isinstance(v, str):
        return _expr.constant(v)
    return to_fraction(v)


def _f(q) -> float:
    q = to_fraction(q)
    return q.numerator / q.denominator


def _slug(label: str | None, params: Mapping[str, Any], name: str | None = None) -> str:
    """The file stem of a figure: ``label`` if given; else ``name`` (the scheme's) followed by the parameter
    values (``w=1/16`` -> ``w1_16``, ``0.003`` -> ``0p003``, a minus sign -> ``m``), so that figures of different
    schemes and parameters never share a file name."""
    values = "-".join(f"{k}{str(v).replace('.', 'p').replace('/', '_').replace('-', 'm')}"
                      for k, v in sorted(params.items()))
    if label:
        text = str(label)
    elif name:
        text = name + ("-" + values if values else "")
    else:
        text = values or "scheme"
    return safe_filename(text, dots=False)


def _param_math(params: Mapping[str, Any]) -> str:
    import sympy

    return ", ".join(f"${sympy.latex(sympy.Symbol(k))} = {v}$" for k, v in sorted(params.items()))


def pyplot():
    """matplotlib.pyplot on the Agg backend with subcert's style set: every figure of subcert is drawn through
    this, so that its bytes do not depend on which other figures the process drew before it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"svg.hashsalt": "subcert", "font.size": 8, "axes.linewidth": 0.6,
                         "xtick.major.width": 0.6, "ytick.major.width": 0.6, "path.simplify": False})
    return plt


def _save(fig, stem: str) -> list[str]:
    import matplotlib.pyplot as plt

    out = []
    for ext, meta in ((".pdf", {"CreationDate": None, "Creator": None, "Producer": None}),
                      (".png", {"Software": None})):
        out.append(write_figure(fig, stem + ext, dpi=DPI, metadata=meta))
    plt.close(fig)
    return out


def _normalise(params_list) -> list[tuple[str | None, dict[str, Any]]]:
    out = []
    for item in params_list:
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], Mapping):
            out.append((item[0], dict(item[1])))
        else:
            out.append((None, dict(item)))
    return out


def make_figures(scheme: Scheme, out_dir: str, params_list: Sequence = ({},), steps: int = 3,
                 polygon: Sequence[Sequence[Any]] = DEFAULT_POLYGON, phi_steps: int | None = None,
                 derivatives: int = 2, name: str | None = None) -> list[str]:
    """Write the figures for each entry of ``params_list`` into ``out_dir``; return the paths (PDF, PNG pairs).

    ``params_list``: dicts {parameter: exact value (str such as "0.003", int, Fraction)} or (label, dict)
    pairs; the label names the files (else ``name``, e.g. the scheme file's stem, and the parameter values:
    ``limit-dyn-levin-gregory-4point-family-w1_16.pdf``). For a scheme without parameters pass
    ``[{}]``. ``steps``: subdivision rounds of the control polygon; ``phi_steps``: rounds for φ (default: the
    least k with m^k ≥ 1000). Every point must fix every parameter (the scheme's ``at`` raises otherwise, and
    DomainError at a pole). Derivative figures are drawn only up to the smoothness the norm criterion
    proves at that point, so that no figure suggests a derivative that is not known to exist.
    """
    plt = pyplot()
    make_folder(out_dir)
    m = scheme.arity
    k_phi = phi_steps if phi_steps is not None else max(1, math.ceil(math.log(1000) / math.log(m) - 1e-9))
    written: list[str] = []
    for label, params in _normalise(params_list):
        exact = {k: _q(v) for k, v in params.items()}
        s = scheme.at(exact) if exact or scheme.is_parametric else scheme
        slug = _slug(label, params, name)
        title = _param_math(params)

        # (a) the control polygon and the polygon after `steps` rounds
        pts = subdivide_closed(s, polygon, steps)
        fig, ax = plt.subplots(figsize=(WIDTH_IN, WIDTH_IN * 0.85))
        cx = [_f(_q(p[0])) for p in polygon] + [_f(_q(polygon[0][0]))]
        cy = [_f(_q(p[1])) for p in polygon] + [_f(_q(polygon[0][1]))]
        ax.plot(cx, cy, "-o", color="tab:blue", lw=0.8, ms=2.5, label="control polygon")
        px = [_f(p[0]) for p in pts] + [_f(pts[0][0])]
        py = [_f(p[1]) for p in pts] + [_f(pts[0][1])]
        ax.plot(px, py, "-", color="tab:red", lw=0.9, label=f"after {steps} steps")
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        if title:
            ax.set_title(title, fontsize=8)
        fig.legend(fontsize=6, loc="lower center", ncol=2, frameon=False)
        fig.tight_layout(rect=(0, 0.06, 1, 1))
        written += _save(fig, os.path.join(out_dir, f"limit-{slug}"))

        # (b) the basic limit function and the certified derivatives
        xs, ys = basic_limit_values(s, k_phi)
        an = analyze(s, max_L=3)
        proved = an.continuity_proved if an.continuity_proved is not None else -1
        M = m**k_phi
        for r in range(0, min(derivatives, proved) + 1) if proved >= 0 else [0]:
            dx, dy = divided_differences(xs, ys, r, M)
            fig, ax = plt.subplots(figsize=(WIDTH_IN, WIDTH_IN * 0.62))
            ax.plot([_f(x) for x in dx], [_f(y) for y in dy], "-", color="black", lw=0.8)
            ax.axhline(0, color="gray", lw=0.4)
            name = r"\varphi" + "'" * r if r <= 3 else rf"\varphi^{{({r})}}"
            ax.set_ylabel(f"${name}$")
            ax.set_xlabel("$x$")
            cert = f"$C^{{{proved}}}$ proved" if proved >= 0 else "convergence not proved"
            ax.set_title((title + "; " if title else "") + cert, fontsize=7)
            fig.tight_layout()
            stem = f"phi-{slug}" if r == 0 else f"phi-d{r}-{slug}"
            written += _save(fig, os.path.join(out_dir, stem))
    return written
