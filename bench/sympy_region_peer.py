"""Plain-SymPy peer of `subcert region proofs/he2025/scheme-normalised.toml --smoothness 0,1,2 --L 1 --at omega=3/1000`.

What a researcher would write with SymPy alone (no python-flint, no subcert) for the same three regions: the
scheme file read with tomllib and its symbol with ``parse_expr`` (``--builtin``: the same symbol as
bench/sympy_baseline.py types it in), omega = 3/1000 substituted, the numerator divided n times by
sigma_m(z) = 1 + z + ... + z^(m-1) (n = 1, 2, 3 for C^0, C^1, C^2), the L = 1 residue classes of the
coefficients of (1/m) a^(n)(z) = m^(n-1) z^(s+n) Q_n(z) / D(mu3), and the set

    { mu3 real : D(mu3) != 0 and max_r sum_j |c_(r,j)(mu3)| < 1 },   c_(r,j) = m^(n-1) q_(r,j)(mu3) / D(mu3),

as maximal open intervals with exact ends, by one of SymPy's own ways:

  --method split (default): the piecewise split. The real roots of D and of every q_(r,j), found by
      ``Poly.real_roots`` (exact CRootOf / Rational objects), cut the line into cells on which every sign is
      constant (read at a rational sample point). On a cell, class r is below 1 iff the polynomial
      G_r = s_D D - m^(n-1) sum_j s_j q_(r,j) is > 0; the real roots of the G_r in the cell cut it further,
      and each piece is decided at a rational point. Adjacent inside pieces are joined through their common
      point unless it is a pole or a root of a G_r (exact division by the point's minimal polynomial).
  --method inequality: ``solve_univariate_inequality(sum_j Abs(c_(r,j)) < 1)`` for each class, and the
      intersection of the m sets (the same regions; about two orders of magnitude slower).

Ordering the algebraic numbers (``sorted``, ``<``) is SymPy's own comparison (numerical evaluation to a
precision at which the sign is certain); equality of ends is never decided by it.

``--check FILE.json`` compares the regions with subcert's ``--json`` output exactly: every end on both sides is
reduced to (its minimal polynomial over Z, primitive with positive leading coefficient; its index among that
polynomial's real roots in increasing order). subcert's ends are read from their exact strings without any
evaluation (a rational ``p/q``, a closed form ``(a + k*sqrt(r))/d``, or ``root of P in [lo, hi]``): the
closed form (d x - a)^2 = k^2 r gives the polynomial, the sign of the radical the index (the larger root for
+); ``root of P in [lo, hi]`` counts P's real roots below lo (Sturm, exact). The peer's ends are CRootOf
objects, which carry both. The poles are compared the same way. Exit 0 iff every region and pole agrees.

    .venv/bin/python bench/sympy_region_peer.py [SCHEME.toml] [--at omega=3/1000] [--builtin]
        [--method split|inequality] [--check subcert-region.json] [--time]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time

import tomllib

import sympy as sp
from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sympy_baseline import _laurent_normal_form, six_ary_family  # noqa: E402  (plain SymPy helpers)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCHEME = os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml")
ORDERS = (1, 2, 3)  # n: C^(n-1) by ||(1/m S_n)^1|| < 1


# ---------------------------------------------------------------------------------------------- the classes

def read_symbol(path: str, at: dict[str, str]):
    """(a(z) with the --at values substituted, z, the free parameter as a real Symbol, the arity), read from
    a scheme file the way a SymPy user would: tomllib, and parse_expr on the symbol string (^ as power)."""
    with open(path, "rb") as fh:
        d = tomllib.load(fh)
    z = sp.Symbol("z")
    params = {p: sp.Symbol(p) for p in d.get("parameters", [])}
    free = [p for p in params if p not in at]
    if len(free) != 1 or set(at) - set(params):
        raise SystemExit(f"fix all parameters but one with --at (parameters: {', '.join(params)})")
    names = {**params, "z": z}
    tr = standard_transformations + (convert_xor,)
    if "symbol" in d:
        expr = parse_expr(d["symbol"], local_dict=names, transformations=tr)
    else:  # a [mask] table: the symbol sum_i a_i z^(first + i)
        first = int(d["mask"]["first"])
        expr = sum(parse_expr(str(c), local_dict=names, transformations=tr) * z ** (first + i)
                   for i, c in enumerate(d["mask"]["coefficients"]))
    mu = sp.Symbol(free[0], real=True)
    expr = expr.subs({**{params[k]: sp.Rational(v) for k, v in at.items()}, params[free[0]]: mu})
    return expr, z, mu, int(d["arity"])


def builtin_symbol(at: dict[str, str]):
    """The same family as bench/sympy_baseline.py types it in (--builtin), at omega = --at's value."""
    expr, z, (w, u), m = six_ary_family()
    mu = sp.Symbol("mu3", real=True)
    return expr.subs({w: sp.Rational(at["omega"]), u: mu}), z, mu, m


