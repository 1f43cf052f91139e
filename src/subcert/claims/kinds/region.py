"""The ``region`` kind: "the scheme is C^n on the printed set by the norm criterion ||(1/m S_(n+1))^L|| < 1",
decided exactly in the invariant t of a pencil family (or on the exact criterion region of a one-parameter
family), a refutation by an exact witness point; the verdict carries the wedge, criterion and norm steps of the
L it is about."""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Mapping

from flint import arb, fmpq

from ...analysis.printed_sets import affine_printed_areas
from ...analysis.region1d import criterion_region
from ...analysis.wedges import Window, area_dict, compare_on_window, minus, printed_areas
from ...certify import writer as W
from ...errors import DomainError, InputError
from ...exact import expr as _expr
from ...exact.algebraic import RealAlgebraic, simplest_between
from ...exact.ratfunc import to_fmpq
from ...options import parse_window
from ..conditions import Undecided
from ..lines import Line, line_through
from ..model import Claim, Verdict
from ..registry import kind
from ..schema import MAX_AUTO_L
from .branches import claim_branches, line_of, printed_bounds
from .common import apex_str as _apex
from .common import correction, criterion_at, interval_evidence, pencil, proved, unproved, witness
from .holder import holder_at_witness

ENGINE_ERRORS = (Undecided, DomainError, ValueError, ArithmeticError)  # what was tried then has no step form


class _No:
    """No steps for this verdict, and why."""

    def __init__(self, reason: str):
        self.reason = reason


def _proof(claim, verdict, ctx):
    """The Proof of ``verdict`` (see check_region); for an undetermined one, what was tried (an engine error there
    is a reason, not a crash)."""
    if verdict.verdict == "undetermined":
        try:
            made = _made(claim, verdict, ctx)
        except ENGINE_ERRORS as exc:
            made = _No(f"what was tried has no step form ({type(exc).__name__}: {exc})")
    else:
        made = _made(claim, verdict, ctx)
    if isinstance(made, _No):
        return unproved(made.reason)
    steps, used, *scope = made
    return proved(steps, used, scope[0] if scope else None)


def wedge(conds, x: str, y: str, apex) -> tuple[int, list[tuple[str, Line]]] | None:
    """Read a conjunction [x > x*] (or x < x*) and bounds on y as (side, [(kind, line)]) or None."""
    side, bounds = 0, []
    for c in conds:
        ls, rs = _expr.names_in(c.lhs), _expr.names_in(c.rhs)
        if ls == {x} and not rs or rs == {x} and not ls:
            v = _expr.evaluate(c.rhs if ls == {x} else c.lhs, _expr.CONSTANTS)
            if v != apex[x]:
                return None
            gt = (c.op in (">", ">=")) == (ls == {x})
            side = 1 if gt else -1
            continue
        if c.lhs == ("name", y) and y not in rs:
            line = line_of(c.rhs, x)
            bounds.append(("upper" if c.op in ("<", "<=") else "lower", line))
        elif c.rhs == ("name", y) and y not in ls:
            line = line_of(c.lhs, x)
            bounds.append(("lower" if c.op in ("<", "<=") else "upper", line))
        else:
            return None
    return (side, bounds) if side and bounds else None


def slope_interval(side: int, bounds, apex, x, y):
    """For a wedge through the apex: the open t-interval (t_lo, t_hi) it maps to, or None."""
    t_lo = t_hi = None
    for kind_, line in bounds:
        a, b = line.at(apex[x])
        if a != apex[y] or b != 0:
            return None
        s = line.slope()
        is_lower_in_t = (kind_ == "lower") == (side > 0)
        if is_lower_in_t:
            t_lo = s if t_lo is None or s > t_lo else t_lo
        else:
            t_hi = s if t_hi is None or s < t_hi else t_hi
    return t_lo, t_hi


