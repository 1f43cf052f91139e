"""The obligations of the other claim kinds, and ``derive`` over all of them (standard library only).

Where it can, the checker computes the printed quantity itself from the scheme file (exact, over Q(params)); the
steps' masks and families are bound to the scheme file by check.py (``bind``), those nested in a boundary_line
here. docs/certificates.md states each obligation and the theorem it rests on.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from functools import reduce

from .kernel import as_mp, quad
from .obligations import (NO_CONVERGENCE, RULES, NotDischarged, Untried, _cint, _correction, _fails, _int, _of,
                          _pdiv, _said, _step_point, convergence_proof, convergence_text, qle)
from .problem import (_TOKEN, Scheme, Unreadable, condition_holds, const, constant, interval_of, p_add, p_mul,
                      parse_expr)

# ---- polynomials {exponents: Fraction} over the parameters, (N, D) rational functions, the scheme's mask --------


def _listed(xs) -> str:
    return ", ".join(str(x) for x in xs)


def _rf(text, names, key, scale=1) -> tuple:
    """(scale N, D) over ``names`` of a printed expression N/D free of z."""
    n, d = parse_expr(text, ["z"] + list(names), key)
    if any(e[0] for e in list(n) + list(d)):
        raise Unreadable(key, "z in a value")
    return {e[1:]: c * scale for e, c in n.items()}, {e[1:]: c for e, c in d.items()}


def _eq(a, b) -> bool:
    return not p_add(p_mul(a[0], b[1]), p_mul(b[0], a[1]), -1)


def _mp(x, perm=None) -> dict:
    """A certificate's multivariate polynomial [[c, [e...]], ...], its exponents reordered by ``perm``."""
    return reduce(p_add, ({tuple(e[j] for j in perm) if perm is not None else tuple(e): Fraction(c)} for c, e in x), {})


def _ratfunc(x, perm=None) -> tuple:
    return _mp(x["numerator"], perm), _mp(x["denominator"], perm)


def _perm(vs, names):
    """Exponent order: a step's variables ``vs`` read in the order of ``names`` (None: not the same names)."""
    return [list(vs).index(p) for p in names] if sorted(vs) == sorted(names) else None


def _fam(x) -> tuple:
    return list(x["vars"]), [_mp(p) for p in x["numerators"]], _mp(x["denominator"])


def _subst(text, rels: dict) -> str:
    """The printed expression with each name of ``rels`` replaced by its parenthesised printed expression."""
    out, pos, text = [], 0, str(text)
    while pos < len(text) and text[pos:].strip():
        mt = _TOKEN.match(text, pos)
        if not mt:
            raise Unreadable("relations", f"unexpected character in {text!r}")
        t = mt.group(1) or mt.group(2) or mt.group(3)
        out.append(f"({rels[t]})" if t in rels else t)
        pos = mt.end()
    return " ".join(out)


def _mask(S, at) -> tuple:
    """(first, [N_j], D, params): the scheme's mask a_(first+j) = N_j/D (at ``at``) over one denominator."""
    S = S.restrict(at) if at else S
    dens = [d for i, (_, d) in enumerate(S.coeffs) if d not in [e for _, e in S.coeffs[:i]]]
    D = reduce(p_mul, dens, const(1, len(S.params)))
    N = [reduce(p_mul, [x for x in dens if x != d], n) for n, d in S.coeffs]
    nz = [j for j, p in enumerate(N) if p] or [len(N)]  # no zero coefficient at either end
    return S.first + nz[0], N[nz[0]:nz[-1] + 1], D, list(S.params)


def _moment(first, N, k) -> dict:
    """Σ_j (first+j)(first+j−1)…(first+j−k+1) N_j: D times a^(k)(1)."""
    out: dict = {}
    for j, p in enumerate(N):
        out = p_add(out, p, math.prod(range(first + j - k + 1, first + j + 1)))
    return out


def _quantities(S, at) -> dict:
    """The scheme's exact quantities (at ``at``), as analyze defines them (generically for a family)."""
    m, (first, N, D, params) = S.m, _mask(S, at)
    one, m_ = const(1, len(params)), const(m, len(params))
    k, A = 0, N  # sigma_m^k || sum N_j z^j (sigma_m is monic: exact division)
    while len(A) >= m and not any((qr := _pdiv(A, [Fraction(1)] * m))[1]):
        k, A = k + 1, qr[0]
    a1, t1 = (_moment(first, N, 0), D), _moment(first, N, 1)  # tau = t1/(m D)
    mD = {e: m * c for e, c in D.items()}
    rep, fall = -1, m_  # m τ(τ−1)…(τ−j+1) · (mD)^j
    for j in range(k):
        if not _eq((_moment(first, N, j), D), (fall, reduce(p_mul, [mD] * j, one))):
            break
        rep, fall = j, p_mul(fall, p_add(t1, mD, -j))
    sum_rules = k >= 1 and _eq(a1, (m_, one))
    rep = rep if sum_rules else -1
    sym = all(_eq((N[j], one), (N[-1 - j], one)) for j in range(len(N)))
    return {"params": params, "first": first, "N": N, "D": D, "sigma_multiplicity": k, "generation_degree": k - 1,
            "sum_rules": sum_rules, "reproduction_degree": rep, "approximation_order": rep + 1, "a_at_1": a1,
            "tau": (t1, mD), "support": [first, first + len(N) - 1],
            "symmetry": ("primal" if len(N) % 2 else "dual") if sym else "none"}


def _where(at) -> str:
    return f" at {_said(at)}" if at else " identically in the parameters"


