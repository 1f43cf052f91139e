"""The ``no_solution`` kind: the printed equation has no admissible real solution, decided exactly in the
invariant t of a pencil family; a real solution found there is also the refutation's step."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ...analysis import analyze
from ...analysis.effective import INVARIANT_NAME, drop_to_ring
from ...analysis.region1d import integer_poly
from ...certify import writer as W
from ...exact.algebraic import real_roots
from ...exact.ratfunc import RatFunc, Ring
from ..model import Claim, Verdict
from ..registry import kind
from .common import UNDETERMINED, pencil, proved, unproved, witness


def _quantity(ctx, claim, text: str) -> RatFunc:
    """'a4' style names: a^(k)(1)/m written as d{k} (e.g. d4); otherwise an expression in the parameters."""
    s = ctx.scheme(claim)
    if text.startswith("d") and text[1:].isdigit():
        return s.symbol.derivative_at_one(int(text[1:])) / s.arity
    return RatFunc.parse(s.ring, text, allow_z=False)


@kind("no_solution", required={"equation"})
def check_no_solution(claim: Claim, ctx) -> Verdict:
    """The printed equation lhs = rhs (in the parameters, a(z)-derived quantities given as expressions) has no
    admissible real solution: decided exactly in t for a pencil family.

    Proof of a refutation (an equation a^(k)(1)/m = value): a no_solution step expecting fails at an exact
    point of Q(sqrt r)^2 on the line through the apex at one of the real solutions t the check isolated. A
    confirmed verdict (no real solution) has no certificate form here."""
    s = ctx.scheme(claim)
    eff = ctx.effective(claim.scheme)
    lhs_t, _, rhs_t = str(claim.fields["equation"]).partition("=")
    ring = s.ring
    lhs = _quantity(ctx, claim, lhs_t.strip())
    rhs = RatFunc.parse(ring, rhs_t.strip(), allow_z=False)
    diff = lhs - rhs
    ev: dict[str, Any] = {"difference": str(diff)}
    if diff.is_zero():
        return Verdict("refuted", "the equation holds identically", ev, proof=_solution(ctx, claim, []))
    if eff.reduced is None or ring.nparams != 2:
        return Verdict("undetermined", "needs a one-parameter reduction", ev, proof=UNDETERMINED)
    x, y = s.params
    mid = Ring((x, INVARIANT_NAME))
    img = RatFunc.parse(mid, f"({eff.apex[y]}) + t*({x} - ({eff.apex[x]}))", allow_z=False)
    dt = diff.substitute(mid, {y: img})
    dt1 = drop_to_ring(dt, mid, Ring((INVARIANT_NAME,)))
    num = integer_poly(dt1.num)
    den = integer_poly(dt1.den)
    solutions = [r for r in real_roots(num) if not any(r == q for q in real_roots(den))]
    ev["equation_in_t"] = f"{num} = 0"
    ev["real_solutions_t"] = [r.as_dict() for r in solutions]
    # admissible: not a pole of the family
    fam = analyze(eff.reduced, max_L=1, max_n=0)
    pole_roots = [r for p in fam.poles for r in real_roots(integer_poly(p))]
    roots = [r for r in solutions if not any(r == q for q in pole_roots)]
    if not roots:
        return Verdict("confirmed", "no real admissible solution (exact root isolation in t)", ev,
                       proof=unproved("no certificate form yet for no solution found in the invariant t (a step "
                                      "on the reduced family says nothing where t is undefined)"))
    r0 = roots[0]
    ev["counterexample"] = {"t": str(r0), "line": f"{y} = {eff.apex[y]} + t ({x} - ({eff.apex[x]}))"}
    ev["value"] = "0"
    return Verdict("refuted", f"the equation has {len(roots)} real admissible solution(s) in t, e.g. t = {r0} "
                   f"≈ {float(r0):.10f} (every point of that line through the apex)", ev,
                   proof=_solution(ctx, claim, solutions))


def _solution(ctx, claim: Claim, solutions: list):
    """The witness of a refutation: an exact solution point at one of the real ``solutions`` t (in order)."""
    s = ctx.scheme(claim)
    lhs, _, rhs = str(claim.fields["equation"]).partition("=")
    lhs = lhs.strip()
    if not (lhs.startswith("d") and lhs[1:].isdigit()):
        return unproved("only equations a^(k)(1)/m = value are handled")
    k = int(lhs[1:])
    value = RatFunc.parse(s.ring, rhs.strip(), allow_z=False) * s.arity
    pen = pencil(ctx, claim.scheme)
    if pen is None or not solutions:
        return unproved("no exact solution in the evidence")
    fam, shift, red, eff = pen
    x, y = s.params
    for r in solutions:
        t0 = W.Quad.of(r)
        for dx in (1, -1, 2):
            x0 = Fraction(eff.apex[x]) + dx
            y0 = (t0.u * dx + W.q(eff.apex[y]), t0.v * dx, t0.r)
            try:
                st = W.no_solution_step("derivative_at_one", fam, s.arity, value, k=k, shift=shift,
                                        point={x: x0, y: y0}, expect="fails")
            except ValueError:
                continue
            st["note"] = f"t = {r} on the line through the apex, at {x} = {x0}: an exact solution"
            return proved([witness(st)], [claim.scheme])
    return unproved("no exact solution point was verified")
