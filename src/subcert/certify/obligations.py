"""The obligation layer's primitives and its first claim kinds (standard library only).

A rule maps (claim, at, schemes, steps, printed) to the (verdict, statement) the steps prove about the *printed*
claim, raises NotDischarged when they prove no verdict where one is printed, and returns None for a form not bound;
a refutation counts only as a canonical instance of the printed claim. docs/certificates.md states each obligation.
"""

from __future__ import annotations

from fractions import Fraction

from .kernel import join, rational
from .problem import Unreadable, constant, interval_of, p_add, parse_expr, qsign
from .stability import scheme_stable, stable_on


class NotDischarged(Exception):
    """The certificate's steps do not prove the verdict it prints for this claim."""


class Untried(NotDischarged):
    """An undetermined certificate of a kind whose audit always has partial results lacks them."""


def _int(x, key):
    if isinstance(x, str) and x.strip().lstrip("-").isdigit() and len(x) < 20:
        return int(x)
    if not isinstance(x, int) or isinstance(x, bool):
        raise Unreadable(key, f"expected an integer, got {x!r}")
    return x


def _cint(claim, name, *default) -> int:
    """The claim's integer field ``name``."""
    return _int(claim.get(name, *default), f"claim {claim.get('id')}: {name}")


def _point(d, key) -> dict:
    if not isinstance(d, dict):
        raise Unreadable(key, "expected a table {param = value}")
    return {k: constant(v, f"{key}.{k}") for k, v in d.items()}


def _step_point(s) -> dict | None:
    p = s.get("point")
    return {k: Fraction(v) for k, v in p.items()} if isinstance(p, dict) else None


def _of(steps, kind, **want) -> list:
    """(index, step) for each step of ``kind`` whose fields are ``want``."""
    return [(i, s) for i, s in enumerate(steps)
            if s.get("kind") == kind and all(s.get(k) == v for k, v in want.items())]


def _fails(s) -> bool:
    return s.get("expect") == "fails"


def _correction(s) -> bool:
    return s.get("role") == "correction"


def qle(a, b) -> bool:
    """a <= b for (u, v, r) triples with one radicand between them."""
    return qsign(a[0] - b[0], (a[1] if a[2] else 0) - (b[1] if b[2] else 0), a[2] if a[1] else b[2]) <= 0


def _pdiv(A, f) -> tuple:
    """(quotient, remainder) of sum A_i z^i (A_i in Q[params]) by sum f_j z^j (rationals, f[-1] != 0), exactly."""
    A, q = list(A), []
    for i in range(len(A) - len(f), -1, -1):
        c = {e: x / f[-1] for e, x in A[i + len(f) - 1].items()}
        q.append(c)
        for j, fj in enumerate(f):
            if fj:
                A[i + j] = p_add(A[i + j], c, -fj)
    return q[::-1], A[: len(f) - 1]


def _said(pt) -> str:
    """A point as a reader writes it: w = 1/1000, mu3 = 3/8 + (-7/8)*sqrt(2) (a value u + v sqrt(r) as such)."""
    def val(v):
        return f"{v['u']} + ({v['v']})*sqrt({v['r']})" if isinstance(v, dict) and {"u", "v", "r"} <= set(v) else v
    return ", ".join(f"{k} = {val(v)}" for k, v in pt.items()) if isinstance(pt, dict) else str(pt)


def _stable(S, pt, who, bound) -> None:
    """NotDischarged unless the integer shifts of phi at ``pt`` are stable (stability.py's exact test)."""
    if not scheme_stable(S, pt):
        raise NotDischarged(f"the integer shifts of phi{who} are not proved stable (exact test on the symbol): "
                            f"{bound} upper bound of alpha refutes nothing")


def _regularity(claim, at, schemes, steps, printed):
    if "smoothness" in claim:
        b = Fraction(_cint(claim, "smoothness"))
        want, what = "C^n", f"C^{b}"
    else:
        b = constant(claim.get("holder_at_least"), f"claim {claim.get('id')}: holder_at_least")
        want, what = "alpha >=", f"alpha >= {b}"
    where = " at " + _said(claim["at"]) if claim.get("at") else ""
    for _, s in _of(steps, "holder_claim", claim=want):
        if Fraction(s["bound"]) == b and (at is None or _step_point(s) in (None, at)):
            if not _fails(s):
                return "confirmed", f"phi{where} is {what}: a certified lower bound of alpha"
            _stable(schemes[0], at, where, "an")
            return "refuted", (f"phi{where} is not {what}: a certified upper bound of alpha below it (the "
                               "integer shifts of phi are stable: exact test on the symbol)")
    return "undetermined", f"no holder_claim step for {what}{where}: nothing is decided"


