"""The ``example_interval`` kind: a printed decimal interval of one parameter (the others fixed by ``at``) against
the exact criterion region of that member, with the criterion steps of the same exact intervals as its
certificate."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import fmpq

from ...analysis import analyze
from ...analysis.region1d import criterion_region
from ...certify import writer as W
from ...errors import DomainError
from ...exact import expr as _expr
from ...exact.algebraic import simplest_between
from ...exact.ratfunc import to_fmpq, to_fraction
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..registry import claim_point, kind
from .common import correction, interval_evidence, proved, unproved, witness
from .holder import holder_at_witness


class _Read:
    """The claim's exact objects: the scheme, the point ``at``, the parameter, n, L, the printed ends, the member
    (a family in the parameter), its criterion region, and the note of its steps."""

    def __init__(self, claim: Claim, ctx):
        self.s = s = ctx.scheme(claim)
        self.at = claim_point(s.ring, claim.fields["at"], claim.id)
        self.p = claim.fields["param"]
        self.n, self.L = int(claim.fields["smoothness"]), int(claim.fields["L"])
        self.lo, self.hi = (_expr.constant(str(v)) for v in claim.fields["interval"])
        self.member = s.at(self.at)
        an = analyze(self.member, max_L=self.L, max_n=self.n + 1)
        self.reg = criterion_region(an.norm(self.n + 1, self.L))
        fixed = ", ".join(f"{k} = {v}" for k, v in self.at.items())
        self.note = (f"the member {fixed} of the family {s.name!r} (its coefficients with {fixed} substituted "
                     f"exactly), a family in {self.p}")

    def member_family(self):
        """The member as a writer Family in ``p``, or the reason it is not one."""
        if self.member.params != (self.p,):
            return "fixing 'at' does not leave exactly the parameter 'param'"
        return W.family_from_laurent(self.member.symbol)[0]

    def criterion(self, mfam, lo, hi) -> dict:
        return {**W.criterion_interval_step(mfam, self.s.arity, self.n + 1, self.L, lo, hi), "note": self.note}


@kind("example_interval", required={"at", "param", "interval", "smoothness", "L"})
def check_example_interval(claim: Claim, ctx) -> Verdict:
    """The printed decimal interval for one parameter (others fixed) against the exact criterion region.

    Proof, confirmed: the criterion ||(1/m S_(n+1))^L|| < 1 on the printed interval (a criterion_on_interval step
    of the member). Corrected: the criterion fails at a witness point of the printed interval (a witness; the
    checker reads the interval itself), and the exact interval that meets the print as the correction. Refuted,
    the printed interval meeting no exact interval: the criterion failing at a witness point of it; the criterion
    holding nowhere on this line: no rational witness, no steps. Undetermined (the witness lies in
    another certified interval): the criterion steps of the exact intervals that meet the print, none containing
    it. An engine error is an undetermined verdict with its message as the reason and no steps."""
    try:
        return _decide(claim, ctx)
    except (Undecided, DomainError) as exc:
        return Verdict("undetermined", str(exc),
                       proof=unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})"))


def _decide(claim: Claim, ctx) -> Verdict:
    c = _Read(claim, ctx)
    p, n, L, lo, hi, reg, at = c.p, c.n, c.L, c.lo, c.hi, c.reg, c.at
    ev: dict[str, Any] = {"certified": [interval_evidence(iv) for iv in reg.intervals],
                          "printed": [str(lo), str(hi)]}
    host = next((iv for iv in reg.intervals if iv.contains_rational(to_fmpq(lo))
                 or iv.contains_rational(to_fmpq(hi))), None)
    if host is None:
        host = reg.intervals[0] if reg.intervals else None
    if host is not None and not (host.lower is not None and host.lower.cmp_rational(to_fmpq(lo)) > 0) \
            and not (host.upper is not None and host.upper.cmp_rational(to_fmpq(hi)) < 0):
        return Verdict("confirmed", f"[{lo}, {hi}] lies inside the exact criterion interval", ev,
                       proof=_confirmed(claim, c))
    if host is None:
        return Verdict("refuted", "the criterion holds nowhere on this line", ev,
                       proof=_no_witness(c))
    # a rational witness in the printed interval outside the certified one (all of it, when they do not meet)
    below = host.lower is not None and host.lower.cmp_rational(to_fmpq(lo)) > 0
    meets = (host.lower is None or host.lower.cmp_rational(to_fmpq(hi)) < 0) and \
        (host.upper is None or host.upper.cmp_rational(to_fmpq(lo)) > 0)
    if not meets:
        wq = to_fraction(simplest_between(to_fmpq(lo), to_fmpq(hi)))
    else:
        wq = _between(lo, host.lower) if below else _between_upper(host.upper, hi)
    v = to_fraction(analyze(c.member.at({p: wq}), max_L=L, max_n=n + 1).norm(n + 1, L).value())
    if v < 1:  # the witness must fail the criterion exactly; never report one that does not
        reason = (f"the printed interval leaves the exact one, but {p} = {wq} is in another certified interval")
        return Verdict("undetermined", reason, ev, proof=_tried(claim, c, reason))
    if not meets:  # no exact interval to correct the print to: refuted at the witness
        ev["counterexample"] = {p: str(wq), **{k: str(v2) for k, v2 in at.items()}}
        ev["value"] = str(v)
        return Verdict("refuted", f"{p} = {wq} lies in the printed interval, which meets no exact criterion interval, "
                       f"and the exact norm there is {v} >= 1", ev,
                       proof=_witnessed(claim, c, ev["counterexample"]))
    digits = max(len(str(e).split(".")[-1]) for e in claim.fields["interval"])
    inward = (_round_up(host.lower, digits), _round_down(host.upper, digits))
    while not Fraction(inward[0]) < Fraction(inward[1]):  # as many digits as a nonempty inward interval needs
        digits += 1
        inward = (_round_up(host.lower, digits), _round_down(host.upper, digits))
    ev["counterexample"] = {p: str(wq), **{k: str(v2) for k, v2 in at.items()}}
    ev["value"] = str(v)
    ev["holder_at_counterexample"], beyond = holder_at_witness(ctx, claim.scheme, {**at, p: wq}, n)
    return Verdict("corrected", f"{p} = {wq} lies in the printed interval but the exact norm there is {v} >= 1: the "
                   f"printed decimals are rounded outward; exact interval ({host.lower}, {host.upper})." + beyond, ev,
                   correction=f"{inward[0]} < {p} < {inward[1]} (the exact interval rounded inward to {digits} "
                              f"digits; exactly ({host.lower}, {host.upper}) ≈ ({float(host.lower):.8f}, "
                              f"{float(host.upper):.8f}))",
                   proof=_corrected(claim, c, ev["counterexample"], host))


def undetermined(claim: Claim, ctx, reason: str) -> Verdict:
    """The undetermined verdict (``reason``) the check gives when its witness lies in another certified interval,
    with what it compared: the criterion steps of the exact intervals that meet the print."""
    return Verdict("undetermined", reason, {}, proof=_tried(claim, _Read(claim, ctx), reason))


def _quad_ok(e) -> bool:
    return e is not None and e.degree <= 2


def _confirmed(claim, c):
    mfam = c.member_family()
    if isinstance(mfam, str):
        return unproved(mfam)
    return proved([c.criterion(mfam, c.lo, c.hi)], [claim.scheme])


def _no_witness(c):
    mfam = c.member_family()
    return unproved(mfam if isinstance(mfam, str) else "the refutation has no rational witness point")


def _tried(claim, c, reason):
    try:
        return _tried_steps(claim, c, reason)
    except (Undecided, DomainError, ValueError, ArithmeticError) as exc:
        return unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})")


def _tried_steps(claim, c, reason):
    mfam = c.member_family()
    if isinstance(mfam, str):
        return unproved(mfam)
    steps = [c.criterion(mfam, iv.lower, iv.upper) for iv in c.reg.intervals
             if _quad_ok(iv.lower) and _quad_ok(iv.upper)
             and iv.lower.cmp_rational(to_fmpq(c.hi)) < 0 and iv.upper.cmp_rational(to_fmpq(c.lo)) > 0]
    if not steps:
        return unproved(reason)
    return proved(steps, [claim.scheme], f"undetermined: {reason}; the criterion holds on the intervals of the steps, "
                  "none of which contains the printed one")


def _witnessed(claim, c, counterexample):
    """[the criterion failing at the witness in the printed set] (the checker reads the printed interval and at
    point itself)."""
    s = c.s
    if set(counterexample) != set(s.params):
        return unproved("the refutation has no rational witness point")
    pt = {v: Fraction(str(counterexample[v])) for v in s.params}
    fam, _ = W.family_from_laurent(s.symbol)
    return proved([witness(W.norm_step(fam, s.arity, c.n + 1, c.L, "<", 1, expect="fails", point=pt))], [claim.scheme])


def _corrected(claim, c, counterexample, host):
    """[the witness in the printed set, the criterion failing there (witnesses), the exact interval (correction)]."""
    mfam = c.member_family()
    if isinstance(mfam, str):
        return unproved(mfam)
    wit = _witnessed(claim, c, counterexample)
    if wit.reason is not None:
        return wit
    steps = list(wit.steps)
    if not (_quad_ok(host.lower) and _quad_ok(host.upper)):
        return unproved("the exact interval has an unbounded end or an end of degree > 2")
    return proved(steps + [correction(c.criterion(mfam, host.lower, host.upper))], [claim.scheme])


def _between(q: Fraction, r) -> Fraction:
    """A simple rational strictly between the rational q and the algebraic r > q."""
    d = 10
    while True:
        c = Fraction(int(q * d) + 1, d)
        if q < c and r.cmp_rational(to_fmpq(c)) > 0:
            return c
        d *= 10


def _between_upper(r, q: Fraction) -> Fraction:
    d = 10
    while True:
        c = Fraction(-int(-q * d) - 1, d)
        if c < q and r.cmp_rational(to_fmpq(c)) < 0:
            return c
        d *= 10


def _round_up(r, digits: int) -> str:
    d = 10**digits
    k = int(float(r) * d)
    while r.cmp_rational(fmpq(k, d)) >= 0:
        k += 1
    while r.cmp_rational(fmpq(k - 1, d)) < 0:
        k -= 1
    return _dec(k, digits)


def _round_down(r, digits: int) -> str:
    d = 10**digits
    k = int(float(r) * d) + 1
    while r.cmp_rational(fmpq(k, d)) <= 0:
        k -= 1
    while r.cmp_rational(fmpq(k + 1, d)) > 0:
        k += 1
    return _dec(k, digits)


def _dec(k: int, digits: int) -> str:
    s = str(abs(k)).rjust(digits + 1, "0")
    return ("-" if k < 0 else "") + s[:-digits] + "." + s[-digits:]