@kind("region", required={"smoothness", "L"}, optional={"condition", "any_of", "beyond_L", "window", "max_L"})
def check_region(claim: Claim, ctx) -> Verdict:
    """Soundness: every point of the printed set (where the mask is defined) satisfies
    ‖(1/m S_{n+1})^L‖∞ < 1. Decided exactly in the invariant t when the family is a pencil; otherwise a
    refutation needs a witness and a confirmation is left undetermined (the 2-D proof is `subcert region`'s).

    ``L = "auto"``: the criterion at L = 1, 2, ..., max_L (default 8) in turn; confirmed at the first L whose
    verdict is confirmed (that L in the reason and in evidence["L"]); if none, the verdict at L = max_L, its
    reason saying that no L up to max_L proves the printed set (each L refuted or corrected: an exact witness
    or gap at each), or that none gave a proof here (some L undetermined); evidence["L"] = max_L and
    evidence["verdicts_by_L"] the verdict at each L tried.

    Proof (at the L of the verdict): one parameter, confirmed: a criterion step on each printed interval; refuted:
    the criterion failing at a witness point of a printed branch (the checker evaluates the branch there). A pencil
    family, confirmed: a reparametrisation step, each printed branch as a wedge through the apex (wedge step) and
    the criterion on its t-interval; refuted: the witnesses; corrected: the witnesses, and the exact region in t
    as wedges and criterion steps (corrections). Undetermined: a pencil family's exact criterion region in t (no
    wedge step, no witness: the checker decides nothing). No steps where a form is missing (the reason says
    which). An engine error is an undetermined verdict with its message as the reason."""
    try:
        verdict = _region_auto(claim, ctx) if claim.fields["L"] == "auto" else \
            _region_at_L(claim, ctx, int(claim.fields["L"]))
    except (Undecided, DomainError) as exc:
        verdict = Verdict("undetermined", str(exc))
    verdict.proof = _proof(claim, verdict, ctx)
    return verdict


def chosen_L(claim: Claim, verdict: Verdict) -> int:
    """The L a region verdict is about: the claim's integer L, or for L = "auto" the one its check chose."""
    return int(verdict.evidence["L"]) if claim.fields["L"] == "auto" else int(claim.fields["L"])


def _region_auto(claim: Claim, ctx) -> Verdict:
    max_L = int(claim.fields.get("max_L", MAX_AUTO_L))
    v, tried = None, {}
    for L in range(1, max_L + 1):
        v = _region_at_L(claim, ctx, L)
        tried[str(L)] = v.verdict
        if v.verdict == "confirmed":
            return Verdict("confirmed", f"with L = {L}, the smallest L <= {max_L} that proves it: {v.reason}",
                           {**v.evidence, "L": L, "max_L": max_L, "verdicts_by_L": tried})
    if all(x in ("refuted", "corrected") for x in tried.values()):  # an exact witness or gap at every L
        said = f"no L up to {max_L} proves the printed set"
    else:
        said = (f"no L up to {max_L} gave a proof here (undetermined at L = "
                f"{', '.join(k for k, x in tried.items() if x == 'undetermined')})")
    return Verdict(v.verdict, f"{said}; with L = {max_L}: {v.reason}",
                   {**v.evidence, "L": max_L, "max_L": max_L, "verdicts_by_L": tried}, correction=v.correction)


