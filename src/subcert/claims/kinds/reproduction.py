"""The reproduction quantities of a ``value`` claim — reproduction_degree, approximation_order (the degree + 1)
— decided exactly on the scheme's analysis (or its member's, with ``at``), with the Conti-Hormann steps built
from the same analysis."""

from __future__ import annotations

from dataclasses import replace

from ...certify import writer as W
from ..model import Claim, Verdict
from ..quantities import QUANTITIES, value_count
from .common import fam_or_mask, proved, quantity_step, unproved, witness

REPRODUCTION = ("reproduction_degree", "approximation_order")


def check_reproduction_degree(claim: Claim, an) -> Verdict:
    """A value claim of a quantity in :data:`REPRODUCTION` against the analysis ``an`` of the claim's scheme (of its
    member at ``at``), carrying its steps.

    Proof of reproduction of the printed degree d (Conti-Hormann; for approximation_order d = the printed order
    − 1): confirmed, σ_m^(d+1) | a, τ, and a^(j)(1) = m τ(τ−1)…(τ−j+1) for j = 0..d; refuted, τ and the first of
    those conditions that fails (expecting fails; identically, for a family). No steps for d < 0, nor when only
    the divisibility fails: the checker computes the reproduction degree from the scheme file itself."""
    q = claim.fields["quantity"]
    verdict = value_count(claim, an) if q == "reproduction_degree" else QUANTITIES[q](claim, an)
    return replace(verdict, proof=_proof(claim, verdict, an))


def _proof(claim, verdict, an):
    s = an.scheme
    d = int(claim.fields["expected"]) - (claim.fields["quantity"] == "approximation_order")
    if d < 0:
        return proved([], [claim.scheme])  # no reproduction: the checker computes the degree itself
    m = s.arity
    is_fam, obj, shift = fam_or_mask(s)
    tau = an.tau

    def falling(j):
        out = tau * 0 + 1
        for l in range(j):
            out = out * (tau - l)
        return out * m

    if verdict.verdict == "confirmed":
        steps = [W.family_divides_step(obj, m, d + 1) if is_fam else W.divides_step(obj, m, d + 1),
                 quantity_step(is_fam, obj, m, "tau", tau, shift)]
        steps += [quantity_step(is_fam, obj, m, "derivative_at_one", falling(j), shift, j) for j in range(d + 1)]
        return proved(steps, [claim.scheme])
    if verdict.verdict != "refuted":
        return unproved(f"a {verdict.verdict} reproduction degree has no certificate form (the checker computes it)")
    for j in range(d + 1):
        actual = s.symbol.derivative_at_one(j)
        if not (actual == falling(j)):
            steps = [quantity_step(is_fam, obj, m, "tau", tau, shift),
                     {**witness(quantity_step(is_fam, obj, m, "derivative_at_one", falling(j), shift, j,
                                              expect="fails")),
                      "note": f"the Conti-Hormann condition a^({j})(1) = m tau(tau-1)...(tau-{j - 1}), necessary "
                              f"for reproducing degree {j} <= {d}, fails" + (" identically" if is_fam else "")}]
            return proved(steps, [claim.scheme])
    return proved([], [claim.scheme])  # only the divisibility fails: the checker computes the degree itself
