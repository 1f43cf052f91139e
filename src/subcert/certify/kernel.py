"""The checker's arithmetic and data validation: the one copy every rule of the trusted checker uses.

Standard library only, exact (``fractions.Fraction`` and integers: no float decides anything). Validators check
type, size and range before any arithmetic and raise ``Malformed``. Univariate polynomials are lists, lowest degree
first, without trailing zeros; multivariate ones {exponent tuple: coefficient} without zero coefficients.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from functools import reduce
from itertools import zip_longest

LIMIT = 100_000  # bound on shifts and offsets (plain integers, no arithmetic is sized by them)
# ---- resource limits (docs/certificates.md, "Limits"), each checked before the arithmetic it bounds: exceeding
# one makes the file malformed (exit 2), the message naming the limit.
MAX_BYTES = 1_000_000      # a certificate file
MAX_DEPTH = 40             # nesting of JSON arrays and objects
MAX_DIGITS = 1000          # decimal digits of a JSON integer, of a numerator, of a denominator
MAX_LIST = 20_000          # entries of one JSON array
MAX_DEGREE = 2000          # degree of a mask, of sigma_m^n, of an iterated symbol, of a polynomial
MAX_ROOT_DEGREE = 60       # degree of a polynomial whose real roots are counted (Sturm sequences)
MAX_TERMS = 1000           # terms of one multivariate polynomial; exponents are <= MAX_ROOT_DEGREE
MAX_DIM = 64               # dimension of the transition matrices
MAX_PRODUCT = 64           # length of a matrix product
MAX_CLASSES = 4096         # m^L and m^length: residue classes and products enumerated
MAX_SIGN_CHOICES = 20_000  # sign tests of one criterion step: 2^free plus fixed terms, over cells and residues
MAX_ROOT_WORK = 4 * 10**9   # Sturm sequences of one certificate: the sum of deg^3 * digits^2 (integer form)
MAX_WORK = 200_000         # estimated exact operations of one step (matrix products, divisions over Q[p])
MAX_MPOLY_WORK = 1_000_000  # multivariate products of one certificate: term pairs, weighted by coefficient size
MAX_MATRIX_DIGITS = 40     # digits of a numerator or denominator of the Hölder steps' difference mask
MAX_CHARPOLY_DIGITS = 2000  # N times the digits of an N x N matrix whose characteristic polynomial is formed
RELATIONS = ("<", "<=", "=", ">=", ">")


class Malformed(Exception):
    """The file is not a certificate: ``key`` names where (e.g. ``steps[2].mask[3]``)."""

    def __init__(self, key: str, why: str):
        super().__init__(f"key '{key}': {why}")


class Fails(Exception):
    """A step does not hold."""


class Refuted(Fails):
    """The step's own relation is false while all else it states holds (what expect = "fails" asks; NEGATABLE kinds)."""


def limit(value: int, cap: int, name: str, key: str, what: str) -> None:
    """Malformed unless value <= cap (the limit ``name`` of docs/certificates.md)."""
    if value > cap:
        raise Malformed(key, f"{what} {value} exceeds the limit {name} = {cap}")


# ---- validation: every accessor checks type, size and range, and raises Malformed -------------------------

_NUM = re.compile(r"-?[0-9]+(/[0-9]+)?\Z")


def num(x, key: str, digits: int = MAX_DIGITS, ints: bool = False) -> Fraction:
    """An exact rational string 'p' or 'p/q' (q != 0; with ``ints`` a JSON integer too), <= ``digits`` digits each."""
    if ints and isinstance(x, int) and not isinstance(x, bool):
        x = str(x)
    if isinstance(x, str) and len(x) > 2 * digits + 2:
        raise Malformed(key, f"a number of {len(x)} characters exceeds the limit MAX_DIGITS = {digits}")
    if not isinstance(x, str) or not _NUM.match(x) or "/" in x and not x.split("/")[1].strip("0"):
        raise Malformed(key, f"expected an exact rational string 'p' or 'p/q', got {x!r}")
    for part in x.lstrip("-").split("/"):
        limit(len(part), digits, "MAX_DIGITS", key, "digits")
    return Fraction(x)


