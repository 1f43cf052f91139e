"""What the kind modules share: exact helpers to state a scheme's mask for the step builders, and the
:class:`~subcert.claims.model.Proof` constructors (certify/producers.py imports the helpers for the kinds it
still certifies afterwards)."""

from __future__ import annotations

from fractions import Fraction

from ...certify import writer as W
from ..model import Proof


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
    if s.is_parametric:
        fam, shift = W.family_from_laurent(s.symbol)
        return True, fam, shift
    mask, shift = numeric_mask(s)
    return False, mask, shift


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
