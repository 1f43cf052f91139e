"""The ``divides`` kind: the printed factor divides the numerator of a(z), decided by one exact division whose
quotient is also the certificate's step."""

from __future__ import annotations

from ...certify import writer as W
from ...errors import DomainError, InputError
from ...exact.laurent import Laurent
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..registry import claim_point, kind
from .common import poly_dict, proved, witness


@kind("divides", required={"factor"}, optional={"at"})
def check_divides(claim: Claim, ctx) -> Verdict:
    """Exact division of the numerator of a(z) by the printed factor (free of the parameters), over
    Q[parameters][z]; with ``at``, of the numerator of a(z) specialised exactly at that point (some or all
    parameters fixed). Confirmed: a zero remainder (the factor divides a(z) identically in the remaining
    parameters); refuted: a nonzero remainder (an exact polynomial, in the evidence). Input errors: a factor
    with parameters, a pole of a(z) at ``at`` or a(z) vanishing identically there.

    Proof: the polynomial identity numerator = factor x quotient over (z, remaining parameters), of this very
    division: holding when confirmed; expecting fails (the checker divides itself) when refuted."""
    s = ctx.scheme(claim)
    fac = Laurent.from_ratfunc(RatFunc.parse(s.ring, str(claim.fields["factor"])))
    if not s.ring.is_param_free(fac.num):
        raise InputError("the factor must not involve the parameters", key=f"{claim.id}.factor")
    symbol, where, ev, at_text = s.symbol, "at every admissible parameter", {}, ""
    if "at" in claim.fields:
        at = claim_point(s.ring, claim.fields["at"], claim.id)
        try:
            symbol = s.symbol.at(at)
        except DomainError as exc:
            raise InputError(f"a(z) has a pole at the point ({exc})", key=f"{claim.id}.at") from None
        if symbol.num.is_zero():
            raise InputError("a(z) vanishes identically at the point", key=f"{claim.id}.at")
        fac = Laurent.from_ratfunc(RatFunc.parse(symbol.ring, str(claim.fields["factor"])))
        pt = ", ".join(f"{k} = {v}" for k, v in at.items())
        rest = symbol.ring.params
        where = f"at {pt}" + (f", identically in {', '.join(rest)}" if rest else "")
        ev["at"] = {k: str(v) for k, v in at.items()}
        at_text = " at " + pt  # the numerator the checker binds: a(z) specialised at the claim's point
    q, r = divmod(symbol.num, fac.num)
    vars_ = ["z", *symbol.ring.params]
    lhs, rhs = [[poly_dict(symbol.num)]], [[poly_dict(fac.num), poly_dict(q)]]
    if r.is_zero():
        step = W.polynomial_identity_step(vars_, lhs, rhs)
        step["note"] = f"the numerator of a(z){at_text} (without its power of z) = the factor x a quotient"
        proof = proved([step], [claim.scheme])
        if "at" in claim.fields:
            return Verdict("confirmed", "the factor divides the numerator of a(z) specialised exactly "
                           f"{where} (exact division, zero remainder)",
                           {**ev, "quotient_degree": int(max(e[0] for e in q.monoms()))}, proof=proof)
        return Verdict("confirmed", "the factor divides the numerator of a(z) identically (exact division, zero "
                       "remainder), so at every admissible parameter", {"quotient_degree": int(max(e[0] for e in q.monoms()))},
                       proof=proof)
    step = witness(W.polynomial_identity_step(vars_, lhs, rhs, expect="fails"))
    step["note"] = (f"the numerator of a(z){at_text} (without its power of z) is not the factor x the quotient of "
                    "the division: a nonzero remainder")
    proof = proved([step], [claim.scheme])
    if "at" in claim.fields:
        return Verdict("refuted", f"nonzero remainder in the exact division {where}", {**ev, "remainder": str(r)},
                       proof=proof)
    return Verdict("refuted", "nonzero remainder in the exact division", {"remainder": str(r)}, proof=proof)
