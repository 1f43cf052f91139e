"""Independent checker of subcert certificates (``*.cert.json``): ``python -m subcert.certify.check FILE...``

Standard library only, sharing nothing with the writer: every step is recomputed from its own data in exact
``Fraction`` arithmetic, and a certificate holds iff every step behaves as it expects and the steps support the
verdict. docs/certificates.md states the format, each step kind and the exit status (0 holds, 1 fails, 2 not a
certificate).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import stat
import sys
import tomllib
from fractions import Fraction
from functools import reduce
from itertools import accumulate, product

from .kernel import (
    add, as_mp, char_at, difference_mask, div_sigma, divide_sigma, divmod_poly, echelon, evaluate, Fails, family,
    field, gcd_poly, holds, integer, iterate, iterated_degree, join, keys, LIMIT, limit, lst, lstrip0, Malformed,
    matmul, matvec, MAX_BYTES, MAX_CLASSES, MAX_DEGREE, MAX_DEPTH, MAX_DIGITS, MAX_DIM, MAX_LIST, MAX_PRODUCT,
    MAX_ROOT_DEGREE, MAX_SIGN_CHOICES, MAX_WORK, mp_add, mp_eval, mp_mul, mp_scale, mp_sum_of_products, mpoly, mul,
    num, pair, point, positive_on, power, qcmp, qmp_eval, qsign, quad, ratfunc, rational, real_root_count, Refuted,
    relation, reset_work, scale, mul_sigma, sign, transition, trim, univariate, upoly, variables)
from .holder_interval import HolderIntervalError, check_holder_interval
from .obligations import NotDischarged
from .obligations_kinds import derive
from .problem import Scheme, Unreadable, claim_digest, constant

FORMAT = "subcert-certificate/1"
UNBOUND = "steps checked as stated; not bound to a claim"  # the statement of steps not bound to a problem
SUBJECT_KINDS = ("audit-claim", "analysis", "region", "regularity", "smoothness", "fact")
VERDICTS = ("confirmed", "refuted", "corrected", "undetermined", "holds", "fails")
EXPECTS, ROLES = ("holds", "fails"), ("proof", "witness", "correction")
# the kinds that may expect "fails"
NEGATABLE = ("norm", "value", "polynomial_identity", "family_value", "holder_claim", "holder_order", "boundary_line",
             "no_solution", "effective_parameters", "class_sum", "design_solution", "limit_values")
MASK = ("mask", "family", "point")  # a step's mask: "mask", or "family" evaluated at "point"
ARITY, ORDER = (2, 64), (0, 200)  # the ranges of m and n
SIGNS = {"+": 1, "-": -1}
CRITERIA = ("criterion_on_interval", "criterion_fails_on_interval")
CRITERION = ("kind", "m", "n", "L", "mask", "den", "interval")  # the keys both criterion steps require first

# ---- field readers (the resource limits, errors and arithmetic are kernel.py's) -----------------------------

def ints(s, key, **ranges) -> list:
    """The integer fields of ``s`` named in ``ranges``, each in its range [lo, hi] (in the order given)."""
    return [integer(s[f], f"{key}.{f}", lo, hi) for f, (lo, hi) in ranges.items()]


def integers(x, key, lo, hi, min_len=0) -> list:
    """The list ``x`` of integers in [lo, hi] (at least ``min_len`` of them)."""
    return [integer(v, f"{key}[{i}]", lo, hi) for i, v in enumerate(lst(x, key, min_len))]


def rationals(x, key, min_len=0, n=None) -> list:
    """The list ``x`` of exact rationals (at least ``min_len`` of them; exactly ``n`` when n is given)."""
    v = [num(c, f"{key}[{i}]") for i, c in enumerate(lst(x, key, min_len))]
    if n is not None and len(v) != n:
        raise Malformed(key, f"expected {n} entries")
    return v


def ends(x, key) -> list:
    """[lo, hi] of the pair ``x``, each end a rational or u + v·sqrt(r) (lo >= hi: the interval is empty)."""
    return [quad(e, f"{key}[{i}]") for i, e in enumerate(pair(x, key))]


def mnL(s, key, top_L=30) -> tuple:
    """(m, n, L) of a norm criterion step, with at most MAX_CLASSES residue classes m^L."""
    m, n, L = ints(s, key, m=ARITY, n=ORDER, L=(1, top_L))
    limit(m**L, MAX_CLASSES, "MAX_CLASSES", f"{key}.L", "m^L")
    return m, n, L


def coefficient_polys(s, key) -> tuple:
    """(vars, [N_0..N_s], D) of a numeric "mask" (no variables) or a "family"."""
    if "family" in s:
        if "mask" in s:
            raise Malformed(f"{key}.mask", "give either a mask or a family")
        return family(s["family"], f"{key}.family")
    a = upoly(field(s, "mask", key), f"{key}.mask")
    return [], [{(): c} if c else {} for c in a], {(): Fraction(1)}


def mask_of(step, key):
    """The mask a_0..a_s: the list "mask", or the "family" evaluated exactly at the rational "point"."""
    if "point" in step and "family" not in step:
        raise Malformed(f"{key}.point", "a point without a family")
    vs, nums, den = coefficient_polys(step, key)
    x = point(field(step, "point", key), f"{key}.point", vs) if "family" in step else []
    if not (d := mp_eval(den, x)):
        raise Fails("the family's denominator vanishes at the point")
    if not (a := trim([mp_eval(p, x) / d for p in nums])):
        raise (Fails("the family is the zero mask at the point") if "family" in step
               else Malformed(f"{key}.mask", "the zero mask"))
    return a


def _fmt(x):
    return "[" + ", ".join(map(str, x)) + "]" if isinstance(x, list) else str(x)


# ---- the step kinds -------------------------------------------------------------------------------------------

def check_divides(s, key):
    """divides: mask = σ_m^n · quotient; not_divides: mask = σ_m^n · quotient + remainder, r != 0 of degree
    below n(m − 1)."""
    rem = ("remainder",) if s["kind"] == "not_divides" else ()
    keys(s, key, ("kind", "m", "n", "quotient") + rem, MASK + ("shift", "note"))
    m, n = ints(s, key, m=ARITY, n=(len(rem), 200))
    a, q = mask_of(s, key), upoly(s["quotient"], f"{key}.quotient")
    r = upoly(s["remainder"], f"{key}.remainder") if rem else []
    if rem and not r:
        raise Fails("the remainder is zero")
    if len(r) > n * (m - 1):
        raise Fails(f"the remainder has degree >= {n * (m - 1)} = deg sigma_{m}^{n}")
    if (prod_ := mul_sigma(q, m, n, len(a) + len(r))) is None or add(prod_, r) != a:
        raise Fails(f"mask != sigma_{m}^{n} * quotient" + " + remainder" * bool(rem))


def check_value(s, key):
    keys(s, key, ("kind", "quantity", "m", "value"), MASK + ("shift", "k", "actual", "note"))
    a, m, qty = mask_of(s, key), integer(s["m"], f"{key}.m", *ARITY), s["quantity"]

    def got_(r=None):  # the numeric mask as a family without variables
        top, bot = family_quantity(s, key, [{(): c} for c in a], {(): Fraction(1)}, r)
        return top.get((), Fraction(0)) / bot[()]
    sums = qty == "sum_rule"  # one value per residue
    got = [got_(r) for r in range(m)] if sums else got_()
    want, act = ((rationals(s[f], f"{key}.{f}", m) if sums else num(s[f], f"{key}.{f}")) if f in s else None
                 for f in ("value", "actual"))
    if sums and (len(want) != m or act is not None and len(act) != m):
        raise Malformed(f"{key}.value", f"expected {m} sums")
    if act is not None and act != got:  # "actual" (optional, with a failing value): the true quantity
        raise Fails(f"{qty} is {_fmt(got)}, not the stated actual value {_fmt(act)}")
    if got != want:
        raise Refuted(f"{qty} is {_fmt(got)}, not {_fmt(want)}")


def norm_value(a, m: int, n: int, L: int) -> Fraction:
    """‖(1/m S_n)^L‖∞ = max_r Σ_j |c_{r+m^L j}|, c = Π_l a^(n)(z^(m^l)) / m^L, a^(n) = m^n a/σ_m^n."""
    return max(class_sums(a, m, n, L))


def check_norm(s, key):
    keys(s, key, ("kind", "m", "n", "L", "value", "relation", "bound"), MASK + ("shift", "note"))
    m, n, L = mnL(s, key)
    a, value, bound = mask_of(s, key), num(s["value"], f"{key}.value"), num(s["bound"], f"{key}.bound")
    rel = relation(s["relation"], f"{key}.relation")
    if (got := norm_value(a, m, n, L)) != value:
        raise Fails(f"the norm is {got}, not {value}")
    if not holds(value, rel, bound):
        raise Refuted(f"not {value} {rel} {bound}")


def check_polynomial_identity(s, key):
    keys(s, key, ("kind", "vars", "lhs", "rhs"), ("note",))
    nv = len(variables(s, key))
    if mp_sum_of_products(s["lhs"], f"{key}.lhs", nv) != mp_sum_of_products(s["rhs"], f"{key}.rhs", nv):
        raise Refuted("lhs and rhs differ after expansion")


def criterion_terms(s, key):
    """(D, [[N_e, ...] per residue], lo, hi) with c_e = N_e(p)/D(p) the coefficients of Π_l a^(n)(z^(m^l))/m
    on the step's interval [lo, hi]."""
    m, n, L = mnL(s, key)
    A = [upoly(c, f"{key}.mask[{i}]") for i, c in enumerate(lst(s["mask"], f"{key}.mask", 1))]
    if not (den := upoly(s["den"], f"{key}.den")):
        raise Malformed(f"{key}.den", "the zero polynomial")
    if n < 1 or reduce(add, A, []) != scale(den, Fraction(m)):  # Dyn's criterion: C^(n-1) only if a(1) = m, n >= 1
        raise Fails(f"the family's a(1) is not m = {m} identically in p (or n < 1): the sum rules fail, so the "
                    "criterion proves no smoothness")
    A = divide_sigma(A, m, n)  # exact division in z over Q[p]
    iterated_degree(len(A) - 1, m, L, key)
    C, M = iterate([scale(c, Fraction(m) ** n) for c in A], m, L, [Fraction(1)], add, mul), m**L
    lo, hi = ends(s["interval"], f"{key}.interval")
    return scale(power(den, L), Fraction(M)), [[c for c in C[r::M] if c] for r in range(M)], lo, hi


