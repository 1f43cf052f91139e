"""The ``reproduction_rule`` kind: a printed reproduction condition a^(k)(1) = m Π_{l<k} factor(τ, l), refuted by
a witness scheme that reproduces degree d while the printed right-hand side fails at some k <= d."""

from __future__ import annotations

from fractions import Fraction

from ...analysis.reproduction import falling, one_step_reproduces
from ...certify import writer as W
from ...exact import expr as _expr
from ...exact.ratfunc import to_fraction
from ..conditions import ExactAt
from ..model import Claim, Verdict
from ..registry import kind
from .common import UNDETERMINED, correction, numeric_mask, proved, witness


@kind("reproduction_rule", required={"factor", "witnesses"})
def check_reproduction_rule(claim: Claim, ctx) -> Verdict:
    """The printed reproduction condition a^(k)(1) = m Π_{l<k} factor(τ, l), tested on exact schemes whose
    reproduction degree is decided exactly (Conti–Hormann) and confirmed by one exact subdivision step.

    Proof of a correction, on the witness scheme: σ_m^(d+1) | a, τ, its convergence (a norm step
    ||(1/m S_1)^L|| < 1 where the analysis found one), the printed right-hand side at k expecting fails
    (witness), and the Conti-Hormann values a^(j)(1) = m τ(τ−1)…(τ−j+1), j = 0..d (correction). A confirmed
    rule would be a theorem about all schemes: never returned, and no certificate form."""
    tree = _expr.parse(str(claim.fields["factor"]), ["tau", "l"])
    for sid in claim.fields["witnesses"]:
        an = ctx.analysis(sid, max_L=1, max_n=0)
        if an.scheme.is_parametric or not an.sum_rules:
            continue
        tau = to_fraction(an.tau.constant_value())
        m = an.scheme.arity
        for k in range(0, an.reproduction_degree + 1):
            prod = Fraction(1)
            for l in range(k):
                prod *= _expr.evaluate(tree, ExactAt({"tau": tau, "l": Fraction(l)}))
            printed = m * prod
            actual = to_fraction(an.scheme.symbol.derivative_at_one(k).constant_value())
            if printed != actual:
                if not all(one_step_reproduces(an.scheme, tau, d) for d in range(an.reproduction_degree + 1)):
                    raise ArithmeticError("reproduction degree not confirmed by a subdivision step")
                ch = m * falling(tau, k)
                return Verdict("corrected",
                               f"{sid} reproduces polynomials of degree {an.reproduction_degree} (one exact "
                               f"subdivision step maps j^d to ((i - tau)/m)^d for d <= {an.reproduction_degree}), "
                               f"yet the printed condition fails at k = {k}: "
                               f"a^({k})(1) = {actual}, the printed right-hand side is {printed}",
                               {"counterexample": {"scheme": sid, "k": k, "tau": str(tau)},
                                "value": {"a_k_at_1": str(actual), "printed_rhs": str(printed),
                                          "conti_hormann_rhs": str(ch)}},
                               correction="a^(k)(1) = m * prod_{l=0}^{k-1} (tau - l), k = 0..d "
                                          "(Conti and Hormann 2011, Theorem 4)",
                               proof=_witness_steps(ctx, sid, k, printed))
    return Verdict("undetermined", "no witness scheme distinguishes the printed condition from Conti–Hormann's",
                   {}, proof=UNDETERMINED)


def _witness_steps(ctx, sid: str, k: int, printed: Fraction):
    """The steps of a correction on the witness ``sid``, failing at ``k`` with the printed value ``printed``."""
    an = ctx.analysis(sid, max_L=3, max_n=1)  # with the norms of S_1 up to L = 3: the witness's convergence
    s = an.scheme
    m = s.arity
    mask, shift = numeric_mask(s)
    d = an.reproduction_degree
    tau = to_fraction(an.tau.constant_value())
    conv = next((f for f in an.norms if f.n == 1 and f.value() < 1), None)
    steps = [W.divides_step(mask, m, d + 1), W.value_step("tau", mask, m, shift=shift, value=tau)]
    if conv is not None:
        steps.append({**W.norm_step(mask, m, 1, conv.L, "<", 1), "note": "the witness converges (C^0)"})
    steps.append({**witness(W.value_step("derivative_at_one", mask, m, k=int(k), shift=shift, value=printed,
                                         expect="fails")),
                  "note": f"the printed right-hand side at k = {k} for the witness {sid}, which reproduces degree {d}"})
    for j in range(d + 1):
        steps.append({**correction(W.value_step("derivative_at_one", mask, m, k=j, shift=shift,
                                                value=m * falling(tau, j))),
                      "note": "Conti-Hormann: a^(j)(1) = m tau(tau-1)...(tau-j+1)"})
    return proved(steps, [sid])
