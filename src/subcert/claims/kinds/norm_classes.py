"""The ``norm_classes`` kind: printed residue-class sums of ‖(1/m S_n)^L‖∞ against the exact ones, class by
class; each comparison is also a class_sum step of the certificate."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ...certify import writer as W
from ...exact.ratfunc import RatFunc, to_fraction
from ..model import Claim, Verdict
from ..registry import kind
from .common import F, correction, probe_point, proved, unproved, witness


def _weighted(terms: list[RatFunc]) -> dict[tuple[str, str], Fraction]:
    """Σ |R_i| as {(primitive numerator, primitive denominator): total positive weight}: equal dicts mean
    equal functions (the canonical form of a sum of absolute values of rational functions)."""
    out: dict[tuple[str, str], Fraction] = {}
    for t in terms:
        if t.is_zero():
            continue
        ring = t.ring
        cn, N = ring.primitive(t.num)
        cd, Dn = ring.primitive(t.den)
        key = (str(N), str(Dn))
        out[key] = out.get(key, Fraction(0)) + abs(to_fraction(cn / cd))
    return out


def _class_diff(raw: list, computed_terms: list[list[RatFunc]], den: RatFunc) -> dict:
    """For a printed class that matches no exact one: the exact class sharing most terms, and for each printed
    term without an exact twin, the exact term nearest to it written in the print's own scaling, with the
    coefficients that differ (so a typo shows as the digits it changed)."""
    def key(t):
        return _weighted([t])

    best = max(computed_terms, key=lambda terms: sum(1 for e, c in raw if key(e * c / den) in [key(t) for t in terms]))
    best_keys = [key(t) for t in best]
    notes = []
    for e, c in raw:
        if key(e * c / den) in best_keys:
            continue
        ring = e.ring
        cands = []
        for t in best:
            for sign in (1, -1):
                back = t * sign * den / c  # the exact term in the print's scaling
                if back.den.is_constant():
                    pairs = list(_coeff_pairs(ring, e.num * back.den.leading_coefficient(), back.num))
                    cands.append((sum(1 for _, x, y in pairs if x != y), pairs))
        if not cands:
            notes.append(f"printed term {e} has no exact counterpart")
            continue
        _, pairs = min(cands, key=lambda x: x[0])
        changed = [f"{mono}: printed {x}, exact {y}" for mono, x, y in pairs if x != y]
        notes.append(f"in the printed term {e}: " + ", ".join(changed))
    return {"terms": notes}


def _coeff_pairs(ring, p, q):
    """(monomial, coefficient in p, coefficient in q) over the union of monomials."""
    names = ("z",) + ring.params
    dp, dq = p.to_dict(), q.to_dict()
    for e in sorted(set(dp) | set(dq), reverse=True):
        mono = "*".join(f"{n}^{k}" if k > 1 else n for n, k in zip(names, e) if k) or "1"
        yield mono, dp.get(e, 0), dq.get(e, 0)


@kind("norm_classes", required={"n", "L", "classes"}, optional={"denominator"})
def check_norm_classes(claim: Claim, ctx) -> Verdict:
    """The printed residue-class sums of ‖(1/m S_n)^L‖∞ against the exact ones, class by class.

    Proof (families only): each legible printed class as a class_sum step, one of the exact residue-class sums
    (proof) or, at a rational point, none of them (witness); a correction also states every exact class sum.
    An undetermined verdict (an illegible class) still certifies the classes it read."""
    s = ctx.scheme(claim)
    n, L = int(claim.fields["n"]), int(claim.fields["L"])
    an = ctx.analysis(claim.scheme, max_L=L, max_n=n)
    f = an.norm(n, L)
    ring = s.ring
    computed = [_weighted(f.class_terms(c)) for c in f.classes]
    den = RatFunc.parse(ring, str(claim.fields.get("denominator", "1")), allow_z=False)
    fam = W.family_from_laurent(s.symbol)[0] if s.is_parametric else None
    matched, illegible, wrong = [], [], []
    printed_raw: dict[int, list] = {}
    printed_steps: list[tuple[int, list]] = []  # (class index, its terms as class_sum_step takes them)
    for i, spec in enumerate(claim.fields["classes"]):
        if "illegible" in spec:
            illegible.append(i)
            continue
        if "constant" in spec:
            c = RatFunc.parse(ring, str(spec["constant"]), allow_z=False)
            terms = [c]
            printed_raw[i] = [(c * den, Fraction(1))]  # as the other classes: e * weight / den
            if fam is not None:
                printed_steps.append((i, [(abs(F(c.constant_value())), 1, 1)]))
        else:
            scale = RatFunc.parse(ring, str(spec.get("scale", "1")), allow_z=False)
            raw = [(RatFunc.parse(ring, str(e), allow_z=False), scale * Fraction(c)) for c, e in spec["terms"]]
            printed_raw[i] = raw
            terms = [e * c / den for e, c in raw]
            if fam is not None:
                sc = F(scale.constant_value())
                printed_steps.append((i, [(abs(sc * Fraction(c)), *W.family_terms(e / den, fam))
                                          for (c, _), (e, _) in zip(spec["terms"], raw)]))
        w = _weighted(terms)
        (matched if w in computed else wrong).append(i)
    ev: dict[str, Any] = {"computed_classes": len(f.classes), "printed_classes": len(claim.fields["classes"]),
                          "matched": matched, "illegible": illegible, "not_matching": wrong,
                          "computed": f.to_str()}
    if wrong:
        i = wrong[0]
        diffs = [_class_diff(printed_raw[j], [f.class_terms(c) for c in f.classes], den) for j in wrong]
        ev["differences"] = diffs
        d = diffs[0]
        detail = "; ".join(d["terms"]) if d["terms"] else "a different set of terms"
        detail = detail if len(detail) < 600 else detail[:600] + "…"
        return Verdict("corrected", f"printed class {i} is not a residue-class sum of the exact norm: {detail}", ev,
                       correction=f"||(1/{s.arity} S_{n})^{L}||_inf = {f.to_str()}",
                       proof=_class_steps(claim, s, fam, n, L, printed_steps, corrected=True))
    if illegible:
        return Verdict("undetermined", f"{len(matched)} printed classes equal exact residue-class sums; "
                       f"class(es) {illegible} are garbled by the extraction and cannot be read", ev,
                       proof=_class_steps(claim, s, fam, n, L, printed_steps, corrected=False))
    if len(matched) != len(f.classes):
        return Verdict("corrected", "every printed class is exact, but the print has "
                       f"{len(matched)} classes and the norm {len(f.classes)}", ev,
                       correction=f"||(1/{s.arity} S_{n})^{L}||_inf = {f.to_str()}",
                       proof=_class_steps(claim, s, fam, n, L, printed_steps, corrected=True))
    return Verdict("confirmed", f"each of the {len(matched)} printed class sums equals an exact residue-class sum, "
                   "and they are all of them", ev, proof=_class_steps(claim, s, fam, n, L, printed_steps, False))


def _class_steps(claim: Claim, s, fam, n: int, L: int, printed: list, corrected: bool):
    """The class_sum steps of the printed classes (and, for a correction, of the exact ones)."""
    if fam is None:
        return unproved("only families are handled")
    m = s.arity
    steps = []
    for i, raw in printed:
        note = f"printed class {i}"
        try:
            steps.append({**W.class_sum_step(fam, m, n, L, raw), "note": note})
            continue
        except ValueError:
            pass
        for j in range(12):
            pt = probe_point(fam.vars, j)
            try:
                steps.append({**witness(W.class_sum_step(fam, m, n, L, raw, point=pt, expect="fails")),
                              "note": note + ": at this point it is none of the exact class sums"})
                break
            except (ValueError, ZeroDivisionError):
                continue
        else:
            return unproved(f"printed class {i} is wrong but no refuting point was found")
    if corrected:
        classes, Dn = W.exact_classes(fam, m, n, L)
        for r, exact in classes.items():
            if exact:
                steps.append({**correction(W.class_sum_step(fam, m, n, L, [(1, N, Dn) for N in exact])),
                              "note": f"the exact residue class {r}"})
    return proved(steps, [claim.scheme])