def sample_in(D, a, b, s, key, cell: str = "") -> tuple:
    """(x, the sign of D on (a, b)) for x = s["sample"]: Fails unless a < x < b and D has no root in (a, b)."""
    x, where = num(s["sample"], f"{key}.sample"), "cell" if cell else "interval"
    if not (qcmp(a, rational(x)) < 0 and qcmp(rational(x), b) < 0):
        raise Fails(f"{cell}the sample {x} is not inside the {where} (or the ends are not increasing)")
    sD = sign(evaluate(D, x))
    if not sD or not positive_on(scale(D, sD), a, b, x):
        raise Fails(f"{cell}the denominator D(p) vanishes in the {where}")
    return x, sD


def check_criterion_on_interval(s, key):
    keys(s, key, CRITERION + ("breakpoints", "cells"), ("param", "shift", "note", "reparametrisation_of"))
    if not isinstance(s.get("reparametrisation_of", ""), str):
        raise Malformed(f"{key}.reparametrisation_of", "expected a string (a note)")
    D, classes, lo, hi = criterion_terms(s, key)
    bps, cells = rationals(s["breakpoints"], f"{key}.breakpoints"), lst(s["cells"], f"{key}.cells")
    if len(cells) != len(bps) + 1:
        raise Malformed(f"{key}.cells", f"expected {len(bps) + 1} cells for {len(bps)} breakpoints")
    cuts = [lo] + [rational(x) for x in bps] + [hi]
    tests = 0  # counted before any sign test: fixed terms once, free terms 2^free times
    for i, cell in enumerate(cells):
        for r, sig in enumerate(cell.get("signs", []) if isinstance(cell, dict) else []):
            if isinstance(sig, str):
                free = sig.count("?")
                limit(free, 16, "MAX_SIGN_CHOICES", f"{key}.cells[{i}].signs[{r}]", "free terms (at most 16)")
                tests += len(sig) - free + 2**free
    limit(tests, MAX_SIGN_CHOICES, "MAX_SIGN_CHOICES", f"{key}.cells", "number of sign tests")
    for i, (cell, a, b) in enumerate(zip(cells, cuts, cuts[1:])):
        k = f"{key}.cells[{i}]"
        keys(cell, k, ("sample", "signs"))
        x, sD = sample_in(D, a, b, cell, k, f"cell {i}: ")
        if len(signs := lst(cell["signs"], f"{k}.signs")) != len(classes):
            raise Malformed(f"{k}.signs", f"expected {len(classes)} sign strings (one per residue)")
        for r, (terms, sig) in enumerate(zip(classes, signs)):
            if not isinstance(sig, str) or len(sig) != len(terms) or set(sig) - set("+-?"):
                raise Malformed(f"{k}.signs[{r}]", f"expected a string of {len(terms)} of '+', '-', '?'")
            for j, (t, ch) in enumerate(zip(terms, sig)):
                if ch != "?" and not positive_on(scale(t, SIGNS[ch]), a, b, x):
                    raise Fails(f"cell {i}, residue {r}: term {j} does not have sign {ch} on the cell")
            # |D| − Σ s_j N_j over the fixed terms, then every sign choice of the free ones
            base = reduce(add, (scale(t, -SIGNS[ch]) for t, ch in zip(terms, sig) if ch != "?"), scale(D, sD))
            free = [t for t, ch in zip(terms, sig) if ch == "?"]
            for ts in product((1, -1), repeat=len(free)):
                if not positive_on(reduce(add, (scale(t, -tj) for t, tj in zip(free, ts)), base), a, b, x):
                    raise Fails(f"cell {i}, residue {r}: the sum of |c_j| is not < 1 on the whole cell "
                                f"(free signs {ts})")
    for (i, x), (r, terms) in product(enumerate(bps), enumerate(classes)):
        if not sum((abs(evaluate(t, x)) for t in terms), Fraction(0)) < abs(evaluate(D, x)):
            raise Fails(f"breakpoint {i} ({x}): the norm at residue {r} is not < 1")


def check_criterion_fails_on_interval(s, key):
    keys(s, key, CRITERION + ("residue", "signs", "sample"), ("param", "shift", "note"))
    D, classes, a, b = criterion_terms(s, key)
    x, sD = sample_in(D, a, b, s, key)
    r = integer(s["residue"], f"{key}.residue", 0, len(classes) - 1)
    sig, terms = s["signs"], classes[r]
    if not isinstance(sig, str) or len(sig) != len(terms) or set(sig) - set("+-"):
        raise Malformed(f"{key}.signs", f"expected a string of {len(terms)} of '+', '-'")
    # h = Σ s_j N_j − |D|; |N_j| >= s_j N_j whatever the signs, so h > 0 gives Σ|N_j| > |D|
    if not positive_on(reduce(add, (scale(t, SIGNS[ch]) for t, ch in zip(terms, sig)), scale(D, -sD)), a, b, x):
        raise Fails(f"residue {r}: sum of s_j N_j - |D| is not > 0 on the whole interval")


# ---- parametric families: identities in Q[params], no evaluation ---------------------------------------------

def check_family_divides(s, key):
    keys(s, key, ("kind", "m", "n", "family"), ("note",))
    m, n = ints(s, key, m=ARITY, n=ORDER)
    divide_sigma(family(s["family"], f"{key}.family")[1], m, n)


def check_reparametrisation(s, key):
    keys(s, key, ("kind", "family", "reduced", "t"), ("note",))
    vs, A, D = family(s["family"], f"{key}.family")
    ws, Cs, E = family(s["reduced"], f"{key}.reduced")
    if len(ws) != 1:
        raise Malformed(f"{key}.reduced.vars", "expected one variable")
    P, Q = ratfunc(s["t"], f"{key}.t", len(vs))
    if len(A) != len(Cs):
        raise Fails(f"the supports differ: {len(A)} and {len(Cs)} coefficients")
    deg, one = max((e[0] for p in Cs + [E] for e in p), default=0), {(0,) * len(vs): Fraction(1)}
    Pk, Qk = (list(accumulate([X] * deg, mp_mul, initial=one)) for X in (P, Q))  # P^k and Q^k, k <= deg
    PQ = [mp_mul(Pk[k], Qk[deg - k]) for k in range(deg + 1)]  # Q^deg · c(P/Q) = Σ_k c_k P^k Q^(deg − k)
    Eh, *Ch = (reduce(mp_add, (mp_scale(PQ[k], a) for (k,), a in c.items()), {}) for c in [E] + Cs)
    if not Eh:
        raise Fails("the reduced family's denominator vanishes identically at t = P/Q")
    for i, (a, c) in enumerate(zip(A, Ch)):
        if mp_add(mp_mul(a, Eh), mp_mul(c, D), -1):
            raise Fails(f"coefficient {i}: a_{i} != c_{i}(P/Q)")


def check_wedge(s, key):
    keys(s, key, ("kind", "vars", "apex", "side", "bounds", "t_interval"), ("note",))
    xs, ys, side = apex_side(s, key)
    t_ends, seen = ends(s["t_interval"], f"{key}.t_interval"), set()
    for i, b in enumerate(lst(s["bounds"], f"{key}.bounds", 2)):
        k = f"{key}.bounds[{i}]"
        keys(b, k, ("kind", "line"))
        if b["kind"] not in ("lower", "upper"):
            raise Malformed(f"{k}.kind", "expected lower or upper")
        through, slope, _ = slope_line(b, k, xs, ys)
        if not through:
            raise Fails(f"bound {i} does not pass through the apex")
        low_t = (b["kind"] == "lower") == (side == 1)  # for x < x*, a lower bound in y is an upper one in t
        if qcmp(slope, t_ends[not low_t]) != 0:
            raise Fails(f"bound {i}: its slope is not the {'lower' if low_t else 'upper'} end of the t-interval")
        seen.add(low_t)
    if seen != {True, False}:
        raise Fails("the bounds do not give both ends of the t-interval")


# ---- boundaries, solutions and parameter counts (negatable: a witness in the step refutes them) -------------

def decide(proved: bool, refuted: bool, refutation: str, undecided: str, what: str = "the bounds") -> None:
    """The end of a step deciding by its own data: holds if proved, Refuted if only refuted, else Fails."""
    if proved and refuted:
        raise Fails(f"{what} contradict each other")
    if refuted:
        raise Refuted(refutation)
    if not proved:
        raise Fails(undecided)


def slope_line(s, key, xs, ys) -> tuple:
    """(through the apex?, slope a1 + b1 sqrt(r), (a0, a1, b0, b1, r)) of s["line"]."""
    keys(ln := s["line"], f"{key}.line", ("a0", "a1", "b0", "b1", "r"))
    a0, a1, b0, b1, r = (num(ln[c], f"{key}.line.{c}") for c in ("a0", "a1", "b0", "b1", "r"))
    if r < 0:
        raise Malformed(f"{key}.line.r", "the radicand must be >= 0")
    return a0 + a1 * xs == ys and b0 + b1 * xs == 0, (a1, b1, r), (a0, a1, b0, b1, r)


def apex_side(s, key) -> tuple:
    """(x*, y*, side) of a step about a branch x > x* (side 1) or x < x* (side -1) at an apex in two variables."""
    if len(variables(s, key)) != 2:
        raise Malformed(f"{key}.vars", "expected two variables [x, y]")
    ap = pair(s["apex"], f"{key}.apex", "[x*, y*]")
    if s["side"] not in (1, -1) or isinstance(s["side"], bool):
        raise Malformed(f"{key}.side", "expected 1 (x > x*) or -1 (x < x*)")
    return num(ap[0], f"{key}.apex[0]"), num(ap[1], f"{key}.apex[1]"), s["side"]


