"""The ``derivatives`` kind: printed values a^(k)(1)/m, each compared exactly with the scheme's, each comparison
also a certificate step."""

from __future__ import annotations

from ...analysis.reproduction import falling
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..registry import kind
from .common import correction, fam_or_mask, proved, quantity_step, witness


@kind("derivatives", required={"values"})
def check_derivatives(claim: Claim, ctx) -> Verdict:
    """Printed a^(k)(1)/m for several k, each compared exactly (and with τ(τ−1)…(τ−k+1), for reference).

    Proof, per printed k: a value step (a family_value step for a family) a^(k)(1) = m x the printed value,
    holding where it equals the exact one; where it does not, that step expecting fails (witness) and the
    exact value a^(k)(1) (correction)."""
    s = ctx.scheme(claim)
    an = ctx.analysis(claim.scheme, max_L=1, max_n=0)
    m = s.arity
    is_fam, obj, shift = fam_or_mask(s)
    rows, bad, steps = [], [], []
    for k, printed in claim.fields["values"]:
        k = int(k)
        actual = s.symbol.derivative_at_one(k)
        got = actual / m
        exp = RatFunc.parse(s.ring, str(printed), allow_z=False)
        ch = falling(an.tau, k)
        rows.append({"k": k, "computed": str(got), "printed": str(exp), "tau_falling": str(ch)})
        if got != exp:
            bad.append(k)
            steps.append(witness(quantity_step(is_fam, obj, m, "derivative_at_one", exp * m, shift, k,
                                               expect="fails")))
            steps.append(correction(quantity_step(is_fam, obj, m, "derivative_at_one", actual, shift, k)))
        else:
            steps.append(quantity_step(is_fam, obj, m, "derivative_at_one", exp * m, shift, k))
    ev = {"values": rows}
    proof = proved(steps, [claim.scheme])
    if not bad:
        return Verdict("confirmed", "every printed a^(k)(1)/m equals the exact value", ev, proof=proof)
    return Verdict("corrected", f"a^(k)(1)/m differs from the print for k = {bad}", ev,
                   correction="; ".join(f"a^({r['k']})(1)/m = {r['computed']}" for r in rows), proof=proof)