def integer(x, key: str, lo: int = 0, hi: int = LIMIT) -> int:
    if isinstance(x, bool) or not isinstance(x, int) or not lo <= x <= hi:
        raise Malformed(key, f"expected an integer in [{lo}, {hi}], got {x!r}")
    return x


def lst(x, key: str, min_len: int = 0, max_len: int | None = None) -> list:
    if not isinstance(x, list) or len(x) < min_len or max_len is not None and len(x) > max_len:
        raise Malformed(key, f"expected a list of at least {min_len} entries"
                        + (f" and at most {max_len}" if max_len is not None else ""))
    return x


def field(d: dict, name: str, key: str):
    if name not in d:
        raise Malformed(f"{key}.{name}", "missing")
    return d[name]


def keys(d, key: str, required: tuple, optional: tuple = ()) -> None:
    """d is an object with every required key and no key outside required, optional and 'display'."""
    if not isinstance(d, dict):
        raise Malformed(key, "expected an object")
    for k in required:
        field(d, k, key)
    for k in d:
        if k not in required and k not in optional and k != "display":
            raise Malformed(f"{key}.{k}", "unknown key")


def join(ivs) -> list:
    """The closed intervals [lo, hi] of ivs, sorted and joined where they touch or overlap."""
    out: list = []
    for lo, hi in sorted((lo, hi) for lo, hi, *_ in ivs):
        if out and lo <= out[-1][1]:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi])
    return out


def upoly(x, key: str, max_degree: int = MAX_DEGREE, **kw) -> list[Fraction]:
    """A univariate polynomial: coefficient strings, lowest degree first (trailing zeros are dropped)."""
    x = lst(x, key)
    limit(len(x) - 1, max_degree, "MAX_DEGREE", key, "degree")
    return trim([num(c, f"{key}[{i}]", **kw) for i, c in enumerate(x)])


def mpoly(x, key: str, nvars: int) -> dict:
    """A multivariate polynomial: [[coeff, [e_1..e_nvars]], ...] -> {exponents: coefficient}."""
    out: dict = {}
    limit(len(lst(x, key)), MAX_TERMS, "MAX_TERMS", key, "number of terms")
    for i, t in enumerate(x):
        e = lst(pair(t, f"{key}[{i}]", "[coefficient, [exponents]]")[1], f"{key}[{i}][1]")
        if len(e) != nvars:
            raise Malformed(f"{key}[{i}][1]", f"expected {nvars} exponents")
        e = tuple(integer(v, f"{key}[{i}][1][{j}]", 0, LIMIT) for j, v in enumerate(e))
        limit(max(e, default=0), MAX_ROOT_DEGREE, "MAX_ROOT_DEGREE", f"{key}[{i}][1]", "exponent")
        out[e] = out.get(e, 0) + num(t[0], f"{key}[{i}][0]")
    return {e: c for e, c in out.items() if c}


def quad(x, key: str) -> tuple:
    """u + v·sqrt(r): a rational string, or {"u", "v", "r"} with r >= 0."""
    if isinstance(x, str):
        return (num(x, key), Fraction(0), Fraction(0))
    keys(x, key, ("u", "v", "r"))
    u, v, r = (num(x[k], f"{key}.{k}") for k in ("u", "v", "r"))
    if r < 0:
        raise Malformed(f"{key}.r", "the radicand must be >= 0")
    return (u, v, r)


def pair(x, key: str, what: str = "[lo, hi]") -> list:
    """A list of exactly two entries."""
    if not isinstance(x, list) or len(x) != 2:
        raise Malformed(key, f"expected {what}")
    return x


