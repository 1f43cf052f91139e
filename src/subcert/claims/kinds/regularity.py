"""The ``regularity`` kind: "C^n" or "Hölder exponent >= a" at an exact point, decided by the certified Hölder
bounds of the member (joint spectral radius), whose checker steps are the certificate: a holder_claim step proved
or refuted by the very bound that decided the verdict."""

from __future__ import annotations

from fractions import Fraction

from ...certify import writer as W
from ...errors import DomainError, InputError
from ...exact import expr as _expr
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..registry import claim_point, kind
from .common import F, proved, unproved, witness
from .holder import UNSTABLE, holder_evidence, holder_mask, holder_steps

ENGINE_ERRORS = (Undecided, DomainError, ValueError, ArithmeticError)  # what was tried then has no step form


@kind("regularity", required={"at"}, optional={"smoothness", "holder_at_least"})
def check_regularity(claim: Claim, ctx) -> Verdict:
    """"C^n" or "Hölder exponent ≥ a" at an exact point, by the certified Hölder bounds (joint spectral
    radius): confirmed by a lower bound above the claim, refuted by an upper bound below it.

    Proof, confirmed: a holder_claim step carrying the certified upper bound of rho (alpha >= its lower bound);
    refuted (expecting fails, a witness): the one carrying the spectral lower bound of rho (alpha <= its upper
    bound). Undetermined: the certified bounds of alpha as steps (deciding nothing). No steps when the point
    does not fix every parameter, the member does not converge, or a bound has no checker step. An engine error
    is an undetermined verdict with its message as the reason and no steps."""
    s = ctx.scheme(claim)
    at = claim_point(s.ring, claim.fields["at"], claim.id)
    if "smoothness" not in claim.fields and "holder_at_least" not in claim.fields:
        raise InputError("a regularity claim needs 'smoothness' or 'holder_at_least'", key=claim.id)
    try:
        h = ctx.holder(claim.scheme, at)
    except (Undecided, DomainError) as exc:
        why = ("the point does not fix every parameter" if holder_mask(s, at) is None
               else f"what was tried has no step form ({type(exc).__name__}: {exc})")
        return Verdict("undetermined", str(exc), proof=unproved(why))
    verdict = _decide(claim, at, h)
    verdict.proof = _proof(claim, s, at, h, verdict.verdict)
    return verdict


def _decide(claim, at, h) -> Verdict:
    ev = {"at": {k: str(v) for k, v in at.items()}, "holder": holder_evidence(h)}
    if "smoothness" in claim.fields:
        n = int(claim.fields["smoothness"])
        if h.lower is not None and h.lower > n:
            return Verdict("confirmed", f"the certified Hölder exponent is at least {h.lower_float:.9f} > {n}: C^{n}", ev)
        if h.convergent and h.upper is not None and h.upper < n and h.stable_shifts is not True:
            return Verdict("undetermined", UNSTABLE.format(h.upper_float), ev)
        if not h.convergent or (h.upper is not None and h.upper < n):
            return Verdict("refuted", (f"not convergent: {h.reason}" if not h.convergent else
                                       f"the certified Hölder exponent is at most {h.upper_float:.9f} < {n}: not C^{n}"),
                           {**ev, "counterexample": ev["at"]})
        return Verdict("undetermined", f"the certified bounds [{h.lower_float:.9f}, {h.upper_float:.9f}] do not decide "
                       f"C^{n} (the exponent may equal {n})", ev)
    a = _expr.constant(str(claim.fields["holder_at_least"]))
    if h.lower is not None and h.lower >= a:
        return Verdict("confirmed", f"the certified Hölder exponent is at least {h.lower_float:.9f} >= {a}", ev)
    if h.upper is not None and h.upper < a and h.stable_shifts is not True:
        return Verdict("undetermined", UNSTABLE.format(h.upper_float), ev)
    if h.upper is not None and h.upper < a:
        return Verdict("refuted", f"the certified Hölder exponent is at most {h.upper_float:.9f} < {a}",
                       {**ev, "counterexample": ev["at"]})
    return Verdict("undetermined", "the certified bounds do not decide the printed bound", ev)


def _proof(claim, s, at, h, verdict: str):
    """The steps of the verdict ``verdict`` decided on the certified bounds ``h`` (see check_regularity)."""
    mp = holder_mask(s, at)
    if mp is None:
        return unproved("the point does not fix every parameter")
    if not h.convergent:
        return unproved("the member does not converge (no Hölder claim step for that)")
    if verdict == "undetermined":
        try:
            return tried(claim, h)
        except ENGINE_ERRORS as exc:
            return unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})")
    confirm = verdict == "confirmed"
    hs = holder_steps(h, lower_side=not confirm, upper_side=confirm)
    if not hs.steps:
        return unproved("the engine's bound has no checker step")
    if "smoothness" in claim.fields:
        what, bound = "C^n", Fraction(int(claim.fields["smoothness"]))
    else:
        what, bound = "alpha >=", F(W.q(_expr.constant(str(claim.fields["holder_at_least"]))))
    try:
        step = W.holder_claim_step(mp[0], s.arity, what, bound, hs.steps, point=mp[1],
                                   expect="holds" if confirm else "fails")
    except ValueError as exc:
        return unproved(f"the checkable bounds do not decide the claim ({exc})")
    fixed = ", ".join(f"{k} = {v}" for k, v in at.items())
    step["note"] = ((f"the member {fixed} of {s.name!r}: " if fixed else "") + hs.summary()
                    + ("" if confirm else "; C^n would need alpha >= n"))
    return proved([step if confirm else witness(step)], [claim.scheme])


def tried(claim: Claim, h):
    """What an undetermined verdict tried: the checker steps of the certified bounds of alpha of ``h`` (a
    convergent member), which decide nothing, with a scope that states them."""
    hs = holder_steps(h)
    if not hs.steps:
        return unproved("the engine's bounds have no checker step")
    return proved(hs.steps, [claim.scheme], "undetermined: the certified bounds of alpha, " + hs.summary())
