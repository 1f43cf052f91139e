"""The obligation layer: from a claim's machine-readable fields, what a certificate must prove for each verdict.

Standard library only. ``derive`` reads the claim (kind, smoothness, L, condition, at, interval, expected,
factor, nearer/farther) and the certificate's steps, and returns the verdict the steps prove *about the
printed claim* with the statement verified; the steps themselves are checked by check.py (each must hold, or
fail, as it expects), so here a step counts only for what its data say. Guarantees: a refutation counts only
when it is a canonical instance of the printed claim (the printed point set evaluated here at the witness,
the printed value, the printed smoothness and L); `confirmed` only when the whole printed statement is
discharged; a kind not listed in BOUND returns None (the caller says the obligation is not bound).
docs/certificates.md states each obligation and the theorem it rests on.
"""

from __future__ import annotations

from fractions import Fraction

from .kernel import join, quad
from .problem import Unreadable, condition_holds, constant, interval_of, p_add, p_mul, parse_expr, qsign
from .stability import scheme_stable, stable_on



class NotDischarged(Exception):
    """The certificate's steps do not prove the verdict it prints for this claim."""


def _int(x, key):
    if isinstance(x, str) and x.strip().lstrip("-").isdigit() and len(x) < 20:
        return int(x)
    if not isinstance(x, int) or isinstance(x, bool):
        raise Unreadable(key, f"expected an integer, got {x!r}")
    return x


def _point(d, key) -> dict:
    if not isinstance(d, dict):
        raise Unreadable(key, "expected a table {param = value}")
    return {k: constant(v, f"{key}.{k}") for k, v in d.items()}


def _step_point(s) -> dict | None:
    p = s.get("point")
    return {k: Fraction(v) for k, v in p.items()} if isinstance(p, dict) else None


def _steps(steps, kind, **want):
    return [(i, s) for i, s in enumerate(steps) if s.get("kind") == kind
            and all(s.get(k) == v for k, v in want.items())]


def _fails(s) -> bool:
    return s.get("expect") == "fails"


def qle(a, b) -> bool:
    """a <= b for (u, v, r) triples with one radicand between them."""
    return qsign(a[0] - b[0], (a[1] if a[2] else 0) - (b[1] if b[2] else 0), a[2] if a[1] else b[2]) <= 0


def derive(claim: dict, at: dict | None, schemes: list, steps: list, printed: str) -> tuple | None:
    """(verdict, statement) proved about ``claim`` by ``steps`` (assumed checked), or None for a kind whose
    obligation is not bound here. Raises NotDischarged when the claim's fields admit no verified verdict
    by these steps where one is printed (the caller compares the verdict with the printed one)."""
    # dispatch on the claim kind (RULES below); obligations_kinds.derive looks up its own kinds first
    rule = RULES.get(claim.get("kind"))
    return None if rule is None else rule(claim, at, schemes, steps, printed)


def _regularity(claim, at, schemes, steps, printed):
    cid = claim.get("id")
    if "smoothness" in claim:
        want, b = "C^n", Fraction(_int(claim["smoothness"], f"claim {cid}: smoothness"))
    else:
        want, b = "alpha >=", constant(claim.get("holder_at_least"), f"claim {cid}: holder_at_least")
    what = f"C^{b}" if want == "C^n" else f"alpha >= {b}"
    for _, s in _steps(steps, "holder_claim", claim=want):
        if Fraction(s["bound"]) == b and (at is None or _step_point(s) in (None, at)):
            if _fails(s):
                if not scheme_stable(schemes[0], at):
                    raise NotDischarged(f"the integer shifts of phi at {claim.get('at')} are not proved stable "
                                        "(exact test on the symbol): an upper bound of alpha refutes nothing")
                return "refuted", (f"phi at {claim.get('at')} is not {what}: a certified upper bound of alpha "
                                   "below it (the integer shifts of phi are stable: exact test on the symbol)")
            return "confirmed", f"phi at {claim.get('at')} is {what}: a certified lower bound of alpha"
    return "undetermined", f"no holder_claim step for {what} at {claim.get('at')}: nothing is decided"


