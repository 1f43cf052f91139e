"""What the kind modules share: the :class:`~subcert.claims.model.Proof` constructors, exact helpers to state a
scheme's mask for the step builders, and small exact helpers several kinds use (certify/assemble.py imports some
of them too)."""

from __future__ import annotations

from fractions import Fraction

from ...analysis.design import first_nonzero_point
from ...certify import writer as W
from ...errors import DomainError
from ...exact.ratfunc import to_fraction
from ..model import Proof

# The standard-library checker does about 5·10^5 exact Fraction products per second on one core of the test
# machine (measured: the six-ary family of proofs/he2025 at L = 3, 216 residue classes, ~1.4·10^5 products in
# 0.3 s). A norm step whose product count exceeds this budget (≈ 1 s) is left out of certificates.
CHECK_BUDGET_OPS = 450_000


def proved(steps, schemes, scope: str | None = None) -> Proof:
    """The steps that re-prove a verdict, the scheme ids they bind to, and (optionally) what they certify."""
    return Proof(steps=tuple(steps), schemes=tuple(schemes), scope=scope)


def unproved(reason: str) -> Proof:
    """No certificate form for this verdict, and why."""
    return Proof(reason=reason)


UNDETERMINED = unproved("the verdict is undetermined: nothing was proved")


def F(x) -> Fraction:
    """An exact rational (int, str, Fraction or fmpq) as a Fraction."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, int):
        return Fraction(x)
    if isinstance(x, str):
        return Fraction(x)
    v = W.q(x)
    return Fraction(int(v.p), int(v.q))


def numeric_mask(scheme) -> tuple[list, int]:
    """(a_first..a_last as fmpq, first) of a scheme without parameters."""
    return [c.constant_value() for c in scheme.mask()], scheme.support()[0]


def witness(step: dict) -> dict:
    return W.with_role(step, "witness")


def correction(step: dict) -> dict:
    return W.with_role(step, "correction")


def fam_or_mask(s):
    """(True, Family, shift) of a family or (False, coefficients, shift) of a scheme without parameters."""
    return symbol_mask(s.symbol)


def symbol_mask(symbol):
    """``fam_or_mask`` of a Laurent symbol: (True, Family, shift) over parameters, (False, coefficients, shift)
    without them."""
    if symbol.ring.params:
        return (True, *W.family_from_laurent(symbol))
    return False, [c.constant_value() for c in symbol.coefficients()], symbol.support()[0]


def quantity_step(is_fam, obj, m, quantity, value, shift, k=None, expect="holds"):
    """A family_value (family) or value (numeric) step: ``quantity`` equals ``value`` (a RatFunc or rational)."""
    if is_fam:
        return W.family_value_step(quantity, obj, m, value, k=k, shift=shift, expect=expect)
    v = value.constant_value() if hasattr(value, "constant_value") else value
    return W.value_step(quantity, obj, m, k=k, shift=shift, value=v, expect=expect)


def poly_dict(p) -> dict:
    """{exponent tuple: coefficient} of an fmpq_mpoly."""
    return {tuple(int(x) for x in e): c for e, c in p.to_dict().items()}


def probe_point(names, i: int) -> dict[str, Fraction]:
    """The i-th of the small rational points the kinds try in turn: (3 + 2i + j)/(7 + 3j + i) for the j-th name."""
    return {v: Fraction(3 + 2 * i + j, 7 + 3 * j + i) for j, v in enumerate(names)}


def pencil(ctx, sid):
    """(family, shift, reduced family in t, effective parameters) of a verified pencil family, or None."""
    eff = ctx.effective(sid)
    if eff.reduced is None or eff.invariant is None:
        return None
    fam, shift = W.family_from_laurent(ctx.schemes[sid].symbol)
    red, _ = W.family_from_laurent(eff.reduced.symbol)
    return fam, shift, red, eff


def norm_ops(mask_len: int, m: int, n: int, L: int) -> int:
    """The number of exact products the checker's norm recomputation does (its schoolbook products)."""
    s = max(mask_len - 1 - n * (m - 1), 0)  # degree of a^(n)
    ops, clen = 0, 1
    for l in range(L):
        up = s * m**l + 1
        ops += clen * up
        clen += up - 1
    return ops


def rel(v) -> str:
    """The relation of a norm value to 1 that holds: "<" or ">="."""
    return "<" if v < 1 else ">="


def first_point(e):
    """({name: value}, value of ``e`` there) as strings at the first rational point where the RatFunc ``e`` is
    nonzero (analysis.design.first_nonzero_point), or None."""
    r = first_nonzero_point([e])
    if r is None:
        return None
    pt, ex = r
    return {k: str(v) for k, v in pt.items()}, str(ex.value(pt))


def interval_evidence(iv) -> dict:
    """An interval of an exact criterion region (ends RealAlgebraic or None) as a verdict's evidence."""
    return {"lower": None if iv.lower is None else iv.lower.as_dict(),
            "upper": None if iv.upper is None else iv.upper.as_dict()}


def apex_str(eff) -> str:
    """The apex of a pencil family's effective parameters, as "x = a, y = b"."""
    return ", ".join(f"{k} = {v}" for k, v in eff.apex.items())


def criterion_at(ctx, sid, pt, n, L, eff):
    """‖(1/m S_{n+1})^L‖∞ exactly at a rational point (None at a pole)."""
    try:
        an = ctx.analysis(sid, pt, max_L=L, max_n=n + 1)
    except DomainError:
        return None
    if an.sigma_multiplicity < n + 1:
        return None
    return to_fraction(an.norm(n + 1, L).value())
