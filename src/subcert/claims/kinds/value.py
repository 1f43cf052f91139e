"""The ``value`` kind: one printed quantity of a scheme (of its member at ``at``) against the exact one of its
analysis. The quantities with steps of their own are decided in their modules (structure.py, reproduction.py,
symbol.py); tau, a(1) and a^(k)(1)/m are decided here with the value steps that state them, built from the same
analysed scheme and the same exact values the comparison used."""

from __future__ import annotations

from ...certify import writer as W
from ...errors import DomainError, InputError
from ...exact import expr as _expr
from ...exact.ratfunc import RatFunc, to_fraction
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..quantities import QUANTITIES, value_count, witness_point
from ..registry import claim_point, kind
from .common import correction, fam_or_mask, proved, quantity_step, unproved, witness
from .reproduction import REPRODUCTION, check_reproduction_degree
from .structure import STRUCTURE, check_structure
from .symbol import check_symbol

BUILTIN_QUANTITIES = ("generation_degree", "reproduction_degree", "sigma_multiplicity", "sum_rules", "tau", "a_at_1",
                      "derivative", "norm", "symbol")

_STEP_QUANTITY = {"tau": "tau", "a_at_1": "mask_at_one", "derivative": "derivative_at_one"}


@kind("value", required={"quantity", "expected"}, optional={"at", "order", "n", "L", "against"})
def check_value(claim: Claim, ctx) -> Verdict:
    """The printed ``expected`` against the exact quantity of the scheme (of its member at ``at``).

    Proof: tau, a_at_1, derivative: a value step (a family_value step for a family) 'quantity = printed'
    (a^(k)(1) = m x the printed value), holding where the print is exact; else that step expecting fails
    (witness) and the exact value (correction). sigma_multiplicity, support, symmetry, reproduction_degree,
    approximation_order, symbol: the steps of their modules. generation_degree and sum_rules: no steps (the
    checker computes them from the scheme file). A norm value at a point: the norm step of the member (the checker
    recomputes the norm) stating 'norm = printed', expecting fails where it is not. An undetermined norm value (a
    family without every parameter fixed): no steps, the statement says so. Every other verdict: no certificate
    form, and why (the checker computes the undetermined quantities itself). An engine error (Undecided,
    DomainError) is an undetermined verdict with its message as the reason."""
    try:
        return _decide(claim, ctx)
    except (Undecided, DomainError) as exc:
        return Verdict("undetermined", str(exc), proof=_undetermined(claim, str(exc)))


def _undetermined(claim: Claim, reason: str):
    q = claim.fields["quantity"]
    if q == "norm":
        return proved([], [claim.scheme], f"undetermined: {reason}; no steps: no norm value was computed")
    return unproved(f"the checker computes the {q} itself: it cannot print undetermined")


