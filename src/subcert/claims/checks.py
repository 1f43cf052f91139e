"""One check per claim kind. Each returns a Verdict resting on exact arithmetic or rigorous enclosures.

The kinds of claims/kinds/ (value, interpolatory, prescribed_values, lemma24_lhs, point_in_regions, regularity,
holder_order, example_interval, smoothness, boundary, rules, divides, derivatives, reproduction_rule, effective_parameters,
max_reproduction, no_solution, norm_classes) return their verdict with its certificate steps; this module
imports them, so that the registry (claims/registry.py) is complete once it is imported. The other kinds
(region, design_families) are decided here and certified afterwards by certify/producers.py.

Floats appear only to propose candidate witness points; a witness is accepted only after the printed
condition is decided rigorously at the rational point and the criterion is evaluated exactly there.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import arb, fmpq

from ..analysis import analyze
from ..analysis.effective import effective_parameters
from ..analysis.printed_sets import affine_printed_areas
from ..analysis.region1d import criterion_region
from ..errors import InputError
from ..exact import expr as _expr
from ..exact.algebraic import simplest_between
from ..exact.laurent import Laurent
from ..exact.ratfunc import RatFunc, to_fmpq
from ..scheme.model import Scheme
from .conditions import Undecided
from .lines import Line, line_through
from .kinds.branches import claim_branches, printed_interval  # noqa: F401 - read from here by review.py
from .kinds.branches import line_of as _line_of
from .kinds.common import apex_str as _apex
from .kinds.common import criterion_at as _criterion_at
from .kinds.common import interval_evidence as _iv
from .kinds.holder import holder_at_witness
from .model import Claim, Verdict
from .schema import MAX_AUTO_L
from . import kinds  # noqa: F401 - importing the package registers its kinds
from .registry import CHECKS, KINDS, claim_point, kind  # noqa: F401 - the registry, read from here by audit.py


class Context:
    """Shared, cached computations of one audit (analyses, effective parameters, exact regions)."""

    def __init__(self, schemes: dict[str, Scheme], designs: dict[str, dict] | None = None):
        self.schemes = schemes
        self.designs = designs or {}
        self._design: dict = {}
        self._an: dict = {}
        self._eff: dict = {}
        self._reg: dict = {}
        self._holder: dict = {}
        self._an_reduced: dict = {}

    def scheme(self, claim: Claim) -> Scheme:
        if claim.scheme is None:
            raise InputError("this claim kind needs a 'scheme'", key=f"{claim.id}.scheme")
        return self.schemes[claim.scheme]

    def analysis(self, sid: str, at: dict | None = None, max_L: int = 1, max_n: int | None = None):
        key = (sid, tuple(sorted((at or {}).items())), max_L, max_n)
        if key not in self._an:
            s = self.schemes[sid]
            self._an[key] = analyze(s.at(at) if at else s, max_L=max_L, max_n=max_n)
        return self._an[key]

    def interpolation_analysis(self, sid: str):
        """The analysis an interpolatory claim rests on: the lattice values of phi and, for a scheme without
        parameters, C^0 by ||(1/m S_1)^L|| < 1 for some L <= 3 with m^L <= 256 (the powers a certificate's norm
        step is written for); a family's lattice values are stated where it converges."""
        s = self.schemes[sid]
        L = 1
        while not s.is_parametric and L < 3 and s.arity ** (L + 1) <= 256:
            L += 1
        return self.analysis(sid, max_L=L, max_n=0 if s.is_parametric else 1)

    def effective(self, sid: str):
        if sid not in self._eff:
            self._eff[sid] = effective_parameters(self.schemes[sid])
        return self._eff[sid]

    def design(self, did: str):
        """The design problem of a claims file's [[design]] table, built exactly (cached)."""
        if did not in self._design:
            self._design[did] = _build_design(self.designs[did], did)
        return self._design[did]

    def holder(self, sid: str, at: dict):
        """Certified Hölder bounds of the member at the exact point ``at`` (cached)."""
        from ..analysis.regularity import holder_exponent

        key = (sid, tuple(sorted((k, Fraction(v)) for k, v in at.items())))
        if key not in self._holder:
            self._holder[key] = holder_exponent(self.schemes[sid].at(at) if at else self.schemes[sid])
        return self._holder[key]

    def t_region(self, sid: str, n: int, L: int):
        """The exact criterion region ‖(1/m S_n)^L‖ < 1 in the invariant t of a rank-1 pencil family."""
        key = (sid, n, L)
        if key not in self._reg:
            f = self._reduced_analysis(sid, n, L).norm(n, L)
            self._reg[key] = (criterion_region(f), f)
        return self._reg[key]

    def _reduced_analysis(self, sid: str, n: int, L: int):
        """An analysis of the reduced family (in t) with norms up to (n, L): a cached one when it has them, else
        a new one up to L and up to the largest n asked so far for this family (a claims file asks for the
        orders at L = 1 first, then each order at larger L: one analysis per larger L serves them all)."""
        have = self._an_reduced.setdefault(sid, [])
        for an_n, an_L, an in have:
            if an_n >= n and an_L >= L:
                return an
        top = max([n] + [an_n for an_n, _, _ in have])
        an = analyze(self.effective(sid).reduced, max_L=L, max_n=top)
        have.append((top, L, an))
        return an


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
            line = _line_of(c.rhs, x)
            bounds.append(("upper" if c.op in ("<", "<=") else "lower", line))
        elif c.rhs == ("name", y) and y not in ls:
            line = _line_of(c.lhs, x)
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
def check_region(claim: Claim, ctx: Context) -> Verdict:
    """Soundness: every point of the printed set (where the mask is defined) satisfies
    ‖(1/m S_{n+1})^L‖∞ < 1. Decided exactly in the invariant t when the family is a pencil; otherwise a
    refutation needs a witness and a confirmation is left undetermined (the 2-D proof is `subcert region`'s).

    ``L = "auto"``: the criterion at L = 1, 2, ..., max_L (default 8) in turn; confirmed at the first L whose
    verdict is confirmed (that L in the reason and in evidence["L"]); if none, the verdict at L = max_L, its
    reason saying that no L up to max_L proves the printed set (each L refuted or corrected: an exact witness
    or gap at each), or that none gave a proof here (some L undetermined); evidence["L"] = max_L and
    evidence["verdicts_by_L"] the verdict at each L tried."""
    if claim.fields["L"] == "auto":
        return _region_auto(claim, ctx)
    return _region_at_L(claim, ctx, int(claim.fields["L"]))


