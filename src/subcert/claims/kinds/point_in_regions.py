"""The ``point_in_regions`` kind: at one exact point, ||(1/m S_(n+1))^L|| < 1 for each printed smoothness n, with
one norm step per n stating the comparison the check decided."""

from __future__ import annotations

from ...certify import writer as W
from ..model import Claim, Verdict
from ..registry import claim_point, kind
from .common import numeric_mask, proved, witness


@kind("point_in_regions", required={"at", "smoothness", "L"})
def check_point(claim: Claim, ctx) -> Verdict:
    """The criterion at one exact point, for each smoothness listed: confirmed when it holds for every one.

    Proof: per printed n, the norm step ||(1/m S_(n+1))^L|| < 1 of the mask (of the family at the point),
    holding where the exact norm is below 1, else expecting fails (a witness)."""
    s = ctx.scheme(claim)
    at = claim_point(s.ring, claim.fields["at"], claim.id)
    L = int(claim.fields["L"])
    levels = [int(n) for n in claim.fields["smoothness"]]
    an = ctx.analysis(claim.scheme, at, max_L=L, max_n=max(levels) + 1)
    below = {n: an.norm(n + 1, L).value() < 1 for n in levels}
    vals = {str(n): str(an.norm(n + 1, L).value()) for n in levels}
    ev = {"norms": vals, "at": {k: str(v) for k, v in at.items()}}
    proof = _steps(claim, s, at, L, levels, below)
    if all(below.values()):
        return Verdict("confirmed", f"at this point ||(1/m S_(n+1))^{L}|| < 1 exactly for n = {levels}", ev,
                       proof=proof)
    bad = [n for n in levels if not below[n]]
    return Verdict("refuted", f"the criterion fails at this point for n = {bad}",
                   {**ev, "counterexample": ev["at"], "value": vals[str(bad[0])]}, proof=proof)


def _steps(claim, s, at, L, levels, below):
    m = s.arity
    if s.is_parametric:
        fam, _ = W.family_from_laurent(s.symbol)
        mask, pt = fam, {v: at[v] for v in fam.vars}
    else:
        mask, pt = numeric_mask(s)[0], None
    steps = []
    for n in levels:
        if below[n]:
            steps.append(W.norm_step(mask, m, n + 1, L, "<", 1, point=pt))
        else:
            steps.append(witness(W.norm_step(mask, m, n + 1, L, "<", 1, expect="fails", point=pt)))
    return proved(steps, [claim.scheme])
