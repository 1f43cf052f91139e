"""The ``lemma24_lhs`` kind: the printed left-hand side of Lemma 2.4 against (1/T) Σ_x φ(x) z^(mT x) built from
the values a [[design]] table prescribes, with the polynomial identity of the same sum as its certificate."""

from __future__ import annotations

from fractions import Fraction

from ...certify import writer as W
from ...exact.laurent import Laurent
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..registry import kind
from .common import first_point, poly_dict, proved, unproved, witness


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


@kind("lemma24_lhs", required={"design", "expected"})
def check_lemma24_lhs(claim: Claim, ctx) -> Verdict:
    """The printed left-hand side of Lemma 2.4 against (1/T) Σ_x φ(x) z^(mT x) built from the prescribed values.

    Proof: the polynomial identity printed = (1/T) Σ_x φ(x) z^(mT x) (x = j/T, so z^(m j)) after multiplying by
    z^(-s0) and by the printed denominator, φ(x) handed over as the [[design]] table prescribes them (the scope
    says so); holding when confirmed, expecting fails (a witness) when refuted."""
    did = str(claim.fields["design"])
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
                       f"x = {', '.join(zeros)}", ev, proof=_identity(ctx, did, design, printed, "confirmed"))
    diff = printed - built
    w = first_point(diff)
    if w:
        ev["counterexample"], ev["value"] = w
    return Verdict("refuted", "differs from (1/T) sum_x phi(x) z^(mT x)", ev,
                   proof=_identity(ctx, did, design, printed, "refuted"))


def _identity(ctx, did, design, printed_rf, verdict: str):
    """The polynomial identity of check_lemma24_lhs for the printed RatFunc ``printed_rf``."""
    values = design_values(ctx, did, design)
    if isinstance(values, str):
        return unproved(values)
    ring, m, T = design.ring, design.m, design.T
    printed = Laurent.from_ratfunc(printed_rf).reduced()
    vars_ = ["z", *ring.params]
    zk = lambda k: {(k,) + (0,) * len(ring.params): 1}  # noqa: E731
    s0 = min([printed.shift] + [int(m * x * T) for x in values])
    lhs = [[poly_dict(printed.num), zk(printed.shift - s0)]]
    rhs = [[poly_dict(p), {(0,) * len(vars_): Fraction(1, T)}, zk(int(m * x * T) - s0), poly_dict(printed.den)]
           for x, p in values.items()]
    try:
        step = W.polynomial_identity_step(vars_, lhs, rhs, expect="holds" if verdict == "confirmed" else "fails")
    except ValueError as exc:
        return unproved(f"the identity does not agree with the verdict ({exc})")
    step["note"] = (f"z^({-s0}) times: lhs = the printed z^{printed.shift} N/D as N z^(shift - s0) (D = "
                    f"{ring.to_str(printed.den)} moved to the right); rhs = the sum over the prescribed points x of "
                    f"phi(x) * (1/{T}) * z^({m}*{T}*x - s0) * D, phi(x) handed over as written in the [[design]] table "
                    f"(x = {', '.join(str(x) for x in values)}; phi = 0 at every other lattice point)")
    if verdict != "confirmed":
        step = witness(step)
    return proved([step], [], "the prescribed values phi(x) are handed over in the step, as in the [[design]] table")
