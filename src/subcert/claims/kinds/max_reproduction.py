"""The ``max_reproduction`` kind: the reproduction degree is at most d at every admissible parameter point,
decided on the jump conditions of σ_m^(d+2) | a and certified by nowhere_divides steps in the pencil's t."""

from __future__ import annotations

from typing import Any

from ...analysis import analyze
from ...analysis.region1d import integer_poly
from ...certify import writer as W
from ...exact.algebraic import real_roots
from ..model import Claim, Verdict
from ..registry import kind
from .common import UNDETERMINED, pencil, proved, unproved


@kind("max_reproduction", required={"degree"})
def check_max_reproduction(claim: Claim, ctx) -> Verdict:
    """Reproduction degree <= d at every admissible parameter point: degree d+1 needs σ_m^(d+2) | a, whose
    jump conditions (exact polynomials) must have no common real zero; decided in the invariant t of a pencil.

    Proof of a confirmed verdict (a verified pencil family): σ_m^(d+1) | a identically, the reparametrisation in
    t, σ_m^(d+2) dividing the member at no real t, nor on the line x = x* (t = infinity). A refuted verdict of a
    family has no certificate form here. A scheme without parameters: decided by its reproduction degree, the
    certificate without steps (the checker computes that degree itself)."""
    d = int(claim.fields["degree"])
    s = ctx.scheme(claim)
    eff = ctx.effective(claim.scheme)
    fam = eff.reduced if (eff.reduced is not None and s.is_parametric) else s
    an = analyze(fam, max_L=1, max_n=0)
    ev: dict[str, Any] = {"generic_reproduction_degree": an.reproduction_degree,
                          "generic_generation_degree": an.generation_degree}
    refuted = unproved("a refuted max_reproduction of a family has no certificate form yet")
    if not s.is_parametric:  # one scheme: its reproduction degree is exact, and the checker computes it itself
        ok = an.reproduction_degree <= d
        return Verdict("confirmed" if ok else "refuted", f"the reproduction degree is {an.reproduction_degree}", ev,
                       proof=proved([], [claim.scheme]))
    if an.reproduction_degree > d:
        return Verdict("refuted", f"generically the reproduction degree is {an.reproduction_degree}", ev,
                       proof=refuted)
    if an.generation_degree > d:
        return Verdict("undetermined", "generation degree exceeds the claimed bound; decide the reproduction "
                       "conditions instead", ev, proof=UNDETERMINED)
    if fam.is_parametric and fam.ring.nparams != 1:
        return Verdict("undetermined", "jump conditions in several parameters need elimination (not built)", ev,
                       proof=UNDETERMINED)
    # σ^(d+2) | a needs every Φ_e with multiplicity < d+2 to jump: common real zeros of all their conditions
    common = None
    for e, mu in an.cyclotomic.items():
        if mu.k >= d + 2:
            continue
        if not mu.jump:
            ev["reason"] = f"Phi_{e} cannot jump"
            common = "never"
            break
        for p in mu.jump:
            ip = integer_poly(p)
            common = ip if common is None else common.gcd(ip)
    roots = [] if common in (None, "never") else [r for r in real_roots(common)]
    ev["common_jump_polynomial"] = None if common in (None, "never") else str(common)
    ev["real_common_zeros"] = [r.as_dict() for r in roots]
    notes = []
    if eff.at_infinity is not None:
        a_inf = analyze(eff.at_infinity, max_L=1, max_n=0)
        ev["t_infinity_member"] = {"reproduction_degree": a_inf.reproduction_degree}
        if a_inf.reproduction_degree > d:
            return Verdict("refuted", "the member on the line t = infinity reproduces more", ev, proof=refuted)
        notes.append("the member t = infinity checked separately")
    if roots:
        return Verdict("undetermined", f"sigma_m^{d + 2} divides a(z) at the real points listed; the reproduction "
                       "conditions must be decided there", ev, proof=UNDETERMINED)
    return Verdict("confirmed", f"generation degree {an.generation_degree} at every admissible point: the conditions "
                   f"for sigma_m^{d + 2} | a(z) have no common real zero (exact gcd and root isolation)"
                   + ("; " + "; ".join(notes) if notes else ""), ev, proof=_nowhere(ctx, claim, d, s.arity))


def _nowhere(ctx, claim: Claim, d: int, m: int):
    pen = pencil(ctx, claim.scheme)
    if pen is None:
        return unproved("only verified pencil families are handled")
    fam, _, red, eff = pen
    x = eff.reduced_from
    try:
        steps = [W.family_divides_step(fam, m, d + 1), W.reparametrisation_step(fam, red, eff.invariant),
                 {**W.nowhere_divides_step(red, m, d + 2),
                  "note": f"no real t: sigma_{m}^{d + 2} never divides the family in t"},
                 {**W.nowhere_divides_step(fam, m, d + 2, fix={x: eff.apex[x]}),
                  "note": f"the line {x} = {eff.apex[x]} (t = infinity)"}]
    except ValueError as exc:
        return unproved(f"the divisibility conditions are not excluded everywhere ({exc})")
    return proved(steps, [claim.scheme])