def _region_at_L(claim: Claim, ctx, L: int) -> Verdict:
    s = ctx.scheme(claim)
    n = int(claim.fields["smoothness"])
    branches = claim_branches(claim, s.params)
    ev: dict[str, Any] = {"criterion": f"||(1/{s.arity} S_{n + 1})^{L}||_inf < 1"}
    if len(s.params) == 1:
        return _region_1d(claim, ctx, s, branches, n, L, ev)
    eff = ctx.effective(claim.scheme)
    if eff.reduced is not None and len(s.params) == 2:
        x, y = s.params
        reg, formula = ctx.t_region(claim.scheme, n + 1, L)
        ev["certified_t_region"] = [interval_evidence(iv) for iv in reg.intervals]
        ev["invariant"] = eff.invariant_str()
        beyond = {}
        for L2 in claim.fields.get("beyond_L", []):  # what the same criterion proves with larger L
            reg2, _ = ctx.t_region(claim.scheme, n + 1, int(L2))
            beyond[str(L2)] = [interval_evidence(iv) for iv in reg2.intervals]
            ends = (reg.intervals[0].lower, reg.intervals[0].upper, reg2.intervals[0].lower, reg2.intervals[0].upper) \
                if len(reg.intervals) == 1 and len(reg2.intervals) == 1 else (None,)
            if all(e is not None for e in ends):
                w1 = float(reg.intervals[0].upper) - float(reg.intervals[0].lower)
                w2 = float(reg2.intervals[0].upper) - float(reg2.intervals[0].lower)
                beyond[str(L2) + "_width_ratio"] = round(w2 / w1, 6)  # for people: how much the region grows
        if beyond:
            ev["beyond_print"] = beyond
        wedges = [wedge(b, x, y, eff.apex) for b in branches]
        if all(w is not None for w in wedges):
            spans = [slope_interval(w[0], w[1], eff.apex, x, y) for w in wedges]
            if all(sp is not None and sp[0] is not None and sp[1] is not None for sp in spans):
                ev["claimed_t_intervals"] = [[str(a), str(b)] for a, b in spans]
                ev["area_on_window"] = _areas(claim, s, eff, reg, wedges, spans)
                inside = all(any(_contains(iv, a, b) for iv in reg.intervals) for a, b in spans)
                if inside:
                    equal = all(any(iv.lower == a and iv.upper == b for iv in reg.intervals) for a, b in spans)
                    return Verdict("confirmed", "each printed branch is the wedge t in (t_lo, t_hi) through the apex "
                                   f"{_apex(eff)}, inside the exact criterion region in t"
                                   + (" (and equal to it: the print is not conservative)" if equal else ""), ev)
        if "area_on_window" not in ev:
            ev["area_on_window"] = _box_areas(claim, s, eff, reg, branches)
        witness = _search_witness(ctx, claim.scheme, branches, n, L)  # only once no proof was found
        if witness:
            return _refuted_region(claim, ctx, witness, ev, eff, reg, x, y, L)
        return Verdict("undetermined", "the printed set is not a union of wedges through the apex and no exact "
                       "witness was found", ev)
    witness = _search_witness(ctx, claim.scheme, branches, n, L)
    if witness:
        return Verdict("refuted", "an exact point of the printed set where the criterion fails", {**ev, **witness})
    return Verdict("undetermined", "no witness found; a proof over a two-parameter set needs `subcert region`", ev)


def _window(claim, s):
    """The claim's bounded window for areas (default [−10, 10]²)."""
    x, y = s.params
    given = claim.fields.get("window", {})
    if not isinstance(given, dict) or set(given) - {x, y}:
        raise InputError(f"'window' must be a table with keys among {x}, {y}", key=f"{claim.id}.window")
    ends = []
    for name in (x, y):
        text = given.get(name, "-10:10")
        try:
            lo, hi = parse_window(str(text))
        except InputError as e:
            raise e.located(key=f"{claim.id}.window.{name}") from None
        if lo is None or hi is None:
            raise InputError("the window must be bounded", key=f"{claim.id}.window.{name}")
        ends.append((lo, hi))
    return Window(ends[0][0], ends[0][1], ends[1][0], ends[1][1])


def _areas(claim, s, eff, reg, wedges, spans) -> dict:
    """certified ⊆ printed, measured: exact-in-t areas of both differences on a bounded window."""
    x, y = s.params
    w = _window(claim, s)
    apex = (eff.apex[x], eff.apex[y])
    if not (w.x0 < apex[0] < w.x1 and w.y0 < apex[1] < w.y1):
        return {"skipped": f"the apex {_apex(eff)} is outside the window"}
    claimed: dict[int, list] = {}
    for (side, _), sp in zip(wedges, spans):
        claimed.setdefault(side, []).append(sp)
    return compare_on_window(apex, [(iv.lower, iv.upper) for iv in reg.intervals], claimed, w)


def _box_areas(claim, s, eff, reg, branches) -> dict:
    """Areas of the printed set (any shape) against the certified double wedge on the window, with
    rigorous bounds: by 1-D integration when every printed condition is affine in the two parameters
    (printed_sets.affine_printed_areas, exact up to the arb radius), else by a quadtree (wedges.printed_areas)."""
    x, y = s.params
    apex, spans, w = (eff.apex[x], eff.apex[y]), [(iv.lower, iv.upper) for iv in reg.intervals], _window(claim, s)
    exact = affine_printed_areas([[(c.lhs, c.op, c.rhs) for c in conds] for conds in branches], x, y, apex, spans, w)
    if exact is not None:
        return exact

    def in_printed(xb, yb):
        balls = {x: xb, y: yb}
        answers = [[c.on_box(balls) for c in conds] for conds in branches]
        if any(all(a is True for a in ans) for ans in answers):
            return True
        if all(any(a is False for a in ans) for ans in answers):
            return False
        return None

    return printed_areas(in_printed, apex, spans, w)