def _refuted(steps, printed, why, tail="; the correction's steps hold as stated"):
    """A refutation; corrected when the certificate prints it with a correction step among ``steps``."""
    if printed == "corrected" and any(_correction(s) for s in steps):
        return "corrected", why + tail
    return "refuted", why


# ---- value: every quantity, computed by the checker from the scheme file ---------------------------------------


def _value(claim, at, schemes, steps, printed):
    """The printed quantity against the checker's own exact value (at ``at``; a family: generically)."""
    q, S, key = claim.get("quantity"), schemes[0], f"claim {claim.get('id')}: expected"
    if q in ("norm", "symbol"):
        return (_norm_value if q == "norm" else _symbol)(claim, at, schemes, steps, printed)
    Q, exp = _quantities(S, at), claim.get("expected")
    got = (_moment(Q["first"], Q["N"], _cint(claim, "order")), Q["tau"][1]) if q == "derivative" else Q.get(q)
    if q in ("tau", "a_at_1", "derivative"):  # a derivative over m D
        same = _eq(got, _rf(exp, Q["params"], key))
    elif q in ("sigma_multiplicity", "generation_degree", "reproduction_degree", "approximation_order"):
        same = got == _int(exp, key)
    elif q == "sum_rules" and not isinstance(exp, bool):
        raise Unreadable(key, "expected a boolean")
    elif q == "support" and (not isinstance(exp, list) or len(exp) != 2):
        raise Unreadable(key, "expected [first, last]")
    elif q == "symmetry" and exp not in ("none", "primal", "dual"):
        raise Unreadable(key, "expected one of ['dual', 'none', 'primal']")
    elif q in ("sum_rules", "support", "symmetry"):
        same = got == ([_int(x, key) for x in exp] if q == "support" else exp)
    else:
        return None
    what = f"{q}{_where(at)}" + (" (generically)" if Q["params"] and q in ("support", "symmetry") else "")
    shown = got if not isinstance(got, tuple) else "the checker's exact value"
    if same:
        return "confirmed", f"{what} = {exp}: computed by the checker from the scheme file (exact)"
    return _refuted(steps, printed, f"{what} is {shown}, not the printed {exp}: computed by the checker from the "
                    "scheme file (exact)")


def _symbol(claim, at, schemes, steps, printed):
    """The printed symbol against the `against` scheme's (default the claim's, at ``at``), exactly."""
    S = schemes[0]
    if claim.get("against") not in (None, claim.get("scheme")):  # the claims format: against, not at
        if len(schemes) < 2:
            raise NotDischarged("the `against` scheme is not among the certificate's inputs")
        S, at = schemes[1], None
    first, N, D, params = _mask(S, at)
    key = f"claim {claim.get('id')}: expected"
    pn, pd = parse_expr(claim.get("expected"), ["z"] + params, key)
    if any(e[0] for e in pd):
        raise Unreadable(key, "z in the denominator")
    A = {(first + j,) + e: c for j, p in enumerate(N) for e, c in p.items()}
    Dz = {(0,) + e: c for e, c in D.items()}
    what = f"the symbol of {S.name or 'the against scheme'}" if S is not schemes[0] else f"the scheme's{_where(at)}"
    if not p_add(p_mul(pn, Dz), p_mul(A, pd), -1):
        return "confirmed", f"the printed symbol is {what} (exact, by the checker)"
    return _refuted(steps, printed, f"the printed symbol differs from {what} (exact, by the checker)")


def _norm_value(claim, at, schemes, steps, printed):
    n, L = _cint(claim, "n"), _cint(claim, "L")
    exp = constant(claim.get("expected"), f"claim {claim.get('id')}: expected")
    for i, s in _of(steps, "norm", n=n, L=L):
        if isinstance(s.get("value"), str) and _step_point(s) in (None, at):
            v = Fraction(s["value"])
            return ("confirmed", f"||(1/m S_{n})^{L}|| = {exp} at the claim's point (step {i}, recomputed)") \
                if v == exp else ("refuted", f"||(1/m S_{n})^{L}|| = {v}, not the printed {exp} (step {i}, recomputed)")
    raise NotDischarged(f"no norm step (n = {n}, L = {L}) at the claim's point")


# ---- rules, derivatives, point_in_regions, no_solution, reproduction_rule ---------------------------------------

def _rules(claim, at, schemes, steps, printed):
    """The printed rules and support against the scheme file's mask (p_(mi+r) = Σ a_(r−m·off) p_(i+off))."""
    S = schemes[0]
    first, N = _mask(S, at)[:2]
    lo, hi = (_int(x, f"claim {claim.get('id')}: support") for x in claim.get("support", [None, None]))
    whys, used, res = [], [], []
    for rule in claim.get("rules", []):
        res.append(r := _int(rule.get("residue"), "rules.residue"))
        for idx, off in rule.get("terms", []):
            used.append(idx := _int(idx, "rules.terms"))
            if idx != r - S.m * (off := _int(off, "rules.terms")):
                whys.append(f"rule {S.m}i+{r}: a_{idx} on p_(i{off:+d}), the convention puts a_{r - S.m * off} there")
    sup = [first, first + len(N) - 1]
    whys += [w for bad, w in [
        (sorted(res) != list(range(S.m)), f"the rules do not cover each residue 0..{S.m - 1} once"),
        (sorted(used) != list(range(lo, hi + 1)), f"the rules do not use each index {lo}..{hi} once"),
        ([lo, hi] != sup, f"the mask's support is {sup}, not [{lo}, {hi}]")] if bad]
    if not whys:
        return "confirmed", (f"the printed rules are the scheme file's: support [{lo}, {hi}] = the mask's, each index "
                             "once, where the convention puts it (checked by the checker)")
    return _refuted(steps, printed, whys[0] + " (checked by the checker against the scheme file)")