def chosen_L(claim: Claim, verdict: Verdict) -> int:
    """The L a region verdict is about: the claim's integer L, or for L = "auto" the one its check chose."""
    return int(verdict.evidence["L"]) if claim.fields["L"] == "auto" else int(claim.fields["L"])


def _region_auto(claim: Claim, ctx: Context) -> Verdict:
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


def _region_at_L(claim: Claim, ctx: Context, L: int) -> Verdict:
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
        ev["certified_t_region"] = [_iv(iv) for iv in reg.intervals]
        ev["invariant"] = eff.invariant_str()
        beyond = {}
        for L2 in claim.fields.get("beyond_L", []):  # what the same criterion proves with larger L
            reg2, _ = ctx.t_region(claim.scheme, n + 1, int(L2))
            beyond[str(L2)] = [_iv(iv) for iv in reg2.intervals]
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
    from ..analysis.wedges import Window
    from ..options import parse_window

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
    from ..analysis.wedges import compare_on_window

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
    from ..analysis.wedges import printed_areas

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
    ev["certified"] = [_iv(iv) for iv in reg.intervals]
    claimed = []
    for conds in branches:
        lo, hi = printed_interval(conds, p, claim.id)
        if lo is None or hi is None or not lo < hi:
            return Verdict("undetermined", "a printed interval is unbounded or empty", ev)
        claimed.append((lo, hi))
    ev["claimed"] = [[str(a), str(b)] for a, b in claimed]
    ev["length_on_window"] = _lengths(claim, p, [(iv.lower, iv.upper) for iv in reg.intervals], claimed)
    beyond = _beyond_1d(claim, ctx, n, claimed, ev)
    for lo, hi in claimed:
        if any(_contains(iv, lo, hi) for iv in reg.intervals):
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
        beyond[str(L2)] = [_iv(iv) for iv in reg2.intervals]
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
    from ..analysis.wedges import area_dict, minus
    from ..exact.algebraic import RealAlgebraic
    from ..options import parse_window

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