def _region_1d(claim, ctx, s, branches, n, L, ev) -> Verdict:
    """One parameter: each printed conjunction of constant bounds is an interval with exact algebraic ends,
    compared with the exact criterion region (claimed ⊆ certified, exactly; else a rational witness)."""
    (p,) = s.params
    an = ctx.analysis(claim.scheme, max_L=L, max_n=n + 1)
    reg = criterion_region(an.norm(n + 1, L))
    ev["certified"] = [interval_evidence(iv) for iv in reg.intervals]
    claimed, closed = [], []
    for conds in branches:
        lo, hi, lo_closed, hi_closed = printed_bounds(conds, p, claim.id)
        if lo is None or hi is None or not lo < hi:
            return Verdict("undetermined", "a printed interval is unbounded or empty", ev)
        claimed.append((lo, hi))
        closed.append((lo_closed, hi_closed))
    ev["claimed"] = [[str(a), str(b)] for a, b in claimed]
    ev["length_on_window"] = _lengths(claim, p, [(iv.lower, iv.upper) for iv in reg.intervals], claimed)
    beyond = _beyond_1d(claim, ctx, n, claimed, ev)
    for (lo, hi), (lo_closed, hi_closed) in zip(claimed, closed):
        if any(_contains(iv, lo, hi, lo_closed, hi_closed) for iv in reg.intervals):
            continue
        # a rational in (lo, hi) outside the certified set: between lo (or hi) and the nearest certified end
        cuts = sorted([e for iv in reg.intervals for e in (iv.lower, iv.upper) if e is not None and lo < e < hi]
                      + [lo, hi])
        for a, b in zip(cuts[:-1], cuts[1:]):
            q = a.rational_between(b)
            if not reg.contains(q):
                v = an.norm(n + 1, L).value({p: q})
                ev["counterexample"] = {p: str(q)}
                ev["value"] = str(v)
                return Verdict("refuted", f"{p} = {q} lies in the printed interval but the exact norm there is {v} "
                               ">= 1 (or a pole)" + beyond, ev)
        # no interior point fails: a closed printed end is an end of the (open) criterion region
        end = lo if lo_closed and not any(_contains(iv, lo, lo, True, True) for iv in reg.intervals) else hi
        if not end.is_rational():
            return Verdict("undetermined", f"the printed set holds its end {p} = {end}, an end of the exact criterion "
                           "region where the criterion fails, and that end has no rational witness", ev)
        q = end.lo
        v = an.norm(n + 1, L).value({p: q})
        ev["counterexample"], ev["value"] = {p: str(q)}, str(v)
        return Verdict("refuted", f"{p} = {q}, a closed end of the printed interval, is an end of the exact criterion "
                       f"region: the exact norm there is {v} >= 1 (or a pole)" + beyond, ev)
    return Verdict("confirmed", "every printed interval lies inside the exact criterion region", ev)


def _covers(reg, claimed) -> bool:
    """Every claimed (lo, hi) inside one interval of the exact criterion region ``reg`` (exact comparisons)."""
    return all(any(_contains(iv, lo, hi) for iv in reg.intervals) for lo, hi in claimed)


def _beyond_1d(claim, ctx, n: int, claimed, ev) -> str:
    """One parameter, each L2 of ``beyond_L``: the exact criterion region ‖(1/m S_{n+1})^{L2}‖∞ < 1 in
    ev["beyond_print"][str(L2)] and whether it contains every printed interval (exact, as at L) in
    ev["beyond_print"][f"{L2}_covers_print"]; returns a sentence for a refuted verdict's reason naming the
    smallest such L2 that proves the printed set (or that none of them does), "" without ``beyond_L``."""
    Ls = sorted(int(x) for x in claim.fields.get("beyond_L", []))
    if not Ls:
        return ""
    beyond: dict[str, Any] = {}
    proving = []
    for L2 in Ls:
        reg2 = criterion_region(ctx.analysis(claim.scheme, max_L=L2, max_n=n + 1).norm(n + 1, L2))
        beyond[str(L2)] = [interval_evidence(iv) for iv in reg2.intervals]
        beyond[f"{L2}_covers_print"] = _covers(reg2, claimed)
        if beyond[f"{L2}_covers_print"]:
            proving.append(L2)
    ev["beyond_print"] = beyond
    if proving:
        return (f"; with L = {proving[0]} (beyond_L) the exact criterion region contains every printed interval, "
                f"so the printed set is C^{n} by the criterion at L = {proving[0]}")
    return f"; nor does the exact criterion region at L = {', '.join(map(str, Ls))} (beyond_L) contain the printed set"