def _qstep(s, quantity, k, names):
    """(N, D) stated by a value / family_value step about ``quantity`` (k), over ``names``; None if another."""
    if s.get("quantity") != quantity or (k is not None and s.get("k") != k):
        return None
    if s.get("kind") == "value":
        return const(Fraction(s["value"]), len(names)), const(1, len(names))
    perm = _perm(s["family"]["vars"], names)
    return None if perm is None else _ratfunc(s["value"], perm)


def _derivatives(claim, at, schemes, steps, printed):
    """Every printed a^(k)(1)/m against the checker's exact value (corrected: correction steps state the exact ones)."""
    cid, Q, bad = claim.get("id"), _quantities(schemes[0], at), []
    for k, v in claim.get("values", []):
        k = _int(k, f"claim {cid}: values")
        got = (_moment(Q["first"], Q["N"], k), Q["tau"][1])
        if not _eq(got, _rf(v, Q["params"], f"claim {cid}: values")):
            bad.append((k, got))
    if not bad:
        return "confirmed", f"every printed a^(k)(1)/m equals the exact value{_where(at)} (computed by the checker)"
    why = f"a^(k)(1)/m differs from the print for k = {[k for k, _ in bad]} (computed by the checker)"
    if printed == "corrected":
        for k, got in bad:
            if not any(_correction(s) and (v := _qstep(s, "derivative_at_one", k, Q["params"])) and
                       _eq(v, (got[0], Q["D"])) for s in steps):
                raise NotDischarged(f"no correction step states the exact a^({k})(1)")
        return "corrected", why + "; the correction steps state the exact values"
    return "refuted", why


def _point_in_regions(claim, at, schemes, steps, printed):
    """At ``at``, ||(1/m S_(n+1))^L|| < 1 for every printed n: one norm step each (relation '<', bound 1)."""
    L, got = _cint(claim, "L"), {}
    for lev in claim.get("smoothness", []):
        n = _int(lev, f"claim {claim.get('id')}: smoothness") + 1
        for _, s in _of(steps, "norm", n=n, L=L, relation="<", bound="1"):
            if _step_point(s) in (None, at):
                got[n - 1] = _fails(s)  # whether the last such step fails
        if n - 1 not in got:
            raise NotDischarged(f"no norm step (n = {n}, L = {L}, '<' 1) at the claim's point")
    bad = [lev for lev, fails in got.items() if fails]
    if bad:
        return "refuted", f"at the claim's point ||(1/m S_(n+1))^{L}|| >= 1 for n = {_listed(bad)} (recomputed norms)"
    return "confirmed", (f"at the claim's point ||(1/m S_(n+1))^{L}|| < 1 for n = {_listed(sorted(got))}: C^n by Dyn's "
                         "criterion")


def _no_solution(claim, at, schemes, steps, printed):
    """dk = RHS (a^(k)(1)/m = RHS): a no_solution step of value m·RHS, holding (no real root) or failing (a root)."""
    lhs, _, rhs = str(claim.get("equation", "")).partition("=")
    mt = re.fullmatch(r"\s*d(\d{1,2})\s*", lhs)
    if not mt:  # an equation in the parameters has no step form here
        raise NotDischarged("an equation other than dk = RHS has no bound step form")
    S, k = schemes[0], int(mt.group(1))
    want = _rf(rhs, S.params, f"claim {claim.get('id')}: equation", S.m)
    for i, s in _of(steps, "no_solution", quantity="derivative_at_one", k=k):
        v = _qstep(s, "derivative_at_one", k, S.params)
        if v is None or not _eq(v, want):
            continue
        if _fails(s):
            return "refuted", f"d{k} = {rhs.strip()} has the exact solution {_said(s.get('point'))} (step {i})"
        if S.same_family(*_fam(s["family"]), None) is not None:
            continue  # no real root of a reduced family says nothing where its t is undefined
        return "confirmed", f"d{k} = {rhs.strip()} has no real solution in the family's parameter (step {i})"
    raise NotDischarged(f"no no_solution step states a^({k})(1)/m = {rhs.strip()}")


def _reproduction_rule(claim, at, schemes, steps, printed):
    """Refuted: a witness scheme reproducing degree d with a^(k)(1) != m Π_(l<k) factor(τ, l) for some k <= d."""
    if printed in ("confirmed", "undetermined"):
        raise NotDischarged(f"a {printed} reproduction rule (about all schemes) has no certificate form")
    for S in schemes:
        Q = _quantities(S, None)
        if Q["params"]:
            continue
        d, tau = Q["reproduction_degree"], Fraction(_moment(Q["first"], Q["N"], 1).get((), 0)) / (S.m * Q["D"][()])
        for k in range(d + 1):
            rhs = Fraction(S.m) * math.prod(constant(_subst(claim.get("factor"), {"tau": f"({tau})", "l": str(l_)}),
                                                     f"claim {claim.get('id')}: factor") for l_ in range(k))
            got = Fraction(_moment(Q["first"], Q["N"], k).get((), 0)) / Q["D"][()]
            if got != rhs:
                return _refuted(steps, printed, (
                    f"the witness {S.name or 'scheme'} reproduces degree {d} (tau = {tau}) and has a^({k})(1) = {got}, "
                    f"not the printed {rhs} (computed by the checker from the scheme file)"))
    raise NotDischarged("no witness scheme among the inputs reproduces a degree where the printed rule fails")