def _holder_order(claim, at, schemes, steps, printed):
    cid = claim.get("id")
    near, far = _point(claim.get("nearer"), f"claim {cid}: nearer"), _point(claim.get("farther"), f"claim {cid}: farther")
    for _, s in _steps(steps, "holder_order", relation=">="):
        if _step_point(s["first"]) == near and _step_point(s["second"]) == far:
            if _fails(s):
                if not scheme_stable(schemes[0], {**(at or {}), **near}):
                    raise NotDischarged(f"the integer shifts of phi at nearer {claim['nearer']} are not proved "
                                        "stable (exact test on the symbol): its upper bound of alpha refutes nothing")
                return "refuted", (f"alpha(nearer {claim['nearer']}) < alpha(farther {claim['farther']}): "
                                   "certified bounds (the integer shifts of phi at nearer are stable: exact test "
                                   "on the symbol)")
            return "confirmed", "alpha(nearer) >= alpha(farther): certified bounds"
    raise NotDischarged("no holder_order step compares the claim's nearer and farther points")


def convergence_proof(S, at, steps, lv) -> tuple | None:
    """(index, L, point) of a C^0 convergence proof for the limit_values step ``lv`` (Dyn's criterion): a holding
    norm step n = 1, '<' 1 (it divides by sigma_m exactly) on the scheme file's mask (bound by check.py) where
    the checker finds a(1) = m; for a family at a rational member equal to ``lv``'s rank point (where the lattice
    eigenvalue 1 is simple, so that member's phi is ``lv``'s values). None without one."""
    free = [p for p in S.params if p not in (at or {})]
    rank = _step_point({"point": lv.get("rank_point")}) or {}
    for c, s in _steps(steps, "norm", n=1, relation="<", bound="1"):
        pt = _step_point(s) or {}
        full = {**(at or {}), **pt}
        got = S.at(full) if set(full) == set(S.params) else None  # a(1) = m at the member (None: a pole)
        if not _fails(s) and set(pt) == set(free) and pt == rank and got is not None and sum(got[1]) == S.m:
            return c, s["L"], pt
    return None


def convergence_text(proof) -> str:
    c, L, pt = proof
    where = (" at the member " + ", ".join(f"{k} = {v}" for k, v in pt.items())) if pt else ""
    return (f"the scheme converges{where} (C^0 by Dyn's criterion: ||(1/m S_1)^{L}|| < 1, step {c}, with sigma_m | a "
            "and a(1) = m on the scheme file's mask)" + (GENERIC if pt else ""))


GENERIC = ("; identically in the parameters the same holds at every member that converges, off a proper algebraic "
           "subset (poles, the simplicity minor's zeros); which members converge is not bound")
NO_CONVERGENCE = ("no C^0 convergence proof: a holding norm step (n = 1, '<' 1) of Dyn's criterion on the scheme's "
                  "mask where a(1) = m, for a family at the limit_values step's rank point (limit values of a scheme "
                  "not proved to converge prove nothing)")


def _interpolatory(claim, at, schemes, steps, printed):
    """interpolatory (confirmed): a limit_values step of the printed kind (phi(n) = delta_(n,0) on the lattice
    eigenvector, identically in the parameters) and a C^0 convergence proof (``convergence_proof``)."""
    want = claim.get("expected")
    if printed != "confirmed" or want not in ("primal", "dual"):
        return None  # a refutation of interpolation has no step form yet
    lvs = [(i, s) for i, s in _steps(steps, "limit_values") if s.get("interpolatory") == want]
    if not lvs:
        raise NotDischarged(f"no limit_values step proves the scheme {want} interpolatory")
    for i, lv in lvs:
        proof = convergence_proof(schemes[0], at, steps, lv)
        if proof:
            return "confirmed", (f"phi(n) = delta_(n,0) on the integers ({want}: tau in "
                                 f"{'Z' if want == 'primal' else 'Z + 1/2'}); phi on the lattice is the simple "
                                 f"eigenvector of the lattice map with partition of unity (step {i}): "
                                 + convergence_text(proof))
    raise NotDischarged(NO_CONVERGENCE)


