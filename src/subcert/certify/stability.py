"""Stable integer shifts of phi, the refinable function of a mask, decided exactly (standard library only).

The theorem it decides (Jia & Wang 1993, for every arity m) and why: docs/certificates.md, "Stable shifts". Both
kinds of zero it excludes are tested on b = a / sigma_m^k (k maximal), none being an m-th root of unity.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache, reduce
from itertools import chain, combinations
from math import gcd

from .kernel import (add, deriv, div_sigma, divmod_poly, evaluate, gcd_poly, lstrip0, mp_mul, qeval_sign, remainders,
                     scale, trim, univariate, variations)
from .problem import Unreadable

MAX_DEGREE, MAX_T_DEGREE = 64, 400  # degree in z of a mask; in t of a polynomial the interval test builds


@cache
def _cyclotomic(n: int) -> list:
    p = [-1] + [0] * (n - 1) + [1]
    for d in (d for d in range(1, n) if n % d == 0):
        p = divmod_poly(p, _cyclotomic(d))[0]
    return p


def _phi(n: int) -> int:
    """Euler's totient, by trial division."""
    out, k, p = n, n, 2
    while p * p <= k:
        if k % p == 0:
            out -= out // p
            while k % p == 0:
                k //= p
        p += 1
    return out - out // k if k > 1 else out


def _has_root(p, lo, hi) -> bool:
    """Whether p has a real root in [lo, hi] (the zero polynomial has), by Sturm's theorem."""
    if len(p := trim(p)) < 2 or not qeval_sign(p, lo) or not qeval_sign(p, hi):
        return len(p) != 1
    chain = remainders(p, deriv(p), -1)
    return variations(chain, lo) != variations(chain, hi)


def _res(f, g) -> Fraction:
    """Res(f, g) = lc(f)^deg g times the product of g over the roots of f (f nonconstant, both trimmed)."""
    if len(g) < 2:
        return Fraction(g[0] if g else 0) ** (len(f) - 1)
    if not (h := divmod_poly(f, g)[1]):
        return Fraction(0)
    return (-1) ** ((len(f) - 1) * (len(g) - 1)) * Fraction(g[-1]) ** (len(f) - len(h)) * _res(g, h)


def _sigma_free(a, m, k=-1) -> list:
    """a / sigma_m^k (k = -1: the largest k), a nonzero; sigma_m = 1 + z + ... + z^(m-1)."""
    while k and (q := div_sigma(a, m)) is not None:
        a, k = q, k - 1
    return a


def _circle_root(g) -> bool:
    """Whether g (rational) has a root of modulus 1: such a root is one of h = gcd(g, reversed g), palindromic
    once w = 1, -1 are excluded, h(w) = w^e H(w + 1/w), and then H has the root 2 cos(theta) in (-2, 2)."""
    if len(g := trim(g)) < 2 or not qeval_sign(g, (1, 0, 0)) or not qeval_sign(g, (-1, 0, 0)):
        return len(g) > 1
    h = gcd_poly(g, g[::-1])
    e = (len(h) - 1) // 2
    H, D = [h[e]], ([2], [0, 1])  # D_k(w + 1/w) = w^k + w^-k
    for k in range(1, e + 1):
        H = trim(x + h[e + k] * y for x, y in zip(H + [0] * len(D[1]), D[1] + [0] * len(H)))
        D = (D[1], [y - x for x, y in zip(D[0] + [0, 0], [0] + D[1])])
    return e > 0 and _has_root(H, (-2, 0, 0), (2, 0, 0))


def stable_shifts(mask: list, m: int) -> bool:
    """Whether the integer shifts of phi (of the rational ``mask`` of arity m; its power of z is irrelevant) are
    stable, exactly. ValueError beyond MAX_DEGREE, for an arity outside 2..64, or when a(1) != m."""
    a = lstrip0(trim(Fraction(c) for c in mask))
    if not a or len(a) > MAX_DEGREE + 1 or not 2 <= m <= 64 or sum(a) != m:
        raise ValueError(f"expected a mask of degree <= {MAX_DEGREE}, an arity 2..64 and a(1) = m")
    b, g = _sigma_free(a, m), []
    for r in range(m):  # (z^m - w) divides b iff every polyphase component b[r::m] vanishes at w
        g = gcd_poly(g, b[r::m])
    d = len(b) - 1  # (ii) for rational b: a zero at one primitive N-th root is one at all, Phi_N | b
    return not _circle_root(g) and not any(
        gcd(n, m) == 1 and _phi(n * m) <= d and all(not divmod_poly(b, _cyclotomic(n * e))[1] for e in range(2, m + 1)
                                                     if m % e == 0) for n in range(2, 2 * d * d + 3))


def _interpolate(xs, ys) -> list:
    """The polynomial of degree < len(xs) with the value ys[i] at xs[i] (Newton's divided differences)."""
    c, p = [Fraction(y) for y in ys], []
    for j in range(1, len(c)):
        for i in range(len(c) - 1, j - 1, -1):
            c[i] = (c[i] - c[i - 1]) / (xs[i] - xs[i - j])
    for i in range(len(c) - 1, -1, -1):
        p = [0] + p
        for k in range(len(p) - 1):
            p[k] -= xs[i] * p[k + 1]
        p[0] += c[i]
    return trim(p)


def _at(nums, ts) -> list:
    return [[evaluate(q, t) for q in nums] for t in ts]


