"""The ``effective_parameters`` kind: how many independent combinations of the parameters the mask depends on,
decided by the exact effective-parameter analysis, whose pencil gives the refutation's steps."""

from __future__ import annotations

from itertools import combinations
from typing import Any

from ...certify import writer as W
from ..model import Claim, Verdict
from ..registry import kind
from .common import correction, pencil, probe_point, proved, unproved, witness


@kind("effective_parameters", required={"count"})
def check_effective(claim: Claim, ctx) -> Verdict:
    """The printed number of parameters the mask depends on, against the rank of its exact Jacobian.

    Proof: confirmed, a nonzero count x count Jacobian minor at a rational point (with fewer than all parameters,
    also the pencil's reparametrisation, which bounds the count from above); refuted (count >= 2, rank 1),
    the reparametrisation a_i(x, y) = c_i(t) through the invariant t (the Jacobian has rank <= 1), and for a
    correction also a nonzero derivative (one effective parameter) and the reparametrisation step."""
    eff = ctx.effective(claim.scheme)
    ev: dict[str, Any] = {"effective_parameters": eff.rank, "invariant": eff.invariant_str(), "proof": eff.proof}
    if eff.apex:
        ev["apex"] = {k: str(v) for k, v in eff.apex.items()}
        ev["reduced_family_verified"] = eff.reduced is not None
    n = int(claim.fields["count"])
    fam, _ = W.family_from_laurent(ctx.scheme(claim).symbol)
    if eff.rank == n:
        return Verdict("confirmed", f"the mask depends on {n} independent parameters ({eff.proof})", ev,
                       proof=_confirmation(ctx, claim, fam, n, eff))
    why = (f"the mask depends on the {n} printed parameters only through {eff.rank} combination(s): {eff.proof}"
           if eff.rank < n else f"the mask depends on {eff.rank} independent parameters, not the printed {n}: "
           f"{eff.proof}")
    if eff.invariant is not None:
        why += (f"; substituting {eff.params[1]} = {eff.apex[eff.params[1]]} + t ({eff.params[0]} - "
                f"({eff.apex[eff.params[0]]})) leaves every coefficient free of {eff.params[0]} (checked exactly)")
        return Verdict("corrected", why, ev,
                       correction=f"a one-parameter family in t = {eff.invariant}; "
                                  f"the line {eff.params[0]} = {eff.apex[eff.params[0]]} is the member t = infinity",
                       proof=_refutation(ctx, claim, fam, n, eff, corrected=True))
    return Verdict("refuted", why, ev, proof=_refutation(ctx, claim, fam, n, eff, corrected=False))


def _confirmation(ctx, claim, fam, n: int, eff):
    """A nonzero n x n minor (at least n); fewer than all parameters, also the pencil's reparametrisation through
    its one invariant t (at most one)."""
    st = _minor(fam, n)
    if st is None:
        return unproved("no nonzero Jacobian minor found")
    if n == len(fam.vars):
        return proved([st], [claim.scheme])
    pen = pencil(ctx, claim.scheme)
    if pen is None or n != 1:
        return unproved("an upper bound below the number of parameters needs the reparametrisation of a pencil")
    return proved([st, W.reparametrisation_step(fam, pen[2], eff.invariant)], [claim.scheme])


def _minor(fam, k: int):
    """An effective_parameters step: a nonzero k x k minor of the Jacobian at one of the probe points, or None."""
    for i in range(8):
        pt = probe_point(fam.vars, i)
        for rows in combinations(range(len(fam.numerators)), k):
            for cols in combinations(range(len(fam.vars)), k):
                try:
                    return W.effective_parameters_step(fam, k, point=pt, rows=rows, cols=cols)
                except (ValueError, ZeroDivisionError):
                    continue
    return None


def _refutation(ctx, claim, fam, count: int, eff, corrected: bool):
    pen = pencil(ctx, claim.scheme)
    if pen is None or count < 2 or eff.rank != 1:
        return unproved("only a one-combination reparametrisation refutes a parameter count")
    _, _, red, _ = pen
    wit = {**witness(W.effective_parameters_step(fam, count, reduced=red, t=eff.invariant, expect="fails")),
           "note": f"a_i(x, y) = c_i(t), t = {eff.invariant}: the Jacobian has rank <= 1 wherever defined"}
    st = _minor(fam, 1)
    if not corrected or st is None:
        return proved([wit], [claim.scheme]) if not corrected else unproved("no nonzero derivative")
    return proved([wit, correction({**st, "note": "and the family is not constant: one effective parameter"}),
                   correction(W.reparametrisation_step(fam, red, eff.invariant))], [claim.scheme])