def check_boundary_line(s, key):
    keys(s, key, ("kind", "vars", "apex", "side", "line", "steps"), ("x", "note"))
    xs, ys, side = apex_side(s, key)
    through, slope, (a0, a1, b0, b1, r) = slope_line(s, key, xs, ys)
    ivs = []  # (the criterion holds?, lo, hi) of each step
    for i, st in enumerate(lst(s["steps"], f"{key}.steps", 1)):
        k = f"{key}.steps[{i}]"
        if not isinstance(st, dict) or st.get("kind") not in CRITERIA:
            raise Malformed(f"{k}.kind", f"expected one of {CRITERIA}")
        try:
            STEPS[st["kind"]](st, k)
        except Fails as exc:
            raise Fails(f"steps[{i}] ({st['kind']}): {exc}") from None
        if any(st.get(f) != s["steps"][0].get(f) for f in ("m", "n", "L", "mask", "den")):
            raise Fails(f"steps[{i}] is about another family or criterion than steps[0]")
        ivs.append((st["kind"] == CRITERIA[0], *ends(st["interval"], k)))
    # proved: through the apex, and the slope ends an interval where the criterion holds and, on the other
    # side, one where it fails
    proved = through and any(h and not g and (qcmp(slope, a) == 0 and qcmp(slope, d) == 0
                                               or qcmp(slope, b) == 0 and qcmp(slope, c) == 0)
                             for h, a, b in ivs for g, c, d in ivs)
    refuted = False
    if "x" in s:  # a point of the branch whose t lies strictly inside an interval: interior, not boundary
        x0 = num(s["x"], f"{key}.x")
        if side * (x0 - xs) <= 0:
            raise Fails(f"x = {x0} is not on the branch side of x* = {xs}")
        t0 = ((a0 + a1 * x0 - ys) / (x0 - xs), (b0 + b1 * x0) / (x0 - xs), r)
        refuted = any(qcmp(a, t0) < 0 < qcmp(b, t0) for _, a, b in ivs)
    decide(proved, refuted, f"the point x = {s.get('x')} of the line is interior to the criterion set or its "
           "complement", "the steps do not put the line on the boundary (apex, slope and both sides needed)",
           "the steps")


def family_quantity(s, key, nums, den, residue=None) -> tuple:
    """(T, B) with quantity = T/B for the mask N_i/D (sum_rule: of ``residue``, else of the step's)."""
    m, qty = integer(s["m"], f"{key}.m", *ARITY), s["quantity"]
    shift = integer(s.get("shift", 0), f"{key}.shift", -LIMIT, LIMIT)
    if qty == "sum_rule":
        r = integer(field(s, "residue", key), f"{key}.residue", 0, m - 1) if residue is None else residue
        return reduce(mp_add, (p for i, p in enumerate(nums) if (i + shift) % m == r), {}), den
    if qty not in ("mask_at_one", "derivative_at_one", "tau"):
        raise Malformed(f"{key}.quantity", "expected mask_at_one, derivative_at_one, sum_rule or tau")
    k = (integer(field(s, "k", key), f"{key}.k", 0, MAX_ROOT_DEGREE) if qty == "derivative_at_one"
         else int(qty == "tau"))
    # Σ_i (i + shift)_k N_i, the falling factorial of order k
    top = reduce(mp_add, (mp_scale(p, math.prod(i + shift - t for t in range(k))) for i, p in enumerate(nums)), {})
    return top, ({e: m * c for e, c in den.items()} if qty == "tau" else den)


def quantity_equation(s, key, optional: tuple) -> tuple:
    """(vars, B, vd, F) of a step with these optional keys, for its family quantity T/B and value vn/vd:
    F = T vd − vn B, so quantity = value exactly where F = 0 and B, vd != 0."""
    keys(s, key, ("kind", "quantity", "family", "m", "value"), ("shift", "k", "residue", "note") + optional)
    vs, nums, den = family(s["family"], f"{key}.family")
    top, bot = family_quantity(s, key, nums, den)
    vn, vd = ratfunc(s["value"], f"{key}.value", len(vs))
    return vs, bot, vd, mp_add(mp_mul(top, vd), mp_mul(vn, bot), -1)


def check_family_value(s, key):
    if quantity_equation(s, key, ())[3]:
        raise Refuted(f"{s['quantity']} differs from the stated value (the cross-multiplied identity fails)")


def check_no_solution(s, key):
    vs, bot, vd, F = quantity_equation(s, key, ("point",))
    if not F:
        raise Refuted("the equation holds identically")
    if "point" not in s:  # proof: one variable, F has no real root at all
        if len(vs) != 1:
            raise Fails("a proof of no solution needs a one-variable family")
        if real_root_count(univariate(F, 0)):
            raise Fails("the equation has real solutions")
        return
    keys(s["point"], f"{key}.point", tuple(vs))
    xs = [quad(s["point"][v], f"{key}.point.{v}") for v in vs]
    if len(rads := {x[2] for x in xs if x[1] and x[2]}) > 1:
        raise Malformed(f"{key}.point", "all coordinates must use one radicand")
    (r,) = rads or {Fraction(0)}
    xs = [(u, v if rd else Fraction(0)) for u, v, rd in xs]
    for p, what in ((bot, "the family's denominator"), (vd, "the value's denominator")):
        if qsign(*qmp_eval(p, xs, r), r) == 0:
            raise Fails(f"{what} vanishes at the point")
    if qsign(*qmp_eval(F, xs, r), r) != 0:
        raise Fails("the point does not solve the equation")
    raise Refuted("the point solves the equation")


def check_nowhere_divides(s, key):
    keys(s, key, ("kind", "m", "n", "family"), ("fix", "note"))
    m, n = ints(s, key, m=ARITY, n=(1, 200))
    vs, nums, den = family(s["family"], f"{key}.family")
    if not isinstance(fix := s.get("fix", {}), dict) or set(fix) - set(vs) or len(vs) - len(fix) != 1:
        raise Malformed(f"{key}.fix", "fix {name: rational} must leave exactly one free variable")
    i, one = next(j for j, v in enumerate(vs) if v not in fix), {(0,) * len(vs): Fraction(1)}
    fixed = {j: (mp_scale(one, num(fix[v], f"{key}.fix.{v}")), one) for j, v in enumerate(vs) if v in fix}
    A = [univariate(substitute(p, fixed), i) for p in nums]  # the numerator Σ_i A_i z^i, A_i in Q[t], t the free one
    limit(n * (m - 1), MAX_DEGREE, "MAX_DEGREE", "n", "degree n(m-1) of sigma_m^n")
    limit(len(A) * n * (m - 1), MAX_DEGREE**2, "MAX_DEGREE", "family", "length times degree of sigma_m^n")
    w, S = max(map(len, A)), power([Fraction(1)] * m, n)
    # its remainder modulo the monic σ_m^n, one power t^k at a time; rem = its nonzero coefficients of z^j, in Q[t]
    R = [divmod_poly(list(c), S)[1] for c in zip(*(Ai + [0] * (w - len(Ai)) for Ai in A))]
    rem = [r for r in (trim(list(c)) for c in zip(*(Rk + [0] * (len(S) - 1 - len(Rk)) for Rk in R))) if r]
    if not rem:
        raise Fails(f"sigma_{m}^{n} divides the numerator identically")
    # g = the gcd of the remainders, then free of the factors it shares with D
    g, Dp = reduce(gcd_poly, rem), univariate(substitute(den, fixed), i)
    while len(gcd_poly(g, Dp)) > 1:
        g = divmod_poly(g, gcd_poly(g, Dp))[0]
    if real_root_count(g):
        raise Fails("the remainder's coefficients have a common real zero where D does not vanish")


def check_effective_parameters(s, key):
    keys(s, key, ("kind", "family", "count"), ("point", "rows", "cols", "reduced", "t", "note"))
    vs, nums, den = family(s["family"], f"{key}.family")
    k = integer(s["count"], f"{key}.count", 1, len(vs))
    if "point" in s:  # proof: a nonzero k x k minor of the Jacobian at the point
        x = point(s["point"], f"{key}.point", vs)
        rows = integers(s["rows"], f"{key}.rows", 0, len(nums) - 1)
        cols = integers(s["cols"], f"{key}.cols", 0, len(vs) - 1)
        if len(rows) != k or len(cols) != k or len(set(cols)) != k:
            raise Malformed(f"{key}.rows", f"expected {k} rows and {k} distinct columns")
        if not (Dx := mp_eval(den, x)):
            raise Fails("the denominator vanishes at the point")

        def d(p, j):  # ∂p/∂v_j
            return {tuple(c - (t == j) for t, c in enumerate(e)): a * e[j] for e, a in p.items() if e[j]}
        # the minor of D(x)^2 times the Jacobian (∂a_i/∂v_j) of a_i = N_i/D at x (the quotient rule) is nonzero
        J = [[mp_eval(d(nums[i], j), x) * Dx - mp_eval(nums[i], x) * mp_eval(d(den, j), x) for j in cols] for i in rows]
        if echelon(J)[0] != k:
            raise Fails("the Jacobian minor vanishes at the point")
    if "reduced" in s:  # refutation: the family is a function of one combination t
        check_reparametrisation({"kind": "reparametrisation", "family": s["family"], "reduced": s["reduced"],
                                 "t": field(s, "t", key)}, key)
        if k < 2:
            raise Fails("a reparametrisation through one variable does not refute one parameter")
    decide("point" in s, "reduced" in s, f"the family is a function of one combination t, so it has fewer than {k} "
           "parameters", "neither a nonzero Jacobian minor nor a reparametrisation is given", "the data")


def class_sums(a, m: int, n: int, L: int) -> list:
    """[Σ_j |c_{r+m^L j}| for r = 0..m^L − 1], c = Π_l a^(n)(z^(m^l)) / m^L (the norm is their max)."""
    an = scale(divide_sigma(a, m, n), Fraction(m) ** n)
    iterated_degree(len(an) - 1, m, L, "L")
    c = iterate(an, m, L, Fraction(1), lambda x, y: x + y, lambda x, y: x * y)
    return [sum((abs(x) for x in c[r::m**L]), Fraction(0)) / m**L for r in range(m**L)]