def _divides(claim, at, schemes, steps, printed):
    """The checker divides the scheme's numerator by the printed factor itself (exact, over Q[params]); with
    the claim's ``at``, the numerator of the scheme file's mask with those parameters fixed exactly (so a
    certificate of another point proves nothing here)."""
    S = schemes[0]
    where = "identically in the parameters"
    if at:
        S = S.restrict(at)
        where = "at " + ", ".join(f"{k} = {v}" for k, v in at.items()) + \
            (f", identically in {', '.join(S.params)}" if S.params else "")
    num, den = parse_expr(claim.get("factor"), ["z"], f"claim {claim.get('id')}: factor")
    if set(den) != {(0,)}:
        raise Unreadable(f"claim {claim.get('id')}: factor", "expected a polynomial in z")
    lo = min(e[0] for e in num)
    f = [num.get((lo + i,), Fraction(0)) for i in range(max(e[0] for e in num) - lo + 1)]
    zero = (0,) * len(S.params)
    if all(set(d) == {zero} for _, d in S.coeffs):  # constant denominators: divide them out
        A = [{e: c / d[zero] for e, c in nm.items()} for nm, d in S.coeffs]
    elif len({tuple(sorted(d.items())) for _, d in S.coeffs}) == 1:
        A = [dict(nm) for nm, _ in S.coeffs]  # a(z) · D, D common and free of z
    else:
        return None
    # A is a(z) without its power of z (a unit of the Laurent ring, as is the factor's z^lo)
    for i in range(len(A) - len(f), -1, -1):
        c = {e: x / f[-1] for e, x in A[i + len(f) - 1].items()}
        for j, fj in enumerate(f):
            if fj:
                A[i + j] = p_add(A[i + j], c, -fj)
    rem = [p for p in A[: len(f) - 1] if p]
    if rem:
        return "refuted", (f"{claim['factor']} does not divide a(z)" + (f" {where}" if at else "") +
                           ": a nonzero remainder (exact division by the checker)")
    return "confirmed", f"{claim['factor']} divides a(z) {where} (exact division by the checker)"


def _value(claim, at, schemes, steps, printed):
    qty, cid = claim.get("quantity"), claim.get("id")
    S = schemes[0]
    if qty == "tau":
        kind_, k = "tau", None
    elif qty == "derivative":
        kind_, k = "derivative_at_one", _int(claim.get("order"), f"claim {cid}: order")
    else:
        return None
    names = ["z"] + S.params
    en, ed = parse_expr(claim.get("expected"), names, f"claim {cid}: expected")
    if any(e[0] for e in list(en) + list(ed)):
        raise Unreadable(f"claim {cid}: expected", "z in a value")
    en, ed = ({e[1:]: c for e, c in en.items()}, {e[1:]: c for e, c in ed.items()})
    if qty == "derivative":  # the claims format: `derivative` states a^(k)(1)/m; the step states a^(k)(1)
        en = {e: c * S.m for e, c in en.items()}
    for _, s in _steps(steps, "family_value", quantity=kind_):
        if k is not None and s.get("k") != k:
            continue
        vs = s["family"]["vars"]
        if sorted(vs) != sorted(S.params):
            continue
        perm = [vs.index(p) for p in S.params]

        def poly(x):
            out = {}
            for c, e in x:
                out = p_add(out, {tuple(e[j] for j in perm): Fraction(c)})
            return out
        vn, vd = poly(s["value"]["numerator"]), poly(s["value"]["denominator"])
        if p_add(p_mul(vn, ed), p_mul(en, vd), -1):
            continue  # a step about another value
        if _fails(s):
            return "refuted", f"{qty} differs from the printed {claim['expected']} as a rational function of the parameters"
        return "confirmed", f"{qty} = {claim['expected']} identically in the parameters"
    raise NotDischarged(f"no family_value step states the printed {qty}")


def _region(claim, at, schemes, steps, printed):
    """region (one parameter: confirmed by a criterion step covering the printed interval; refuted by a norm
    step failing at a point of the printed set) and example_interval (the same along ``param`` at ``at``)."""
    cid = claim.get("id")
    n = _int(claim.get("smoothness"), f"claim {cid}: smoothness") + 1
    if claim.get("L") == "auto" and claim["kind"] == "region":
        # L = "auto": confirmed by a criterion step covering the printed set at some L <= max_L (each such L
        # tried); any other verdict is the one at L = max_L
        max_L = _int(claim.get("max_L", 8), f"claim {cid}: max_L")
        if printed == "confirmed":
            for L in sorted({s["L"] for _, s in _steps(steps, "criterion_on_interval", n=n)
                             if isinstance(s.get("L"), int) and not isinstance(s["L"], bool) and 1 <= s["L"] <= max_L}):
                try:
                    got = _region_L(claim, at, schemes, steps, printed, n, L)
                except NotDischarged:
                    continue
                if got and got[0] == "confirmed":
                    return got[0], f"L = {L} (L = \"auto\", max_L = {max_L}): {got[1]}"
        got = _region_L(claim, at, schemes, steps, printed, n, max_L)
        return got and (got[0], f"L = \"auto\" (max_L = {max_L}), the verdict at L = {max_L} (the smaller L "
                                "are not bound here): " + got[1])
    return _region_L(claim, at, schemes, steps, printed, n, _int(claim.get("L"), f"claim {cid}: L"))


