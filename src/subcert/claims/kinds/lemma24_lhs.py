"""The ``lemma24_lhs`` kind: the printed left-hand side of Lemma 2.4 against (1/T) Σ_x φ(x) z^(mT x) built from
the values a [[design]] table prescribes. The checker builds the same sum from the claims file itself, so the
certificate carries no steps."""

from __future__ import annotations

from fractions import Fraction

from ...exact.laurent import Laurent
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..registry import kind
from .common import first_point, proved


def design_values(ctx, did: str, design) -> dict | str:
    """{x: phi(x) as a polynomial} of the prescribed values of the [[design]] table ``did`` (``design`` its built
    Design), x = j/T; or the reason they have no step form (a value that is not a polynomial, or a lattice
    (1/T)Z other than tau's)."""
    if int(ctx.designs[did]["T"]) != design.tau.denominator:
        return "the lattice (1/T)Z of the design is not that of tau"
    values = {}
    for j, v in sorted(design.values.items()):
        if not v.den.is_constant():
            return "a prescribed value is not a polynomial"
        values[Fraction(j, design.T)] = v.num * (1 / v.den.leading_coefficient())
    return values


PROOF = proved([], [], "the checker builds the sum from the [[design]] table itself")


@kind("lemma24_lhs", required={"design", "expected"})
def check_lemma24_lhs(claim: Claim, ctx) -> Verdict:
    """The printed left-hand side of Lemma 2.4 against (1/T) Σ_x φ(x) z^(mT x) built from the prescribed values.

    Proof, confirmed or refuted: a certificate without steps; the checker builds (1/T) Σ_x φ(x) z^(mT x) from the
    claims file's [[design]] table and compares it with the print itself (docs/certificates.md)."""
    design, _ = ctx.design(claim.fields["design"])
    ring = design.ring
    z = RatFunc(ring, ring.z(), reduced=True)
    mT = design.m * design.T
    built = RatFunc.const(ring, 0)
    for j, v in sorted(design.values.items()):
        built = built + v * z ** (design.m * j) / design.T  # x = j/T, z^(mT x) = z^(m j)
    printed = RatFunc.parse(ring, str(claim.fields["expected"]))
    ev = {"built": str(Laurent.from_ratfunc(built).reduced()), "lattice_points": sorted(design.values)}
    if printed == built:
        zeros = [str(Fraction(j, design.T)) for j in range(-max(design.values), max(design.values) + 1)
                 if j not in design.values]
        return Verdict("confirmed", f"equals (1/T) sum_x phi(x) z^({mT} x) exactly; it prescribes phi = 0 at "
                       f"x = {', '.join(zeros)}", ev, proof=PROOF)
    diff = printed - built
    w = first_point(diff)
    if w:
        ev["counterexample"], ev["value"] = w
    return Verdict("refuted", "differs from (1/T) sum_x phi(x) z^(mT x)", ev,
                   proof=PROOF)