# ---- the design kinds: the claims file's [[design]] table (check.py puts it under the claim's `design`) ------------

def _design(claim):
    d = claim.get("design")
    if not isinstance(d, dict):
        raise NotDischarged("the claim's design is not a [[design]] table of the claims file")
    names = [str(x) for x in d.get("unknowns", [])] + [str(x) for x in d.get("parameters", [])]
    vals = {}
    for x, e in d.get("values", {}).items():  # the symmetric prescription: phi(-x) = phi(x)
        q = constant(x, "design.values")
        vals[q] = vals[-q] = e
    return d, names, vals


def _lemma24_lhs(claim, at, schemes, steps, printed):
    """The printed left-hand side against (1/T) Σ_x φ(x) z^(m T x), built by the checker from the design's values."""
    d, names, vals = _design(claim)
    key, m, T = f"claim {claim.get('id')}: expected", _int(d.get("arity"), "design.arity"), _int(d.get("T"), "design.T")
    pn, pd = parse_expr(claim.get("expected"), ["z"] + names, key)
    rn, rd = {}, const(1, len(names) + 1)
    for x, e in vals.items():
        if (x * T).denominator != 1:
            raise Unreadable("design.values", f"{x} is not on the lattice (1/{T})Z")
        vn, vd = parse_expr(e, ["z"] + names, "design.values")
        zk = {(int(m * T * x),) + (0,) * len(names): Fraction(1)}
        rn, rd = p_add(p_mul(rn, vd), p_mul(p_mul(vn, zk), rd)), p_mul(rd, vd)
    rd = {e: T * c for e, c in rd.items()}
    if any(e[0] for e in list(pd) + list(rd)):
        raise Unreadable(key, "z in a denominator")
    if not p_add(p_mul(pn, rd), p_mul(rn, pd), -1):
        return "confirmed", f"the printed left-hand side = (1/{T}) sum_x phi(x) z^({m}*{T}x) with the design's values"
    return "refuted", (f"the printed left-hand side differs from (1/{T}) sum_x phi(x) z^({m}*{T}x) (exact, by the "
                       "checker)")


def _prescribed_values(claim, at, schemes, steps, printed):
    """The design's values (the printed relations substituted) against φ on the lattice of a convergent scheme."""
    d, names, vals = _design(claim)
    S, rels = schemes[0], claim.get("relations", {})
    zero = ({}, const(1, len(S.params)))
    for i, s in _of(steps, "limit_values"):
        perm, fam = (_perm(s["family"]["vars"], S.params), True) if "family" in s else ([], False)
        if perm is None:
            continue
        E = _mp(s["denominator"], perm) if fam else const(1, 0)
        phi = {Fraction(x): (_mp(P, perm) if fam else const(Fraction(P), 0), E) for x, P in s["values"]}
        proof = convergence_proof(S, at, steps, s)
        if proof is None:  # phi's values are the eigenvector's only for a convergent scheme
            continue
        conv = convergence_text(proof)
        for x in sorted(set(phi) | set(vals)):
            try:
                want = _rf(_subst(vals[x], rels), S.params, "relations") if x in vals else zero
            except Unreadable:
                raise NotDischarged("the relations leave names the scheme does not have") from None
            if not _eq(want, phi.get(x, zero)):
                return "refuted", (f"at x = {x} the prescribed value differs from phi (step {i}, phi the simple "
                                   f"eigenvector of the lattice map with partition of unity, identically): {conv}")
        return "confirmed", f"the prescribed values are phi on the lattice (step {i}): {conv}"
    if _of(steps, "limit_values"):
        raise NotDischarged(NO_CONVERGENCE)
    raise NotDischarged("no limit_values step on the scheme's family")


def _design_why(s, d, vals):
    """Why a design_solution step is not about the design table ``d`` (ansatz, elimination, values, m, tau), or None."""
    vs = list(s["vars"])
    if sorted(vs) != sorted(str(x) for x in d.get("unknowns", []) + d.get("parameters", [])):
        return "its variables are not the design's"
    if s["m"] != d.get("arity") or Fraction(s["tau"]) != constant(d.get("tau"), "design.tau"):
        return "its m or tau is not the design's"
    el, want = {v: r for v, r in s.get("eliminate", [])}, d.get("eliminate", {})
    if set(el) != set(want) or any(not _eq(_ratfunc(el[v]), _rf(want[v], vs, "design.eliminate")) for v in el):
        return "its elimination is not the design's"
    got = {Fraction(x): P for x, P in s["values"]}
    if set(got) != set(vals) or any(not _eq((_mp(got[x]), const(1, len(vs))), _rf(vals[x], vs, "design"))
                                    for x in got):
        return "its values are not the design's"
    A, one = {}, const(1, len(vs) + 1)
    for prod in s["ansatz"]:
        A = p_add(A, {(e[0] + s["shift"],) + e[1:]: c for e, c in reduce(p_mul, map(_mp, prod), one).items()})
    pn, pd = parse_expr(d.get("ansatz"), ["z"] + vs, "design.ansatz")
    return "its ansatz is not the design's" if p_add(p_mul(A, pd), pn, -1) else None