def check_class_sum(s, key):
    keys(s, key, ("kind", "family", "m", "n", "L", "terms"), ("residue", "match", "point", "note"))
    vs, nums, den = family(s["family"], f"{key}.family")
    nv = len(vs)
    m, n, L = mnL(s, key, 3)
    terms = []  # the printed sum Σ_k w_k |P_k / Q_k|
    for i, t in enumerate(lst(s["terms"], f"{key}.terms", 1)):
        k = f"{key}.terms[{i}]"
        if not isinstance(t, list) or len(t) != 3:
            raise Malformed(k, "expected [weight, P, Q]")
        w, P, Q = num(t[0], f"{k}[0]"), mpoly(t[1], f"{k}[1]", nv), mpoly(t[2], f"{k}[2]", nv)
        if w <= 0 or not Q:
            raise Malformed(k, "expected a weight > 0 and Q not identically zero")
        terms.append((w, P, Q))
    if "point" in s:  # refutation: at the point, the printed sum is none of the residue-class sums
        x = point(s["point"], f"{key}.point", vs)
        if not mp_eval(den, x) or any(not mp_eval(Q, x) for _, _, Q in terms):
            raise Fails("a denominator vanishes at the point")
        got = sum(w * abs(mp_eval(P, x) / mp_eval(Q, x)) for w, P, Q in terms)
        if got in (sums := class_sums(trim([mp_eval(p, x) / mp_eval(den, x) for p in nums]), m, n, L)):
            raise Fails(f"the printed sum {got} equals a residue-class sum at the point")
        raise Refuted(f"at the point the printed sum is {got}, no residue-class sum ({_fmt(sums)})")
    # proof: residue r; c_j = N_j / (m^L D^L) = lam_j P_k / Q_k for match[j] = [k, lam_j], Σ_(j→k) |lam_j| = w_k
    q = [mp_scale(c, Fraction(m) ** n) for c in divide_sigma(nums, m, n)]
    C = iterate(q, m, L, {(0,) * nv: Fraction(1)}, mp_add, mp_mul)
    Dn = reduce(mp_mul, [den] * L, {(0,) * nv: Fraction(m) ** L})
    r = integer(field(s, "residue", key), f"{key}.residue", 0, m**L - 1)
    exact = [c for c in C[r::m**L] if c]
    if len(match := lst(field(s, "match", key), f"{key}.match")) != len(exact):
        raise Fails(f"residue {r} has {len(exact)} terms, the match lists {len(match)}")
    tot = [Fraction(0)] * len(terms)
    for j, (Nj, mt) in enumerate(zip(exact, match)):
        mt = pair(mt, f"{key}.match[{j}]", "[k, lambda]")
        kk, lam = integer(mt[0], f"{key}.match[{j}][0]", 0, len(terms) - 1), num(mt[1], f"{key}.match[{j}][1]")
        _, P, Q = terms[kk]
        if mp_add(mp_mul(Nj, Q), mp_scale(mp_mul(P, Dn), lam), -1):
            raise Fails(f"exact term {j} of residue {r} is not {lam} times printed term {kk}")
        tot[kk] += abs(lam)
    if tot != [w for w, _, _ in terms]:
        raise Fails("the weights of the printed terms are not the sums of the matched |lambda|")


# ---- the joint spectral radius of the transition matrices, and the Hölder exponent --------------------------

# An upper bound of the joint spectral radius bounds the Hölder exponent from below unconditionally; a lower bound
# bounds it from above only when the integer shifts of phi are stable, which these steps do not test (no symmetric
# zeros is not enough: 1 + z^3 of arity 2 has unstable shifts), so every refutation resting on it says so.
STABILITY = "(assuming the integer shifts of phi are stable; stability is not verified)"
ALPHA_STEPS = {"spectral_lower": "alpha_upper", "polytope_upper": "alpha_lower", "norms_upper": "alpha_lower"}
HOLDER_CLAIMS = ("C^n", "alpha >", "alpha >=")