def _holder_order(claim, at, schemes, steps, printed):
    near, far = (_point(claim.get(w), f"claim {claim.get('id')}: {w}") for w in ("nearer", "farther"))
    for _, s in _of(steps, "holder_order", relation=">="):
        if _step_point(s["first"]) == near and _step_point(s["second"]) == far:
            if not _fails(s):
                return "confirmed", "alpha(nearer) >= alpha(farther): certified bounds"
            _stable(schemes[0], {**(at or {}), **near}, f" at nearer {_said(claim['nearer'])}", "its")
            return "refuted", (f"alpha(nearer {_said(claim['nearer'])}) < alpha(farther {_said(claim['farther'])}): "
                               "certified bounds (the integer shifts of phi at nearer are stable: exact test on "
                               "the symbol)")
    raise NotDischarged("no holder_order step compares the claim's nearer and farther points")


def convergence_proof(S, at, steps, lv) -> tuple | None:
    """(index, L, point) of a holding norm step n = 1, '<' 1 (Dyn's C^0 criterion) on the scheme file's mask where
    a(1) = m, for a family at ``lv``'s rank point (the limit_values step's member); None without one."""
    free = [p for p in S.params if p not in (at or {})]
    rank = _step_point({"point": lv.get("rank_point")}) or {}
    for c, s in _of(steps, "norm", n=1, relation="<", bound="1"):
        pt = _step_point(s) or {}
        full = {**(at or {}), **pt}
        got = S.at(full) if set(full) == set(S.params) else None  # a(1) = m at the member (None: a pole)
        if not _fails(s) and set(pt) == set(free) and pt == rank and got is not None and sum(got[1]) == S.m:
            return c, s["L"], pt
    return None


def convergence_text(proof) -> str:
    c, L, pt = proof
    where = " at the member " + _said(pt) if pt else ""
    return (f"the scheme converges{where} (C^0 by Dyn's criterion: ||(1/m S_1)^{L}|| < 1, step {c}, with sigma_m | a "
            "and a(1) = m on the scheme file's mask)" + (GENERIC if pt else ""))


GENERIC = ("; identically in the parameters the same holds at every member that converges, off a proper algebraic "
           "subset (poles, the simplicity minor's zeros); which members converge is not bound")
NO_CONVERGENCE = ("no C^0 convergence proof: a holding norm step (n = 1, '<' 1) of Dyn's criterion on the scheme's "
                  "mask where a(1) = m, for a family at the limit_values step's rank point (limit values of a scheme "
                  "not proved to converge prove nothing)")


EIGEN = "phi on the lattice is the simple eigenvector of the lattice map with partition of unity"


def _interpolatory(claim, at, schemes, steps, printed):
    """A limit_values step of the printed kind and a C^0 convergence proof (``convergence_proof``) at its rank
    point: confirmed where the step holds; refuted where it expects fails (tau or phi(n) at the rank point).
    Printed "no": the step of kind "no" (phi(n) != delta_(n,0) at an integer n) holding, or failing (refuted)."""
    want, no = claim.get("expected"), printed == "refuted"
    if printed not in ("confirmed", "refuted") or want not in ("primal", "dual", "no"):
        return None  # other verdicts of interpolation have no step form yet
    lvs = [(i, s) for i, s in _of(steps, "limit_values") if s.get("interpolatory") == want and _fails(s) == no]
    if not lvs:  # what the missing step would prove: the printed claim, or its negation
        shown = f"{'not ' * no}{want} interpolatory" if want != "no" else f"{'' if no else 'not '}interpolatory"
        raise NotDischarged(f"no limit_values step proves the scheme {shown}")
    for i, lv in lvs:
        proof = convergence_proof(schemes[0], at, steps, lv)
        if proof and want == "no":  # "not interpolatory": phi(n) != delta_(n,0) at an integer n, or refuted
            said = (f"phi is interpolatory: phi(n) = delta_(n,0) at every integer n (step {i}, expect fails)" if no
                    else f"phi is not interpolatory: phi(n) != delta_(n,0) at an integer n (step {i}; for a family "
                    "at the rank point, so off the zeros of a nonzero polynomial too)")
            return printed, f"{said}; {EIGEN}: {convergence_text(proof)}"
        tau, Z = Fraction(lv["tau"]), "Z" if want == "primal" else "Z + 1/2"
        if proof and no:
            return "refuted", (f"phi is not {want} interpolatory: " + (
                f"tau = {tau} is not in {Z}" if (tau - Fraction(want == "dual", 2)).denominator != 1 else
                "phi(n) != delta_(n,0) at an integer n (for a family at the rank point, so off the zeros of the "
                "nonzero polynomial P_n - E delta_(n,0) too)") + f" (step {i}, expect fails; {EIGEN}): "
                + convergence_text(proof))
        if proof:
            return "confirmed", (f"phi(n) = delta_(n,0) on the integers ({want}: tau in {Z}); {EIGEN} (step {i}): "
                                 + convergence_text(proof))
    raise NotDischarged(NO_CONVERGENCE)