def _design_families(claim, at, schemes, steps, printed):
    """Each printed family: a design_solution step of the design with exactly its relations, holding or failing."""
    d, names, vals = _design(claim)
    sols = [s for _, s in _of(steps, "design_solution")]
    for i, s in _of(steps, "design_solution"):
        if why := _design_why(s, d, vals):
            raise NotDischarged(f"step {i} (design_solution): {why}")
    bad = []
    for fam in claim.get("families", []):
        rel = fam.get("relations", {})
        hit = [s for s in sols if not _correction(s) and {v for v, _ in s["relations"]} == set(rel)
               and all(_eq(_ratfunc(r), _rf(rel[v], s["vars"], "families.relations")) for v, r in s["relations"])]
        if not hit:
            raise NotDischarged(f"no design_solution step states family {fam.get('name')} as printed")
        bad += [fam.get("name")] if _fails(hit[0]) else []
    if not bad:
        return "confirmed", ("every printed family solves the design equations (recomputed by the checker); that the "
                             "list holds every solution is not certified")
    return _refuted(sols, printed, f"families {_listed(bad)} as printed do not solve the design equations "
                    "(recomputed by the checker)",
                    "; the correction families solve them (that a repair is the only one is not certified)")


# ---- effective_parameters, max_reproduction ---------------------------------------------------------------------

def _effective_parameters(claim, at, schemes, steps, printed):
    """count k: >= k by a nonzero k×k Jacobian minor, <= k as the number of parameters or by a reparametrisation."""
    S, k = schemes[0], _cint(claim, "count")
    mine = _of(steps, "effective_parameters", count=k)
    if any(_fails(s) and "reduced" in s for _, s in mine):
        why = f"the family is a function of one combination t, so it has fewer than {k} parameters"
        one = [s for _, s in _of(steps, "effective_parameters", count=1) if "point" in s and not _fails(s)]
        if printed == "corrected" and one and _of(steps, "reparametrisation"):
            return "corrected", why + "; and one: a nonzero derivative at a point (the correction)"
        return "refuted", why
    if any("point" in s and not _fails(s) for _, s in mine):
        if k == len(S.params) or (k == 1 and (_of(steps, "reparametrisation") or any("reduced" in s for _, s in mine))):
            return "confirmed", f"exactly {k} effective parameters: a nonzero Jacobian minor of size {k}" + \
                ("" if k == len(S.params) else " and a reparametrisation through one combination")
        raise NotDischarged(f"a nonzero minor gives at least {k}; nothing bounds the count from above")
    raise NotDischarged(f"no effective_parameters step of count {k}")


def _max_reproduction(claim, at, schemes, steps, printed):
    """degree d: nowhere_divides steps (σ_m^(d+2)) covering the parameter space: reproduction degree <= d."""
    S, n = schemes[0], _cint(claim, "degree") + 2
    if not S.params:  # a scheme without parameters: its reproduction degree, computed by the checker
        rep = _quantities(S, None)["reproduction_degree"]
        return ("confirmed" if rep <= n - 2 else "refuted"), (f"the reproduction degree is {rep} (computed by the "
                                                             "checker from the scheme file)")
    if printed in ("refuted", "corrected"):
        raise NotDischarged("a refutation of max_reproduction has no step form")
    nd = [s for _, s in _of(steps, "nowhere_divides", n=n)]
    full = [s for s in nd if S.same_family(*_fam(s["family"]), None) is None]
    if len(S.params) == 1 and any(not s.get("fix") for s in full):
        return "confirmed", f"sigma_m^{n} divides a(z) for no value of the parameter: reproduction degree <= {n - 2}"
    for _, r in _of(steps, "reparametrisation"):
        R = Scheme.of_family(*_fam(r["reduced"]))
        if not any(R.same_family(*_fam(s["family"]), None) is None for s in nd):
            continue
        fv = list(r["family"]["vars"])
        P, Q = _ratfunc(r["t"])
        lin = [i for i in range(len(fv)) if any(e[i] for e in Q)]
        if not lin:  # Q a nonzero constant: t is defined everywhere
            return "confirmed", (f"sigma_m^{n} divides a(z) nowhere (through the reparametrisation): reproduction "
                                 f"degree <= {n - 2}")
        if len(lin) != 1 or any(sum(e) > 1 for e in Q):
            continue
        i = lin[0]  # Q = c (x_i − x0): its zero set is covered by a step with x_i fixed at x0
        c = Q.get(tuple(int(t == i) for t in range(len(fv))), 0)
        x0 = -Q.get((0,) * len(fv), Fraction(0)) / c
        if any({k: Fraction(v) for k, v in s.get("fix", {}).items()} == {fv[i]: x0} for s in full):
            return "confirmed", (f"sigma_m^{n} divides a(z) nowhere: for t = P/Q (every point with {fv[i]} != {x0}, "
                                 f"through the reparametrisation) and on {fv[i]} = {x0}: reproduction degree "
                                 f"<= {n - 2}")
    if printed == "undetermined" and _of(steps, "nowhere_divides"):  # what was tried
        return "undetermined", "the nowhere_divides steps do not cover the parameter space"
    raise NotDischarged(f"the nowhere_divides steps (n = {n}) do not cover every point of the parameter space")


# ---- lines of a pencil: boundary; region and example_interval, a two-parameter region by its wedges ---------------

_SQRT = r"sqrt\(\s*([0-9]+(?:/[0-9]+)?)\s*\)"


