"""Certified lower bounds of the joint spectral radius: spectral radii of products, decided by exact characteristic polynomials and arb root enclosures."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from flint import fmpq_mat, fmpq_poly

from .matrices import _compound2, _product
from .numbers import _arb_to_bounds, _int_root, _q, _rational_root_below, simplest_between


@dataclass
class _Lower:
    word: tuple[int, ...]
    rho: Fraction  # exact rational lower bound of ρ(T_w)^(1/ℓ)
    cert: dict
    eig: complex  # float proposal of the dominant eigenvalue
    rational_eig: Fraction | None  # the dominant eigenvalue when it is rational (then it is exact)
    simple_real: bool  # dominant eigenvalue real, simple and strictly dominant in modulus


def _root_bracket(p: fmpq_poly, root_ball) -> tuple[Fraction, Fraction] | None:
    """Exact rationals x0 ≤ x1 of one sign around a real root of p, with p(x0) p(x1) ≤ 0, checked exactly."""
    lo, hi = _arb_to_bounds(root_ball.real)
    if lo <= 0 <= hi:
        return None
    mag = max(abs(lo), abs(hi))
    w = mag * Fraction(1, 10**13)
    cands = [(simplest_between(lo - w, lo), simplest_between(hi, hi + w)), (lo, hi)]
    for x0, x1 in cands:
        if (x0 > 0) != (x1 > 0) or x0 == 0 or x1 == 0:
            continue
        v0, v1 = p(_q(x0)), p(_q(x1))
        if v0 * v1 <= 0:
            return x0, x1
    return None


def _certify_lower(T: list[fmpq_mat], word: tuple[int, ...], rel: Fraction) -> _Lower | None:
    """A certified lower bound of ρ(T_w)^(1/ℓ), made a simple rational at relative loss ≤ rel."""
    ell = len(word)
    P = _product(T, word)
    p = P.charpoly()
    if p.degree() < 1:
        return None
    roots = p.complex_roots()
    if not roots:
        return None
    # rational roots, exactly
    rat = [(Fraction(int(r.p), int(r.q)), mult) for r, mult in p.roots()]
    mods = [(abs(complex(float(r.real.mid()), float(r.imag.mid()))), r, mult) for r, mult in roots]
    mods.sort(key=lambda t: -t[0])
    top_abs, top, mult = mods[0]
    if top_abs == 0:
        return None
    second = mods[1][0] if len(mods) > 1 else 0.0
    is_real = top.imag.is_exact() and top.imag == 0
    # a conjugate partner of the same modulus, or another root of equal modulus: not strictly dominant
    simple_real = is_real and mult == 1 and second < top_abs * (1 - 1e-12)
    eig = complex(float(top.real.mid()), float(top.imag.mid()))
    rational_eig = None
    if is_real:
        for r, mu in rat:  # the rational root inside the dominant root's ball, if any (decided exactly)
            lo, hi = _arb_to_bounds(top.real)
            if lo <= r <= hi and mu == mult:
                rational_eig = r
    cert: dict[str, Any] = {"product": list(word), "power": ell}
    if rational_eig is not None and mult % 2 == 1:
        x0 = x1 = rational_eig
        kind, bound, expo = "real", abs(rational_eig), ell
    elif is_real and mult % 2 == 1:
        br = _root_bracket(p, top)
        if br is None:
            return None
        x0, x1 = br
        kind, bound, expo = "real", min(abs(x0), abs(x1)), ell
    elif not is_real:
        C = _compound2(P)
        pc = C.charpoly()
        target = top_abs**2
        found = None
        for r, mu in pc.complex_roots():
            if r.imag.is_exact() and r.imag == 0 and mu % 2 == 1:
                if abs(float(r.real.mid()) - target) <= 1e-9 * target:
                    found = r
                    break
        if found is None:
            return _arb_lower(word, top, eig, simple_real)
        br = _root_bracket(pc, found)
        if br is None:
            return _arb_lower(word, top, eig, simple_real)
        x0, x1 = br
        kind, bound, expo = "complex", min(abs(x0), abs(x1)), 2 * ell
        cert["matrix"] = "compound2"
    else:
        return _arb_lower(word, top, eig, simple_real)
    root = None
    if rational_eig is not None and kind == "real":
        pr, qr = _int_root(bound.numerator, expo), _int_root(bound.denominator, expo)
        if pr is not None and qr is not None:
            root = Fraction(pr, qr)  # ρ(T_w)^(1/ℓ) itself: keep it exact
    rho = root if root is not None else _rational_root_below(bound, expo, rel)
    cert.update({"kind": kind, "bracket": [str(x0), str(x1)], "rho": str(rho)})
    if kind == "real":
        cert["matrix"] = "product"
    return _Lower(word, rho, cert, eig, rational_eig if kind == "real" else None, simple_real)


def _arb_lower(word, top, eig, simple_real) -> _Lower | None:
    """A lower bound from the arb enclosure of |λ| only (kind "arb": not re-checkable with fractions)."""
    ell = len(word)
    a = abs(top)
    lo, _ = _arb_to_bounds(a)
    if lo <= 0:
        return None
    rho = _rational_root_below(lo, ell, Fraction(1, 10**12))
    cert = {"product": list(word), "power": ell, "kind": "arb", "abs_eigenvalue_lower": str(lo), "rho": str(rho)}
    return _Lower(tuple(word), rho, cert, eig, None, simple_real)