def _decide(claim: Claim, ctx) -> Verdict:
    f = claim.fields
    q = f["quantity"]
    s = ctx.scheme(claim)
    at = claim_point(s.ring, f.get("at", {}), claim.id)
    an = ctx.analysis(claim.scheme, at or None, max_L=1, max_n=0)
    if q in ("generation_degree", "sum_rules"):
        return _stepless(claim, value_count(claim, an))
    if q in STRUCTURE:  # sigma_multiplicity, support, symmetry: with their steps (structure.py)
        return check_structure(claim, an)
    if q in REPRODUCTION:  # reproduction_degree, approximation_order: with their steps (reproduction.py)
        return check_reproduction_degree(claim, an)
    if q in _STEP_QUANTITY:
        return _exact_value(claim, an)
    if q == "norm":
        n, L = int(f["n"]), int(f["L"])
        at_an = ctx.analysis(claim.scheme, at or None, max_L=L, max_n=n)
        nf = at_an.norm(n, L)
        if not nf.is_numeric():
            reason = ("a norm value needs every parameter fixed by 'at'; printed residue-class formulas of a family "
                      "are checked by the kind 'norm_classes'")
            return Verdict("undetermined", reason, {}, proof=_undetermined(claim, reason))
        got, exp = nf.value(), _expr.constant(str(f["expected"]))
        ok = to_fraction(got) == exp
        is_fam, mask, _ = fam_or_mask(at_an.scheme)  # the member at `at`: every parameter fixed
        step = None if is_fam else W.norm_step(mask, s.arity, n, L, "=", exp, expect="holds" if ok else "fails")
        proof = unproved("a norm value needs every parameter fixed by 'at'") if step is None else \
            proved([step if ok else witness(step)], [claim.scheme])  # the norm, and 'norm = printed' (fails)
        return Verdict("confirmed" if ok else "refuted",
                       f"||(1/m S_{n})^{L}||_inf = {got} exactly" + ("" if ok else f", not {exp}"),
                       {"computed": str(got)} if ok else {"computed": str(got),
                                                          "counterexample": {k: str(v) for k, v in at.items()},
                                                          "value": str(got)},
                       proof=proof)
    if q == "symbol":  # with its polynomial identities (symbol.py)
        return check_symbol(claim, ctx, an)
    if q in QUANTITIES:  # a quantity of claims/quantities.py without steps of its own
        return _stepless(claim, QUANTITIES[q](claim, an))
    known = sorted(BUILTIN_QUANTITIES + tuple(QUANTITIES))
    raise InputError(f"unknown quantity {q!r} (known: {', '.join(known)})", key=f"{claim.id}.quantity")


def _stepless(claim: Claim, verdict: Verdict) -> Verdict:
    """A verdict of a quantity without a step form: a certificate without steps where the checker computes the
    quantity itself (generation_degree, sum_rules), else the reason it has no certificate."""
    q = claim.fields["quantity"]
    if verdict.verdict == "undetermined":
        verdict.proof = _undetermined(claim, verdict.reason)
    elif q in ("generation_degree", "sum_rules") and verdict.verdict in ("confirmed", "refuted"):
        verdict.proof = proved([], [claim.scheme])  # the checker computes it from the scheme file
    else:
        verdict.proof = unproved(f"no certificate form for value claims of quantity {q} yet")
    return verdict


def _exact_value(claim: Claim, an) -> Verdict:
    """tau, a_at_1, derivative (a^(k)(1)/m) of the analysed scheme ``an.scheme`` against the print, with its steps."""
    f = claim.fields
    q = f["quantity"]
    s, ring = an.scheme, an.scheme.ring
    m = s.arity
    k = int(f["order"]) if q == "derivative" else None
    if q == "tau":
        got = an.tau
    elif q == "a_at_1":
        got = an.a_at_1
    else:
        got = s.symbol.derivative_at_one(k) / m
    exp = RatFunc.parse(ring, str(f["expected"]), allow_z=False)
    label = {"tau": "tau = a'(1)/m", "a_at_1": "a(1)", "derivative": f"a^({f.get('order')})(1)/m"}[q]
    is_fam, obj, shift = fam_or_mask(s)
    quantity = _STEP_QUANTITY[q]
    scale = m if q == "derivative" else 1  # the step states a^(k)(1), the print a^(k)(1)/m
    if got == exp:
        proof = proved([quantity_step(is_fam, obj, m, quantity, exp * scale, shift, k)], [claim.scheme])
        return Verdict("confirmed", f"{label} = {got} exactly", {"computed": str(got)}, proof=proof)
    ev = {"computed": str(got), "printed": str(exp)}
    w = witness_point(ring, got - exp)
    if w:
        ev["counterexample"] = {k: str(v) for k, v in w.items()}
        ev["value"] = {"computed": str(got.value(w)) if ring.nparams else str(got),
                       "printed": str(exp.value(w)) if ring.nparams else str(exp)}
    proof = proved([witness(quantity_step(is_fam, obj, m, quantity, exp * scale, shift, k, expect="fails")),
                    correction(quantity_step(is_fam, obj, m, quantity, got * scale, shift, k))], [claim.scheme])
    return Verdict("corrected", f"{label} = {got}, not the printed {exp}", ev, correction=f"{label} = {got}",
                   proof=proof)
