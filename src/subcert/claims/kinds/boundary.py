"""The ``boundary`` kind: each printed branch curve y = f(x) of a pencil family lies on the boundary of the
criterion set iff it is the line through the apex whose slope is an exact end of the criterion region in t; the
certificate's boundary_line steps are built from the same lines and region ends the check matched."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import fmpq

from ...certify import writer as W
from ...errors import InputError
from ...exact.algebraic import simplest_between
from ..conditions import Undecided, parse_conditions
from ..lines import Line, line_through, quadratic_number, read_line
from ..model import Claim, Verdict
from ..registry import kind
from .common import apex_str as _apex
from .common import correction, criterion_at, pencil, proved, unproved, witness


@kind("boundary", required={"branches", "smoothness", "L"})
def check_boundary(claim: Claim, ctx) -> Verdict:
    """Each printed branch curve y = f(x) (on ``where``) lies on the boundary of the criterion set: exactly,
    for a pencil family, iff it is the line through the apex with a slope equal to an exact endpoint of the
    criterion region in t.

    Proof (a verified pencil family): a reparametrisation step, then per printed branch a boundary_line step: on
    the boundary (the line t = T through the apex, the criterion holding on one side of T and failing on the
    other: a criterion step inside beside the exact end T and a failing one outside), or refuted by a point of the
    curve whose t lies inside an interval where the criterion holds or fails throughout (a witness); a corrected
    verdict adds the true lines (corrections). No steps where a region end has no step form (degree > 2 or
    unbounded) or no point of a wrong branch is placed in an interval of constant status."""
    s = ctx.scheme(claim)
    x, y = s.params
    n, L = int(claim.fields["smoothness"]), int(claim.fields["L"])
    eff = ctx.effective(claim.scheme)
    if eff.reduced is None:
        return Verdict("undetermined", "the family is not a verified pencil; 2-D boundaries need `subcert region`",
                       {}, proof=unproved("boundaries are certified only for verified pencil families (exact in t)"))
    reg, _ = ctx.t_region(claim.scheme, n + 1, L)
    ends = [e for iv in reg.intervals for e in (iv.lower, iv.upper) if e is not None]
    ev: dict[str, Any] = {"certified_t_endpoints": [e.as_dict() for e in ends], "branches": []}
    wrong, rows = [], []
    for br in claim.fields["branches"]:
        curve = str(br["curve"])
        lhs, _, rhs = curve.partition("=")
        if lhs.strip() != y:
            raise InputError(f"a curve must read '{y} = ...'", key=f"{claim.id}.branches")
        line = read_line(rhs, x, s.params)
        a, b = line.at(eff.apex[x])
        through = a == eff.apex[y] and b == 0
        slope = line.slope()
        match = next((e for e in ends if e == slope), None) if through else None
        nearest = None
        entry = {"where": br.get("where", []), "curve": curve, "through_apex": through,
                 "printed_form": list(line.printed_form())}
        if match is not None:
            entry["verdict"] = "on the boundary"
        else:
            # the boundary line the print most likely meant: same radicand first, then the nearest slope
            lines = [e for e in ends if e.degree <= 2]  # a line through the apex needs a slope of degree <= 2
            nearest = min(lines, key=lambda e: (line_through(eff.apex[x], eff.apex[y], e).r != line.r,
                                                abs(float(e) - float(slope)))) if lines else None
            entry["verdict"] = "not on the boundary"
            if nearest is not None:
                good = line_through(eff.apex[x], eff.apex[y], nearest)
                entry["corrected_curve"] = f"{y} = {good.to_str(x)}"
                entry["differences"] = _diff_forms(line.printed_form(), good.printed_form(), line.r, good.r)
                w = _between_lines(ctx, claim.scheme, br, line, good, eff, n, L)
                if w is not None:
                    entry["witness"] = w
                    ev.setdefault("counterexample", w["point"])
                    ev.setdefault("value", w["value"])
            wrong.append(entry)
        ev["branches"].append(entry)
        rows.append((br, curve, line, match, nearest, entry))
    if not wrong:
        return Verdict("confirmed", f"every printed branch is the line through the apex {_apex(eff)} whose slope is an "
                       "exact endpoint of the criterion region in t", ev,
                       proof=_steps(claim, ctx, "confirmed", reg, rows))
    w = wrong[0]
    if "corrected_curve" in w:
        reason = (f"{w['curve']} is not on the boundary of the criterion set; the boundary line is "
                  f"{w['corrected_curve']} ({'; '.join(w['differences'])})")
        corr = "; ".join(f"{e['where']}: {e['corrected_curve']}" for e in wrong)
        return Verdict("corrected", reason, ev, correction=corr, proof=_steps(claim, ctx, "corrected", reg, rows))
    return Verdict("refuted", f"{w['curve']} is not on the boundary of the criterion set", ev,
                   proof=_steps(claim, ctx, "refuted", reg, rows))


def _between_lines(ctx, sid, br, printed: Line, true: Line, eff, n, L):
    """An exact rational point strictly between the printed curve and the true boundary line, on the branch,
    with the exact criterion value there: the criterion's status is constant between the two lines, so the
    point shows on which side the printed curve errs."""
    s = ctx.schemes[sid]
    x, y = s.params
    conds = [c for w in br.get("where", []) for c in parse_conditions(str(w), s.params)]
    for dx in (Fraction(1), Fraction(-1), Fraction(1, 2), Fraction(-1, 2), Fraction(5), Fraction(-5)):
        xv = eff.apex[x] + dx
        try:
            if not all(c.holds_at({x: xv, y: Fraction(0)}) for c in conds):
                continue
        except Undecided:
            continue
        v1, v2 = quadratic_number(*printed.at(xv), printed.r), quadratic_number(*true.at(xv), true.r)
        if v1 == v2:
            continue
        lo, hi = (v1, v2) if v1 < v2 else (v2, v1)
        q = lo.rational_between(hi)
        yq = Fraction(int(q.p), int(q.q))
        val = criterion_at(ctx, sid, {x: xv, y: yq}, n, L, eff)
        if val is not None:
            return {"point": {x: str(xv), y: str(yq)}, "value": str(val),
                    "criterion_holds": val < 1}
    return None


def _diff_forms(p, q, rp, rq) -> list[str]:
    names = ["constant", "sqrt coefficient", "x coefficient", "sqrt*x coefficient", "denominator"]
    out = [f"{nm}: printed {a}, correct {b}" for nm, a, b in zip(names, p, q) if a != b]
    if rp != rq:
        out.append(f"radicand: printed {rp}, correct {rq}")
    return out or ["same form"]


def _steps(claim, ctx, verdict: str, reg, rows):
    """The steps of check_boundary's verdict from its rows (printed branch, curve, its line, the exact region end
    it meets or None, the true boundary end nearest to it or None, its evidence entry)."""
    pen = pencil(ctx, claim.scheme)
    if pen is None:
        return unproved("boundaries are certified only for verified pencil families (exact in t)")
    fam, _, red, eff = pen
    s = ctx.scheme(claim)
    x, y = s.params
    n, L = int(claim.fields["smoothness"]) + 1, int(claim.fields["L"])
    m = s.arity
    xs, ys = eff.apex[x], eff.apex[y]
    steps = [W.reparametrisation_step(fam, red, eff.invariant)]
    for br, curve, line, match, nearest, entry in rows:
        side = 1 if any(">" in str(w) for w in br.get("where", [])) else -1
        lt = (line.a0, line.a1, line.b0, line.b1, line.r)
        note = f"the printed branch {curve} for {', '.join(map(str, br.get('where', [])))}"
        if match is not None:
            es = _end_steps(red, m, n, L, reg, match)
            if es is None:
                return unproved("a region end has no certificate form (degree > 2 or unbounded)")
            steps.append({**W.boundary_line_step([x, y], (xs, ys), side, lt, es), "note": note})
            continue
        if "corrected_curve" not in entry and verdict == "corrected":
            return unproved("a wrong branch has no correction in the evidence")
        wit = None
        for dx in (1, 2, 3, 5, 7, 10):
            x0 = Fraction(xs) + side * dx
            u, v = line.at(x0)
            t0 = W.Quad((u - ys) / (x0 - xs), v / (x0 - xs), line.r)
            if line.r == 1 or t0.v == 0:
                t0 = W.Quad(t0.u + t0.v * (1 if line.r == 1 else 0))
            st = _around(red, m, n, L, reg, t0)
            if st is not None:
                wit = witness({**W.boundary_line_step([x, y], (xs, ys), side, lt, [st], x=x0, expect="fails"),
                               "note": note + f": at {x} = {x0} its t lies inside an interval of constant status"})
                break
        if wit is None:
            return unproved("no point of a wrong branch was placed in an interval of constant status")
        steps.append(wit)
        if verdict == "corrected":
            good = line_through(xs, ys, nearest)
            es = _end_steps(red, m, n, L, reg, nearest)
            if es is None:
                return unproved("the true boundary end has no certificate form")
            steps.append({**correction(W.boundary_line_step([x, y], (xs, ys), side,
                                                            (good.a0, good.a1, good.b0, good.b1, good.r), es)),
                          "note": f"the corrected branch {entry.get('corrected_curve')}"})
    return proved(steps, [claim.scheme])


def _quad_ok(e) -> bool:
    return e is not None and e.degree <= 2


def _near_end(e: W.Quad, other: W.Quad, direction: int) -> fmpq:
    """A simple rational strictly between the end e and the other end (on side ``direction`` of e), near e."""
    lo, hi = e.bounds(64)
    ol, oh = other.bounds(64)
    if direction > 0:
        return simplest_between(hi + (ol - hi) / 16, hi + (ol - hi) / 8)
    return simplest_between(lo - (lo - oh) / 8, lo - (lo - oh) / 16)


def _end_steps(red, m, n, L, reg, end):
    """[criterion_on_interval beside the exact region end ``end`` (inside), criterion_fails beside it (outside)]."""
    for iv in reg.intervals:
        for e, o, inside_dir in ((iv.lower, iv.upper, 1), (iv.upper, iv.lower, -1)):
            if e is None or o is None or not (e == end) or not _quad_ok(e) or not _quad_ok(o):
                continue
            eq, oq = W.Quad.of(e).canonical(), W.Quad.of(o).canonical()
            near = _near_end(eq, oq, inside_dir)
            inside = W.criterion_interval_step(red, m, n, L, *((eq, near) if inside_dir > 0 else (near, eq)))
            outside = W.criterion_fails_beside(red, m, n, L, eq, -inside_dir)
            return [inside, outside]
    return None


def _around(red, m, n, L, reg, t0: W.Quad):
    """A criterion step on a small rational interval around t0 (holds or fails there), or None."""
    lo0, hi0 = t0.bounds(64)
    for k in range(4, 40, 3):
        w = fmpq(1, 2**k)
        a, b = simplest_between(lo0 - 2 * w, lo0 - w), simplest_between(hi0 + w, hi0 + 2 * w)
        try:
            return W.criterion_interval_step(red, m, n, L, a, b)
        except W.CriterionFails:
            pass
        try:
            return W.criterion_fails_step(red, m, n, L, a, b)
        except ValueError:
            pass
    return None