def _lengths(claim, p: str, certified, claimed) -> dict:
    """certified ⊆ printed, measured in one parameter: lengths of both differences on a bounded window
    (the claim's ``window = {p = "lo:hi"}``, default [−10, 10]); enclosures with rational bounds."""
    given = claim.fields.get("window", {})
    if not isinstance(given, dict) or set(given) - {p}:
        raise InputError(f"'window' must be a table with the key {p}", key=f"{claim.id}.window")
    try:
        lo, hi = parse_window(str(given.get(p, "-10:10")))
    except InputError as e:
        raise e.located(key=f"{claim.id}.window.{p}") from None
    if lo is None or hi is None:
        raise InputError("the window must be bounded", key=f"{claim.id}.window.{p}")
    outside = [(None, RealAlgebraic.rational(fmpq(lo.numerator, lo.denominator))),
               (RealAlgebraic.rational(fmpq(hi.numerator, hi.denominator)), None)]

    def length(spans) -> dict:
        total = arb(0)
        for a, b in minus(spans, outside):
            total += b.enclosure() - a.enclosure()
        return area_dict(total)

    return {"window": [str(lo), str(hi)], "certified": length(certified), "printed": length(claimed),
            "certified_not_printed": length(minus(certified, claimed)),
            "printed_not_certified": length(minus(claimed, certified))}


def _contains(iv, a, b, a_closed: bool = False, b_closed: bool = False) -> bool:
    """The printed interval from a to b (each end in it when closed) inside the open criterion interval ``iv``."""
    lo_ok = iv.lower is None or (iv.lower < a if a_closed else not a < iv.lower)
    hi_ok = iv.upper is None or (b < iv.upper if b_closed else not iv.upper < b)
    return lo_ok and hi_ok


def _refuted_region(claim, ctx, witness, ev, eff, reg, x, y, L) -> Verdict:
    ev.update(witness)
    ev["holder_at_counterexample"], beyond = holder_at_witness(ctx, claim.scheme, witness["counterexample"],
                                                                int(claim.fields["smoothness"]))
    lines = []
    for iv in reg.intervals:
        if iv.lower is not None and iv.upper is not None:
            lo = line_through(eff.apex[x], eff.apex[y], iv.lower).to_str(x)
            hi = line_through(eff.apex[x], eff.apex[y], iv.upper).to_str(x)
            lines.append(f"{x} > {eff.apex[x]} and {lo} < {y} < {hi}, or {x} < {eff.apex[x]} and {hi} < {y} < {lo}")
    corr = "; ".join(lines) if lines else "the criterion holds nowhere"
    return Verdict("corrected", "an exact point of the printed set where the criterion fails; the exact criterion "
                   f"region is the wedge(s) through {_apex(eff)} given as the correction." + beyond, ev,
                   correction=f"C^{claim.fields['smoothness']} by the L = {L} criterion exactly for: "
                              + corr)