def relation(x, key: str) -> str:
    if x not in RELATIONS:
        raise Malformed(key, f"expected one of {RELATIONS}")
    return x


def holds(a, rel: str, b) -> bool:
    return {"<": a < b, "<=": a <= b, "=": a == b, ">=": a >= b, ">": a > b}[rel]


def variables(s, key) -> list:
    v = lst(field(s, "vars", key), f"{key}.vars")
    if not all(isinstance(x, str) for x in v) or len(set(v)) != len(v):
        raise Malformed(f"{key}.vars", "expected distinct variable names")
    return v


def family(x, key) -> tuple:
    """(vars, [N_0..N_s], D) with a_i = N_i/D, polynomials over vars; Fails if D is identically zero."""
    keys(x, key, ("vars", "numerators", "denominator"), ("note",))
    vs = variables(x, key)
    nums = [mpoly(p, f"{key}.numerators[{i}]", len(vs))
            for i, p in enumerate(lst(x["numerators"], f"{key}.numerators", 1))]
    return vs, nums, _denominator(x, key, len(vs))


def ratfunc(x, key, nv: int) -> tuple:
    """(N, D) for {"numerator", "denominator"}; Fails if D is identically zero."""
    keys(x, key, ("numerator", "denominator"))
    return mpoly(x["numerator"], f"{key}.numerator", nv), _denominator(x, key, nv)


def _denominator(x, key, nv: int) -> dict:
    d = mpoly(x["denominator"], f"{key}.denominator", nv)
    if not d:
        raise Fails(f"{key}: the denominator is identically zero")
    return d


def point(pt, key, vs) -> list:
    """The rational coordinates of {var: value} with exactly the variables vs, in their order."""
    keys(pt, key, tuple(vs))
    return [num(pt[v], f"{key}.{v}") for v in vs]


# ---- univariate polynomials over Q (lists, lowest degree first, no trailing zeros) -----------------------

def trim(p) -> list:
    """p (any iterable) as a list without trailing zeros (zero numbers, or zero polynomials in a list of them)."""
    p = list(p)
    while p and not p[-1]:
        p.pop()
    return p


def lstrip0(a: list) -> list:
    """a without its leading zeros (zero numbers, or zero polynomials in a list of them)."""
    return a[next((i for i, c in enumerate(a) if c), len(a)):]


def add(p, q):
    return trim([a + b for a, b in zip_longest(p, q, fillvalue=0)])


def scale(p, c):
    return trim([c * a for a in p])


def mul(p, q):
    if not p or not q:
        return []
    out = [0] * (len(p) + len(q) - 1)
    qs = [(j, b) for j, b in enumerate(q) if b]
    for i, a in enumerate(p):
        if a:
            for j, b in qs:
                out[i + j] += a * b
    return trim(out)


def power(p, e: int):
    return reduce(mul, [p] * e, [Fraction(1)])


def divmod_poly(p, q):
    """(quotient, remainder) of p by q != 0 (integers stay integers when q is monic)."""
    p, out = list(p), [Fraction(0)] * max(len(p) - len(q) + 1, 0)
    for i in range(len(p) - len(q), -1, -1):
        c = p[i + len(q) - 1] if q[-1] == 1 else Fraction(p[i + len(q) - 1]) / q[-1]
        out[i] = c
        if c:
            for j, b in enumerate(q):
                p[i + j] -= c * b
    return trim(out), trim(p[: len(q) - 1])


def gcd_poly(f, g) -> list:
    """A gcd of f and g: the last of their remainders, a primitive integer polynomial ([] when both are zero)."""
    return remainders(f, g)[-1]


def deriv(p):
    return trim([i * a for i, a in enumerate(p)][1:])


def evaluate(p, x):
    v = 0
    for a in reversed(p):
        v = v * x + a
    return v


def taylor(p, c) -> list:
    """p(c + h) as a polynomial in h."""
    out: list = []
    for a in reversed(p):
        out = add(mul(out, [c, Fraction(1)]), [a])
    return out