def _line(text, x) -> tuple | None:
    """(a0, a1, b0, b1, r) with the printed expression = (a0 + a1 x) + (b0 + b1 x)·sqrt(r), or None."""
    text, found = str(text), re.findall(_SQRT, str(text))
    if len(set(found)) > 1 or text.count("sqrt") != len(found):
        return None
    r = Fraction(found[0]) if found else Fraction(0)
    n, d = parse_expr(re.sub(_SQRT, "(S_)", text), ["S_", x], "line")
    if set(d) != {(0, 0)}:
        return None
    c = [Fraction(0)] * 4  # a0, a1, b0, b1
    for (i, j), v in n.items():
        if i < 0 or j > 1:
            return None
        c[2 * (i % 2) + j] += v * r ** (i // 2) / d[(0, 0)]
    return (*c, r) if any(c[2:]) else (c[0], c[1], Fraction(0), Fraction(0), Fraction(0))


def _same_line(a, b) -> bool:
    """Equal lines (a sound test: equal parts over one radicand)."""
    return a[:2] == b[:2] if not (a[2] or a[3]) and not (b[2] or b[3]) else a == b


def _step_line(ln) -> tuple:
    return tuple(Fraction(ln[c]) for c in ("a0", "a1", "b0", "b1", "r"))


def _strict(cond) -> list | None:
    """[a, rel, b] for a printed 'a < b' or 'a > b'; None else."""
    parts = [p.strip() for p in re.split(r"(<=|>=|<|>|=)", str(cond))]
    return parts if len(parts) == 3 and parts[1] in ("<", ">") else None


def _side(cond, x, apex_x) -> int | None:
    """-1 or 1 for a printed 'x < apex_x' or 'x > apex_x' (either way round); None else."""
    a, rel, b = _strict(cond) or (None, None, None)  # (None: no side)
    s = -1 if rel == "<" else 1
    if b == x:
        a, b, s = b, a, -s
    try:
        return s if a == x and constant(b, "where") == apex_x else None
    except Unreadable:
        return None


def _reduced_at(steps, vs, apex) -> list:
    """The reduced families of the reparametrisation steps over ``vs`` with t = (y − y*)/(x − x*) at ``apex``."""
    out = []
    for _, r in _of(steps, "reparametrisation"):
        fv = list(r["family"]["vars"])
        if sorted(fv) != sorted(vs):
            continue
        P, Q = _ratfunc(r["t"])
        unit = [p_add({tuple(int(t == fv.index(v)) for t in range(len(fv))): Fraction(1)},
                      {(0,) * len(fv): Fraction(c)}, -1) for v, c in zip(vs, apex)]
        if not p_add(p_mul(P, unit[0]), p_mul(Q, unit[1]), -1):
            out.append(Scheme.of_family(*_fam(r["reduced"])))
    return out


def _criterion_bound(s, reds, n, L) -> bool:
    """A (nested) criterion step of the printed n and L whose family is one of ``reds``."""
    if s.get("n") != n or s.get("L") != L:
        return False
    nums, den = [as_mp([Fraction(c) for c in q]) for q in s["mask"]], as_mp([Fraction(c) for c in s["den"]])
    return any(R.same_family([s.get("param", "p")], nums, den, None) is None for R in reds)


def _boundary(claim, at, schemes, steps, printed):
    """Each printed branch y = f(x) on its side of the apex: a boundary_line step of that line and side, holding."""
    n, L = _cint(claim, "smoothness") + 1, _cint(claim, "L")
    bls = []
    for i, s in _of(steps, "boundary_line"):
        x, y = s["vars"]
        apex = [Fraction(a) for a in s["apex"]]
        reds = _reduced_at(steps, [x, y], apex)
        if not all(_criterion_bound(c, reds, n, L) for c in s["steps"]):
            raise NotDischarged(f"step {i} (boundary_line): a nested criterion step is not of n = {n}, L = {L} on "
                                "the reduced family of a reparametrisation at its apex")
        bls.append((i, s, x, y, apex))
    verdicts = []
    for b in claim.get("branches", []):
        lhs, _, rhs = str(b.get("curve", "")).partition("=")
        where = b.get("where", [])
        hit = next(((i, s) for i, s, x, y, apex in bls if (ln := _line(rhs, x) if lhs.strip() == y else None)
                    and len(where) == 1 and _side(where[0], x, apex[0]) == s["side"] and not _correction(s)
                    and _same_line(ln, _step_line(s["line"]))), None)
        if hit is None:
            raise NotDischarged(f"no boundary_line step states the printed branch {b.get('curve')} on its side")
        verdicts.append((hit, b))
    bad = [(i, s, b) for (i, s), b in verdicts if _fails(s)]
    if not bad:
        return "confirmed", (f"every printed branch is where the L = {L} criterion for C^{n - 1} changes status "
                             f"(steps {[i for (i, _), _ in verdicts]})")
    why = f"the printed branch {bad[0][2].get('where')} is not the boundary (step {bad[0][0]})"
    if printed == "corrected" and all(any(_correction(s) and s["side"] == bs["side"] for _, s, *_ in bls)
                                      for _, bs, _ in bad):
        return "corrected", why + "; the correction's boundary_line steps on that side hold"
    return "refuted", why


def _region(claim, at, schemes, steps, printed):
    """region (one or two parameters), example_interval: the criterion at the printed L (L = "auto": confirmed at
    some L <= max_L, else the verdict at L = max_L); in two parameters confirmed when each printed branch is a wedge."""
    two = claim["kind"] == "region" and len(schemes[0].params) == 2  # (a region's scheme read first)
    n = _cint(claim, "smoothness") + 1
    if claim.get("L") == "auto" and claim["kind"] == "region":
        max_L = _cint(claim, "max_L", 8)
        if printed == "confirmed":
            for L in sorted({s["L"] for _, s in _of(steps, "criterion_on_interval", n=n)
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
    L = _cint(claim, "L")
    if not two or printed not in ("confirmed", "corrected", "undetermined"):
        return _region_L(claim, at, schemes, steps, printed, n, L)
    if printed == "undetermined":  # derive has found the confirmed obligation not discharged
        got = _region_L(claim, at, schemes, steps, printed, n, L)
        if got is None and not _of(steps, "wedge"):
            raise NotDischarged("no wedge step: nothing was tried on the printed region")
        return got or ("undetermined", "the wedges do not cover the printed region")
    crit = _of(steps, "criterion_on_interval")
    if not crit or any(s.get("n") != n or s.get("L") != L for _, s in crit):
        raise NotDischarged(f"the criterion steps are not all of n = {n}, L = {L}")
    if printed == "corrected":  # the refutation as in one parameter; the correction: its wedges' smoothness
        wedges = [i for i, w in _of(steps, "wedge") if _correction(w)]
        return _region_L(claim, at, schemes, steps, printed, n, L, (
            f"the correction: C^{n - 1} on the wedges of steps {wedges}, each inside the interval of a criterion step "
            f"(n = {n}, L = {L}) on the reduced family in t (that they are the whole true region is not bound)")
            if wedges else None)
    used = []
    for br in claim.get("any_of") or [claim.get("condition", [])]:
        hit = next((i for i, w in _of(steps, "wedge") if _is_wedge(br, w)), None)
        if hit is None:
            raise NotDischarged(f"no wedge step is the printed branch {br}")
        used.append(hit)
    return "confirmed", (f"every printed branch is a wedge (steps {used}) on which ||(1/m S_{n})^{L}|| < 1 (a "
                         f"criterion step on the reduced family in t): C^{n - 1} by Dyn's criterion")


def _region_L(claim, at, schemes, steps, printed, n, L, fix=None):
    """The region at one L: refuted (corrected; ``fix``: what a bound correction proves) by a failing norm step at a
    point of the printed set, confirmed by a criterion step on an interval holding it; None: confirmed in two params."""
    cid = claim.get("id")
    if claim["kind"] == "example_interval":
        param, (lo_, hi_) = claim.get("param"), claim.get("interval", [None, None])
        branches = [[f"{lo_} < {param}", f"{param} < {hi_}"]]
    else:
        branches, params = claim.get("any_of") or [claim.get("condition", [])], schemes[0].params
        param = params[0] if len(params) == 1 else None
    witness = next(((i, s) for i, s in _of(steps, "norm", n=n, L=L, relation="<", bound="1")
                    if (pt := _step_point(s)) is not None and _fails(s)
                    and all(pt.get(k) == v for k, v in (at or {}).items())
                    and any(all(condition_holds(c, pt, f"claim {cid}: condition") for c in b) for b in branches)), None)
    covered = correction = None
    one = param is not None and len(branches) == 1  # one interval in the one parameter
    if one:
        iv = interval_of(branches[0], param, f"claim {cid}: condition")
        for i, s in _of(steps, "criterion_on_interval", n=n, L=L):
            if s.get("param", "p") != param or iv is None:
                continue
            lo, hi = quad(s["interval"][0], "interval"), quad(s["interval"][1], "interval")
            if qle(lo, iv[0]) and qle(iv[1], hi):
                covered = i
            elif _correction(s):
                correction = (i, s["interval"])
    if witness:
        said = f"the printed set contains the point {_said(witness[1]['point'])} where"
        if correction:
            return "corrected", (f"{said} the L = {L} criterion for C^{n - 1} fails (step {witness[0]}); the criterion "
                                 f"holds on the interval {correction[1]} (step {correction[0]}), the correction")
        said += f" ||(1/m S_{n})^{L}|| >= 1 (step {witness[0]})"
        if any(_correction(s) for s in steps):
            return "corrected", f"{said}, verified; " + (fix or "the correction's steps hold as stated, but the "
                                                           "correction's obligation is not bound yet")
        return "refuted", f"{said}: the L = {L} criterion does not give C^{n - 1} there"
    if covered is not None:
        return "confirmed", (f"||(1/m S_{n})^{L}|| < 1 on an interval containing the printed set (step {covered}): "
                             f"C^{n - 1} by Dyn's criterion")
    if printed in ("refuted", "corrected"):
        raise NotDischarged(f"no norm step (n = {n}, L = {L}, relation '<', bound 1, expected to fail) at a point "
                            "of the printed set: a refutation must be an instance of the printed claim")
    if one:
        raise NotDischarged(f"no criterion step (n = {n}, L = {L}) on an interval containing the printed set")
    return None  # a confirmed two-parameter region: the wedge obligation is not bound yet


def _is_wedge(br, w) -> bool:
    """The printed branch ``br`` (one side of the apex, lower < y < upper) is the wedge step ``w``: side and lines."""
    x, y = w["vars"]
    want, side = set(), None
    for c in br:
        parts = _strict(c)
        if parts is None:
            return False
        a, rel, b = parts if parts[1] == "<" else (parts[2], "<", parts[0])
        sd = _side(c, x, Fraction(w["apex"][0]))
        ln = _line(a if b == y else b, x) if y in (a, b) else None
        if sd is not None:
            side = sd
        elif ln is not None:
            want.add(("lower" if b == y else "upper", ln))
        else:
            return False
    got = {(bd["kind"], _step_line(bd["line"])) for bd in w["bounds"]}
    return side == w["side"] and len(got) == len(want) == 2 and all(
        any(k == k2 and _same_line(ln, l2) for k2, l2 in got) for k, ln in want)


# ---- norm_classes -----------------------------------------------------------------------------------------------

def _norm_classes(claim, at, schemes, steps, printed):
    """Each legible printed class against the class_sum steps whose terms are exactly it, holding or failing."""
    S, n, L = schemes[0], _cint(claim, "n"), _cint(claim, "L")
    one = const(1, len(S.params))
    den = _rf(claim.get("denominator", "1"), S.params, f"claim {claim.get('id')}: denominator")
    ok, bad, open_ = [], [], []
    for ci, spec in enumerate(claim.get("classes", [])):
        if "illegible" in spec:
            open_.append(ci)
            continue
        if "constant" in spec:
            want = [(abs(constant(spec["constant"], "classes.constant")), one, one)]
        else:
            sc = constant(spec.get("scale", "1"), "classes.scale")
            want = [(abs(sc * Fraction(w)), p_mul(N, den[1]), p_mul(D, den[0]))
                    for w, (N, D) in ((w, _rf(e, S.params, "classes.terms")) for w, e in spec.get("terms", []))]
        hit = next((s for _, s in _of(steps, "class_sum", n=n, L=L) if _is_class(s, want, S.params)), None)
        (bad if hit and _fails(hit) else ok if hit else open_).append(ci)
    if bad:
        return _refuted(steps, printed, f"the printed classes {_listed(bad)} are at a point none of the residue-class "
                        f"sums (n = {n}, L = {L})", "; the correction's class sums hold as stated")
    if not open_:
        return "confirmed", (f"every printed class is an exact residue-class sum of ||(1/m S_{n})^{L}|| (that the list "
                             "holds every class is not bound)")
    if not ok:  # an undetermined certificate certifies what was tried: some printed class
        raise Untried(f"no class_sum step (n = {n}, L = {L}) is about a printed class")
    return "undetermined", (f"printed classes {_listed(ok)} are exact residue-class sums; {_listed(open_)} are "
                            "illegible or not decided")


def _is_class(s, want, params) -> bool:
    """A class_sum step, not a correction, whose terms w |P/Q| are ``want``'s: w P Q' = ± w' P' Q each."""
    perm = _perm(s["family"]["vars"], params)
    if perm is None or _correction(s) or len(s["terms"]) != len(want):
        return False
    terms = [(Fraction(w), _mp(P, perm), _mp(Q, perm)) for w, P, Q in s["terms"]]
    return all(any(not p_add(p_mul({e: w * c for e, c in P.items()}, Q2), p_mul({e: w2 * c for e, c in P2.items()}, Q),
                             sg) for sg in (1, -1)) for (w, P, Q), (w2, P2, Q2) in zip(terms, want))


DERIVE = {**RULES, "value": _value, "rules": _rules, "derivatives": _derivatives, "point_in_regions": _point_in_regions,
          "no_solution": _no_solution, "reproduction_rule": _reproduction_rule, "lemma24_lhs": _lemma24_lhs,
          "prescribed_values": _prescribed_values, "design_families": _design_families,
          "effective_parameters": _effective_parameters, "max_reproduction": _max_reproduction,
          "boundary": _boundary, "region": _region, "example_interval": _region, "norm_classes": _norm_classes}


def derive(claim: dict, at: dict | None, schemes: list, steps: list, printed: str) -> tuple | None:
    """(verdict, statement) proved about the printed ``claim`` by ``steps``, or None for a kind (or form) whose
    obligation is not bound; NotDischarged when the steps prove no verdict where one is printed. An undetermined
    print is accepted (as "undetermined", with what the steps establish) only when the steps discharge neither the
    confirmed nor the refuted obligation; else the decided verdict they prove is returned (not the printed one)."""
    rule = DERIVE.get(claim.get("kind"))
    if rule is None or printed != "undetermined":
        return None if rule is None else rule(claim, at, schemes, steps, printed)
    unbound = []  # undetermined: the steps (each checked apart) must discharge neither decided obligation
    for v in ("confirmed", "refuted"):
        try:
            got = rule(claim, at, schemes, steps, v)
        except NotDischarged:
            continue
        if got is None:
            unbound.append(v)
        elif got[0] != printed:
            return got  # the decided verdict the steps prove, not the printed one
    if len(unbound) == 2:
        return None
    try:  # what the steps establish: the rule's own undetermined statement, and each step's numbers
        said = rule(claim, at, schemes, steps, printed)
    except Untried:
        raise
    except NotDischarged:
        said = None
    each = [ESTABLISHED.get(s.get("kind"), "{kind}").format_map({**dict.fromkeys(ESTABLISHED_KEYS, "?"), **s})
            for s in steps]
    return printed, ((said[1] + "; " if said and said[0] == printed else "") + (
        "the steps hold: " + "; ".join(sorted({f"{x}{f' (x{each.count(x)})' * (each.count(x) > 1)}" for x in each}))
        if steps else "no steps") + "; they discharge neither the confirmed nor the refuted obligation"
        + "".join(f" (the {v} one is not bound for this form)" for v in unbound))


ESTABLISHED = {"norm": "||(1/m S_{n})^{L}|| = {value} {relation} {bound}", "holder_claim": "{claim} {bound}",
               "spectral_lower": "alpha <= {alpha_upper}", "polytope_upper": "alpha >= {alpha_lower}",
               "norms_upper": "alpha >= {alpha_lower}"}
ESTABLISHED_KEYS = ("kind", "n", "L", "value", "relation", "bound", "claim", "alpha_upper", "alpha_lower")