def _search_witness(ctx, sid, branches, n, L):
    """Floats propose points of the printed set near its bounds; exact arithmetic decides each proposal."""
    s = ctx.schemes[sid]
    if len(s.params) != 2:
        return None
    x, y = s.params
    eff = ctx.effective(sid)
    for conds in branches:
        side = None
        bounds = []
        for c in conds:
            ls, rs = _expr.names_in(c.lhs), _expr.names_in(c.rhs)
            if c.lhs == ("name", y) or c.rhs == ("name", y):
                other = c.rhs if c.lhs == ("name", y) else c.lhs
                try:
                    bounds.append(line_of(other, x))
                except InputError:
                    pass
            elif (ls == {x} and not rs) or (rs == {x} and not ls):
                v = float(_expr.evaluate(c.rhs if ls == {x} else c.lhs, _expr.CONSTANTS))
                gt = (c.op in (">", ">=")) == (ls == {x})
                side = (v, 1 if gt else -1)
        if side is None or len(bounds) < 2:
            continue
        x0, sgn = side
        for step in (1, Fraction(1, 2), 2, 5, Fraction(1, 10), Fraction(1, 100), Fraction(1, 1000), 10, 100):
            xv = Fraction(x0).limit_denominator(10**6) + sgn * Fraction(step)
            ys = sorted(b.value_float(float(xv)) for b in bounds)
            lo, hi = ys[0], ys[-1]
            if not hi > lo:
                continue
            for a, b in ((0, 1e-3), (1 - 1e-3, 1), (0.25, 0.75), (0, 1e-6), (1 - 1e-6, 1)):
                ya, yb = Fraction(lo + (hi - lo) * a), Fraction(lo + (hi - lo) * b)
                if not ya < yb:
                    continue
                q = simplest_between(to_fmpq(ya), to_fmpq(yb))
                pt = {x: xv, y: Fraction(int(q.p), int(q.q))}
                try:
                    if not all(c.holds_at(pt) for c in conds):
                        continue
                except Undecided:
                    continue
                v = criterion_at(ctx, sid, pt, n, L, eff)
                if v is not None and v >= 1:
                    return {"counterexample": {k: str(val) for k, val in pt.items()}, "value": str(v)}
    return None


def _point_of(ev: Mapping, names) -> dict[str, Fraction] | None:
    ce = ev.get("counterexample")
    if not isinstance(ce, dict) or set(ce) != set(names):
        return None
    return {v: Fraction(str(ce[v])) for v in names}


# -- regions ----------------------------------------------------------------------------------------------------

def _made(claim, verdict, ctx):
    s = ctx.scheme(claim)
    if verdict.verdict == "undetermined":
        return _region_tried(claim, verdict, ctx, s)
    n, L = int(claim.fields["smoothness"]), chosen_L(claim, verdict)  # L = "auto": the L the check chose
    branches = claim_branches(claim, s.params)
    if len(s.params) == 1:
        return _region_one(claim, verdict, ctx, s, branches, n, L)
    if len(s.params) == 2:
        return _regionpencil(claim, verdict, ctx, s, branches, n, L)
    return _No("regions in more than two parameters have no certificate form yet")


def _region_tried(claim, verdict, ctx, s):
    """An undetermined region of a pencil family: the exact criterion region in t it was compared with (a
    reparametrisation step and a criterion step on each bounded interval with ends of degree <= 2); no wedge step
    and no witness, so the checker decides nothing. Elsewhere a NoCertificate (then no steps)."""
    L = verdict.evidence.get("L", claim.fields["L"])  # L = "auto": the largest L tried
    pen = pencil(ctx, claim.scheme) if len(s.params) == 2 and L != "auto" else None
    if pen is None:
        return _No("of an undetermined region, only a pencil family's exact region in t has a step form")
    fam, _, red, eff = pen
    n = int(claim.fields["smoothness"]) + 1
    reg, _ = ctx.t_region(claim.scheme, n, int(L))
    steps = [W.criterion_interval_step(red, s.arity, n, int(L), iv.lower, iv.upper) for iv in reg.intervals
             if _quad_ok(iv.lower) and _quad_ok(iv.upper)]
    if not steps:
        return _No("the exact region in t has no bounded interval with ends of degree <= 2")
    return [W.reparametrisation_step(fam, red, eff.invariant)] + steps, [claim.scheme], (
        f"undetermined: what was compared, ||(1/m S_{n})^{L}|| < 1 on the intervals of t = {eff.invariant_str()} of "
        "the criterion steps (the exact region in t); the printed set is not a union of wedges through the apex, "
        "and no exact witness of failure was found")


def _printed_interval(conds, p):
    """The printed conjunction of constant bounds on p as (lo, hi, lo_closed, hi_closed), the ends RealAlgebraic
    numbers (degree <= 2), or None."""
    try:
        lo, hi, lo_closed, hi_closed = printed_bounds(conds, p, "")
    except InputError:
        return None
    return (lo, hi, lo_closed, hi_closed) if lo is not None and hi is not None and lo < hi else None


