"""The ``interpolatory`` kind: is the scheme primal or dual interpolatory, or not ("no")? Decided on the exact
lattice eigenvector of phi of the analysis the claim rests on (Context.interpolation_analysis), with the
limit_values step of that same eigenvector and a C^0 convergence proof as its certificate."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ...certify import writer as W
from ...errors import DomainError
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..registry import kind
from .common import CHECK_BUDGET_OPS, F, norm_ops, numeric_mask, proved, rel, unproved
from .lattice import CONVERGENCE_MAX_L, LATTICE_NOTE, convergent_lattice, lattice_step


@kind("interpolatory", required={"expected"})
def check_interpolatory(claim: Claim, ctx) -> Verdict:
    """The printed kind (primal, dual, no) against the analysis's: confirmed when equal, undetermined when the
    analysis cannot tell, else refuted.

    Proof, confirmed: phi(n) = delta_(n,0) on the lattice eigenvector (limit_values) and a C^0 convergence proof
    (a norm step of Dyn's criterion); for a family at a rational member, which is also the limit_values step's
    rank point, so that member is proved interpolatory and, generically, every member that converges. Refuted: the
    same two steps, the limit_values step of the printed kind expecting fails (at the rank point, tau is not of
    that kind or phi(n) != delta_(n,0) at an integer n). Printed "no": the step of kind "no", holding or expecting
    fails. No steps when the sum rules fail (no limit function). Undetermined: what was tried (norm steps of the
    C^0 criterion, phi's lattice values), never both halves of a proof. An engine error is an undetermined
    verdict with its message as the reason and no steps."""
    want = claim.fields["expected"]
    try:
        an = ctx.interpolation_analysis(claim.scheme)
    except (Undecided, DomainError) as exc:
        return Verdict("undetermined", str(exc),
                       proof=unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})"))
    ev: dict[str, Any] = {"computed": an.interpolatory}
    if an.lattice is not None and an.lattice.values is not None:
        T = an.lattice.T
        ev["phi_lattice"] = {str(Fraction(j, T)): str(v) for j, v in zip(an.lattice.indices, an.lattice.values)}
    s = ctx.scheme(claim)
    if an.interpolatory == want:
        return Verdict("confirmed", f"{an.interpolatory_reason}", ev, proof=_decided(claim, s, an, "confirmed"))
    if an.interpolatory == "undetermined":
        try:
            proof = _tried(claim, s, an, str(want))
        except (Undecided, DomainError, ValueError, ArithmeticError) as exc:
            proof = unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})")
        return Verdict("undetermined", an.interpolatory_reason, ev, proof=proof)
    what = "not interpolatory" if an.interpolatory == "no" else f"{an.interpolatory} interpolatory"  # or shifted
    return Verdict("refuted", f"the scheme is {what}: {an.interpolatory_reason}", ev,
                   proof=_decided(claim, s, an, "refuted"))


def _decided(claim, s, an, verdict: str):
    """The steps of a confirmed or refuted print (see check_interpolatory)."""
    want = str(claim.fields["expected"])
    if want not in ("primal", "dual", "no"):
        return unproved(f"an interpolation claim expecting {want!r} with the verdict {verdict} has no "
                        "certificate form yet")
    if not an.sum_rules:
        return unproved("the sum rules fail, so the scheme does not converge: no limit function to "
                        f"{'refute' if verdict == 'refuted' else 'certify'} with")
    steps = convergent_lattice(s, an, interpolatory=want, expect="holds" if verdict == "confirmed" else "fails")
    if isinstance(steps, str):
        return unproved(steps)
    if verdict == "refuted" and want != "no":
        steps[0]["note"] = _not_interpolatory_note(an, want, steps[0]) + "; " + steps[0]["note"]
    return proved(steps, [claim.scheme])


def _tried(claim, s, an, want):
    """An undetermined interpolation claim of a scheme without parameters: the convergence criterion as tried, norm
    steps ||(1/m S_1)^L|| >= 1 or < 1 (holding) for every L the audit tried (m^L <= 256, L <= CONVERGENCE_MAX_L), and
    phi's lattice eigenvector (a limit_values step, of the printed kind where it is one) where it is determined.
    Never both a C^0 proof and a limit_values step of the printed kind, so the checker decides nothing."""
    if s.is_parametric or not an.sum_rules:
        return unproved(an.interpolatory_reason)
    mask, steps, vals = numeric_mask(s)[0], [], []
    for L in range(1, CONVERGENCE_MAX_L + 1):
        if s.arity**L > 256 or norm_ops(len(mask), s.arity, 1, L) > CHECK_BUDGET_OPS:
            break
        v = W.norm_value(mask, s.arity, 1, L)
        steps.append(W.norm_step(mask, s.arity, 1, L, rel(v), 1))
        vals.append(f"||(1/m S_1)^{L}|| {rel(v)} 1")
    tried = ", ".join(vals)
    kind_ = want if isinstance(lattice_step(s, an, interpolatory=want), dict) else None
    lv = lattice_step(s, an, interpolatory=kind_)
    if isinstance(lv, dict) and not (kind_ and any(st["relation"] == "<" for st in steps)):  # never both halves
        steps.insert(0, {**lv, "note": LATTICE_NOTE.split("; ")[0]})
        tried += ("; phi's lattice eigenvector (limit_values step)" + (
            "" if kind_ is None else " is " + ("not interpolatory" if want == "no" else f"{want} interpolatory")))
    if not steps:
        return unproved(an.interpolatory_reason)
    return proved(steps, [claim.scheme], f"undetermined: {tried} ({an.interpolatory_reason})")


def _not_interpolatory_note(an, want: str, step) -> str:
    """Why the limit_values step of kind ``want`` fails (the checker finds it itself): tau, or the first integer n
    with phi(n) != delta_(n,0) at the step's rank point."""
    tau = F(an.tau.constant_value())
    if (tau - (0 if want == "primal" else Fraction(1, 2))).denominator != 1:
        return f"not {want} interpolatory: tau = {tau} is not in {'Z' if want == 'primal' else 'Z + 1/2'}"
    pt = {k: Fraction(v) for k, v in step.get("rank_point", {}).items()}
    ints = an.lattice.at_integers()
    for n in sorted(set(ints) | {0}):
        v = (ints[n].value(pt) if pt else ints[n].constant_value()) if n in ints else 0
        if v != int(n == 0):
            return f"not {want} interpolatory: phi({n}) = {v}, not {int(n == 0)}" + " at the rank point" * bool(pt)
    return f"not {want} interpolatory"