def residue_classes(expr, z, mu, m, orders=ORDERS):
    """(D, {n: [class_0, ..., class_(m-1)]}): each class the list of the Polys m^(n-1) q_(r,j) in mu, the
    coefficients of (1/m) a^(n)(z) times D(mu), grouped by their true Laurent index mod m."""
    s, N, D = _laurent_normal_form(expr, z)  # a(z) = z^s N(z) / D(mu), N in ZZ[mu][z]
    sigma = sp.Poly([1] * m, z, domain=N.domain)
    out = {}
    for n in orders:
        Qn, rem = sp.div(N, sigma ** n)
        if not rem.is_zero:
            raise SystemExit(f"sigma_{m}^{n} does not divide a(z)")
        scale = sp.Integer(m) ** (n - 1)
        classes = [[] for _ in range(m)]
        for i, c in enumerate(Qn.all_coeffs()[::-1]):  # ascending: coefficient of z^(s + n + i)
            if c != 0:
                classes[(s + n + i) % m].append(sp.Poly(scale * c.as_expr(), mu))
        out[n] = classes
    return sp.Poly(D, mu), out


# ---------------------------------------------------------------------------------------- the split method

def _key(r):
    """A hashable exact identity of a real algebraic number from SymPy: (primitive minimal polynomial's
    coefficients, index among its real roots)."""
    if r.is_Rational:
        return ((int(r.q), -int(r.p)), 0)
    return (_primitive(r.poly.all_coeffs()), int(r.index))