def _pair_resultant(f, g) -> list:
    """Res_w(f, g) in t (f, g: lists in w of t-polynomials), interpolated where no leading coefficient vanishes."""
    deg = (max(map(len, f)) - 1) * (len(g) - 1) + (max(map(len, g)) - 1) * (len(f) - 1)
    if deg > MAX_T_DEGREE:
        raise ValueError(f"a resultant of degree > {MAX_T_DEGREE} in t")
    ts = [t for t in range(deg + 2 * max(map(len, f + g)) + 1) if evaluate(f[-1], t) and evaluate(g[-1], t)]
    return _interpolate(ts[:deg + 1], [_res(F, G) if len(F) > 1 else F[0] ** (len(G) - 1)
                                       for F, G in zip(_at(f, ts[:deg + 1]), _at(g, ts[:deg + 1]))])


def stable_on(nums: list, den: list, m: int, lo: tuple, hi: tuple) -> bool:
    """True only when at every real t in [lo, hi] ((u, v, r) ends: u + v sqrt(r)) the mask a_i = nums[i](t) / den(t)
    (rational coefficient lists in t) has den(t) != 0, a(1) = m and stable shifts. False: not proved (an unstable
    t, or inconclusive: the sufficient test asks resultants in t to have no root in [lo, hi]). ValueError beyond
    the caps, before the arithmetic."""
    nums, den = trim([trim(map(Fraction, q)) for q in nums]), trim(map(Fraction, den))
    dt = max(map(len, nums + [den])) - 1
    if len(nums) > MAX_DEGREE + 1 or dt > MAX_T_DEGREE // 8 or not 2 <= m <= 64:
        raise ValueError(f"a family of degree > {MAX_DEGREE} in z or > {MAX_T_DEGREE // 8} in t, or arity > 64")
    if not den or _has_root(den, lo, hi) or reduce(add, nums, scale(den, -m)):  # a(1) != m somewhere
        return False
    ts = [t for t in range(2 * dt + 2) if evaluate(den, t)][:dt + 1]
    A = [trim(a) for a in _at(nums, ts)]  # a(1) = m den(t) != 0 there: no sample is the zero mask
    k = min(len(a) - len(_sigma_free(a, m)) for a in A) // (m - 1)  # sigma^k | a at dt + 1 points: at all t
    A = [_sigma_free(a, m, k) for a in A]
    B = trim([_interpolate(ts, [a[j] if j < len(a) else 0 for a in A]) for j in range(len(nums) - k * (m - 1))])
    db, P = len(B) - 1, (len(B) - 1) // (m - 1)  # a cycle of period p needs (m - 1) p zeros of b
    if m ** P > 4 * MAX_T_DEGREE ** 2:  # then phi(m (m^P - 1)) > MAX_T_DEGREE
        raise ValueError(f"a norm polynomial of degree > {MAX_T_DEGREE} in t")
    Ms = set()  # n m for the cycles of x/n whose zeros x_j + r/m, with their conjugates (b is real), are <= db
    for n in {n for p in range(1, P + 1) for n in range(2, m ** p) if (m ** p - 1) % n == 0}:
        for x in (x for x in range(1, n) if gcd(x, n) == 1):
            cyc = {x * m ** j % n for j in range(P + 1)}
            if len({s * (c * m + r * n) % (n * m) for c in cyc for r in range(1, m) for s in (1, -1)}) <= db:
                Ms.add(n * m)
    if any(_phi(M) * dt > MAX_T_DEGREE for M in Ms):
        raise ValueError(f"a norm polynomial of degree > {MAX_T_DEGREE} in t")
    comps = [lstrip0(c) for c in (trim(B[r::m]) for r in range(m)) if c]
    # (i): a component without a zero, or a pair of components, or one and its reverse (on the circle conj(w) =
    # 1/w), without a common root; (ii): the product of b over the primitive M-th roots of unity
    long = [c for c in comps if len(c) > 1]
    tests = (c[0] if len(c) == 1 else _pair_resultant(c, c[::-1]) for c in comps)
    return (db < m or any(not _has_root(p, lo, hi) for p in chain(
        tests, (_pair_resultant(f, g) for f, g in combinations(long, 2))))) and \
        not any(_has_root(_interpolate(range(_phi(M) * dt + 1), [_res(_cyclotomic(M), trim(b)) for b in
                                                                 _at(B, range(_phi(M) * dt + 1))]), lo, hi) for M in Ms)


def scheme_stable(S, at: dict | None, piece: tuple | None = None) -> bool:
    """Whether the checker proves the shifts stable for the scheme S (a problem.Scheme): at ``at`` (every parameter
    fixed), or with ``piece`` = (lo, hi) at every value in [lo, hi] of the one parameter ``at`` leaves free.
    False where not proved, and beyond the caps."""
    try:
        if piece is None:
            got = None if set(S.params) - set(at or {}) else S.at(at or {})
            return got is not None and stable_shifts(got[1], S.m)
        S = S.restrict(at) if at else S
        if len(S.params) != 1:
            return False
        dens = list({tuple(sorted(d.items())): d for _, d in S.coeffs}.values())
        nums = [reduce(mp_mul, (e for e in dens if e != d), dict(n)) for n, d in S.coeffs]
        den = reduce(mp_mul, dens, {(0,): Fraction(1)})
        return stable_on([univariate(p, 0) for p in nums], univariate(den, 0), S.m, *piece)
    except (ValueError, ArithmeticError, Unreadable):
        return False