def _region_one(claim, verdict, ctx, s, branches, n, L):
    m = s.arity
    fam, _ = W.family_from_laurent(s.symbol)
    if verdict.verdict == "confirmed":
        steps = []
        for conds in branches:
            iv = _printed_interval(conds, s.params[0])
            if iv is None:
                return _No("a printed interval is not a bounded conjunction of constant bounds")
            if any(iv[2:]):
                return _No("a printed interval with a closed end has no certificate form yet")
            steps.append(W.criterion_interval_step(fam, m, n + 1, L, iv[0], iv[1]))
        return steps, [claim.scheme]
    if verdict.verdict in ("refuted", "corrected"):
        steps = _regionwitness(verdict, s, branches, fam, m, n, L)
        if isinstance(steps, _No):
            return steps
        if verdict.verdict == "corrected":
            return _No("one-parameter region corrections have no certificate form yet")
        return steps, [claim.scheme]
    return _No(f"verdict {verdict.verdict}")


def _regionwitness(verdict, s, branches, fam, m, n, L):
    """The witness steps of a refuted region: the exact point lies in a printed branch, and there the
    printed criterion ‖(1/m S_(n+1))^L‖∞ < 1 fails (expect = "fails"); NoCertificate when there is none."""
    pt = _point_of(verdict.evidence, s.params)
    if pt is None:
        return _No("the refutation has no rational witness point")
    if not any(all(x.holds_at(pt) for x in c) for c in branches):  # the checker evaluates the branches itself
        return _No("the witness lies in no printed branch")
    return [witness(W.norm_step(fam, m, n + 1, L, "<", 1, expect="fails", point=pt))]


def _quad_ok(e) -> bool:
    return e is not None and e.degree <= 2


def _regionpencil(claim, verdict, ctx, s, branches, n, L):
    pen = pencil(ctx, claim.scheme)
    if pen is None:
        return _No("two-parameter regions are certified only for verified pencil families (exact in t)")
    fam, _, red, eff = pen
    x, y = s.params
    m = s.arity
    apex = (eff.apex[x], eff.apex[y])
    rep = W.reparametrisation_step(fam, red, eff.invariant)
    if verdict.verdict == "confirmed":
        steps, done = [rep], []
        for conds in branches:
            w = wedge(conds, x, y, eff.apex)
            if w is None:
                return _No("a printed branch is not a wedge through the apex")
            side, bounds = w
            lo, hi = slope_interval(side, bounds, eff.apex, x, y)
            if not (_quad_ok(lo) and _quad_ok(hi)):
                return _No("a printed branch has no t-interval with ends of degree <= 2")
            steps.append(W.wedge_step([x, y], apex, side, (lo, hi),
                                      [(kd, (ln.a0, ln.a1, ln.b0, ln.b1, ln.r)) for kd, ln in bounds]))
            if not any(lo == a and hi == b for a, b in done):
                steps.append(W.criterion_interval_step(red, m, n + 1, L, lo, hi))
                done.append((lo, hi))
        return steps, [claim.scheme]
    if verdict.verdict not in ("refuted", "corrected"):
        return _No(f"verdict {verdict.verdict}")
    steps = _regionwitness(verdict, s, branches, fam, m, n, L)
    if isinstance(steps, _No):
        return steps
    if verdict.verdict == "refuted":
        return steps, [claim.scheme]
    reg, _ = ctx.t_region(claim.scheme, n + 1, L)
    corr = []
    for iv in reg.intervals:
        if not (_quad_ok(iv.lower) and _quad_ok(iv.upper)):
            continue
        for side in (1, -1):
            corr.append(correction(W.wedge_step([x, y], apex, side, (iv.lower, iv.upper))))
        corr.append(correction(W.criterion_interval_step(red, m, n + 1, L, iv.lower, iv.upper)))
    if not corr:
        return _No("the exact region in t has no bounded interval with ends of degree <= 2")
    return steps + [rep] + corr, [claim.scheme]


# -- boundaries, solutions, parameter counts -----------------------------------------------------------------
