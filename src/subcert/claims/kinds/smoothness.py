"""The claim kind `smoothness`: "the scheme is C^n on the printed set", decided on whole intervals by the true
smoothness region (analysis.smoothness), not by one norm criterion.

Fields: ``smoothness`` n, ``condition`` (list) or ``any_of`` (list of lists) of constant bounds on the one
free parameter (after ``at``); optional ``at`` (table), ``window`` (table NAME = "lo:hi": where the true region
is searched, default the printed hull), ``tol``, ``max_seconds``, and ``invariant = true`` for a pencil
family (two parameters, one effective): the conditions are then bounds on its invariant t.

Verdicts (each printed interval taken closed, [lo, hi]):
* confirmed: every printed interval lies in one proved interval (C^n at every point, scheme convergence);
* corrected: a refuted interval meets a printed one (an exact point there is in the evidence) and every
  crossing of the window is located (undecided length ≤ tol, not partial): the correction is the true
  region on the window, its ends as intervals;
* refuted: as corrected, but the search was partial, so only the witness is certain, or C^n is proved on no
  interval of the window (nothing to correct the print to);
* undetermined: otherwise (a printed end lies in an undecided interval, or the budget ran out).

Each verdict carries the holder_interval steps of the decided pieces of the very region it was decided on (see
:func:`check_smoothness`).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ...analysis.regularity import simplest_between
from ...analysis.smoothness import certificate_steps, smoothness_region, statement
from ...certify import writer as W
from ...errors import DomainError, InputError
from ...exact import expr as _expr
from ...options import parse_window
from ..conditions import Undecided
from ..model import Claim, Verdict
from ..registry import claim_point as _point
from ..registry import kind
from .branches import claim_branches as _branches
from .branches import printed_interval
from .common import proved, unproved


def _F(q) -> Fraction:
    return Fraction(int(q.p), int(q.q))


def _iv(a, b) -> list[str]:
    return [str(a), str(b)]


@kind("smoothness", required={"smoothness"},
      optional={"condition", "any_of", "at", "window", "tol", "max_seconds", "invariant"})
def check_smoothness(claim: Claim, ctx) -> Verdict:
    """C^n on the printed set against the true region: proved and refuted intervals (exact), see the module.

    Proof: the holder_interval steps of every decided piece of the region the verdict rests on (each proves C^n,
    "below", or not C^n, "above", on a whole closed interval of the free parameter; checked by
    certify/holder_interval.py); for ``invariant = true`` a reparametrisation step comes first (the mask is
    c_i(t) with t the pencil's invariant, so the pieces' family in t is bound to the scheme file). Roles: a
    refuted or corrected verdict's "above" pieces are witnesses, a corrected verdict's "below" pieces the
    correction; except for a correction (the true region on the whole window) only the pieces that meet a printed
    interval are kept. No steps when no piece was decided. An engine error is an undetermined verdict with its
    message as the reason and no steps."""
    try:
        verdict, region, printed = _decide(claim, ctx)
    except (Undecided, DomainError) as exc:
        return Verdict("undetermined", str(exc), proof=_no_form(exc))
    if verdict.verdict != "undetermined":
        verdict.proof = _steps(claim, ctx, verdict.verdict, region, printed)
        return verdict
    try:  # what was tried: an engine error there is a reason, not a crash
        verdict.proof = _steps(claim, ctx, verdict.verdict, region, printed)
    except (Undecided, DomainError, ValueError, ArithmeticError) as exc:
        verdict.proof = _no_form(exc)
    return verdict


def _no_form(exc):
    return unproved(f"what was tried has no step form ({type(exc).__name__}: {exc})")


def _steps(claim, ctx, verdict: str, region, printed):
    if region is None or not region.pieces:
        return unproved("no piece of the smoothness region was decided")
    steps = []
    for st, piece in zip(certificate_steps(region), region.pieces):
        meets = any(lo.cmp_rational(piece.upper) <= 0 and hi.cmp_rational(piece.lower) >= 0 for lo, hi in printed)
        if verdict != "corrected" and not meets:
            continue  # only a correction (the true region on the window) needs the pieces off the printed set
        if verdict in ("refuted", "corrected") and st["verdict"] == "above":
            st = W.with_role(st, "witness")
        elif verdict == "corrected" and st["verdict"] == "below":
            st = W.with_role(st, "correction")
        steps.append(st)
    if verdict == "corrected" and not any(st.get("role") == "correction" for st in steps):
        return unproved("the correction (C^n on no interval of the window) has no step form")
    if claim.fields.get("invariant") is True:
        eff = ctx.effective(claim.scheme)
        if eff.reduced is None or eff.invariant is None:
            return unproved("the pencil family has no exact invariant")
        fam, _ = W.family_from_laurent(ctx.schemes[claim.scheme].symbol)
        red, _ = W.family_from_laurent(eff.reduced.symbol)
        steps.insert(0, W.reparametrisation_step(fam, red, eff.invariant))
    return proved(steps, [claim.scheme])


def _decide(claim: Claim, ctx):
    """(verdict, the SmoothnessRegion it rests on or None when no region was searched, the printed closed
    intervals as (lo, hi) RealAlgebraic pairs)."""
    s = ctx.scheme(claim)
    at = _point(s.ring, claim.fields["at"], claim.id) if "at" in claim.fields else {}
    member = s.at(at) if at else s
    if claim.fields.get("invariant") is True:
        # a pencil family: the scheme depends on the two parameters only through the invariant t (exact
        # reparametrisation, analysis.effective); the conditions are then bounds on t
        eff = ctx.effective(claim.scheme)
        if at or eff.reduced is None:
            raise InputError("'invariant = true' needs a two-parameter pencil family and no 'at'", key=claim.id)
        member = eff.reduced
    if len(member.params) != 1:
        raise InputError("a smoothness claim needs exactly one free parameter (fix the others with 'at')",
                         key=claim.id)
    (p,) = member.params
    n = int(claim.fields["smoothness"])
    printed = []
    for conds in _branches(claim, member.params):
        lo, hi = printed_interval(conds, p, claim.id)
        if lo is None or hi is None or not lo < hi:
            return Verdict("undetermined", "a printed interval is unbounded or empty", {}), None, []
        printed.append((lo, hi))
    win = claim.fields.get("window", {})
    if win:
        if set(win) != {p}:
            raise InputError(f"the window must be a table {{ {p} = \"lo:hi\" }}", key=f"{claim.id}.window")
        wlo, whi = parse_window(str(win[p]))
        if wlo is None or whi is None:
            raise InputError("the window needs both ends", key=f"{claim.id}.window")
    else:
        wlo = min(_F(lo.lo) for lo, _ in printed)
        whi = max(_F(hi.hi) for _, hi in printed)
    tol = _expr.constant(str(claim.fields["tol"])) if "tol" in claim.fields else None
    secs = float(claim.fields.get("max_seconds", 120))
    r = smoothness_region(member, n, (Fraction(wlo), Fraction(whi)), at=None, tol=tol, max_seconds=secs)
    ev: dict[str, Any] = {
        "param": p, "window": _iv(r.window[0], r.window[1]), "tol": str(r.tol),
        "printed": [_iv(a, b) for a, b in printed],
        "proved": [_iv(a, b) for a, b in r.proved], "refuted": [_iv(a, b) for a, b in r.refuted],
        "undecided": [_iv(a, b) for a, b in r.undecided], "partial": r.partial, "seconds": round(r.seconds, 3),
        "statement": statement(n),
    }
    if at:
        ev["at"] = {k: str(v) for k, v in at.items()}
    # for people (floats, display only): how much of the true region on the window the print covers
    true_len = sum(float(y - x) for x, y in r.proved)
    covered = sum(max(0.0, min(float(y), float(hi)) - max(float(x), float(lo))) for x, y in r.proved for lo, hi in printed)
    ev["display"] = {"proved_length": true_len, "printed_length": sum(float(hi) - float(lo) for lo, hi in printed),
                     "proved_outside_print": true_len - covered}

    def inside(lo, hi) -> bool:  # [lo, hi] ⊂ one proved interval, exactly
        return any(lo.cmp_rational(a) >= 0 and hi.cmp_rational(b) <= 0 for a, b in r.proved)

    if all(inside(lo, hi) for lo, hi in printed):
        return Verdict("confirmed", f"C^{n} is proved on every printed interval (true region, "
                       f"{len(r.pieces)} certified pieces)", ev), r, printed
    for lo, hi in printed:
        for a, b in r.refuted:
            # a rational strictly inside both [a, b] and (lo, hi): an exact point where C^n is refuted
            x0 = max(a, _F(lo.hi) if lo.cmp_rational(a) > 0 else a)
            x1 = min(b, _F(hi.lo) if hi.cmp_rational(b) < 0 else b)
            if x0 < x1:
                pt = simplest_between(x0 + (x1 - x0) / 4, x1 - (x1 - x0) / 4)
                ev["counterexample"] = {p: str(pt)}
                ev["refuted_interval"] = _iv(x0, x1)
                why = (f"C^{n} is refuted on [{x0}, {x1}] inside the printed interval "
                       f"(e.g. at {p} = {pt}: rho > {r.threshold})")
                if not r.partial and not r.proved:  # nothing to correct the print to: refuted at the witness
                    return Verdict("refuted", why + f"; C^{n} is proved on no interval of the window", ev), r, printed
                if not r.partial:  # every undecided gap is within the tolerance
                    corr = ("C^" + str(n) + " exactly on " + (", ".join(f"[{x}, {y}]" for x, y in r.proved) or "no interval")
                            + f" of the window [{r.window[0]}, {r.window[1]}], not C^{n} on "
                            + ", ".join(f"[{x}, {y}]" for x, y in r.refuted)
                            + ("; the ends lie in " + ", ".join(f"[{x}, {y}]" for x, y in r.undecided)
                               if r.undecided else ""))
                    return Verdict("corrected", why, ev, correction=corr), r, printed
                return Verdict("refuted", why + "; the true region is not fully located (partial)", ev), r, printed
    found = "; ".join(f"{label} on " + ", ".join(f"[{float(x):.8g}, {float(y):.8g}]" for x, y in ivs)
                      for label, ivs in (("C^%d proved" % n, r.proved), ("refuted", r.refuted)) if ivs)
    return Verdict("undetermined", "a printed end lies in an undecided interval or outside the proved region"
                   + (f" ({r.reason})" if r.partial else "") + (f"; {found}" if found else ""), ev), r, printed