def _primitive(coeffs):
    coeffs = [int(c) for c in coeffs]
    g = 0
    for c in coeffs:
        g = sp.igcd(g, c)
    sign = -1 if coeffs[0] < 0 else 1
    return tuple(sign * c // g for c in coeffs)


def _roots(p: sp.Poly) -> list:
    return p.real_roots(radicals=False) if p.degree() > 0 else []


def _sample(a, b):
    """A rational strictly between a < b (either may be infinite)."""
    if a == -sp.oo and b == sp.oo:
        return sp.Integer(0)
    if a == -sp.oo:
        return sp.floor(b) - 1
    if b == sp.oo:
        return sp.ceiling(a) + 1
    if a.is_Rational and b.is_Rational:
        return (a + b) / 2
    for digits in (15, 30, 60):  # a decimal midpoint, checked to lie strictly between (SymPy's comparison)
        q = sp.Rational(str(((a + b) / 2).evalf(digits)))
        if a < q < b:
            return q
    raise AssertionError(f"no rational found between {a} and {b}")


def _vanishes(g: sp.Poly, r) -> bool:
    """g(r) == 0 exactly: a rational evaluation, or division by r's irreducible polynomial."""
    if g.is_zero:
        return True
    if r.is_Rational:
        return g.eval(r) == 0
    f = sp.Poly(r.poly.all_coeffs(), g.gen)
    return g.rem(f).is_zero


def region_split(mu, D: sp.Poly, classes) -> tuple[list, list]:
    """(intervals, poles): the region as maximal open intervals (a, b) of SymPy numbers (-oo / oo when
    unbounded), and the real poles, by the piecewise split at the real roots of D and of the coefficients."""
    crit = {}
    for p in {D, *(c for cl in classes for c in cl)}:  # each distinct polynomial once
        for r in _roots(p):
            crit.setdefault(_key(r), r)
    points = sorted(crit.values())
    poles = sorted({_key(r): r for r in _roots(D)}.values())
    pole_keys = {_key(r) for r in poles}
    bounds = [-sp.oo] + points + [sp.oo]
    pieces = []  # (a, b, inside, the class polynomials of the cell)
    for a, b in zip(bounds[:-1], bounds[1:]):
        q = _sample(a, b)
        sD = sp.sign(D.eval(q))
        G = [sD * D - sum((sp.sign(c.eval(q)) * c for c in cl), sp.Poly(0, mu)) for cl in classes]
        cuts = {}
        for g in G:
            for r in _roots(g):
                if (a == -sp.oo or a < r) and (b == sp.oo or r < b):
                    cuts.setdefault(_key(r), r)
        sub = [a] + sorted(cuts.values()) + [b]
        for x, y in zip(sub[:-1], sub[1:]):
            t = _sample(x, y)
            pieces.append((x, y, all(g.eval(t) > 0 for g in G), G))
    intervals, cur = [], None
    for x, y, inside, G in pieces:
        if not inside:
            if cur is not None:
                intervals.append(cur[:2])
                cur = None
            continue
        if cur is not None and _key(cur[1]) == _key(x) and _key(x) not in pole_keys \
                and not any(_vanishes(g, x) for g in cur[2] + G):
            cur = (cur[0], y, G)
            continue
        if cur is not None:
            intervals.append(cur[:2])
        cur = (x, y, G)
    if cur is not None:
        intervals.append(cur[:2])
    return intervals, poles


# ----------------------------------------------------------------------------------- the inequality method

def region_inequality(mu, D: sp.Poly, classes) -> tuple[list, list]:
    """The same by solve_univariate_inequality on each class's sum of Abs, and the intersection."""
    De = D.as_expr()
    sets = [sp.solve_univariate_inequality(sum(sp.Abs(c.as_expr() / De) for c in cl) < 1, mu, relational=False)
            for cl in classes]
    region = sp.Intersection(*sets)
    ivs = list(region.args) if isinstance(region, sp.Union) else [region]
    intervals = []
    for iv in ivs:
        if iv is sp.S.EmptySet:
            continue
        assert isinstance(iv, sp.Interval) and iv.left_open and iv.right_open, iv
        intervals.append((_as_root(iv.start, mu), _as_root(iv.end, mu)))
    return intervals, sorted({_key(r): r for r in _roots(D)}.values())


def _as_root(e, mu):
    """A radical end as the CRootOf of its minimal polynomial that it is (infinite ends unchanged)."""
    if e in (sp.oo, -sp.oo) or e.is_Rational:
        return e
    P = sp.Poly(sp.minimal_polynomial(e, mu), mu)
    roots = P.real_roots(radicals=False)
    hits = [r for r, ((lo, hi), _) in zip(roots, P.intervals()) if lo < e < hi]  # both in increasing order
    assert len(hits) == 1, e
    return hits[0]


# ---------------------------------------------------------------------------------------------- the output

def show(r) -> str:
    if r in (sp.oo, -sp.oo):
        return "+inf" if r == sp.oo else "-inf"
    exact = r if r.is_Rational else sp.CRootOf(r.poly.as_expr(), r.index, radicals=True)
    return f"{exact}  (≈ {sp.N(r, 12)})"


def subcert_key(s: str):
    """(primitive minimal polynomial, index) of one exact end string of `subcert region --json`, read without
    evaluating it."""
    s = s.strip()
    m = re.fullmatch(r"(-?\d+)(?:/(\d+))?", s)
    if m:
        p, q = int(m[1]), int(m[2] or 1)
        return _primitive([q, -p]), 0
    m = re.fullmatch(r"\(?(?:(-?\d+) ([+-]) )?(-)?(?:(\d+)\*)?sqrt\((\d+)\)\)?(?:/(\d+))?", s)
    if m and (s.startswith("(") == bool(m[6])):
        a = int(m[1] or 0)
        plus = (m[2] or "+") == "+" and not m[3]
        k, r, d = int(m[4] or 1), int(m[5]), int(m[6] or 1)
        P = _primitive([d * d, -2 * a * d, a * a - k * k * r])  # (d x - a)^2 = k^2 r
        return P, 1 if plus else 0
    m = re.fullmatch(r"root of (.+) in \[(-?\d+(?:/\d+)?), (-?\d+(?:/\d+)?)\]", s)
    if m:
        x = sp.Symbol("x")
        P = sp.Poly(_read_flint_poly(m[1]), x)
        lo = sp.Rational(m[2])
        below = P.count_roots(None, lo)  # exact (Sturm); lo is not a root
        return _primitive(P.all_coeffs()), int(below)
    raise ValueError(f"unreadable exact end {s!r}")


def _read_flint_poly(text: str) -> dict:
    """The integer coefficients {exponent: c} of a python-flint fmpz_poly string, e.g. '3*x^2 + (-5)*x + 1'."""
    coeffs = {}
    for term in text.split(" + "):
        m = re.fullmatch(r"(?:\(?(-?\d+)\)?)?(?:\*?(x)(?:\^(\d+))?)?", term)
        if not m or not (m[1] or m[2]):
            raise ValueError(f"unreadable polynomial {text!r}")
        c = int(m[1]) if m[1] else 1
        e = (int(m[3]) if m[3] else 1) if m[2] else 0
        coeffs[e] = coeffs.get(e, 0) + c
    return sum(c * sp.Symbol("x") ** e for e, c in coeffs.items())


def check(regions: dict, path: str) -> int:
    """Compare with subcert's --json output exactly; print one line per order; 0 iff all agree."""
    with open(path, encoding="utf-8") as fh:
        data = json.load(fh)
    data = data if isinstance(data, list) else [data]
    theirs = {d["smoothness"] + 1: d for d in data}
    bad = 0
    for n, (intervals, poles) in regions.items():
        d = theirs.get(n)
        if d is None or d["L"] != 1:
            print(f"C^{n - 1}: not in {path}")
            bad += 1
            continue
        mine = [tuple(None if e in (sp.oo, -sp.oo) else _key(e) for e in iv) for iv in intervals]
        sub = [tuple(None if iv[k] is None else subcert_key(iv[k]["exact"]) for k in ("lower", "upper"))
               for iv in d["intervals"]]
        mp = sorted(_key(p) for p in poles)
        sp_ = sorted(subcert_key(p["exact"]) for p in d["poles"])
        ok = mine == sub and mp == sp_
        bad += not ok
        print(f"C^{n - 1}: {len(mine)} interval(s), {len(mp)} pole(s): "
              + ("the same exact ends as subcert" if ok else f"DIFFERENT: peer {mine} {mp}, subcert {sub} {sp_}"))
    return 0 if bad == 0 else 1


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scheme", nargs="?", default=SCHEME, help="scheme file (default: the paper's, normalised)")
    ap.add_argument("--at", action="append", default=None, metavar="NAME=VALUE",
                    help="fix a parameter to an exact rational (default for the default scheme: omega=3/1000)")
    ap.add_argument("--builtin", action="store_true",
                    help="the symbol as bench/sympy_baseline.py types it in, instead of reading the scheme file")
    ap.add_argument("--smoothness", default="0,1,2", metavar="N,...", help="the orders C^N (default 0,1,2)")
    ap.add_argument("--method", choices=("split", "inequality"), default="split")
    ap.add_argument("--check", metavar="FILE.json", help="compare with `subcert region ... --json` output exactly")
    ap.add_argument("--time", action="store_true", help="print the CPU seconds of each step")
    args = ap.parse_args(argv)
    default_at = ["omega=3/1000"] if args.scheme == SCHEME else []
    at = dict(a.split("=", 1) for a in (default_at if args.at is None else args.at))
    t0 = time.process_time()
    expr, z, mu, m = builtin_symbol(at) if args.builtin else read_symbol(args.scheme, at)
    t1 = time.process_time()
    orders = tuple(int(k) + 1 for k in args.smoothness.split(","))
    D, classes = residue_classes(expr, z, mu, m, orders)
    if args.time:
        print(f"import sympy: {t0:.3f} CPU s (from the process start), symbol: {t1 - t0:.3f} CPU s, "
              f"divisions and classes: {time.process_time() - t1:.3f} CPU s")
    solve = region_split if args.method == "split" else region_inequality
    regions, blocks = {}, []
    for n in orders:
        t = time.process_time()
        intervals, poles = solve(mu, D, classes[n])
        regions[n] = (intervals, poles)
        lines = [f"C^{n - 1} by ||(1/m S_{n})^1||_inf < 1 (SymPy, {args.method}), for {mu} in:"]
        lines += [f"  ({show(a)},\n   {show(b)})" for a, b in intervals] or ["  (nowhere)"]
        if poles:
            lines.append("poles: " + ", ".join(show(p) for p in poles))
        if args.time:
            lines.append(f"[C^{n - 1} region: {time.process_time() - t:.3f} CPU s]")
        blocks.append("\n".join(lines))
    print("\n\n".join(blocks))
    return check(regions, args.check) if args.check else 0


if __name__ == "__main__":
    sys.exit(main())