def transition_matrices(s, key, fields: tuple):
    """(m, k, N, T_0..T_{m-1}) of a step with the keys ``fields`` (and its bound ALPHA_STEPS[kind]): the canonical
    transition matrices of d = m^(k−1) a/σ_m^k from the mask alone, which its size, offset and matrices must be."""
    keys(s, key, ("kind", "m", "k", "mask", "size", "offset", "matrices") + fields,
         (ALPHA_STEPS[s["kind"]], "shift", "note"))
    m, k = ints(s, key, m=ARITY, k=(1, 200))
    a = lstrip0(mask_of(s, key))
    if sum(a, Fraction(0)) != m:  # the sum rules, hypotheses of every convergence and Hölder theorem used here
        raise Fails(f"a(1) = {sum(a, Fraction(0))}, not m = {m}: the scheme is not normalised (no sum rules), "
                    "so no smoothness theorem applies")
    if div_sigma(list(a), m) is None:
        raise Fails(f"sigma_{m} does not divide the mask: the sum rules fail")
    d = difference_mask(a, m, k)
    N = max(1, -(-(len(d) - 1) // (m - 1)))
    limit(N, MAX_DIM, "MAX_DIM", f"{key}.mask", "transition-matrix dimension")
    if integer(s["size"], f"{key}.size", 1, MAX_DIM) != N or integer(s["offset"], f"{key}.offset", -LIMIT, LIMIT):
        raise Fails(f"size {s['size']} and offset {s['offset']} are not the canonical size {N} and offset 0 "
                    "of the transition matrices of this mask")
    T = transition(d, m, N)
    given = lst(s["matrices"], f"{key}.matrices")
    for e, g in enumerate(given):
        got = [rationals(row, f"{key}.matrices[{e}][{i}]") for i, row in enumerate(lst(g, f"{key}.matrices[{e}]"))]
        if e >= m or got != T[e]:
            raise Fails(f"matrices[{e}] is not T_{e} rebuilt from the mask")
    if len(given) != m:
        raise Fails(f"expected {m} matrices")
    return m, k, N, T


def alpha_bound(s, key, m, k, rho):
    """The step's bound ALPHA_STEPS[kind] = a/b, if any: α ≤ a/b from ρ ≥ rho: m^((k−1)b − a) ≤ rho^b; α ≥ a/b from
    ρ ≤ rho: rho^b ≤ m^((k−1)b − a)."""
    if (name := ALPHA_STEPS[s["kind"]]) not in s:
        return
    upper, al = name == "alpha_upper", num(s[name], f"{key}.{name}")
    if al.denominator > 10_000 or abs(al) > 1000:
        raise Malformed(f"{key}.{name}", "denominator above 10000 or |alpha| above 1000")
    lhs, rhs = Fraction(m) ** ((k - 1) * al.denominator - al.numerator), rho**al.denominator
    if not (lhs <= rhs if upper else rhs <= lhs):
        raise Fails(f"the bound on rho does not give alpha {'<=' if upper else '>='} {al}")


def check_spectral_lower(s, key):
    m, k, N, T = transition_matrices(s, key, ("product", "bracket", "rho"))
    prod_ = integers(s["product"], f"{key}.product", 0, m - 1, 1)
    limit(len(prod_), MAX_PRODUCT, "MAX_PRODUCT", f"{key}.product", "product length")
    limit((len(prod_) + N) * N**3, MAX_WORK, "MAX_WORK", f"{key}.product", "matrix work (length + N) N^3")
    br = lst(s["bracket"], f"{key}.bracket", 2)
    x0, x1, rho = num(br[0], f"{key}.bracket[0]"), num(br[1], f"{key}.bracket[1]"), num(s["rho"], f"{key}.rho")
    if not (rho > 0 and x0 < x1 and (x0 > 0 or x1 < 0)):
        raise Fails("need rho > 0, x0 < x1 and 0 not in [x0, x1]")
    P = reduce(matmul, [T[e] for e in prod_])  # the product
    if char_at(P, x0) * char_at(P, x1) > 0:
        raise Fails("the characteristic polynomial of the product has no sign change on the bracket")
    if min(abs(x0), abs(x1)) < rho ** len(prod_):
        raise Fails(f"min(|x0|, |x1|) < rho^{len(prod_)}")
    alpha_bound(s, key, m, k, rho)


def check_polytope_upper(s, key):
    m, k, N, T = transition_matrices(s, key, ("rho", "vertices", "basis", "beta", "coefficients"))
    if (rho := num(s["rho"], f"{key}.rho")) <= 0:
        raise Fails("rho must be > 0")
    V = [rationals(v, f"{key}.vertices[{i}]", n=N) for i, v in enumerate(lst(s["vertices"], f"{key}.vertices", 1))]
    K = len(V)
    limit(m * K * N * (N + K), MAX_WORK, "MAX_WORK", f"{key}.vertices", "polytope work m K N (N + K)")
    basis = integers(s["basis"], f"{key}.basis", 0, K - 1)
    beta = [rationals(r, f"{key}.beta[{i}]", n=N) for i, r in enumerate(lst(s["beta"], f"{key}.beta"))]
    if len(basis) != N or len(beta) != N:
        raise Malformed(f"{key}.basis", f"expected {N} basis indices and {N} rows of beta")
    for i, row in enumerate(matmul(beta, [V[t] for t in basis])):  # e_i = Σ_k beta_ik v_{basis_k}
        if row != [int(c == i) for c in range(N)]:
            raise Fails(f"beta row {i} does not express e_{i} in the basis vertices")
    coef, Vt, beta_t = lst(s["coefficients"], f"{key}.coefficients"), list(zip(*V)), list(zip(*beta))
    if len(coef) != m:
        raise Malformed(f"{key}.coefficients", f"expected {m} lists (one per matrix)")
    for e, ce in enumerate(coef):
        if len(lst(ce, f"{key}.coefficients[{e}]")) != K:
            raise Malformed(f"{key}.coefficients[{e}]", f"expected {K} coefficient vectors")
        for j, c in enumerate(ce):
            c = rationals(c, f"{key}.coefficients[{e}][{j}]", n=K)
            res = [x - rho * y for x, y in zip(matvec(T[e], V[j]), matvec(Vt, c))]  # T_e v_j − rho Σ_t c_t v_t
            by = dict(zip(basis, matvec(beta_t, res)))  # its coordinates in the basis: T_e v_j = rho Σ_t w_t v_t
            if (l1 := sum(abs(x + by.get(t, 0) / rho) for t, x in enumerate(c))) > 1:  # w = c + by/rho
                raise Fails(f"T_{e} v_{j} is not in rho * absconv(vertices): l1 norm of its coefficients {l1} > 1")
    alpha_bound(s, key, m, k, rho)


def check_norms_upper(s, key):
    m, k, N, T = transition_matrices(s, key, ("length", "value", "rho"))
    ell = integer(s["length"], f"{key}.length", 1, 64)
    limit(m**ell, MAX_CLASSES, "MAX_CLASSES", f"{key}.length", "m^length")
    limit(m**ell * N**3, MAX_WORK, "MAX_WORK", f"{key}.length", "matrix work m^length N^3")
    rho, value = num(s["rho"], f"{key}.rho"), num(s["value"], f"{key}.value")
    level = [[[Fraction(int(i == j)) for j in range(N)] for i in range(N)]]
    for _ in range(ell):
        level = [matmul(P, t) for P in level for t in T]
    if (best := max(sum(abs(x) for x in row) for P in level for row in P)) != value:
        raise Fails(f"the largest infinity norm of the products is {best}, not {value}")
    if rho <= 0 or value > rho**ell:
        raise Fails(f"not {value} <= rho^{ell}")
    alpha_bound(s, key, m, k, rho)


def alpha_interval(s, key, m: int) -> tuple:
    """(lo, hi): the bounds lo <= α <= hi (None: unbounded) that the steps in ``s["bounds"]``, each checked in
    full and about the mask of ``s`` up to leading zeros, prove."""
    a, got = lstrip0(mask_of(s, key)), {"alpha_lower": [], "alpha_upper": []}
    for i, b in enumerate(lst(field(s, "bounds", key), f"{key}.bounds", 1)):
        k = f"{key}.bounds[{i}]"
        if (kind := b.get("kind") if isinstance(b, dict) else None) not in ALPHA_STEPS:
            raise Malformed(f"{k}.kind", f"expected one of {sorted(ALPHA_STEPS)}")
        name = ALPHA_STEPS[kind]
        got[name].append(num(field(b, name, k), f"{k}.{name}"))
        try:
            STEPS[kind](b, k)
        except Fails as exc:
            raise Fails(f"bounds[{i}] ({kind}): {exc}") from None
        if integer(b["m"], f"{k}.m", *ARITY) != m or lstrip0(upoly(b["mask"], f"{k}.mask")) != a:
            raise Fails(f"bounds[{i}] is about another mask or arity than the step")
    return max(got["alpha_lower"], default=None), min(got["alpha_upper"], default=None)


def check_holder_claim(s, key):
    keys(s, key, ("kind", "m", "claim", "bound", "bounds"), MASK + ("shift", "note"))
    m, claim, b = integer(s["m"], f"{key}.m", *ARITY), s["claim"], num(s["bound"], f"{key}.bound")
    if claim not in HOLDER_CLAIMS:
        raise Malformed(f"{key}.claim", f"expected one of {HOLDER_CLAIMS}")
    if claim == "C^n" and (b.denominator != 1 or b < 0):
        raise Malformed(f"{key}.bound", "C^n needs an integer n >= 0")
    lo, hi = alpha_interval(s, key, m)
    # C^n: proved by α > n (Hölder exponent above n), refuted by α < n (C^n implies α >= n)
    proved = lo is not None and (lo >= b if claim == "alpha >=" else lo > b)
    refuted = hi is not None and (hi <= b if claim == "alpha >" else hi < b)
    decide(proved, refuted, f"alpha <= {hi}, so not {f'C^{b}' if claim == 'C^n' else f'{claim} {b}'} {STABILITY}",
           f"the certified bounds ({lo}, {hi}) of alpha decide nothing about the claim")


def check_holder_order(s, key):
    keys(s, key, ("kind", "m", "relation", "first", "second"), ("note",))
    m, rel = integer(s["m"], f"{key}.m", *ARITY), s["relation"]
    if rel not in (">", ">="):
        raise Malformed(f"{key}.relation", "expected '>' or '>='")
    sides = []
    for name in ("first", "second"):
        keys(s[name], f"{key}.{name}", ("bounds",), MASK + ("shift", "note"))
        sides.append(alpha_interval(s[name], f"{key}.{name}", m))
    (lo1, hi1), (lo2, hi2) = sides
    proved = lo1 is not None and hi2 is not None and holds(lo1, rel, hi2)
    refuted = hi1 is not None and lo2 is not None and (hi1 <= lo2 if rel == ">" else hi1 < lo2)
    decide(proved, refuted, f"alpha(first) <= {hi1}, {lo2} <= alpha(second): not alpha(first) {rel} "
           f"alpha(second) {STABILITY}", "the certified bounds decide nothing about the claim")


def check_holder_step(s, key) -> None:
    """A "holder_interval" step: C^n proved (ρ < θ) or refuted (ρ > θ) on a parameter interval (holder_interval.py)."""
    try:
        check_holder_interval(s)
    except HolderIntervalError as exc:
        raise Fails(str(exc)) from None


# ---- the basic limit function on the lattice, and refinement rules ------------------------------------------

def lattice_window(first: int, last: int, m: int, tau: Fraction) -> tuple:
    """(T, W): T = the denominator of τ, W = the j with (first − τ)T/(m − 1) < j < (last − τ)T/(m − 1)."""
    T = tau.denominator
    lo, hi = (first - tau) * T / (m - 1), (last - tau) * T / (m - 1)
    return T, [j for j in range(int(lo) - 1, int(hi) + 2) if lo < j < hi]


def eigen_residuals(a: dict, v: dict, D: dict, m: int, tau: Fraction, window: list) -> list:
    """[(j, D v_j − Σ_k a_k v_(m j + τT − kT))], T = den(τ), v_i = 0 where not given: v = M v iff all vanish."""
    T, out = tau.denominator, []
    for j in window:
        rhs = reduce(mp_add, (mp_mul(p, v.get(m * j + int(tau * T) - k * T, {})) for k, p in a.items()), {})
        out.append((j, mp_add(mp_mul(v.get(j, {}), D), rhs, -1)))
    return out


def check_limit_values(s, key):
    keys(s, key, ("kind", "m", "tau", "values"),
         ("mask", "family", "shift", "denominator", "rank_point", "interpolatory", "note"))
    m, tau = integer(s["m"], f"{key}.m", *ARITY), num(s["tau"], f"{key}.tau")
    shift = integer(s.get("shift", 0), f"{key}.shift", -LIMIT, LIMIT)
    vs, N, D = coefficient_polys(s, key)
    nv = len(vs)
    if not N[0] or not N[-1]:
        raise Fails("the first and the last coefficient must not vanish (identically)")
    if mp_add(reduce(mp_add, (mp_scale(p, i + shift) for i, p in enumerate(N)), {}), D, -m * tau):  # a'(1) = m tau
        raise Fails(f"tau = a'(1)/m is not {tau}")
    if tau.denominator > 64:
        raise Malformed(f"{key}.tau", "a denominator above 64")
    T, window = lattice_window(shift, shift + len(N) - 1, m, tau)
    limit(len(window), MAX_DIM, "MAX_DIM", f"{key}.tau", "points of the lattice window")
    if "denominator" in s and not nv:
        raise Malformed(f"{key}.denominator", "the values of a numeric mask are rationals (no denominator)")
    if not (E := mpoly(s["denominator"], f"{key}.denominator", nv) if nv else {(): Fraction(1)}):
        raise Fails("the common denominator of the values is identically zero")
    P: dict = {}  # P_j / E = φ(j/T)
    for i, item in enumerate(lst(s["values"], f"{key}.values", 1)):
        k = f"{key}.values[{i}]"
        x = num(pair(item, k, "[x, numerator]")[0], f"{k}[0]")
        if (j := x * T).denominator != 1 or j not in window:
            raise Fails(f"values[{i}]: {x} is not a point of (1/{T})Z strictly inside the support")
        if int(j) in P:
            raise Malformed(f"{k}[0]", "a point given twice")
        P[int(j)] = mpoly(item[1], f"{k}[1]", nv) if nv else {(): c for c in [num(item[1], f"{k}[1]")] if c}
    for j, res in eigen_residuals({shift + i: Nk for i, Nk in enumerate(N) if Nk}, P, D, m, tau, window):
        if res:  # v = M v: P_j D = Σ_k N_k P_(m j + τT − kT)
            raise Fails(f"the refinement equation fails at x = {Fraction(j, T)}")
    for r in range(T):  # partition of unity: Σ_n v((r + nT)/T) = 1
        if mp_add(reduce(mp_add, (P.get(j, {}) for j in window if j % T == r), {}), E, -1):
            raise Fails(f"the values at x = {Fraction(r, T)} + Z do not sum to 1")
    if not nv and "rank_point" in s:
        raise Malformed(f"{key}.rank_point", "only a family has a rank point")
    pt = point(field(s, "rank_point", key), f"{key}.rank_point", vs) if nv else []
    d, e = mp_eval(D, pt), mp_eval(E, pt)
    if not d or not e:
        raise Fails("a denominator vanishes at the rank point")
    a, pos = [mp_eval(p, pt) / d for p in N], {j: c for c, j in enumerate(window)}
    M = [[-Fraction(int(r == c)) for c in range(len(window))] for r in range(len(window))]
    for (r, j), (idx, c) in product(enumerate(window), enumerate(a)):  # the lattice matrix at the rank point, − I
        if (i := m * j + int(tau * T) - (shift + idx) * T) in pos:
            M[r][pos[i]] += c
    if echelon(M)[0] != len(window) - 1:
        raise Fails("the eigenvalue 1 of the lattice matrix is not simple (geometrically) at the rank point")
    if (kind := s.get("interpolatory")) is None:
        return
    if kind not in ("primal", "dual", "no"):  # Refuted (what expect = "fails" asks) only where false at the rank point
        raise Malformed(f"{key}.interpolatory", "expected primal, dual or no")
    diff = {j // T: mp_add(P.get(j, {}), E if j == 0 else {}, -1) for j in window if j % T == 0}
    bad = sorted((not mp_eval(p, pt), n) for n, p in diff.items() if p)  # nonzero at the rank point first
    if kind == "no":  # the negation, whatever tau: 0 outside the support, or phi(n) != delta at the rank point
        if 0 in pos and not (bad and not bad[0][0]):
            raise (Fails if bad else Refuted)("phi(n) = delta_(n,0) at every integer n"
                                              + " at the rank point (not identically)" * bool(bad))
        return
    if (tau - (0 if kind == "primal" else Fraction(1, 2))).denominator != 1:
        raise Refuted(f"tau = {tau} is not {'an integer' if kind == 'primal' else 'in Z + 1/2'}")
    if 0 not in pos:
        raise Refuted("0 is not inside the support, so phi(0) = 0")
    if bad:
        raise (Fails if bad[0][0] else Refuted)(f"phi({bad[0][1]}) is not {int(bad[0][1] == 0)}"
                                                + " (identically; at the rank point it is)" * bad[0][0])


def substitute(p: dict, rels: dict) -> dict:
    """Π_i Q_i^(d_i) · p(x_i = P_i/Q_i for i in rels), d_i = deg_(x_i) p: a polynomial, zero iff p vanishes
    identically under the substitution (the Q_i are not identically zero)."""
    d = {i: max((e[i] for e in p), default=0) for i in rels}
    out: dict = {}
    for e, c in p.items():  # c Π_i P_i^(e_i) Q_i^(d_i − e_i), times the variables not substituted
        fs = [X for i, (P, Q) in rels.items() for X in [P] * e[i] + [Q] * (d[i] - e[i])]
        out = mp_add(out, reduce(mp_mul, fs, {tuple(0 if i in rels else x for i, x in enumerate(e)): c}))
    return out


def assignments(s, name, key, vs, banned: set) -> dict:
    """{index of var: (P, Q)} of [[var, {numerator, denominator}], ...]: each var of vs once and none in banned, no
    expression using an assigned or banned variable (so var = P/Q is one simultaneous substitution)."""
    out: dict = {}
    for i, it in enumerate(lst(s.get(name, []), f"{key}.{name}")):
        if not isinstance(it, list) or len(it) != 2 or it[0] not in vs or vs.index(it[0]) in set(out) | banned:
            raise Malformed(f"{key}.{name}[{i}]", "expected [variable, rational function], each variable once")
        out[vs.index(it[0])] = ratfunc(it[1], f"{key}.{name}[{i}][1]", len(vs))
    if any(e[j] for pq in out.values() for p in pq for e in p for j in set(out) | banned):
        raise Malformed(f"{key}.{name}", "an expression uses a substituted variable")
    return out


def check_design_solution(s, key):
    keys(s, key, ("kind", "vars", "m", "tau", "shift", "ansatz", "values", "relations"), ("eliminate", "note"))
    vs = variables(s, key)
    nv, m, tau = len(vs), integer(s["m"], f"{key}.m", *ARITY), num(s["tau"], f"{key}.tau")
    shift, one = integer(s["shift"], f"{key}.shift", -LIMIT, LIMIT), {(0,) * len(vs): Fraction(1)}
    if "z" in vs or tau.denominator > 64:
        raise Malformed(key, "z is the ansatz's variable (not one of vars); tau needs a denominator <= 64")
    elim = assignments(s, "eliminate", key, vs, set())
    if any(set(Q) != {(0,) * nv} for _, Q in elim.values()):
        raise Malformed(f"{key}.eliminate", "an eliminated variable needs a polynomial expression")
    elim = {i: (mp_scale(P, 1 / Q[(0,) * nv]), one) for i, (P, Q) in elim.items()}
    rels = assignments(s, "relations", key, vs, set(elim))
    coef: dict = {}  # a_k = the coefficient of z^(k − shift) of the ansatz, with the eliminations substituted
    for e, c in mp_sum_of_products(s["ansatz"], f"{key}.ansatz", nv + 1).items():
        coef.setdefault(e[0] + shift, {})[e[1:]] = c
    if not (a := {k: q for k, q in ((k, substitute(p, elim)) for k, p in sorted(coef.items())) if q}):
        raise Fails("the ansatz vanishes identically")
    T, window = lattice_window(min(a), max(a), m, tau)
    v: dict = {}  # v_j = the prescribed φ(j/T) (a polynomial), 0 at the other points of the window
    for i, it in enumerate(lst(s["values"], f"{key}.values")):
        j = num(pair(it, f"{key}.values[{i}]", "[x, polynomial]")[0], f"{key}.values[{i}][0]") * T
        if j.denominator != 1 or j not in window or int(j) in v:
            raise Fails(f"values[{i}]: {it[0]} is not a new point of (1/{T})Z strictly inside the support")
        v[int(j)] = mpoly(it[1], f"{key}.values[{i}][1]", nv)
    if any(e[x] for p in v.values() for e in p for x in elim):
        raise Malformed(f"{key}.values", "a value uses an eliminated variable")
    eqs = [(f"the eigen-equation at x = {Fraction(j, T)}", r) for j, r in eigen_residuals(a, v, one, m, tau, window)]
    eqs += [(f"the sum rule of residue {r}", reduce(mp_add, (a[k] for k in a if (k - r) % m == 0), mp_scale(one, -1)))
            for r in range(m)]  # Σ_(k ≡ r) a_k − 1
    if bad := [label for label, p in eqs if substitute(p, rels)]:
        raise Refuted(f"{bad[0]} (and {len(bad) - 1} more of {len(eqs)}) does not vanish under the relations")


STEPS = {
    "holder_interval": check_holder_step, "divides": check_divides, "not_divides": check_divides,
    "value": check_value, "norm": check_norm, "polynomial_identity": check_polynomial_identity,
    "criterion_on_interval": check_criterion_on_interval,
    "spectral_lower": check_spectral_lower, "polytope_upper": check_polytope_upper,
    "norms_upper": check_norms_upper, "family_divides": check_family_divides, "family_value": check_family_value,
    "reparametrisation": check_reparametrisation, "wedge": check_wedge, "holder_claim": check_holder_claim,
    "holder_order": check_holder_order, "limit_values": check_limit_values,
    "criterion_fails_on_interval": check_criterion_fails_on_interval,
    "boundary_line": check_boundary_line, "no_solution": check_no_solution,
    "nowhere_divides": check_nowhere_divides, "effective_parameters": check_effective_parameters,
    "class_sum": check_class_sum, "design_solution": check_design_solution,
}


# ---- certificates -----------------------------------------------------------------------------------------------

def require(ok, key: str, why: str) -> None:
    """Malformed(key, why) unless ``ok``."""
    if not ok:
        raise Malformed(key, why)


def check_header(obj) -> None:
    """Malformed unless ``obj`` has a certificate's format, subject, inputs, tool and steps (docs/certificates.md)."""
    keys(obj, "(top)", ("format", "subject", "inputs", "tool", "steps"))
    require(obj["format"] == FORMAT, "format", f"expected {FORMAT!r}")
    sub = obj["subject"]
    keys(sub, "subject", ("kind", "id", "statement", "verdict"), ("claim_sha256",))
    require(sub["kind"] in SUBJECT_KINDS, "subject.kind", f"expected one of {SUBJECT_KINDS}")
    allowed = {"audit-claim": VERDICTS[:4], "fact": VERDICTS}.get(sub["kind"], ("holds",))
    require(sub["verdict"] in allowed,  # a claim's verdict, or "holds" for a result about a scheme
            "subject.verdict", f"expected one of {allowed} for a {sub['kind']} certificate")
    for k in ("id", "statement"):
        require(isinstance(sub[k], str), f"subject.{k}", "expected a string")
    for i, inp in enumerate(lst(obj["inputs"], "inputs")):
        keys(inp, f"inputs[{i}]", ("path", "sha256"))
        require(isinstance(inp["path"], str) and re.fullmatch(r"[0-9a-f]{64}", str(inp["sha256"])), f"inputs[{i}]",
                "expected a path and a lowercase hex SHA-256")
    keys(obj["tool"], "tool", ("subcert", "python-flint", "python"))
    require(all(isinstance(v, str) for v in obj["tool"].values()), "tool", "expected version strings")
    # no step: an undetermined verdict (nothing computed), or a claim the checker decides from the problem itself
    lst(obj["steps"], "steps", int(sub["verdict"] != "undetermined" and sub["kind"] != "audit-claim"))


def read_input(root: str, rel, key: str) -> bytes:
    """The bytes of the input file ``rel`` under ``root``: Malformed unless rel is relative, its real path lies
    inside the real path of root and names a regular file of at most MAX_BYTES bytes (nothing else is opened)."""
    require(isinstance(rel, str) and rel and "\0" not in rel and not os.path.isabs(rel), key,
            "expected a relative path inside the root")
    base = os.path.realpath(root)
    real = os.path.realpath(os.path.join(base, rel))
    require(os.path.commonpath([base, real]) == base and real != base, key, f"{rel!r} lies outside the root {root!r}")
    try:
        st = os.stat(real)
    except OSError as exc:
        raise Malformed(key, f"{rel!r}: missing input ({exc.strerror})") from None
    require(stat.S_ISREG(st.st_mode), key, f"{rel!r} is not a regular file")
    limit(st.st_size, MAX_BYTES, "MAX_BYTES", key, "size in bytes")
    with open(real, "rb") as fh:
        return fh.read(MAX_BYTES + 1)


# ---- the problem: the claims and scheme files the certificate names, read and parsed here ---------------------

SHIFTED = ("value", "family_value", "limit_values", "no_solution")  # the shift matters


class Problem:
    """What a certificate is about, read from its inputs under the root: ``label`` (the claim id or the scheme's
    name), ``claim`` (the claim's table, or None), ``schemes`` (the Scheme objects it names), ``at`` ({param:
    Fraction}, or None) and ``changed`` (the inputs whose SHA-256 differs: failures)."""

    def __init__(self, obj, root: str):
        sub, self.claim, self.schemes, self.at, self.changed, files = obj["subject"], None, [], None, [], {}
        self.label = sub["id"]
        for i, inp in enumerate(obj["inputs"]):
            data = read_input(root, inp["path"], f"inputs[{i}].path")
            if hashlib.sha256(data).hexdigest() != inp["sha256"]:
                self.changed.append(f"input {i} ({inp['path']}): SHA-256 differs from the recorded one")
            try:
                files[os.path.normpath(inp["path"])] = tomllib.loads(data.decode("utf-8"))
            except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
                raise Malformed(f"inputs[{i}].path", f"{inp['path']}: not TOML ({exc})") from None
        claims = [(p, d) for p, d in files.items() if isinstance(d.get("claim"), list)]
        if sub["kind"] == "audit-claim":
            require(len(claims) == 1, "inputs", "an audit-claim certificate names exactly one claims file")
            (path, data), = claims
            if len(found := [c for c in data["claim"] if isinstance(c, dict) and c.get("id") == sub["id"]]) != 1:
                raise Fails(f"subject.id {sub['id']!r} is not a claim id of {path}")
            c = found[0]
            if sub.get("claim_sha256") != claim_digest(c):  # bound to this claim's table, not a copy's
                raise Fails(f"subject.claim_sha256 is not the SHA-256 of claim {sub['id']!r} of {path} (its table "
                            "as canonical JSON): a certificate of another claim, or of none")
            designs = {d.get("id"): d for d in data.get("design", []) if isinstance(d, dict)}
            if "design" in c:  # the obligation reads the claim's [[design]] table itself
                c = {**c, "design": designs.get(c["design"])}
            self.claim, tables = c, {t.get("id"): t for t in data.get("scheme", []) if isinstance(t, dict)}
            names = [c[k] for k in ("scheme", "against") if isinstance(c.get(k), str)]
            for name in names + [w for w in c.get("witnesses", []) if isinstance(w, str)]:
                require((t := tables.get(name)) and isinstance(t.get("file"), str), "inputs",
                        f"the claim names scheme {name!r}, which the claims file lacks")
                sp = os.path.normpath(os.path.join(os.path.dirname(path), t["file"]))
                if sp in files:  # a witness the certificate does not use need not be an input
                    self.schemes.append(Scheme(files[sp], sp))
                elif name == c.get("scheme"):
                    raise Malformed("inputs", f"the claim's scheme {name!r} ({sp}) is not among the inputs")
            if isinstance(c.get("at"), dict):
                self.at = {k: constant(v, f"claim {sub['id']}: at.{k}") for k, v in c["at"].items()}
        elif sub["kind"] in ("analysis", "region", "regularity", "smoothness"):
            require(len(files) == 1 and not claims, "inputs",
                    f"a {sub['kind']} certificate names exactly one scheme file")
            (path, data), = files.items()
            S = Scheme(data, path)
            self.schemes, self.label = [S], S.name  # a region result's id also names its smoothness and L
            at = re.fullmatch(re.escape(S.name) + r" at ((?:\w+=-?[0-9]+(?:/[0-9]+)?(?:, )?)+)", sub["id"])
            if at and sub["kind"] != "region":  # a result at a point: "NAME at p=v, q=v"
                self.at = {k: num(v, "subject.id") for k, v in (x.split("=") for x in at.group(1).split(", "))}
                free = set(S.params) - set(self.at)
                if not set(self.at) <= set(S.params) or len(free) != (sub["kind"] == "smoothness"):
                    raise Fails("subject.id: the point must fix every parameter of the scheme"
                                + (" but one" if sub["kind"] == "smoothness" else ""))
            elif sub["id"] != S.name and not re.fullmatch(re.escape(S.name) + r"-C\d+-L\d+", sub["id"]):
                raise Fails(f"subject.id {sub['id']!r} is not the name of the scheme in {path}")


def step_family(s, key, kind):
    """(vars, numerators, denominator, shift) of the mask a step is about, or None for a step without one."""
    shift = integer(s["shift"], f"{key}.shift", -LIMIT, LIMIT) if "shift" in s else (0 if kind in SHIFTED else None)
    if kind in ("holder_interval", "criterion_on_interval"):  # a family in its one free parameter
        fam, fn, fd, pre = (s, "mask", "den", key) if kind == "criterion_on_interval" else (
            s["family"] if isinstance(s.get("family"), dict) else {}, "mask_numerators", "mask_denominator",
            f"{key}.family")
        nums = [as_mp(upoly(q, f"{pre}.{fn}[{j}]")) for j, q in enumerate(lst(fam.get(fn), f"{pre}.{fn}"))]
        return [fam.get("param", "p")], nums, as_mp(upoly(fam.get(fd), f"{pre}.{fd}")), None
    if "family" not in s and "mask" not in s:
        return None
    return (*coefficient_polys(s, key), shift)


def bind(obj, prob: Problem) -> list:
    """The failures of binding every step's mask to the problem: it must be the mask of a scheme file the
    claim names (at the claim's ``at``), or the reduced family of a reparametrisation step."""
    steps, out, reduced, fams = obj["steps"], [], {}, {}
    arities = {S.m for S in prob.schemes}
    for i, s in enumerate(steps):
        if s.get("kind") == "reparametrisation":
            reduced[i] = Scheme.of_family(*family(s["reduced"], f"steps[{i}].reduced"))
        fam = s.get("family") if s.get("kind") == "holder_interval" else None  # every object with an arity:
        nested = [s] + ([fam] if isinstance(fam, dict) else [])
        nested += [b for b in s.get("bounds", []) if isinstance(b, dict)]
        for side in ("first", "second"):
            if isinstance(s.get(side), dict):
                nested += [s[side]] + s[side].get("bounds", [])
        if arities and any("m" in x and x["m"] not in arities for x in nested):
            out.append(f"step {i} ({s.get('kind')}): its arity m is not the scheme's ({sorted(arities)})")
    for i, s in enumerate(steps):
        fam = fams[i] = step_family(s, f"steps[{i}]", s.get("kind"))
        if fam is None:
            continue
        why = mask_mismatch(prob, *fam, s.get("point"), f"steps[{i}]")
        # a family in one combination t of the parameters: a reparametrisation step's reduced family
        if why and None in [R.same_family(*fam[:3], None) for R in reduced.values()]:
            why = None
        if why:
            out.append(f"step {i} ({s.get('kind')}): its mask is not the problem's: {why}")
    return out + wedge_links(steps, fams, reduced)


def wedge_links(steps, fams: dict, reduced: dict) -> list:
    """The failures of linking every wedge to a criterion step whose interval contains its t-interval, on the
    reduced family (``reduced``, by step) of a reparametrisation with t = (y − y*)/(x − x*) at its apex."""
    def unit(k, c0, nv):  # the polynomial v_k − c0 in nv variables
        return mp_add({tuple(int(t == k) for t in range(nv)): Fraction(1)}, {(0,) * nv: Fraction(c0)}, -1)

    out = []
    for i, w in enumerate(steps):
        if w.get("kind") != "wedge":
            continue
        key = f"steps[{i}]"
        apex = [num(a, f"{key}.apex") for a in w["apex"]]
        (x0, y0), (lo, hi) = apex, [quad(e, f"{key}.t_interval") for e in w["t_interval"]]
        vs, ok = list(w["vars"]), False
        for j, c in enumerate(steps):
            if c.get("kind") != "criterion_on_interval":
                continue
            clo, chi = (quad(e, f"steps[{j}].interval") for e in c["interval"])
            if not (qcmp(clo, lo) <= 0 and qcmp(hi, chi) <= 0):
                continue
            for r, R in reduced.items():
                fv = variables(steps[r]["family"], f"steps[{r}].family")
                if sorted(fv) != sorted(vs):
                    continue
                P, Q = ratfunc(steps[r]["t"], f"steps[{r}].t", len(fv))
                ix, iy = fv.index(vs[0]), fv.index(vs[1])
                if mp_add(mp_mul(P, unit(ix, x0, len(fv))), mp_mul(Q, unit(iy, y0, len(fv))), -1):
                    continue
                if R.same_family(*fams[j][:3], None) is None:
                    ok = True
        if not ok:
            out.append(f"step {i} (wedge): its t-interval is not inside the interval of a criterion step on the "
                       "reduced family of a reparametrisation with t = (y - y*)/(x - x*) at its apex")
    return out


def mask_mismatch(prob: Problem, vs, nums, den, shift, point, key) -> str | None:
    """None when the family (vs, nums, den) is one of the problem's schemes, evaluated at the claim's ``at``
    where there is one (a family step's ``point`` must then be that point); else why not."""
    whys = []
    for S in prob.schemes:
        if prob.at is not None and vs and set(prob.at) < set(S.params) and sorted(vs) != sorted(S.params):
            try:  # the claim fixes some parameters (e.g. an example interval along one of them)
                S = S.restrict(prob.at)
            except Unreadable as exc:
                whys.append(exc.why)
                continue
        if vs or not S.params:
            why = S.same_family(vs, nums, den, shift)
            if why is None and point is not None and prob.at is not None:
                pt = {v: num(point[v], f"{key}.point.{v}") for v in prob.at}
                why = None if pt == prob.at else f"the point {point} is not at the claim's at"
        elif prob.at is None or set(prob.at) != set(S.params) or point is not None:
            why = "a numeric mask of a parametric scheme needs the claim's at point"
        else:
            at = S.at(prob.at)
            why = S.of_family([], [{(): c} for c in at[1]], {(): Fraction(1)}).same_family(
                vs, nums, den, None if shift is None else shift - at[0]) if at else "a pole at the claim's point"
        if why is None:
            return None
        whys.append(why)
    return "; ".join(whys) or "the claim names no scheme"


def verdict_problem(verdict: str, steps: list) -> str | None:
    """Why the steps' marks do not support the verdict, or None: a verdict other than undetermined needs a step;
    confirmed, holds and undetermined allow no refuting step (expect "fails", or a holder_interval witness "above":
    it proves "not C^n"); refuted, fails and corrected need one, corrected also a step with role "correction"."""
    if not steps and verdict != "undetermined":
        return "no step, and no obligation of the claim derived by the checker"
    fails = any(s.get("expect") == "fails" or s["kind"] == "holder_interval" and s.get("verdict") == "above"
                and s.get("role") == "witness" for s in steps)
    if verdict in ("confirmed", "holds", "undetermined") and fails:
        return "a step expects its statement to fail, which contradicts this verdict"
    if verdict in ("refuted", "fails", "corrected") and not fails:
        return "no step refutes the printed statement (expect = 'fails')"
    if verdict == "corrected" and not any(s.get("role") == "correction" for s in steps):
        return "no step has role 'correction'"
    return None


def check_certificate(obj, inputs_root: str | None = None, first_only: bool = True) -> list[str]:
    """The failures of a parsed certificate, each 'step I (KIND): reason' (empty: it holds); Malformed when it is
    not a certificate. With ``inputs_root``, every input must exist under it with the recorded SHA-256."""
    return verify(obj, inputs_root, first_only)[0]


def verify(obj, root: str | None = None, first_only: bool = True) -> tuple:
    """(failures, label, statement): the failures as in ``check_certificate``, the claim id (or scheme name) and
    the statement verified. Without ``root`` nothing is read and the steps are checked as stated (unbound)."""
    check_header(obj)
    reset_work()
    if root is None:
        return _verify_steps(obj, first_only, [], obj["subject"]["id"], UNBOUND, False)
    try:
        return _verify_steps(obj, first_only, *_bound(obj, root))
    except (TypeError, KeyError, IndexError, ValueError, AttributeError) as exc:
        raise Malformed("steps", f"unexpected data ({type(exc).__name__}: {exc})") from None


def _bound(obj, root) -> tuple:
    """(failures, label, statement, derived) of the problem read under ``root``: the subject and masks bound, the
    obligation derived or not (an unreadable claim field, Unreadable, is a Malformed: exit 2)."""
    try:
        prob = Problem(obj, root)
        failures = prob.changed or (bind(obj, prob) if obj["subject"]["kind"] != "fact" else [])
    except Fails as exc:
        return [f"subject: {exc}"], obj["subject"]["id"], UNBOUND, False
    try:
        return failures, prob.label, *obligation_statement(obj, prob)
    except NotDischarged as exc:
        return failures + [f"obligation: {exc}"], prob.label, UNBOUND, False


def _verify_steps(obj, first_only, failures, label, statement, derived):
    """Check every step (after the subject's failures so far): (failures, label, statement). Where the obligation
    is not ``derived`` from the claim, the steps' expect/role marks must support the verdict (verdict_problem)."""
    for i, step in enumerate(obj["steps"]):
        key = f"steps[{i}]"
        require(isinstance(step, dict) and isinstance(step.get("kind"), str) and step["kind"] in STEPS,
                f"{key}.kind", f"expected one of {sorted(STEPS)}")
        e, r = step.get("expect", "holds"), step.get("role", "proof")
        require(e in EXPECTS and r in ROLES, f"{key}.expect" if e not in EXPECTS else f"{key}.role",
                f"expected expect in {EXPECTS} and role in {ROLES}")
        require(e != "fails" or step["kind"] in NEGATABLE and r != "correction", f"{key}.expect",
                f"only {', '.join(NEGATABLE)} steps that are not corrections may expect 'fails'")
    if not derived and (problem := verdict_problem(obj["subject"]["verdict"], obj["steps"])):
        failures.append(f"verdict {obj['subject']['verdict']}: {problem}")
    for i, step in enumerate(obj["steps"]):
        if failures and first_only:
            break
        try:
            try:
                STEPS[step["kind"]]({k: v for k, v in step.items() if k not in ("expect", "role")}, f"steps[{i}]")
            except Refuted:
                if step.get("expect") != "fails":
                    raise
                continue
            if step.get("expect") == "fails":
                raise Fails("expected to fail (expect = 'fails'), but the statement holds")
        except (TypeError, KeyError, IndexError, ValueError) as exc:
            raise Malformed(f"steps[{i}]", f"unexpected data ({type(exc).__name__}: {exc})") from None
        except Fails as exc:
            failures.append(f"step {i} ({step['kind']}): {exc}")
        except (ArithmeticError, RecursionError, MemoryError) as exc:
            failures.append(f"step {i} ({step['kind']}): arithmetic error {type(exc).__name__}: {exc}")
    return failures, label, statement


def smoothness_statement(obj, prob: Problem) -> str:
    """What the holder_interval steps of a smoothness result prove, interval by interval."""
    steps = [st for st in obj["steps"] if st.get("kind") == "holder_interval"]
    if len(steps) != len(obj["steps"]) or not steps:
        raise NotDischarged("a smoothness result consists of holder_interval steps only")
    if len(n := {st.get("smoothness") for st in steps}) != 1:
        raise NotDischarged("the steps are about different orders of smoothness")
    (n,) = n
    param = steps[0]["family"].get("param", "p")
    fixed = "".join(f", {k} = {v}" for k, v in sorted((prob.at or {}).items()))
    pieces = {"below": [], "above": []}
    for st in steps:
        pieces.get(st.get("verdict"), []).append([num(st["lower"], "lower"), num(st["upper"], "upper")])
    said = []
    for side, what in (("below", f"C^{n} (the scheme converges to C^{n} limits)"), ("above", f"not C^{n}")):
        if pieces[side]:  # adjacent pieces of one side joined: the statement reads as intervals
            said.append(f"{what} for {param} in " + " u ".join(f"[{lo}, {hi}]" for lo, hi in join(pieces[side])))
    return f"{prob.schemes[0].name}{fixed}: " + "; ".join(said) + " (every step's family is the scheme file's)"


def obligation_statement(obj, prob: Problem) -> tuple:
    """(what a holding certificate proves about its problem, whether that is an obligation derived from a claim)."""
    sub = obj["subject"]
    if sub["kind"] in ("fact", "smoothness"):  # a fact's steps are not bound; a smoothness result's are its pieces
        return UNBOUND if sub["kind"] == "fact" else smoothness_statement(obj, prob), False
    if prob.claim is None:
        bounds = sorted({f"alpha {'<=' if b['kind'] == 'spectral_lower' else '>='} "
                         f"{b.get('alpha_upper', b.get('alpha_lower'))}" for b in obj["steps"]
                         if b.get("kind") in ALPHA_STEPS and ("alpha_upper" in b or "alpha_lower" in b)})
        said = f"; certified: {', '.join(bounds)} {STABILITY if any('<=' in x for x in bounds) else ''}".rstrip()
        return (f"{sub['kind']} of {sub['id']}: every step's mask is the scheme file's; the steps prove what "
                "each states (docs/certificates.md)" + (said if bounds else "")), False
    got = derive(prob.claim, prob.at, prob.schemes, obj["steps"], sub["verdict"]) \
        if prob.schemes or "scheme" not in prob.claim else None  # a kind naming no scheme is bound too
    if got is None:
        return (f"claim {prob.label} (kind {prob.claim.get('kind')}): every mask bound to the claims and scheme "
                f"files; the obligation of this kind is not bound yet: the verdict {sub['verdict']} rests on the "
                "steps' expect/role marks"), False
    if got[0] != sub["verdict"]:
        raise NotDischarged(f"the steps prove '{got[0]}' about the printed claim ({got[1]}), not the printed "
                            f"verdict '{sub['verdict']}'")
    return f"{got[0]}: {got[1]}", True


# ---- reading a certificate file ---------------------------------------------------------------------------

def _no_constant(x: str):
    raise Malformed("(number)", f"{x} is not a number (numbers are exact strings)")


def _json_int(x: str) -> int:
    """A JSON integer, its digits counted before conversion (no int() of an unbounded string)."""
    limit(len(x.lstrip("-")), MAX_DIGITS, "MAX_DIGITS", "(number)", "digits of an integer")
    return int(x)


def _unique_keys(pairs: list) -> dict:
    out: dict = {}
    for k, v in pairs:
        require(k not in out, k, "duplicate key (every key must appear once per object)")
        out[k] = v
    return out


def parse(text: str):
    """The certificate in ``text``: duplicate keys, integers above MAX_DIGITS digits, NaN/Infinity refused
    while parsing; floats, over-long arrays and nesting beyond MAX_DEPTH refused after (except under a key
    named 'display', which is ignored)."""
    limit(len(text.encode("utf-8")), MAX_BYTES, "MAX_BYTES", "(file)", "size in bytes")
    try:
        obj = json.loads(text, parse_float=lambda x: ("__float__", x), parse_int=_json_int,
                         parse_constant=_no_constant, object_pairs_hook=_unique_keys)
    except RecursionError:  # nesting beyond the reader's recursion, far beyond MAX_DEPTH
        raise Malformed("(file)", f"nesting depth exceeds the limit MAX_DEPTH = {MAX_DEPTH}") from None
    _scan(obj, "(top)", 0)
    return obj


def load(path: str):
    """Parse a certificate file (see ``parse``); a regular file of at most MAX_BYTES bytes."""
    require(os.path.isfile(path), "(file)", "not a regular file")  # a FIFO or device is refused before it is opened
    with open(path, "rb") as fh:
        data = fh.read(MAX_BYTES + 1)
    limit(len(data), MAX_BYTES, "MAX_BYTES", "(file)", "size in bytes")
    return parse(data.decode("utf-8"))


def _scan(x, key, depth):
    limit(depth, MAX_DEPTH, "MAX_DEPTH", key, "nesting depth")
    if isinstance(x, tuple):
        raise Malformed(key, f"a floating-point number {x[1]} (floats only under 'display')")
    if isinstance(x, dict):
        for k, v in x.items():
            if k != "display":
                _scan(v, f"{key}.{k}" if key != "(top)" else k, depth + 1)
    elif isinstance(x, list):
        limit(len(x), MAX_LIST, "MAX_LIST", key, "array length")
        for i, v in enumerate(x):
            _scan(v, f"{key}[{i}]", depth + 1)


def main(argv=None) -> int:
    """Check every certificate named; exit 0 all hold, 1 some step fails (the first failing certificate and
    step are named), 2 a file is not a certificate or an input is missing (one line on stderr)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    root, as_json, files = ".", False, []
    while argv:
        a = argv.pop(0)
        if a in ("--root", "--inputs") and argv:
            root = argv.pop(0)
        elif a == "--json":
            as_json = True
        elif a == "-h" or a.startswith("--"):  # a request for help or an unknown option: the usage only
            files, argv = [], []
        else:
            files.append(a)
    if not files:
        print("usage: python -m subcert.certify.check [--root DIR] [--json] CERT.cert.json ...", file=sys.stderr)
        return 2
    results = []
    for path in files:
        try:
            obj = load(path)
            failures, label, statement = verify(obj, root)
        except Malformed as exc:
            print(f"subcert: error: {path}: {exc}", file=sys.stderr)
            return 2
        except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
            why = f"{type(exc).__name__}: {exc}".splitlines()[0]
            print(f"subcert: error: {path}: key '(file)': not a certificate: unreadable or not JSON ({why})",
                  file=sys.stderr)
            return 2
        except Exception as exc:  # a checker bug must still not print a traceback
            print(f"subcert: error: {path}: internal error {type(exc).__name__}: {exc}".splitlines()[0],
                  file=sys.stderr)
            return 2
        results.append({"certificate": path, "claim": label, "verdict": obj["subject"]["verdict"], "ok": not failures,
                        "reason": failures[0] if failures else statement})
        if not as_json:
            print(f"{path}: FAILS: {failures[0]}" if failures else f"{path}: ok")
    if as_json:
        print(json.dumps(results, indent=1))
    return 0 if all(r["ok"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