def _contains(iv, a, b) -> bool:
    lo_ok = iv.lower is None or not (a < iv.lower)
    hi_ok = iv.upper is None or not (iv.upper < b)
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
                    bounds.append(_line_of(other, x))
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
                v = _criterion_at(ctx, sid, pt, n, L, eff)
                if v is not None and v >= 1:
                    return {"counterexample": {k: str(val) for k, val in pt.items()}, "value": str(v)}
    return None


# -------------------------------------------------------------------------------- example intervals
# ------------------------------------------------------------------------------------- the derivation
def _build_design(d: dict, did: str):
    from ..analysis.design import Design
    from ..exact.ratfunc import Ring

    names = [str(x) for x in d["unknowns"]] + [str(x) for x in d["parameters"]]
    full = Ring(tuple(names))
    ring = Ring(tuple(n for n in names if n not in d.get("eliminate", {})))  # eliminated unknowns are gone
    elim = {k: RatFunc.parse(ring, str(v), allow_z=False) for k, v in d.get("eliminate", {}).items()}
    mask_rf = RatFunc.parse(full, str(d["ansatz"])).substitute(ring, elim)
    mask = Laurent.from_ratfunc(mask_rf)
    tau = _expr.constant(str(d["tau"]))
    T = int(d["T"])
    values = {}
    for x, e in d["values"].items():
        q = _expr.constant(str(x))
        j = q * T
        if j.denominator != 1:
            raise InputError(f"{x} is not on the lattice (1/{T})Z", key=f"design {did}.values")
        v = RatFunc.parse(ring, str(e), allow_z=False)
        values[int(j)] = v
        values[-int(j)] = v  # symmetric prescription, as printed: phi(k/2) for k and -k
    return Design(ring, int(d["arity"]), tau, mask, values, T), elim


@kind("design_families", required={"design", "families"})
def check_design_families(claim: Claim, ctx: Context) -> Verdict:
    """Each printed solution family (relations var = expr) substituted into the design equations: a solution iff
    every equation vanishes identically. A family that fails is repaired, when possible, by the smallest exact
    change: one constant of a relation changed, or missing relations solved for (unique linear solution)."""
    from ..analysis.design import first_nonzero_point, fix_one_relation, solve_missing, substitute_all

    design, elim = ctx.design(claim.fields["design"])
    ring = design.ring
    eqs = design.equations()
    params = [str(p) for p in ctx.designs[claim.fields["design"]]["parameters"]]
    rows, corrections = [], []
    for fam in claim.fields["families"]:
        name = str(fam["name"])
        rel = {k: RatFunc.parse(ring, str(v), allow_z=False) for k, v in fam["relations"].items()}
        sub, target = substitute_all(eqs, ring, rel)
        bad = [e for e in sub if not e.is_zero()]
        row: dict[str, Any] = {"family": name, "relations": {k: str(v) for k, v in rel.items()}}
        if not bad:
            row["verdict"] = "solution"
            rows.append(row)
            continue
        row["verdict"] = "not a solution"
        w = first_nonzero_point(bad)
        if w:
            pt, e = w
            row["counterexample"] = {k: str(v) for k, v in pt.items()}
            row["value"] = str(e.value(pt))
        fix = fix_one_relation(eqs, ring, rel)
        if fix is not None:
            row["correction"] = f"{fix[0]} = {fix[1]} (printed {rel[fix[0]]})"
        else:
            missing = solve_missing(eqs, ring, rel, [p for p in params if p not in rel])
            if missing is not None:
                row["correction"] = "add " + ", ".join(f"{k} = {v}" for k, v in missing.items())
        if "correction" in row:
            corrections.append(f"family {name}: {row['correction']}")
        rows.append(row)
    ev = {"families": rows, "equations": len(eqs)}
    wrong = [r for r in rows if r["verdict"] != "solution"]
    if not wrong:
        return Verdict("confirmed", "every printed family satisfies every design equation identically", ev)
    names = ", ".join(r["family"] for r in wrong)
    first = next((r for r in wrong if "counterexample" in r), None)
    if first:
        ev["counterexample"], ev["value"] = first["counterexample"], first["value"]
    if len(corrections) == len(wrong):
        return Verdict("corrected", f"famil{'y' if len(wrong) == 1 else 'ies'} {names} do not solve the design "
                       "equations as printed; each is repaired exactly as stated", ev, correction="; ".join(corrections))
    return Verdict("refuted", f"famil{'y' if len(wrong) == 1 else 'ies'} {names} do not solve the design equations", ev)