def tail(p, delta) -> Fraction:
    """Σ_{r≥1} |p_r| δ^r ≥ |p(h) − p(0)| for |h| ≤ δ."""
    return sum((abs(a) * delta**r for r, a in enumerate(p) if r), Fraction(0))


def sign(x) -> int:
    return (x > 0) - (x < 0)


# ---- multivariate polynomials over Q ----------------------------------------------------------------------

def mp_add(p: dict, q: dict, c=1) -> dict:
    """p + c·q."""
    out = dict(p)
    for e, a in q.items():
        out[e] = out.get(e, 0) + c * a
    return {e: x for e, x in out.items() if x}


_mp_work = [0]  # reset for every certificate (reset_work)


def _bits(p: dict) -> int:
    return max((c.numerator.bit_length() + c.denominator.bit_length() for c in p.values()), default=0)


def mp_mul(p: dict, q: dict) -> dict:
    """p q; its term pairs, weighted by coefficient size, are counted against MAX_MPOLY_WORK before the arithmetic."""
    if len(p) * len(q) > 1:
        _mp_work[0] += len(p) * len(q) * (1 + (_bits(p) + _bits(q)) // 2000)
        limit(_mp_work[0], MAX_MPOLY_WORK, "MAX_MPOLY_WORK", "(the certificate's polynomial products)",
              "weighted term pairs")
    out: dict = {}
    for e, a in p.items():
        for f, b in q.items():
            g = tuple(x + y for x, y in zip(e, f))
            out[g] = out.get(g, 0) + a * b
    return {e: c for e, c in out.items() if c}


def mp_sum_of_products(x, key: str, nv: int) -> dict:
    """Σ_i Π_j x[i][j] for a certificate's list of products of polynomials in nv variables (read by ``mpoly``)."""
    total: dict = {}
    for i, prod_ in enumerate(lst(x, key)):
        acc = {(0,) * nv: Fraction(1)}
        for j, p in enumerate(lst(prod_, f"{key}[{i}]")):
            acc = mp_mul(acc, mpoly(p, f"{key}[{i}][{j}]", nv))
        total = mp_add(total, acc)
    return total


def mp_scale(p: dict, c) -> dict:
    return {e: c * x for e, x in p.items() if c * x}


def mp_eval(p: dict, pt) -> Fraction:
    return sum((c * math.prod(x**k for x, k in zip(pt, e)) for e, c in p.items()), Fraction(0))


def univariate(p: dict, i: int) -> list:
    """p as a list in its variable i (p must not hold the others)."""
    return reduce(add, ([Fraction(0)] * e[i] + [c] for e, c in p.items()), [])


def as_mp(p: list) -> dict:
    """A univariate list as a multivariate polynomial in its one variable."""
    return {(i,): c for i, c in enumerate(p) if c}


# ---- numbers u + v·sqrt(r) and root counting (Sturm) -------------------------------------------------------

def qsign(u, v, r) -> int:
    """The sign of u + v·sqrt(r), r >= 0, exactly (by squaring)."""
    su, sv = sign(u), sign(v) if r else 0
    if sv == 0 or su == sv or su == 0:
        return su or sv
    d = u * u - v * v * r
    return su if d > 0 else (sv if d < 0 else 0)


def qmul(a: tuple, b: tuple, r) -> tuple:
    return (a[0] * b[0] + a[1] * b[1] * r, a[0] * b[1] + a[1] * b[0])


def qeval_sign(p, x: tuple) -> int:
    """The sign of p(x) for x = (u, v, r) = u + v·sqrt(r)."""
    u0, v0, r = x
    u, v = Fraction(0), Fraction(0)
    for a in reversed(p):
        u, v = u * u0 + v * v0 * r + a, u * v0 + v * u0
    return qsign(u, v, r)


def qmp_eval(p: dict, pt: list, r) -> tuple:
    """p at a point of Q(sqrt r)^k: (u, v) with p(pt) = u + v sqrt(r)."""
    tot = (Fraction(0), Fraction(0))
    for e, c in p.items():
        t = (c, Fraction(0))
        for x, k in zip(pt, e):
            for _ in range(k):
                t = qmul(t, x, r)
        tot = (tot[0] + t[0], tot[1] + t[1])
    return tot


def qcmp(a: tuple, b: tuple) -> int:
    """sign(a − b) for a = (u, v, r), b = (w, x, s); both irrational parts must use the same radicand."""
    (u, v, r), (w, x, s) = a, b
    v, x = (v if r else 0), (x if s else 0)
    if v and x and r != s:
        raise Fails("cannot compare two numbers with different radicands")
    return qsign(u - w, v - x, r if v else s)


def rational(x) -> tuple:
    return (x, Fraction(0), Fraction(0))


def integral(p: list) -> list:
    """The primitive integer polynomial that is a positive multiple of p (the same roots and signs)."""
    den = math.lcm(*(c.denominator for c in p))
    g = math.gcd(*(p := [int(c * den) for c in p]))
    return [c // g for c in p] if g > 1 else p


def prem(a: list, b: list) -> list:
    """A positive multiple of the remainder of a by b over Z (pseudo-division by |lc b|: the true signs)."""
    a, lb = list(a), b[-1]
    sb = 1 if lb > 0 else -1
    while a and len(a) >= len(b):
        c, shift = a[-1], len(a) - len(b)
        a = [x * abs(lb) for x in a]
        for j, bj in enumerate(b):
            a[shift + j] -= c * sb * bj
        a = trim(a)
    return a


def remainders(f, g, sgn: int = 1) -> list:
    """f, g and their remainders over Z up to a gcd, each a primitive positive multiple of the classical remainder
    times sgn (-1: Sturm's sequence)."""
    seq = [integral(trim(f)), integral(trim(g))]
    while seq[-1]:
        seq.append(integral([sgn * c for c in prem(seq[-2], seq[-1])]))
    return seq[:-1]


_sturm_cache: dict = {}
_root_work = [0]  # reset for every certificate (reset_work)


def reset_work() -> None:
    """Start a new certificate: its MAX_ROOT_WORK and MAX_MPOLY_WORK are counted from zero."""
    _root_work[0] = 0
    _mp_work[0] = 0
    _sturm_cache.clear()


def sturm(p):
    """The Sturm sequence of p's squarefree part, each term a positive primitive integer multiple of the classical."""
    limit(len(p) - 1, MAX_ROOT_DEGREE, "MAX_ROOT_DEGREE", "(a polynomial whose roots are counted)", "degree")
    key = tuple(p)
    if key not in _sturm_cache:
        digits = max(abs(c).bit_length() for c in integral(p)) * 0.302 + 1
        _root_work[0] += (len(p) - 1) ** 3 * digits**2  # the measured cost of the sequence (bench_checker)
        limit(int(_root_work[0]), MAX_ROOT_WORK, "MAX_ROOT_WORK", "(the certificate's root counting)",
              "work deg^3 * digits^2 summed over its Sturm sequences")
        g = divmod_poly(p, gcd_poly(p, deriv(p)))[0]  # p's squarefree part: its sequence ends with a constant
        _sturm_cache[key] = [[Fraction(c) for c in f] for f in remainders(g, deriv(g), -1)]
    return _sturm_cache[key]


def variations(seq, x: tuple) -> int:
    signs = [s for s in (qeval_sign(f, x) for f in seq) if s]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def roots_in(p, a: tuple, b: tuple) -> int:
    """The number of distinct real roots of p != 0 in the open interval (a, b), a < b (V(a) − V(b) counts (a, b])."""
    if len(p) <= 1:
        return 0
    seq = sturm(p)
    return variations(seq, a) - variations(seq, b) - (qeval_sign(seq[0], b) == 0)


def positive_on(p, a: tuple, b: tuple, sample: Fraction) -> bool:
    """p > 0 on the open interval (a, b) (sample lies in it): p(sample) > 0 and no root in (a, b)."""
    return evaluate(p, sample) > 0 and roots_in(p, a, b) == 0


def real_root_count(p) -> int:
    """The number of distinct real roots of p != 0 (Sturm between -oo and +oo)."""
    if len(p) <= 1:
        return 0
    seq = sturm(p)
    at = lambda inf: sum(1 for a, b in zip(seq, seq[1:])  # noqa: E731
                         if sign(a[-1]) * inf ** (len(a) - 1) != sign(b[-1]) * inf ** (len(b) - 1))
    return at(-1) - at(1)


# ---- multiplication and division by sigma_m = 1 + z + ... + z^(m-1) ------------------------------------------

def mul_sigma(p, m: int, n: int = 1, cap: float = math.inf) -> list | None:
    """σ_m^n · p by running sums (linear time per factor: no power of σ_m is ever formed), or None as soon as its
    length exceeds cap (then it cannot equal a polynomial that short)."""
    limit(n * (m - 1), MAX_DEGREE, "MAX_DEGREE", "n", "degree n(m-1) of sigma_m^n")
    for _ in range(n):
        out, run = [], Fraction(0)
        for k in range(len(p) + m - 1 if p else 0):
            run += (p[k] if k < len(p) else 0) - (p[k - m] if k >= m else 0)
            out.append(run)
        if len(p := trim(out)) > cap:
            return None
    return p


def div_sigma(a, m: int):
    """a / σ_m if σ_m divides a exactly, else None (linear time; the quotient is confirmed by mul_sigma)."""
    n = len(a) - m + 1
    if n <= 0:
        return [] if not a else None
    q, window = [Fraction(0)] * n, Fraction(0)  # window = q[i+1] + ... + q[i+m-1]
    for i in range(n - 1, -1, -1):
        q[i] = a[i + m - 1] - window
        window += q[i] - (q[i + m - 1] if i + m - 1 < n else 0)
    return q if mul_sigma(q, m) == a else None


def divide_sigma(A: list, m: int, n: int) -> list:
    """Σ_i A[i] z^i / σ_m^n, which must be exact (else Fails), for A[i] in Q, or in Q[p] (lists) or Q[vars] (dicts):
    those are divided power by power of p (monomial by monomial: σ_m is rational), within n·len·m <= MAX_WORK/10,
    and their zero polynomial fails (n >= 1)."""
    limit(n * (m - 1), MAX_DEGREE, "MAX_DEGREE", "n", "degree n(m-1) of sigma_m^n")
    if any(isinstance(c, (list, dict)) for c in A):
        limit(n * len(A) * m, MAX_WORK // 10, "MAX_WORK", "n", "division work n * length * m")
        dicts, A = any(isinstance(c, dict) for c in A), trim(A)
        if n and not A:
            raise Fails(f"sigma_{m}^{n} does not divide the mask")
        terms, out = [c if dicts else dict(enumerate(c)) for c in A], [{} for _ in range(len(A) - n * (m - 1))]
        for e in {e for t in terms for e, c in t.items() if c}:
            for i, c in enumerate(divide_sigma(trim(t.get(e, 0) for t in terms), m, n)):
                if c:
                    out[i][e] = c
        return out if dicts else [trim(r.get(j, 0) for j in range(max(r, default=-1) + 1)) for r in out]
    for _ in range(n):
        if (A := div_sigma(A, m)) is None:
            raise Fails(f"sigma_{m}^{n} does not divide the mask")
    return A


def difference_mask(a, m: int, k: int):
    """The coefficients of (m z/σ_m)^k a(z)/m (shift dropped), requiring σ_m^k || a exactly."""
    q = divide_sigma(a, m, k)
    if div_sigma(q, m) is not None:
        raise Fails(f"sigma_{m}^{k + 1} divides the mask: k is not the exact multiplicity")
    d = scale(q, Fraction(m) ** (k - 1))  # the transition matrices' entries, bounded before their products
    limit(_digits(d), MAX_MATRIX_DIGITS, "MAX_MATRIX_DIGITS", "mask",
          "digits (about) of a coefficient of the difference mask")
    return d


def _digits(xs) -> int:
    """About the decimal digits of the largest numerator or denominator of xs (bits · log10 2, plus one)."""
    bits = max((max(abs(x.numerator).bit_length(), x.denominator.bit_length()) for x in xs), default=0)
    return bits * 30103 // 100000 + 1


def iterated_degree(d: int, m: int, L: int, key: str) -> None:
    """The degree d (m^L - 1)/(m - 1) of Π_{l<L} a(z^(m^l)) for deg a = d is within MAX_DEGREE·(m^L)."""
    limit(m**L, MAX_CLASSES, "MAX_CLASSES", f"{key}.L", "m^L")
    limit(d * (m**L - 1) // (m - 1), MAX_DEGREE, "MAX_DEGREE", f"{key}.L", "degree of the iterated symbol")


def iterate(A: list, m: int, L: int, one, plus, times) -> list:
    """The coefficients of Π_{l<L} A(z^(m^l)) over a coefficient ring (plus, times; a falsy entry is zero)."""
    C = [one]
    for l in range(L):
        out = [type(one)()] * (len(C) + (len(A) - 1) * m**l)
        for i, c in enumerate(C):
            for j, d in enumerate(A):
                if c and d:
                    out[i + j * m**l] = plus(out[i + j * m**l], times(c, d))
        C = out
    return C


def transition(d: list, m: int, N: int) -> list:
    """(T_e)_{ij} = d_{m i − j + e} for 0 <= i, j < N, e = 0..m−1 (d_t = 0 outside 0..len(d)−1)."""
    at = lambda t: d[t] if 0 <= t < len(d) else Fraction(0)  # noqa: E731
    return [[[at(m * i - j + e) for j in range(N)] for i in range(N)] for e in range(m)]


# ---- exact matrices (lists of rows) -------------------------------------------------------------------------

def matmul(A, B):
    Bt = list(zip(*B))
    return [[sum((a * b for a, b in zip(row, col) if a and b), Fraction(0)) for col in Bt] for row in A]


def matvec(A, v):
    return [sum((a * x for a, x in zip(row, v) if a and x), Fraction(0)) for row in A]


def echelon(A) -> tuple:
    """(rank, det) of A by Gaussian elimination over Q (det only meaningful for a square A)."""
    A, r, det = [list(row) for row in A], 0, Fraction(1)
    for c in range(len(A[0]) if A else 0):
        piv = next((i for i in range(r, len(A)) if A[i][c]), None)
        if piv is None:
            det = Fraction(0)
            continue
        if piv != r:
            A[r], A[piv], det = A[piv], A[r], -det
        det *= A[r][c]
        for i in range(r + 1, len(A)):
            if A[i][c]:
                f = A[i][c] / A[r][c]
                A[i] = [x - f * y for x, y in zip(A[i], A[r])]
        r += 1
    return r, det


def char_at(A, t) -> Fraction:
    """det(t I − A), by elimination over Q; its pivots are ratios of minors, of about N times the digits of A's
    entries, which is bounded by MAX_CHARPOLY_DIGITS before the arithmetic."""
    limit(len(A) * _digits(x for row in A for x in row), MAX_CHARPOLY_DIGITS, "MAX_CHARPOLY_DIGITS",
          "(a characteristic polynomial)", "size N times the digits (about) of the matrix")
    return echelon([[(t if i == j else 0) - x for j, x in enumerate(row)] for i, row in enumerate(A)])[1]