def _region_L(claim, at, schemes, steps, printed, n, L):
    cid = claim.get("id")
    if claim["kind"] == "example_interval":
        param = claim.get("param")
        lo_, hi_ = claim.get("interval", [None, None])
        branches = [[f"{lo_} < {param}", f"{param} < {hi_}"]]
    else:
        branches = claim.get("any_of") or [claim.get("condition", [])]
        params = schemes[0].params
        param = params[0] if len(params) == 1 else None
    witness = None
    for i, s in _steps(steps, "norm", n=n, L=L, relation="<", bound="1"):
        pt = _step_point(s)
        if _fails(s) and pt is not None and (at is None or all(pt.get(k) == v for k, v in at.items())) and \
                any(all(condition_holds(c, pt, f"claim {cid}: condition") for c in b) for b in branches):
            witness = (i, "the point " + ", ".join(f"{k} = {v}" for k, v in s["point"].items()))
            break
    covered = correction = None
    if param is not None and len(branches) == 1:
        iv = interval_of(branches[0], param, f"claim {cid}: condition")
        for i, s in _steps(steps, "criterion_on_interval", n=n, L=L):
            if s.get("param", "p") != param or iv is None:
                continue
            lo, hi = quad(s["interval"][0], "interval"), quad(s["interval"][1], "interval")
            if qle(lo, iv[0]) and qle(iv[1], hi):
                covered = i
            elif s.get("role") == "correction":
                correction = (i, s["interval"])
    if witness and correction:
        return "corrected", (f"the printed set contains {witness[1]} where the L = {L} criterion for C^{n - 1} "
                             f"fails (step {witness[0]}); the criterion holds on the interval {correction[1]} "
                             f"(step {correction[0]}), the correction")
    if witness and any(s.get("role") == "correction" for s in steps):
        return "corrected", (f"the printed set contains {witness[1]} where ||(1/m S_{n})^{L}|| >= 1 "
                             f"(step {witness[0]}), verified; the correction's steps hold as stated, but the "
                             "correction's obligation is not bound yet")
    if witness:
        return "refuted", (f"the printed set contains {witness[1]} where ||(1/m S_{n})^{L}|| >= 1 "
                           f"(step {witness[0]}): the L = {L} criterion does not give C^{n - 1} there")
    if covered is not None:
        return "confirmed", (f"||(1/m S_{n})^{L}|| < 1 on an interval containing the printed set (step {covered}): "
                             f"C^{n - 1} by Dyn's criterion")
    if printed in ("refuted", "corrected"):
        raise NotDischarged(f"no norm step (n = {n}, L = {L}, relation '<', bound 1, expected to fail) at a point "
                            "of the printed set: a refutation must be an instance of the printed claim")
    if param is not None and len(branches) == 1:
        raise NotDischarged(f"no criterion step (n = {n}, L = {L}) on an interval containing the printed set")
    return None  # a confirmed two-parameter region: the wedge obligation is not bound yet


