"""The ``holder_order`` kind: "smoother nearer a point", alpha(nearer) >= alpha(farther), decided by the certified
Hölder bounds at the two points, whose checker steps are the certificate: a holder_order step carrying the bounds
that separated the two exponents, or, undetermined, both intervals of alpha as holder_claim steps."""

from __future__ import annotations

from ...certify import writer as W
from ...errors import DomainError
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..registry import claim_point, kind
from .common import proved, unproved, witness
from .holder import UNSTABLE, holder_evidence, holder_mask, holder_steps
from .regularity import ENGINE_ERRORS


@kind("holder_order", required={"nearer", "farther"})
def check_holder_order(claim: Claim, ctx) -> Verdict:
    """"Smoother nearer a point": the Hölder exponent at ``nearer`` is at least the one at ``farther``.
    Refuted when the certified upper bound at ``nearer`` is below the certified lower bound at ``farther``.

    Proof, confirmed: a holder_order step alpha(nearer) >= alpha(farther) from a polytope/norms bound at nearer
    and a spectral bound at farther; refuted (expecting fails, a witness): alpha(nearer) <= u1 < l2 <=
    alpha(farther) from the other sides. Undetermined: at each point a holder_claim step alpha >= (its certified
    lower bound) carrying every certified bound there (no holder_order step: the checker decides nothing). No
    steps where a point gives no convergent member or a bound has no checker step. An engine error is an
    undetermined verdict with its message as the reason and no steps."""
    s = ctx.scheme(claim)
    points = {name: claim_point(s.ring, claim.fields[name], f"{claim.id}.{name}") for name in ("nearer", "farther")}
    try:
        hs = {name: ctx.holder(claim.scheme, at) for name, at in points.items()}
    except (Undecided, DomainError) as exc:
        return Verdict("undetermined", str(exc),
                       proof=unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})"))
    verdict = _decide(points, hs)
    if verdict.verdict == "undetermined":
        try:
            verdict.proof = tried(claim, s, points, hs)
        except ENGINE_ERRORS as exc:
            verdict.proof = unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})")
    else:
        verdict.proof = _proof(claim, s, points, hs, verdict.verdict == "confirmed")
    return verdict


def _decide(points, hs) -> Verdict:
    (p1, p2), (h1, h2) = points.values(), hs.values()
    ev = {"nearer": {"at": {k: str(v) for k, v in p1.items()}, "holder": holder_evidence(h1)},
          "farther": {"at": {k: str(v) for k, v in p2.items()}, "holder": holder_evidence(h2)}}
    if h1.upper is not None and h2.lower is not None and h1.upper < h2.lower and h1.stable_shifts is not True:
        return Verdict("undetermined", "at nearer: " + UNSTABLE.format(h1.upper_float), ev)
    if h1.upper is not None and h2.lower is not None and h1.upper < h2.lower:
        return Verdict("refuted", f"alpha(nearer) <= {h1.upper_float:.9f} < {h2.lower_float:.9f} <= alpha(farther): "
                       "the farther point is strictly smoother", {**ev, "counterexample": ev["farther"]["at"]})
    if h1.lower is not None and h2.upper is not None and h1.lower >= h2.upper:
        return Verdict("confirmed", f"alpha(nearer) >= {h1.lower_float:.9f} >= {h2.upper_float:.9f} >= alpha(farther)", ev)
    return Verdict("undetermined", "the certified intervals overlap", ev)


def _proof(claim, s, points, hs, confirm: bool):
    """The holder_order step of a decided order (see check_holder_order)."""
    sides = []
    for i, name in enumerate(("nearer", "farther")):
        mp, h = holder_mask(s, points[name]), hs[name]
        if mp is None or not h.convergent:
            return unproved(f"the {name} point does not give a convergent member")
        first_upper = (i == 0) != confirm  # refuted: nearer's alpha upper bound, farther's lower bound
        bounds = holder_steps(h, lower_side=first_upper, upper_side=not first_upper)
        if not bounds.steps:
            return unproved(f"the engine's bound at the {name} point has no checker step")
        sides.append((mp[0], mp[1], bounds.steps))
    try:
        step = W.holder_order_step(s.arity, ">=", sides[0], sides[1], expect="holds" if confirm else "fails")
    except ValueError as exc:
        return unproved(f"the checkable bounds do not decide the order ({exc})")
    step["note"] = "first = the nearer point, second = the farther one; the claim: alpha(nearer) >= alpha(farther)"
    return proved([step if confirm else witness(step)], [claim.scheme])


def tried(claim: Claim, s, points, hs):
    """An undetermined order: at each point a holder_claim step alpha >= (its certified lower bound) carrying every
    certified bound there, so both intervals of alpha are re-checked; they overlap, or they separate where phi's
    shifts at nearer are not proved stable (neither is a holder_order step: the checker decides nothing)."""
    steps, said = [], []
    for name in ("nearer", "farther"):
        mp, h = holder_mask(s, points[name]), hs[name]
        bounds = holder_steps(h) if mp is not None and mp[1] is not None and h.convergent else None
        if bounds is None or bounds.alpha_lower is None:
            return unproved(f"the {name} point has no certified lower bound of alpha in a checker step")
        try:
            step = W.holder_claim_step(mp[0], s.arity, "alpha >=", bounds.alpha_lower, bounds.steps, point=mp[1])
        except ValueError as exc:
            return unproved(f"the bounds at the {name} point do not hold as a holder_claim ({exc})")
        steps.append({**step, "note": f"the {name} point {claim.fields[name]}: {bounds.summary()}"})
        said.append(f"at {name}, {bounds.summary()}")
    return proved(steps, [claim.scheme], ("undetermined: the certified bounds of alpha at the two points, which do "
                                          "not decide the order (" + "; ".join(said) + ")"))
