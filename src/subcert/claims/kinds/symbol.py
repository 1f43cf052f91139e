"""The ``symbol`` quantity of a ``value`` claim: the printed symbol against the scheme's (or another scheme's,
``against``) as exact Laurent polynomials, with the cross-multiplied polynomial identities as its steps."""

from __future__ import annotations

from typing import Any

from ...certify import writer as W
from ...exact.laurent import Laurent
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..quantities import witness_point
from .common import correction, poly_dict, proved, quantity_step, symbol_mask, unproved, witness


def check_symbol(claim: Claim, ctx, an) -> Verdict:
    """The printed a(z) against the symbol of the claim's scheme (of its member at ``at``; ``an`` its analysis) or
    of the ``against`` scheme: confirmed when equal, else corrected to the actual symbol.

    Proof: printed = target as polynomial identities over (z, parameters), Np z^(sp−s0) Dt = Nt z^(st−s0) Dp
    with s0 = min(sp, st): holding, or expecting fails (witness) with, where the print breaks the sum rule,
    a(1) = m expecting fails; a correction states printed = ratio x target where the ratio is free of z, and
    a(1) = m of the target. No certificate when the two symbols have different parameters."""
    f = claim.fields
    ring = an.scheme.ring
    printed = Laurent.from_ratfunc(RatFunc.parse(ring, str(f["expected"]))).reduced()
    target = ctx.schemes[f["against"]].symbol if "against" in f else an.scheme.symbol
    if printed == target:
        return Verdict("confirmed", "the printed symbol equals the scheme's symbol exactly", {},
                       proof=_identities(claim, ctx, an.scheme, printed, "confirmed"))
    ratio = printed.to_ratfunc() / target.to_ratfunc()
    ev: dict[str, Any] = {"printed_over_actual": str(ratio)}
    a1 = printed.value_at_one()
    ev["printed_a_at_1"] = str(a1)
    w = witness_point(ring, a1 - an.scheme.arity)
    if w:
        ev["counterexample"] = {k: str(v) for k, v in w.items()}
        ev["value"] = str(a1.value(w))
    why = f"the printed symbol is {ratio} times the scheme's"
    if not (a1 == an.scheme.arity):
        why += f"; it has a(1) = {a1}, so it violates the sum rules (a(1) must be {an.scheme.arity})"
    return Verdict("corrected", why, ev, correction=f"a(z) = {target.reduced().to_ratfunc()}",
                   proof=_identities(claim, ctx, an.scheme, printed, "corrected"))


def _identities(claim, ctx, s, printed, verdict: str):
    """printed = target as Laurent polynomials: cross-multiplied polynomial identities over (z, params); the
    target is the `against` scheme, else ``s`` (the claim's scheme, or its member at ``at``)."""
    target_id = claim.fields.get("against", claim.scheme)
    t = ctx.schemes[target_id] if "against" in claim.fields else s
    if t.ring is not s.ring:
        return unproved("the printed and the actual symbol have different parameters")
    ring = s.ring
    target = t.symbol.reduced()
    vars_ = ["z", *ring.params]
    z = ring.z()
    s0 = min(printed.shift, target.shift)
    zp, zt = z ** (printed.shift - s0), z ** (target.shift - s0)
    P = [poly_dict(printed.num), poly_dict(zp), poly_dict(target.den)]
    Tt = [poly_dict(target.num), poly_dict(zt), poly_dict(printed.den)]
    if verdict == "confirmed":
        return proved([W.polynomial_identity_step(vars_, [P], [Tt])], [claim.scheme, target_id])
    steps = [{**witness(W.polynomial_identity_step(vars_, [P], [Tt], expect="fails")),
              "note": "the printed symbol z^sp Np/Dp differs from the scheme's z^st Nt/Dt: Np z^(sp-s0) Dt != "
                      "Nt z^(st-s0) Dp, s0 = min(sp, st)"}]
    if not (printed.value_at_one() == s.arity) and printed.to_ratfunc() == s.symbol.to_ratfunc():  # the scheme's
        is_fam, obj, shift = symbol_mask(printed)
        steps.append({**witness(quantity_step(is_fam, obj, s.arity, "mask_at_one", s.arity, shift, expect="fails")),
                      "note": "the printed symbol violates the sum rule a(1) = m"})
    ratio = printed.to_ratfunc() / target.to_ratfunc()
    if ring.is_z_free(ratio.num) and ring.is_z_free(ratio.den):  # else the correction is the target's a(1) = m
        steps.append({**correction(W.polynomial_identity_step(
            vars_, [P + [poly_dict(ratio.den)]], [Tt + [poly_dict(ratio.num)]])),
            "note": f"printed = ({ratio}) x the scheme's symbol"})
    is_fam, obj, shift = symbol_mask(target)
    steps.append(correction(quantity_step(is_fam, obj, t.arity, "mask_at_one", t.arity, shift)))
    return proved(steps, [claim.scheme, target_id])