def _smoothness(claim, at, schemes, steps, printed):
    """smoothness: C^n on the printed intervals, against the holder_interval steps (each checked by
    holder_interval.py: "below" = C^n at every point of its closed piece, "above" = not C^n there).

    confirmed: every printed interval, taken closed, lies in one union of adjacent or overlapping "below"
    pieces; refuted: an "above" piece meets the interior of a printed interval (an open overlap: a point of the
    printed set, whether its ends are strict or not, where the scheme is not C^n); corrected: refuted, with
    every "below" piece marked as the correction (they hold; that they are the whole true region is not bound);
    undetermined: neither. Only steps of the printed n whose family's parameter is the claim's free one count:
    with ``at`` the scheme's one parameter left free (the steps' family is bound to the scheme at ``at``), with
    ``invariant = true`` t, the steps' family then being a reparametrisation step's reduced family."""
    cid = claim.get("id")
    n = _int(claim.get("smoothness"), f"claim {cid}: smoothness")
    if claim.get("invariant") is True:
        param = "t"
        reps = [s for _, s in _steps(steps, "reparametrisation")]
        if not reps:
            raise NotDischarged("a claim in the invariant t needs a reparametrisation step (t = P/Q)")
    else:
        if _steps(steps, "reparametrisation"):  # the pieces' family must be the scheme's own, not a reduced one
            raise NotDischarged("a claim in the scheme's own parameter has no reparametrisation step")
        free = [p for p in schemes[0].params if p not in (at or {})]
        if len(free) != 1:
            raise Unreadable(f"claim {cid}", "a smoothness claim leaves exactly one parameter free")
        param = free[0]
    branches = claim.get("any_of") or [claim.get("condition", [])]
    ivs = []
    for b in branches:
        # one lower and one upper bound (<, <=, >, >=) read without their strictness: the closed interval
        # [lo, hi] is compared for a confirmation, its interior for a refutation
        iv = interval_of(b if isinstance(b, list) else [b], param, f"claim {cid}: condition", ("<", "<=", ">", ">="))
        if iv is None:
            raise NotDischarged(f"the printed set is not read as intervals in {param}")
        ivs.append(iv)
    pieces = {"below": [], "above": []}
    for i, s in _steps(steps, "holder_interval", smoothness=n):
        fam = s.get("family") if isinstance(s.get("family"), dict) else {}
        if fam.get("param", "p") == param and s.get("verdict") in pieces:
            pieces[s["verdict"]].append((Fraction(s["lower"]), Fraction(s["upper"]), i))
    joined = join(pieces["below"])  # closed pieces joined where they touch or overlap: C^n on each union
    F3 = lambda x: (x, Fraction(0), Fraction(0))  # noqa: E731
    for lo, hi in ivs:
        for a, b, i in pieces["above"]:
            if not qle(hi, F3(a)) and not qle(F3(b), lo):  # a < hi and lo < b: an open overlap
                # "above" is about the scheme (no convergence to C^n limits: no hypothesis); with stable shifts
                # on the piece (Jia-Wang, checked here) the same bound is phi's own, so phi is not C^n either
                phi = ("phi itself is not C^n either: its integer shifts are stable there (exact test on the symbol)"
                       if _stable_piece(schemes, at, steps[i], claim.get("invariant") is True, F3(a), F3(b)) else
                       "a statement about the scheme: stable shifts of phi, which would make it phi's, not proved")
                what = (f"not C^{n} on [{a}, {b}] (step {i}; {phi}), which meets the printed interval in {param}")
                below = _steps(steps, "holder_interval", verdict="below")
                if below and all(s.get("role") == "correction" for _, s in below):
                    return "corrected", (what + "; the correction's pieces prove C^" + str(n) + " on "
                                         + ", ".join(f"[{x}, {y}]" for x, y in joined)
                                         + " (that this is the whole true region is not bound)")
                return "refuted", what
    if all(any(qle(F3(x), lo) and qle(hi, F3(y)) for x, y in joined) for lo, hi in ivs):
        return "confirmed", (f"C^{n} (the scheme converges to C^{n} limits) at every {param} of each printed "
                             "interval, taken closed: it lies in the union of certified pieces "
                             + ", ".join(f"[{x}, {y}]" for x, y in joined)
                             + (" (t as in the reparametrisation step)" if claim.get("invariant") is True else ""))
    return "undetermined", (f"the certified pieces neither cover a printed interval by C^{n} pieces nor refute "
                            f"C^{n} inside one: they certify only what was tried")


def _stable_piece(schemes, at, s, invariant, lo, hi) -> bool:
    """Stable shifts on [lo, hi]: of the scheme file's family at ``at``, or (in the invariant t) of the step's
    family, which bind() has tied to a reparametrisation of the scheme's."""
    if not invariant:
        return scheme_stable(schemes[0], at, (lo, hi))
    fam = s["family"]
    try:
        return stable_on([[Fraction(c) for c in q] for q in fam["mask_numerators"]],
                         [Fraction(c) for c in fam["mask_denominator"]], schemes[0].m, lo, hi)
    except (ValueError, ArithmeticError):
        return False
RULES = {"regularity": _regularity, "holder_order": _holder_order, "divides": _divides, "value": _value,
         "region": _region, "example_interval": _region, "interpolatory": _interpolatory, "smoothness": _smoothness}
BOUND = tuple(RULES)  # the claim kinds bound here (obligations_kinds.BOUND: all of them)
