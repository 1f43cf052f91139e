"""What the ``interpolatory`` and ``prescribed_values`` kinds share: the limit_values step of an analysis's exact
lattice eigenvector of phi, and the C^0 convergence proof (Dyn's criterion) that makes those values phi's.

Each function returns the step(s) it built, or a str: the reason there is none (the kind turns it into
``unproved(reason)``)."""

from __future__ import annotations

import math
from fractions import Fraction

from ...certify import writer as W
from .common import F, fam_or_mask

CONVERGENCE_MAX_L = 3        # the powers L tried for the C^0 criterion of an interpolatory claim
CONVERGENCE_TRIES = 400      # the rational points of a family tried for it

LATTICE_NOTE = ("phi(j/T) = the values given, wherever the scheme converges to a continuous limit and the eigenvalue "
                "1 of the lattice matrix is simple (checked at the rank point, so outside a proper algebraic subset "
                "for a family); convergence itself is the norm step beside this one")

CONVERGENCE_NOTE = ("C^0 by Dyn's criterion (sigma_m | a, a(1) = m, ||(1/m S_1)^L|| < 1): the scheme converges here, "
                    "so phi is continuous and its lattice values are those of the limit_values step")


def lattice_step(s, an, interpolatory=None, rank_point=None, expect="holds") -> dict | str:
    """The limit_values step of the analysis ``an``'s exact lattice eigenvector (or the reason there is none);
    ``rank_point`` the point of a family where simplicity (and, with expect='fails', the failure of
    ``interpolatory``) is checked (default: one the writer finds)."""
    lv = an.lattice
    if lv is None or lv.values is None:
        return "the lattice values of phi are not determined"
    is_fam, obj, shift = fam_or_mask(s)
    vals = {Fraction(j, lv.T): (v if is_fam else F(v.constant_value())) for j, v in zip(lv.indices, lv.values)
            if not v.is_zero()}
    try:
        return W.limit_values_step(obj, s.arity, vals, shift=shift, interpolatory=interpolatory,
                                   rank_point=rank_point, expect=expect)
    except ValueError as exc:
        return f"the lattice values are not certified ({exc})"


def _simple_rationals():
    """0, 1, -1, 2, -2, 1/2, -1/2, 3/2, ..., the dyadic rationals in [-2, 2] of denominator <= 16 by height."""
    out = []
    for q in (1, 2, 4, 8, 16):
        out += [Fraction(sg * p, q) for p in range(0, 2 * q + 1) if math.gcd(p, q) == 1
                for sg in ((1, -1) if p else (1,))]
    return out


def _convergence_points(names):
    """Candidate rational points of a family (simplest first): pairs ordered by the larger index."""
    vals = _simple_rationals()
    if len(names) == 1:
        return [{names[0]: v} for v in vals]
    if len(names) == 2:
        out = []
        for top in range(len(vals)):
            out += [{names[0]: vals[i], names[1]: vals[top]} for i in range(top)]
            out += [{names[0]: vals[top], names[1]: vals[j]} for j in range(top + 1)]
        return out
    return []


def _convergence_norm(obj, m, point=None):
    """A norm step ||(1/m S_1)^L|| < 1 for the smallest L <= CONVERGENCE_MAX_L where it holds, or None."""
    for L in range(1, CONVERGENCE_MAX_L + 1):
        if m**L > 256:
            break
        try:
            return W.norm_step(obj, m, 1, L, "<", 1, point=point)
        except (ValueError, ZeroDivisionError, ArithmeticError):
            continue
    return None


def convergent_lattice(s, an, interpolatory=None, expect="holds") -> list | str:
    """[limit_values step, C^0 norm step] with notes: the lattice values of phi (of ``an``) and a convergence proof
    (Dyn's criterion) of the mask of ``s`` or, for a family, of the simplest rational member found where it holds
    (and the limit_values step can be written), which is then the limit_values step's rank point; or the reason
    there is none."""
    is_fam, obj, _ = fam_or_mask(s)
    points = _convergence_points(list(obj.vars))[:CONVERGENCE_TRIES] if is_fam else [None]
    for pt in points:
        conv = _convergence_norm(obj, s.arity, point=pt)
        if conv is None:
            continue
        step = lattice_step(s, an, interpolatory=interpolatory, rank_point=pt, expect=expect)
        if isinstance(step, dict):
            return [{**step, "note": LATTICE_NOTE}, {**conv, "note": CONVERGENCE_NOTE}]
        if not is_fam:
            return step
    return "C^0 is not proved by the norm criterion" + (
        " at any rational member tried (with a simple lattice eigenvalue there)" if is_fam else "")