def _divides(claim, at, schemes, steps, printed):
    """The checker divides the scheme file's numerator (with ``at`` fixed exactly) by the printed factor itself."""
    S, where = schemes[0], "identically in the parameters"
    if at:
        S = S.restrict(at)
        where = f"at {_said(at)}" + (f", identically in {', '.join(S.params)}" if S.params else "")
    key = f"claim {claim.get('id')}: factor"
    num, den = parse_expr(claim.get("factor"), ["z"], key)
    if set(den) != {(0,)}:
        raise Unreadable(key, "expected a polynomial in z")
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
    if any(_pdiv(A, f)[1]):
        return "refuted", (f"{claim['factor']} does not divide a(z)" + (f" {where}" if at else "") +
                           ": a nonzero remainder (exact division by the checker)")
    return "confirmed", f"{claim['factor']} divides a(z) {where} (exact division by the checker)"


def _smoothness(claim, at, schemes, steps, printed):
    """C^n on the printed intervals against the holder_interval pieces ("below": C^n, "above": not C^n there)."""
    cid, n, invariant = claim.get("id"), _cint(claim, "smoothness"), claim.get("invariant") is True
    if invariant != bool(_of(steps, "reparametrisation")):  # in t the pieces' family is a reduced one, else not
        raise NotDischarged("a claim in the invariant t needs a reparametrisation step (t = P/Q)" if invariant else
                            "a claim in the scheme's own parameter has no reparametrisation step")
    free = ["t"] if invariant else [p for p in schemes[0].params if p not in (at or {})]
    if len(free) != 1:
        raise Unreadable(f"claim {cid}", "a smoothness claim leaves exactly one parameter free")
    param = free[0]
    ivs = []
    for b in claim.get("any_of") or [claim.get("condition", [])]:
        iv = interval_of(b if isinstance(b, list) else [b], param, f"claim {cid}: condition", ("<", "<=", ">", ">="))
        if iv is None:
            raise NotDischarged(f"the printed set is not read as intervals in {param}")
        ivs.append(iv)
    pieces = {"below": [], "above": []}
    for i, s in _of(steps, "holder_interval", smoothness=n):
        fam = s.get("family") if isinstance(s.get("family"), dict) else {}
        if fam.get("param", "p") == param and s.get("verdict") in pieces:
            pieces[s["verdict"]].append((Fraction(s["lower"]), Fraction(s["upper"]), i))
    joined = join(pieces["below"])  # closed pieces joined where they touch or overlap: C^n on each union
    shown = ", ".join(f"[{x}, {y}]" for x, y in joined)
    for a, b, i in (h for lo, hi in ivs for h in pieces["above"]  # a < hi and lo < b: an open overlap
                    if not qle(hi, rational(h[0])) and not qle(rational(h[1]), lo)):
        # "above" is about the scheme; with stable shifts on the piece (Jia-Wang) it is phi's own
        phi = ("phi itself is not C^n either: its integer shifts are stable there (exact test on the symbol)"
               if _stable_piece(schemes, at, steps[i], invariant, rational(a), rational(b)) else
               "a statement about the scheme: stable shifts of phi, which would make it phi's, not proved")
        what = f"not C^{n} on [{a}, {b}] (step {i}; {phi}), which meets the printed interval in {param}"
        below = _of(steps, "holder_interval", verdict="below")
        if below and all(_correction(s) for _, s in below):
            return "corrected", (f"{what}; the correction's pieces prove C^{n} on {shown} (that this is the whole "
                                 "true region is not bound)")
        return "refuted", what
    if all(any(qle(rational(x), lo) and qle(hi, rational(y)) for x, y in joined) for lo, hi in ivs):
        return "confirmed", (f"C^{n} (the scheme converges to C^{n} limits) at every {param} of each printed "
                             f"interval, taken closed: it lies in the union of certified pieces {shown}"
                             + (" (t as in the reparametrisation step)" if invariant else ""))
    return "undetermined", (f"the certified pieces neither cover a printed interval by C^{n} pieces nor refute "
                            f"C^{n} inside one: they certify only what was tried")


def _stable_piece(schemes, at, s, invariant, lo, hi) -> bool:
    """Stable shifts on [lo, hi]: of the scheme file's family at ``at``, or in t of the step's (bound) family."""
    if not invariant:
        return scheme_stable(schemes[0], at, (lo, hi))
    fam = s["family"]
    try:
        return stable_on([[Fraction(c) for c in q] for q in fam["mask_numerators"]],
                         [Fraction(c) for c in fam["mask_denominator"]], schemes[0].m, lo, hi)
    except (ValueError, ArithmeticError):
        return False


RULES = {"regularity": _regularity, "holder_order": _holder_order, "divides": _divides, "interpolatory": _interpolatory,
         "smoothness": _smoothness}
