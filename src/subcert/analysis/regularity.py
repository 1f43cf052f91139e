"""Certified Hölder regularity: rigorous bounds on the joint spectral radius of the difference scheme.

Conventions (these are what the certificate means; an independent checker needs only ``fractions``)
-----------------------------------------------------------------------------------------------------
* Mask and symbol. An m-ary mask a = (a_i), symbol a(z) = Σ a_i z^i. The index of the first coefficient
  (the shift) changes nothing below; the certificate lists the mask from its first nonzero coefficient.
* k is the exact multiplicity of σ_m(z) = 1 + z + … + z^(m−1) in a(z) (exact division in Q[z]).
* Difference mask. d(z) = (m z / σ_m(z))^k a(z) / m with the power of z removed, i.e.
  d(z) = m^(k−1) · a(z) / σ_m(z)^k, written d_0 + d_1 z + … + d_s z^s with d_0 ≠ 0 and d_s ≠ 0
  (a(z) taken as a polynomial from its first nonzero coefficient). d is the mask of (1/m) S_k.
* Transition matrices. N = max(1, ceil(s / (m − 1))) and, for e = 0..m−1,
  (T_e)_{ij} = d_{m i − j + e}  (0 ≤ i, j < N; d_t = 0 outside 0..s).
  The word [e_1, …, e_ℓ] denotes the product T_{e_1} T_{e_2} ⋯ T_{e_ℓ}.
  With this index range every product of length L has as entries coefficients of the iterated symbol
  c(z) = Π_{l<L} d(z^(m^l)), and (the test suite checks it)
      max_{|w| = L} ‖T_w‖_1 = ‖((1/m) S_k)^L‖∞ = max_r Σ_j |c_{r + m^L j}|,
  ‖·‖_1 the maximum column sum. Hence ρ := JSR{T_e} = lim_L ‖((1/m) S_k)^L‖∞^(1/L) on the whole of R^N:
  no restriction to an invariant subspace is needed for this ρ.
* Hölder exponent (DESIGN.md): α = k − 1 − log_m ρ. The engine proves ρ_lo ≤ ρ ≤ ρ_hi and hence
  α_lo ≤ α ≤ α_hi with α_lo, α_hi rational.
* k = 0, or a(1) ≠ m: the scheme does not converge (no sum rules); no exponent is reported
  (``convergent`` False, ``lower``/``upper`` None, the float values −inf) and C^0 is refuted.

What the certificate proves, and how a checker re-verifies it (all exact rationals, strings "p/q")
----------------------------------------------------------------------------------------------------
* ``difference_mask``: recompute d from ``mask`` by exact division by σ_m^k (the division by σ_m^(k+1)
  must leave a nonzero remainder), then T_e from d.
* ``lower`` (ρ ≥ ρ_lo): the word w of length ℓ = ``power``; kind "real": with p(x) = det(x I − T_w),
  p(x0) · p(x1) ≤ 0 and x0, x1 of one sign with min(|x0|, |x1|) ≥ ρ_lo^ℓ. Then p has a real root x in
  [x0, x1], an eigenvalue of T_w, so ρ ≥ ρ(T_w)^(1/ℓ) ≥ |x|^(1/ℓ) ≥ ρ_lo. Kind "complex": the same with
  p(x) = det(x I − C_2(T_w)), C_2 the second compound (2×2 minors, rows and columns indexed by pairs
  i < j in lexicographic order) and min(|x0|, |x1|) ≥ ρ_lo^(2ℓ): the eigenvalues of C_2(T_w) are the
  products λ_i λ_j (i < j), so ρ(T_w)^2 ≥ |x|. Kind "arb" (rare: a dominant real root of even
  multiplicity): only the arb enclosure, not re-checkable without ball arithmetic.
* ``upper`` kind "polytope" (ρ ≤ ρ_hi, Guglielmi–Protasov invariant polytope): vertices v_1..v_n ∈ Q^N,
  P = absconv{±v_k}. ``basis`` lists N vertex indices and ``beta`` an N×N matrix with
  e_i = Σ_k beta[i][k] v_{basis[k]} exactly (so P spans R^N and contains the cross-polytope of radius
  ε = 1/B, B = max_i Σ_k |beta[i][k]|). ``combinations`` has one entry [e, j, [[k, c_k], …]] (sparse)
  for every e and every vertex j; with r = T_e v_j − ρ_hi Σ c_k v_k (computed exactly) the checker
  requires   ρ_hi · Σ_k |c_k| + B · ‖r‖_1 ≤ ρ_hi.
  Proof: for the Minkowski norm of P, ‖r‖_P ≤ Σ_i |r_i| ‖e_i‖_P ≤ B ‖r‖_1, so
  ‖T_e v_j‖_P ≤ ρ_hi Σ|c_k| + B ‖r‖_1 ≤ ρ_hi for every vertex; by convexity ‖T_e x‖_P ≤ ρ_hi ‖x‖_P
  for every x, so every product of length L has induced norm ≤ ρ_hi^L and ρ ≤ ρ_hi.
  (The engine usually makes r = 0 by solving for c exactly.)
* ``upper`` kind "norms": ‖((1/m) S_k)^L‖∞ = ``norm`` (recomputed from the iterated symbol of d) and
  ``norm`` ≤ ρ_hi^L; then ρ ≤ ‖·‖^(1/L) ≤ ρ_hi.
* ``holder``: α_lo = a/b with ρ_hi^b ≤ m^((k−1)b − a) and α_hi = a'/b' with ρ_lo^b' ≥ m^((k−1)b' − a'),
  both checked as integer inequalities (move negative powers to the other side).

Floats (numpy) only propose: the spectrum-maximising product, eigenvectors, which points are vertices
and which vertices to combine. Every bound above is decided exactly (fmpq_mat, fmpq_poly) or, for the
root enclosures, by FLINT's arb; a wrong proposal can only make a bound weaker or the search fail.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
from flint import arb, ctx, fmpq, fmpq_mat, fmpq_poly, fmpz

from ..errors import InputError

__all__ = [
    "HolderResult",
    "GridBest",
    "holder_exponent",
    "holder_curve",
    "best_on_grid",
    "difference_mask",
    "transition_matrices",
    "subdivision_norm",
]

Progress = Callable[[int, int], None]

SCAN_LIMIT = 400_000  # most products of one length the float scan evaluates (times N^2 floats)
MAX_VERTICES = 400  # vertex budget of one invariant-polytope attempt
NORM_TERMS = 300_000  # most coefficients of an iterated symbol in the norm fallback
MAX_POLYGON = 16  # most starting points of one complex dominant eigenvector (a polygon of its plane)
MARGINS = (1, 30, 1000, 30_000, 10**6)  # relative margins of ρ_hi over the s.m.p. rate, in units of the ρ budget


# ------------------------------------------------------------------------------------------------
# small exact helpers
# ------------------------------------------------------------------------------------------------
def _q(x) -> fmpq:
    if isinstance(x, fmpq):
        return x
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    if isinstance(x, (int, fmpz)):
        return fmpq(x)
    raise InputError(f"mask coefficients must be exact rationals, got {x!r}")


def _F(x) -> Fraction:
    x = _q(x)
    return Fraction(int(x.p), int(x.q))


def _s(x) -> str:
    """The exact rational as "p/q" (or "p")."""
    x = _F(x)
    return str(x)


def _floor(x: Fraction) -> int:
    return x.numerator // x.denominator


def simplest_between(lo: Fraction, hi: Fraction) -> Fraction:
    """The rational with the least denominator in the closed interval [lo, hi] (lo ≤ hi), exactly."""
    if lo > hi:
        raise ValueError("empty interval")
    if lo <= 0 <= hi:
        return Fraction(0)
    if hi < 0:
        return -simplest_between(-hi, -lo)
    f = _floor(lo)
    if f == lo or f + 1 <= hi:
        return Fraction(f) if f == lo else Fraction(f + 1)
    return f + 1 / simplest_between(1 / (hi - f), 1 / (lo - f))


def _arb_to_bounds(x: arb) -> tuple[Fraction, Fraction]:
    """Exact rational endpoints [lo, hi] of the ball x (lo ≤ x ≤ hi for the value enclosed)."""
    out = []
    for e in (x.lower(), x.upper()):
        man, exp = e.man_exp()
        man, exp = int(man), int(exp)
        out.append(Fraction(man) * (Fraction(2) ** exp))
    return out[0], out[1]


def _arb_of(q: Fraction) -> arb:
    return arb(fmpq(q.numerator, q.denominator))


def _pow_le(base: Fraction, n: int, m: int, t: int) -> bool:
    """base^n ≤ m^t exactly (base > 0, n ≥ 0, t any integer), by integer arithmetic."""
    p, q = base.numerator, base.denominator
    if t >= 0:
        return p**n <= q**n * m**t
    return p**n * m ** (-t) <= q**n


def _pow_ge(base: Fraction, n: int, m: int, t: int) -> bool:
    """base^n ≥ m^t exactly (base > 0)."""
    p, q = base.numerator, base.denominator
    if t >= 0:
        return p**n >= q**n * m**t
    return p**n * m ** (-t) >= q**n


# ------------------------------------------------------------------------------------------------
# input, difference mask, transition matrices, norms
# ------------------------------------------------------------------------------------------------
def _mask_input(obj) -> tuple[list[fmpq], int, str]:
    """(coefficients from the first nonzero one, arity, label) of a Scheme or of (coefficients, m)."""
    from ..scheme.model import Scheme

    if isinstance(obj, Scheme):
        if obj.params:
            raise InputError(
                "the Hölder exponent needs every parameter fixed; unset: " + ", ".join(obj.params)
                + " (use Scheme.at)",
                file=obj.path,
            )
        coeffs = [c.constant_value() for c in obj.mask()]
        m, label = obj.arity, obj.name
    else:
        try:
            coeffs, m = obj
        except (TypeError, ValueError):
            raise InputError("expected a Scheme or a pair (mask coefficients, arity)") from None
        coeffs = [_q(c) for c in coeffs]
        label = "mask"
    if not isinstance(m, int) or m < 2:
        raise InputError(f"the arity must be an integer >= 2, got {m!r}")
    while coeffs and coeffs[0] == 0:
        coeffs = coeffs[1:]
    while coeffs and coeffs[-1] == 0:
        coeffs = coeffs[:-1]
    if not coeffs:
        raise InputError("the mask is zero")
    return coeffs, m, label


def difference_mask(coeffs: Sequence, m: int) -> tuple[int, list[fmpq]]:
    """(k, d): k the exact multiplicity of σ_m in a(z) = Σ coeffs[i] z^i, and d_0..d_s the coefficients of
    m^(k−1) a(z)/σ_m(z)^k without its power of z (the mask of (1/m) S_k). Exact."""
    a = fmpq_poly([_q(c) for c in coeffs])
    if a.is_zero():
        raise InputError("the mask is zero")
    sigma = fmpq_poly([1] * m)
    k = 0
    while True:
        q, r = divmod(a, sigma)
        if not r.is_zero():
            break
        a, k = q, k + 1
    d = [c * fmpq(m) ** k / m for c in a.coeffs()]
    while d and d[0] == 0:
        d = d[1:]
    return k, d


def transition_matrices(d: Sequence, m: int) -> list[fmpq_mat]:
    """[T_0, …, T_{m−1}], (T_e)_{ij} = d_{m i − j + e} for 0 ≤ i, j < N = max(1, ceil(s/(m−1)))."""
    d = [_q(x) for x in d]
    s = len(d) - 1
    N = max(1, -(-s // (m - 1)))
    zero = fmpq(0)

    def dd(t):
        return d[t] if 0 <= t <= s else zero

    return [fmpq_mat(N, N, [dd(m * i - j + e) for i in range(N) for j in range(N)]) for e in range(m)]


def subdivision_norm(d: Sequence, m: int, L: int) -> fmpq:
    """‖((1/m) S)^L‖∞ exactly for the m-ary scheme S/m with mask d: max over residues r mod m^L of
    Σ_j |c_{r + m^L j}|, c the coefficients of Π_{l<L} d(z^(m^l))."""
    d = [_q(x) for x in d]
    c = fmpq_poly(d)
    for l in range(1, L):
        step = m**l
        inflated = [fmpq(0)] * (step * (len(d) - 1) + 1)
        for i, x in enumerate(d):
            inflated[step * i] = x
        c = c * fmpq_poly(inflated)
    M = m**L
    sums = [fmpq(0)] * M
    for i, x in enumerate(c.coeffs()):
        if x != 0:
            sums[i % M] += abs(x)
    return max(sums)


def _product(T: list[fmpq_mat], word: Sequence[int]) -> fmpq_mat:
    P = T[word[0]]
    for e in word[1:]:
        P = P * T[e]
    return P


def _compound2(P: fmpq_mat) -> fmpq_mat:
    """The second compound matrix: 2×2 minors, pairs i < j in lexicographic order."""
    N = P.nrows()
    pairs = [(i, j) for i in range(N) for j in range(i + 1, N)]
    ent = []
    for (i1, i2) in pairs:
        for (j1, j2) in pairs:
            ent.append(P[i1, j1] * P[i2, j2] - P[i1, j2] * P[i2, j1])
    return fmpq_mat(len(pairs), len(pairs), ent)


def _to_float(M: fmpq_mat) -> np.ndarray:
    N = M.nrows()
    return np.array([float(_F(x)) for x in M.entries()], dtype=float).reshape(N, M.ncols())


def _primitive_root(word: tuple[int, ...]) -> tuple[int, ...]:
    """The least rotation of the primitive root of ``word`` (w = u^p, canonical up to rotation)."""
    n = len(word)
    for p in range(1, n + 1):
        if n % p == 0 and word[:p] * (n // p) == word:
            u = word[:p]
            break
    return min(u[i:] + u[:i] for i in range(len(u)))


# ------------------------------------------------------------------------------------------------
# the result types
# ------------------------------------------------------------------------------------------------
def _fs(x):
    return None if x is None else str(x)


@dataclass
class HolderResult:
    """Certified bounds lower ≤ α ≤ upper of the Hölder exponent α = k − 1 − log_m ρ.

    ``lower``/``upper`` are exact rationals proven by ``certificate`` (``upper`` None: no upper bound,
    i.e. no product with nonzero spectral radius was found). ``exact`` is a closed form when
    ρ_lo = ρ_hi (α itself is then known exactly). ``rho_lower`` ≤ ρ ≤ ``rho_upper``.
    ``smoothness_proved`` = the largest integer n ≥ 0 with n < lower (C^n proved), else −1;
    ``smoothness_refuted`` = the least integer n with upper < n (C^n impossible), None if unknown.
    ``partial`` says a budget ran out before the requested tolerance was met (``reason`` says which).
    """

    lower: Fraction | None
    upper: Fraction | None
    lower_float: float
    upper_float: float
    exact: str | None
    k: int
    m: int
    rho_lower: Fraction | None
    rho_upper: Fraction | None
    method: str
    product: list[int]
    smoothness_proved: int
    smoothness_refuted: int | None
    convergent: bool = True
    partial: bool = False
    reason: str | None = None
    label: str = ""
    seconds: float = 0.0
    certificate: dict = field(default_factory=dict)

    @property
    def width(self) -> float | None:
        if self.lower is None or self.upper is None:
            return None
        return float(self.upper - self.lower)

    def as_dict(self) -> dict:
        """JSON-ready: rationals as strings "p/q", floats as floats (−inf as the string "-inf")."""

        def fl(x):
            return x if math.isfinite(x) else str(x)

        return {
            "label": self.label,
            "m": self.m,
            "k": self.k,
            "convergent": self.convergent,
            "lower": _fs(self.lower),
            "upper": _fs(self.upper),
            "lower_float": fl(self.lower_float),
            "upper_float": fl(self.upper_float),
            "exact": self.exact,
            "rho_lower": _fs(self.rho_lower),
            "rho_upper": _fs(self.rho_upper),
            "method": self.method,
            "product": list(self.product),
            "smoothness_proved": self.smoothness_proved,
            "smoothness_refuted": self.smoothness_refuted,
            "partial": self.partial,
            "reason": self.reason,
            "seconds": round(self.seconds, 3),
            "certificate": self.certificate,
        }

    def __str__(self):
        if not self.convergent:
            return f"not convergent: {self.reason}"
        up = "inf" if self.upper is None else f"{self.upper_float:.9f}"
        s = f"{self.lower_float:.9f} <= alpha <= {up} ({self.method})"
        if self.exact:
            s += f"; alpha = {self.exact} exactly"
        return s


@dataclass
class GridBest:
    """The grid value with the largest certified lower bound, and exactly what is certified about it."""

    param: str
    value: Fraction | None
    result: HolderResult | None
    is_certified_best: bool
    not_excluded: list[Fraction]
    statement: str
    curve: list[tuple[Fraction, HolderResult]]

    def as_dict(self) -> dict:
        return {
            "param": self.param,
            "value": _fs(self.value),
            "lower": _fs(self.result.lower) if self.result else None,
            "is_certified_best": self.is_certified_best,
            "not_excluded": [str(v) for v in self.not_excluded],
            "statement": self.statement,
            "grid": [
                {"value": str(v), "lower": _fs(r.lower), "upper": _fs(r.upper), "exact": r.exact}
                for v, r in self.curve
            ],
        }


# ------------------------------------------------------------------------------------------------
# float scan: propose spectrum-maximising products
# ------------------------------------------------------------------------------------------------
BEAM = 600  # products kept per length beyond the exhaustive scan


def _rates(level: np.ndarray, L: int, scale: float) -> np.ndarray:
    try:
        ev = np.abs(np.linalg.eigvals(level))
    except np.linalg.LinAlgError:
        return np.zeros(level.shape[0])
    rad = ev.max(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(rad > 0, rad ** (1.0 / L), 0.0) * scale
    return np.nan_to_num(out)


def _scan(Tf: list[np.ndarray], max_length: int, deadline: float,
          beam_length: int | None = None) -> tuple[list[tuple[float, tuple]], int]:
    """Float proposals of spectrum-maximising products: [(rate, primitive word)] best first, with
    rate = ρ(T_w)^(1/|w|), and the exhaustively scanned length.

    Every word of length ≤ the scanned length (≤ max_length, limited by SCAN_LIMIT and the deadline) is
    evaluated; beyond it, up to ``beam_length`` (default 3·max_length), a beam search keeps the BEAM
    products of each length with the largest spectral radius or norm and extends them. Proposals only.
    """
    m, N = len(Tf), Tf[0].shape[0]
    beam_length = beam_length or 3 * max_length
    scale = max(max(float(np.max(np.abs(np.linalg.eigvals(t)))) for t in Tf),
                max(float(np.abs(t).sum(axis=0).max()) for t in Tf) * 1e-6, 1e-300)
    S = np.stack(Tf) / scale
    level = S.copy()  # products of length L, row = word
    words = np.arange(m, dtype=np.int64).reshape(m, 1)
    best: dict[tuple, float] = {}
    scanned = 0
    exhaustive = True
    for L in range(1, beam_length + 1):
        if L > 1:
            if time.monotonic() > deadline:
                break
            if exhaustive and (L > max_length or level.shape[0] * m * max(N * N, 4) > SCAN_LIMIT * 4):
                exhaustive = False
            if not exhaustive and level.shape[0] > BEAM:
                r = _rates(level, L - 1, 1.0)
                nrm = np.abs(level).sum(axis=1).max(axis=1)
                keep = np.union1d(np.argsort(-r)[:BEAM // 2], np.argsort(-nrm)[:BEAM // 2])
                level, words = level[keep], words[keep]
            level = np.einsum("aij,bjk->abik", level, S).reshape(-1, N, N)
            words = np.hstack([np.repeat(words, m, axis=0), np.tile(np.arange(m), len(words)).reshape(-1, 1)])
            # keep the products away from overflow and underflow (rates use the true scale)
            mx = np.abs(level).reshape(level.shape[0], -1).max(axis=1)
            if np.any(mx > 1e100) or np.any((mx > 0) & (mx < 1e-100)):
                break
        rates = _rates(level, L, scale)
        if exhaustive:
            scanned = L
        for idx in np.argsort(-rates)[:12]:
            word = _primitive_root(tuple(int(x) for x in words[idx]))
            r = float(rates[idx])
            if r > best.get(word, -1.0):
                best[word] = r
    out = sorted(((r, w) for w, r in best.items()), key=lambda t: (-t[0], len(t[1]), t[1]))
    return out, scanned


# ------------------------------------------------------------------------------------------------
# lower bounds: certified spectral radii of products
# ------------------------------------------------------------------------------------------------
@dataclass
class _Lower:
    word: tuple[int, ...]
    rho: Fraction  # exact rational lower bound of ρ(T_w)^(1/ℓ)
    cert: dict
    eig: complex  # float proposal of the dominant eigenvalue
    rational_eig: Fraction | None  # the dominant eigenvalue when it is rational (then it is exact)
    simple_real: bool  # dominant eigenvalue real, simple and strictly dominant in modulus


def _root_bracket(p: fmpq_poly, root_ball) -> tuple[Fraction, Fraction] | None:
    """Exact rationals x0 ≤ x1 of one sign around a real root of p, with p(x0) p(x1) ≤ 0, checked exactly."""
    lo, hi = _arb_to_bounds(root_ball.real)
    if lo <= 0 <= hi:
        return None
    mag = max(abs(lo), abs(hi))
    w = mag * Fraction(1, 10**13)
    cands = [(simplest_between(lo - w, lo), simplest_between(hi, hi + w)), (lo, hi)]
    for x0, x1 in cands:
        if (x0 > 0) != (x1 > 0) or x0 == 0 or x1 == 0:
            continue
        v0, v1 = p(_q(x0)), p(_q(x1))
        if v0 * v1 <= 0:
            return x0, x1
    return None


def _certify_lower(T: list[fmpq_mat], word: tuple[int, ...], rel: Fraction) -> _Lower | None:
    """A certified lower bound of ρ(T_w)^(1/ℓ), made a simple rational at relative loss ≤ rel."""
    ell = len(word)
    P = _product(T, word)
    p = P.charpoly()
    if p.degree() < 1:
        return None
    roots = p.complex_roots()
    if not roots:
        return None
    # rational roots, exactly
    rat = [(Fraction(int(r.p), int(r.q)), mult) for r, mult in p.roots()]
    mods = [(abs(complex(float(r.real.mid()), float(r.imag.mid()))), r, mult) for r, mult in roots]
    mods.sort(key=lambda t: -t[0])
    top_abs, top, mult = mods[0]
    if top_abs == 0:
        return None
    second = mods[1][0] if len(mods) > 1 else 0.0
    is_real = top.imag.is_exact() and top.imag == 0
    # a conjugate partner of the same modulus, or another root of equal modulus: not strictly dominant
    simple_real = is_real and mult == 1 and second < top_abs * (1 - 1e-12)
    eig = complex(float(top.real.mid()), float(top.imag.mid()))
    rational_eig = None
    if is_real:
        for r, mu in rat:  # the rational root inside the dominant root's ball, if any (decided exactly)
            lo, hi = _arb_to_bounds(top.real)
            if lo <= r <= hi and mu == mult:
                rational_eig = r
    cert: dict[str, Any] = {"product": list(word), "power": ell}
    if rational_eig is not None and mult % 2 == 1:
        x0 = x1 = rational_eig
        kind, bound, expo = "real", abs(rational_eig), ell
    elif is_real and mult % 2 == 1:
        br = _root_bracket(p, top)
        if br is None:
            return None
        x0, x1 = br
        kind, bound, expo = "real", min(abs(x0), abs(x1)), ell
    elif not is_real:
        C = _compound2(P)
        pc = C.charpoly()
        target = top_abs**2
        found = None
        for r, mu in pc.complex_roots():
            if r.imag.is_exact() and r.imag == 0 and mu % 2 == 1:
                if abs(float(r.real.mid()) - target) <= 1e-9 * target:
                    found = r
                    break
        if found is None:
            return _arb_lower(word, top, eig, simple_real)
        br = _root_bracket(pc, found)
        if br is None:
            return _arb_lower(word, top, eig, simple_real)
        x0, x1 = br
        kind, bound, expo = "complex", min(abs(x0), abs(x1)), 2 * ell
        cert["matrix"] = "compound2"
    else:
        return _arb_lower(word, top, eig, simple_real)
    root = None
    if rational_eig is not None and kind == "real":
        pr, qr = _int_root(bound.numerator, expo), _int_root(bound.denominator, expo)
        if pr is not None and qr is not None:
            root = Fraction(pr, qr)  # ρ(T_w)^(1/ℓ) itself: keep it exact
    rho = root if root is not None else _rational_root_below(bound, expo, rel)
    cert.update({"kind": kind, "bracket": [str(x0), str(x1)], "rho": str(rho)})
    if kind == "real":
        cert["matrix"] = "product"
    return _Lower(word, rho, cert, eig, rational_eig if kind == "real" else None, simple_real)


def _arb_lower(word, top, eig, simple_real) -> _Lower | None:
    """A lower bound from the arb enclosure of |λ| only (kind "arb": not re-checkable with fractions)."""
    ell = len(word)
    a = abs(top)
    lo, _ = _arb_to_bounds(a)
    if lo <= 0:
        return None
    rho = _rational_root_below(lo, ell, Fraction(1, 10**12))
    cert = {"product": list(word), "power": ell, "kind": "arb", "abs_eigenvalue_lower": str(lo), "rho": str(rho)}
    return _Lower(tuple(word), rho, cert, eig, None, simple_real)


def _rational_root_below(x: Fraction, n: int, rel: Fraction) -> Fraction:
    """A simple rational r with r^n ≤ x (x > 0), r ≥ x^(1/n)(1 − rel) when possible; exact check."""
    if n == 1:
        r = x
        cand = simplest_between(x * (1 - rel), x)
        return cand if cand > 0 else x
    # exact root when x is a perfect n-th power
    pr, qr = _int_root(x.numerator, n), _int_root(x.denominator, n)
    if pr is not None and qr is not None:
        return Fraction(pr, qr)
    old = ctx.prec
    ctx.prec = 128
    try:
        lo, _ = _arb_to_bounds(_arb_of(x).root(n))
    finally:
        ctx.prec = old
    cand = simplest_between(lo * (1 - rel), lo)
    while cand <= 0 or cand**n > x:  # never expected: arb's lower endpoint is below the root
        lo = lo * (1 - rel)
        cand = lo
    return cand


def _rational_root_above(x: Fraction, n: int, rel: Fraction) -> Fraction:
    """A simple rational r with r^n ≥ x (x > 0), r ≤ x^(1/n)(1 + rel); exact check."""
    if n == 1:
        return simplest_between(x, x * (1 + rel))
    pr, qr = _int_root(x.numerator, n), _int_root(x.denominator, n)
    if pr is not None and qr is not None:
        return Fraction(pr, qr)
    old = ctx.prec
    ctx.prec = 128
    try:
        _, hi = _arb_to_bounds(_arb_of(x).root(n))
    finally:
        ctx.prec = old
    cand = simplest_between(hi, hi * (1 + rel))
    while cand**n < x:
        hi = hi * (1 + rel)
        cand = hi
    return cand


def _int_root(n: int, k: int) -> int | None:
    """The exact integer k-th root of n ≥ 0, or None."""
    if n < 0:
        return None
    r = int(fmpz(n).root(k))
    return r if r**k == n else None


# ------------------------------------------------------------------------------------------------
# upper bounds: the invariant polytope (Guglielmi–Protasov), exactly verified
# ------------------------------------------------------------------------------------------------
def _l1_basis(V: np.ndarray, x: np.ndarray, tol: float = 1e-11, max_iter: int = 2000):
    """Float proposal for min Σ|c| s.t. V c = x (two-phase simplex, Bland's rule).

    Returns (value, [column indices of V in the final basis]) or None when x is (numerically) not in the
    column span or the iteration limit is hit. Proposal only: the caller re-solves exactly.
    """
    N, n = V.shape
    sgn = np.where(x < 0, -1.0, 1.0)
    A = np.hstack([V, -V, np.eye(N)]) * sgn[:, None]
    A[:, 2 * n:] = np.eye(N)
    b = x * sgn
    ntot = 2 * n + N
    basis = list(range(2 * n, ntot))

    def run(cost, allowed):
        for it in range(max_iter):
            B = A[:, basis]
            try:
                xB = np.linalg.solve(B, b)
                pi = np.linalg.solve(B.T, cost[basis])
            except np.linalg.LinAlgError:
                return False, None
            red = cost - pi @ A
            red[basis] = 0.0
            cand = np.nonzero((red < -tol) & allowed)[0]
            if cand.size == 0:
                return True, xB
            # Dantzig's rule (most negative reduced cost), Bland's rule after many pivots (no cycling)
            j = int(cand[np.argmin(red[cand])]) if it < 8 * N + 50 else int(cand[0])
            dcol = np.linalg.solve(B, A[:, j])
            pos = dcol > tol
            if not pos.any():
                return False, None
            ratios = np.full(N, np.inf)
            ratios[pos] = xB[pos] / dcol[pos]
            rmin = ratios.min()
            ties = [i for i in range(N) if pos[i] and ratios[i] <= rmin + 1e-14]
            r = min(ties, key=lambda i: basis[i])
            basis[r] = j
        return False, None

    cost1 = np.zeros(ntot)
    cost1[2 * n:] = 1.0
    ok, xB = run(cost1, np.ones(ntot, dtype=bool))
    if not ok:
        return None
    scale = 1.0 + float(np.abs(b).sum())
    if sum(xB[i] for i in range(N) if basis[i] >= 2 * n) > 1e-9 * scale:
        return None  # not in the span
    # drive artificials out of the basis where possible
    for i in range(N):
        if basis[i] >= 2 * n:
            Binv = np.linalg.inv(A[:, basis])
            row = Binv[i] @ A[:, : 2 * n]
            for j in np.argsort(-np.abs(row)):
                if abs(row[j]) > 1e-9 and int(j) not in basis:
                    basis[i] = int(j)
                    break
    cost2 = np.zeros(ntot)
    cost2[: 2 * n] = 1.0
    allowed = np.zeros(ntot, dtype=bool)
    allowed[: 2 * n] = True
    ok, xB = run(cost2, allowed)
    if not ok:
        return None
    cols = sorted({basis[i] % n for i in range(N) if basis[i] < 2 * n})
    val = float(sum(xB[i] for i in range(N) if basis[i] < 2 * n))
    return val, cols


def _exact_combination(cols: list[int], verts: list[fmpq_mat], u: fmpq_mat) -> list[tuple[int, fmpq]] | None:
    """Exact c with Σ c_k verts[cols[k]] = u (None if inconsistent or the columns are dependent)."""
    N = u.nrows()
    s = len(cols)
    if s == 0:
        return [] if all(x == 0 for x in u.entries()) else None
    ent = []
    for i in range(N):
        for k in cols:
            ent.append(verts[k][i, 0])
        ent.append(u[i, 0])
    R, rank = fmpq_mat(N, s + 1, ent).rref()
    if rank != s:
        return None  # dependent columns, or u not in their span
    for i in range(s):
        if R[i, i] != 1:
            return None
    return [(cols[i], R[i, s]) for i in range(s) if R[i, s] != 0]


@dataclass
class _Polytope:
    rho: Fraction
    vertices: list[fmpq_mat]
    combos: list[tuple[int, int, list[tuple[int, fmpq]]]]
    basis: list[int]
    beta: fmpq_mat
    B: fmpq


def _vkey(v: fmpq_mat) -> tuple:
    return tuple(v.entries())


def _polytope(T: list[fmpq_mat], rho: Fraction, starts: list[fmpq_mat], deadline: float,
              max_vertices: int = MAX_VERTICES, progress: Callable[[], None] | None = None) -> tuple[_Polytope | None, str]:
    """Try to build an absolutely convex polytope P with T_e P ⊂ ρ P for every e (so JSR ≤ ρ).

    The vertices are exact rational vectors (the starting vectors and images T_e v / ρ that were not
    already inside); every inclusion is decided exactly. Returns (polytope, "") or (None, why it stopped).
    """
    N = T[0].nrows()
    m = len(T)
    rq = fmpq(rho.numerator, rho.denominator)
    Ts = [t / rq for t in T]
    verts: list[fmpq_mat] = []
    vf: list[np.ndarray] = []
    index: dict[tuple, int] = {}

    def add(v: fmpq_mat) -> int:
        verts.append(v)
        vf.append(np.array([float(_F(x)) for x in v.entries()]))
        index[_vkey(v)] = len(verts) - 1
        return len(verts) - 1

    for v in starts:
        if _vkey(v) not in index and _vkey(-v) not in index:
            add(v)
    combos: list[tuple[int, int, list[tuple[int, fmpq]]]] = []
    queue = list(range(len(verts)))
    pos = 0
    quick = None  # a fixed basis of vertices: a cheap sufficient test before the LP
    added_complement = False
    while True:
        while pos < len(queue):
            if time.monotonic() > deadline:
                return None, "time budget exhausted"
            j = queue[pos]
            pos += 1
            for e in range(m):
                u = Ts[e] * verts[j]
                key = _vkey(u)
                if all(x == 0 for x in key):
                    combos.append((e, j, []))
                    continue
                if key in index:
                    combos.append((e, j, [(index[key], fmpq(1))]))
                    continue
                nkey = _vkey(-u)
                if nkey in index:
                    combos.append((e, j, [(index[nkey], fmpq(-1))]))
                    continue
                if quick is None and len(verts) >= N:
                    qb = _pick_basis(verts, vf, N)
                    if qb is not None:
                        quick = (qb, np.linalg.inv(np.column_stack([vf[i] for i in qb])))
                c = _inside(u, verts, vf, quick)
                if c is not None:
                    combos.append((e, j, c))
                    continue
                if len(verts) >= max_vertices:
                    return None, f"vertex budget ({max_vertices}) exhausted"
                k = add(u)
                queue.append(k)
                combos.append((e, j, [(k, fmpq(1))]))
            if progress:
                progress()
        # the orbit closed: P must span R^N (else add a small complement basis and go on)
        basis = _pick_basis(verts, vf, N)
        if basis is not None:
            break
        if added_complement:
            return None, "the vertices do not span R^N (reducible family)"
        added_complement = True
        span = np.array(vf).T if vf else np.zeros((N, 0))
        small = fmpq(1, 64)
        for i in range(N):
            ei = np.zeros(N)
            ei[i] = 1.0
            if span.shape[1] and np.linalg.matrix_rank(np.column_stack([span, ei]), tol=1e-9) == np.linalg.matrix_rank(span, tol=1e-9):
                continue
            v = fmpq_mat(N, 1, [small if t == i else fmpq(0) for t in range(N)])
            k = add(v)
            queue.append(k)
            span = np.column_stack([span, ei]) if span.shape[1] else ei.reshape(N, 1)
    Bm = fmpq_mat(N, N, [verts[basis[c]][r, 0] for r in range(N) for c in range(N)])
    beta = Bm.inv().transpose()  # row i: e_i = Σ_k beta[i, k] v_{basis[k]}
    Bnorm = max(sum((abs(beta[i, k]) for k in range(N)), fmpq(0)) for i in range(N))
    # every combination found above is exact (r = 0) with Σ|c| ≤ 1; keep it
    combos = _compact(combos, Ts, verts, Bnorm)
    return _Polytope(rho, verts, combos, basis, beta, Bnorm), ""


def _inside(u: fmpq_mat, verts: list[fmpq_mat], vf: list[np.ndarray], quick=None) -> list[tuple[int, fmpq]] | None:
    """An exact combination u = Σ c_k v_k with Σ|c_k| ≤ 1, or None (float LP proposes the columns)."""
    if not verts:
        return None
    V = np.column_stack(vf)
    x = np.array([float(_F(t)) for t in u.entries()])
    if quick is not None:
        cols, Binv = quick
        y = Binv @ x
        if float(np.abs(y).sum()) < 1 - 1e-6:
            c = _exact_combination(cols, verts, u)
            if c is not None and sum((abs(t) for _, t in c), fmpq(0)) <= 1:
                return c
    res = _l1_basis(V, x)
    if res is None:
        return None
    val, cols = res
    if val > 1 + 1e-7:
        return None
    c = _exact_combination(cols, verts, u)
    if c is None:
        return None
    if sum((abs(t) for _, t in c), fmpq(0)) <= 1:
        return c
    return None


def _pick_basis(verts: list[fmpq_mat], vf: list[np.ndarray], N: int) -> list[int] | None:
    """N vertex indices whose vectors are linearly independent (exactly), chosen for a small β (floats
    propose by greedy column pivoting; the rank is decided exactly)."""
    if len(verts) < N:
        return None
    V = np.column_stack(vf)
    chosen: list[int] = []
    R = V.copy()
    for _ in range(N):
        norms = np.linalg.norm(R, axis=0)
        norms[chosen] = -1
        j = int(np.argmax(norms))
        if norms[j] <= 1e-12:
            break
        chosen.append(j)
        q = R[:, j] / norms[j]
        R = R - np.outer(q, q @ R)
    if len(chosen) < N:
        return None
    Bm = fmpq_mat(N, N, [verts[chosen[c]][r, 0] for r in range(N) for c in range(N)])
    if Bm.det() == 0:
        return None
    return chosen


def _compact(combos, Ts, verts, Bnorm):
    """Replace long exact coefficients by short rationals where the residual inequality still holds."""
    out = []
    for e, j, c in combos:
        if len(c) <= 1 or all(t.q < 2**64 for _, t in c):
            out.append((e, j, c))
            continue
        total = sum((abs(t) for _, t in c), fmpq(0))
        slack = 1 - total
        if slack <= 0:
            out.append((e, j, c))
            continue
        best = c
        for bits in (32, 64, 128):
            cr = [(k, _q(_F(t).limit_denominator(2**bits))) for k, t in c]
            u = Ts[e] * verts[j]
            for k, t in cr:
                u = u - verts[k] * t
            r1 = sum((abs(x) for x in u.entries()), fmpq(0))
            if sum((abs(t) for _, t in cr), fmpq(0)) + Bnorm * r1 <= 1:
                best = cr
                break
        out.append((e, j, best))
    return out


def _eigvecs_exact(P: fmpq_mat, lam: Fraction) -> list[fmpq_mat]:
    """A basis of the eigenspace of P for the rational eigenvalue lam, each vector scaled to
    max |entry| = 1 (exact rref)."""
    N = P.nrows()
    A = P - fmpq_mat(N, N, [fmpq(lam.numerator, lam.denominator) if i == j else 0 for i in range(N) for j in range(N)])
    R, rank = A.rref()
    pivots = []
    r = 0
    for c in range(N):
        if r < rank and R[r, c] != 0:
            pivots.append(c)
            r += 1
    out = []
    for free in (c for c in range(N) if c not in pivots):
        v = [fmpq(0)] * N
        v[free] = fmpq(1)
        for i, pc in enumerate(pivots):
            v[pc] = -R[i, free]
        mx = max(abs(x) for x in v)
        i0 = max(range(N), key=lambda i: abs(v[i]))
        sgn = 1 if v[i0] > 0 else -1
        out.append(fmpq_mat(N, 1, [x * sgn / mx for x in v]))
    return out


def _eigvec_float(P: fmpq_mat, n_polygon: int = 1) -> list[fmpq_mat]:
    """Rational roundings (2^-48) of the dominant eigenvector of P (proposals). For a complex dominant
    eigenvector v, the n_polygon points Re(e^(iπj/n) v), j < n: a polygon in the invariant plane that
    the rotation maps into (1/cos(π/n)) times itself."""
    N = P.nrows()
    w, V = np.linalg.eig(_to_float(P))
    i = int(np.argmax(np.abs(w)))
    v = V[:, i]
    if abs(w[i].imag) > 1e-12 * abs(w[i]):
        parts = [(np.exp(1j * np.pi * j / n_polygon) * v).real for j in range(n_polygon)]
    else:
        parts = [v.real]
    out = []
    for x in parts:
        mx = float(np.max(np.abs(x)))
        if mx == 0:
            continue
        x = x / mx
        out.append(fmpq_mat(N, 1, [fmpq(int(round(t * 2**48)), 2**48) for t in x]))
    return out


def _is_complex_dominant(P: fmpq_mat) -> bool:
    w = np.linalg.eigvals(_to_float(P))
    i = int(np.argmax(np.abs(w)))
    return abs(w[i].imag) > 1e-12 * abs(w[i])


# ------------------------------------------------------------------------------------------------
# Hölder bounds as certified rationals
# ------------------------------------------------------------------------------------------------
def _alpha_arb(rho: Fraction, k: int, m: int) -> arb:
    return arb(k - 1) - _arb_of(rho).log() / arb(m).log()


ALPHA_DEN = 2**17  # largest denominator of the Hölder rationals (keeps the integer-power checks small)


def best_below(x: Fraction, Q: int) -> Fraction:
    """The largest rational a/b ≤ x with 1 ≤ b ≤ Q, exactly (Stern–Brocot descent with batched steps:
    la/lb ≤ x < ha/hb are Farey neighbours, so no fraction between them has a denominator ≤ lb + hb − 1)."""
    x = Fraction(x)
    f = _floor(x)
    if x == f:
        return Fraction(f)
    la, lb, ha, hb = f, 1, f + 1, 1
    while lb + hb <= Q:
        if Fraction(la + ha, lb + hb) <= x:
            t = min(_floor((x * lb - la) / (ha - x * hb)), (Q - lb) // hb)
            la, lb = la + t * ha, lb + t * hb
            if Fraction(la, lb) == x:
                return x
        else:
            num, den = ha - x * hb, x * lb - la  # both > 0
            q = num / den
            t = _floor(q) - (1 if q.denominator == 1 else 0)
            t = min(t, (Q - hb) // lb)
            ha, hb = ha + t * la, hb + t * lb
    return Fraction(la, lb)


def _holder_rational_below(lo: Fraction, w: Fraction) -> Fraction:
    a = simplest_between(lo - w, lo)
    if a.denominator <= ALPHA_DEN:
        return a
    return best_below(lo, ALPHA_DEN)


def _alpha_lower(rho_hi: Fraction, k: int, m: int, w: Fraction) -> Fraction:
    """A rational a/b ≤ k − 1 − log_m ρ_hi (b ≤ ALPHA_DEN), checked exactly: ρ_hi^b ≤ m^((k−1)b − a)."""
    old = ctx.prec
    ctx.prec = 200
    try:
        lo, _ = _arb_to_bounds(_alpha_arb(rho_hi, k, m))
    finally:
        ctx.prec = old
    while True:
        a = _holder_rational_below(lo, w)
        if _pow_le(rho_hi, a.denominator, m, (k - 1) * a.denominator - a.numerator):
            return a
        lo, w = lo - w, w * 2  # never expected (arb's endpoint is a valid bound)


def _alpha_upper(rho_lo: Fraction, k: int, m: int, w: Fraction) -> Fraction:
    """A rational a/b ≥ k − 1 − log_m ρ_lo (b ≤ ALPHA_DEN), checked exactly: ρ_lo^b ≥ m^((k−1)b − a)."""
    old = ctx.prec
    ctx.prec = 200
    try:
        _, hi = _arb_to_bounds(_alpha_arb(rho_lo, k, m))
    finally:
        ctx.prec = old
    while True:
        a = -_holder_rational_below(-hi, w)
        if _pow_ge(rho_lo, a.denominator, m, (k - 1) * a.denominator - a.numerator):
            return a
        hi, w = hi + w, w * 2


def _closed_form(rho: Fraction, k: int, m: int) -> tuple[str, Fraction | None]:
    """α = log_m(m^(k−1)/ρ) in closed form; the rational value when α is rational."""
    X = Fraction(m) ** (k - 1) / rho
    # m = g^t with g minimal; α rational iff X = g^u
    g, t = m, 1
    for base in range(2, m + 1):
        tt, mm = 0, m
        while mm % base == 0:
            mm //= base
            tt += 1
        if mm == 1:
            g, t = base, tt
            break
    u = None
    for num_den_sign in (1, -1):
        Y = X if num_den_sign == 1 else 1 / X
        if Y.denominator == 1 and Y.numerator >= 1:
            n, e = Y.numerator, 0
            while n % g == 0:
                n //= g
                e += 1
            if n == 1:
                u = e * num_den_sign
                break
    if u is not None:
        val = Fraction(u, t)
        return str(val), val
    return f"log_{m}({X})", None


# ------------------------------------------------------------------------------------------------
# the engine
# ------------------------------------------------------------------------------------------------
def holder_exponent(scheme_or_mask, *, max_length: int = 8, max_seconds: float = 10.0,
                    tol: Fraction = Fraction(1, 10**7), progress: Progress | None = None) -> HolderResult:
    """Certified bounds on the Hölder exponent α = k − 1 − log_m ρ (conventions: module docstring).

    ``scheme_or_mask``: a Scheme without free parameters (InputError naming the unset ones otherwise) or a
    pair (list of exact rational coefficients, arity m).

    Guarantee: ``lower`` ≤ α ≤ ``upper`` (exact rationals), ρ_lower ≤ ρ ≤ ρ_upper, every inequality decided
    exactly or by arb enclosures, and the returned certificate re-verifies them with rational arithmetic
    only (except a lower certificate of kind "arb"). The engine aims at upper − lower ≤ tol; if it cannot
    within ``max_length`` / ``max_seconds`` the bounds are still valid, just wider, and ``partial`` and
    ``reason`` say so. ``exact`` is set only when ρ_lo = ρ_hi was proved (then α = exact).
    """
    t0 = time.monotonic()
    deadline = t0 + max_seconds
    coeffs, m, label = _mask_input(scheme_or_mask)
    tol = Fraction(tol)
    if tol <= 0:
        raise InputError("tol must be positive")
    k, d = difference_mask(coeffs, m)
    a1 = sum(coeffs, fmpq(0))
    cert: dict[str, Any] = {
        "m": m,
        "k": k,
        "mask": [_s(c) for c in coeffs],
        "conventions": "d(z) = m^(k-1) a(z) / sigma_m(z)^k without its power of z; N = max(1, ceil(s/(m-1))); "
                       "(T_e)_ij = d_(m i - j + e), 0 <= i, j < N; word [e_1..e_l] = T_e1 T_e2 ... T_el",
    }
    ticks = [0]
    total = max_length + 4

    def tick(n=1):
        ticks[0] = min(total - 1, ticks[0] + n)
        if progress:
            progress(ticks[0], total)

    if k == 0 or a1 != m:
        why = ("no sum rules: sigma_%d(z) does not divide a(z), so the scheme does not converge" % m if k == 0
               else f"a(1) = {_s(a1)} != {m}: the scheme does not converge (constant data are not preserved)")
        cert["difference_mask"] = None
        if progress:
            progress(total, total)
        return HolderResult(None, None, -math.inf, -math.inf, None, k, m, None, None, "not-convergent", [],
                            -1, 0, convergent=False, reason=why, label=label,
                            seconds=time.monotonic() - t0, certificate=cert)

    T = transition_matrices(d, m)
    N = T[0].nrows()
    cert["difference_mask"] = [_s(x) for x in d]
    cert["index_range"] = {"N": N, "s": len(d) - 1, "i": [0, N - 1], "j": [0, N - 1],
                           "rule": "(T_e)_ij = d_(m*i - j + e)"}
    cert["matrices"] = [[[_s(T[e][i, j]) for j in range(N)] for i in range(N)] for e in range(m)]

    logm = math.log(m)
    drho = tol * Fraction(logm).limit_denominator(10**6) / 2  # relative ρ budget
    Tf = [_to_float(t) for t in T]

    # 1. proposals: spectrum-maximising products (floats)
    cands, scanned = _scan(Tf, max_length, deadline)
    tick(max_length)

    # 2. certified lower bounds for the leading candidates (exact char polys, arb roots)
    lowers: list[_Lower] = []
    for rate, word in cands[:8]:
        if time.monotonic() > deadline and lowers:
            break
        lw = _certify_lower(T, word, drho / 8)
        if lw is not None:
            lowers.append(lw)
    tick()
    lowers.sort(key=lambda l: (-l.rho, len(l.word)))
    best_low = lowers[0] if lowers else None
    rho_lo = best_low.rho if best_low else Fraction(0)

    # 3. upper bound: invariant polytope, then norms
    reason = None
    upper_cert = None
    rho_hi = None
    method = None
    if best_low is not None and rho_lo > 0:
        top_rate = cands[0][0] if cands else float(rho_lo)
        smp = [l for l in lowers if float(l.rho) >= float(rho_lo) * (1 - 1e-9)]
        # exact attempt: ρ_lo is an exact root |λ|^(1/ℓ) of a rational eigenvalue; start from the rational
        # eigenvectors (±ρ_lo^ℓ) of every tied product that has them (any start is sound, this one may close)
        attempts: list[tuple[Fraction, list[fmpq_mat], str]] = []
        if best_low.rational_eig is not None and rho_lo ** len(best_low.word) == abs(best_low.rational_eig):
            starts = []
            for l in smp:
                P = _product(T, l.word)
                target = rho_lo ** len(l.word)
                for lam in {target, -target}:
                    if P.charpoly()(fmpq(lam.numerator, lam.denominator)) == 0:
                        starts += _eigvecs_exact(P, lam)
            if starts:
                attempts.append((rho_lo, starts, "exact"))
        base = Fraction(max(float(rho_lo), top_rate))
        smp_products = [_product(T, l.word) for l in smp]
        complex_dominant = any(_is_complex_dominant(P) for P in smp_products)
        for factor in MARGINS:
            marg = drho * factor / 2
            if marg >= Fraction(1, 2):
                break
            n_poly = 1
            if complex_dominant:  # a polygon of the rotation plane, fine enough for this margin
                n_poly = math.ceil(math.pi / math.sqrt(float(marg) / 2))
                n_poly = n_poly if n_poly <= MAX_POLYGON else 2
            starts = []
            for P in smp_products:
                starts += _eigvec_float(P, n_poly)
            rh = simplest_between(base * (1 + marg / 2), base * (1 + marg))
            attempts.append((rh, starts, "margin"))
        why = []
        reserve = t0 + max_seconds * 0.9  # leave a tenth of the budget for the norm fallback
        for i, (rh, starts, kind) in enumerate(attempts):
            now = time.monotonic()
            if now > reserve:
                why.append("time budget exhausted")
                break
            share = 1.0 if i == len(attempts) - 1 else 0.5
            poly, msg = _polytope(T, rh, starts, now + (reserve - now) * share)
            if poly is not None:
                rho_hi = rh
                method = "exact" if kind == "exact" else "invariant-polytope"
                upper_cert = _polytope_cert(poly)
                if why:
                    reason = "earlier attempts: " + "; ".join(why)
                break
            why.append(f"rho = {rh}: {msg}")
        if rho_hi is None:
            reason = "invariant polytope not found (" + "; ".join(why) + "); upper bound from norms"
    tick()
    if rho_hi is None:
        rho_hi, upper_cert = _norm_bound(d, m, max_length, deadline, drho)
        method = "norms"
    tick()

    # 4. Hölder rationals
    w = tol / 8
    exact, val = _closed_form(rho_lo, k, m) if rho_lo == rho_hi else (None, None)
    if val is not None:
        lower = upper = val  # ρ = m^(k−1−val) exactly (the power checks below hold with equality)
    else:
        lower = _alpha_lower(rho_hi, k, m, w)
        upper = _alpha_upper(rho_lo, k, m, w) if rho_lo > 0 else None
    partial = False
    if upper is None or upper - lower > tol:
        partial = True
        reason = reason or "the certified interval is wider than tol"
    cert["lower"] = best_low.cert if best_low else None
    cert["upper"] = upper_cert
    cert["holder"] = {
        "lower": str(lower), "upper": _fs(upper),
        "lower_check": "rho_upper^b <= m^((k-1)b - a) for lower = a/b",
        "upper_check": "rho_lower^b >= m^((k-1)b - a) for upper = a/b",
    }
    cert["scanned_length"] = scanned
    if upper is not None:
        refuted = _floor(upper) + 1
    else:
        refuted = None
    proved = max(-1, -(-lower.numerator // lower.denominator) - 1)
    lf = float(lower)
    uf = float(upper) if upper is not None else math.inf
    if progress:
        progress(total, total)
    return HolderResult(lower, upper, lf, uf, exact, k, m, rho_lo, rho_hi, method,
                        list(best_low.word) if best_low else [], proved, refuted, True, partial,
                        reason, label, time.monotonic() - t0, cert)


def _polytope_cert(p: _Polytope) -> dict:
    N = p.beta.nrows()
    return {
        "kind": "polytope",
        "rho": str(p.rho),
        "vertices": [[_s(x) for x in v.entries()] for v in p.vertices],
        "combinations": [[e, j, [[k, _s(c)] for k, c in cs]] for e, j, cs in p.combos],
        "basis": list(p.basis),
        "beta": [[_s(p.beta[i, k]) for k in range(N)] for i in range(N)],
        "B": _s(p.B),
        "inequality": "rho * sum|c_k| + B * ||T_e v_j - rho * sum c_k v_k||_1 <= rho for every (e, j)",
    }


def _norm_bound(d, m, max_length, deadline, drho) -> tuple[Fraction, dict]:
    """ρ ≤ ‖((1/m)S_k)^L‖∞^(1/L) for the best L ≤ max_length that fits the budgets (exact norms)."""
    s = len(d) - 1
    best = None
    for L in range(1, max_length + 1):
        terms = s * (m**L - 1) // max(1, m - 1) + 1
        if L > 1 and (terms > NORM_TERMS or time.monotonic() > deadline):
            break
        nrm = _F(subdivision_norm(d, m, L))
        r = _rational_root_above(nrm, L, drho / 4)
        if best is None or r < best[0]:
            best = (r, L, nrm)
    r, L, nrm = best
    return r, {"kind": "norms", "length": L, "norm": str(nrm), "rho": str(r),
               "inequality": "norm <= rho^length, norm = ||((1/m) S_k)^length||_inf from the iterated symbol"}


# ------------------------------------------------------------------------------------------------
# families
# ------------------------------------------------------------------------------------------------
def holder_curve(scheme_family, param: str, values: Iterable, fixed: Mapping[str, Any] | None = None,
                 progress: Progress | None = None, **kw) -> list[tuple[Fraction, HolderResult]]:
    """[(value, holder_exponent(family at {param: value, **fixed}))] for each grid value, in order.

    Each entry carries its own guarantee (see holder_exponent); nothing is claimed between grid points.
    InputError if ``param`` is not a parameter of the family or a parameter is left unset.
    """
    fixed = dict(fixed or {})
    if param not in scheme_family.params:
        raise InputError(f"{param!r} is not a parameter of the family (parameters: {', '.join(scheme_family.params)})")
    values = [Fraction(v) for v in values]
    out = []
    for i, v in enumerate(values):
        member = scheme_family.at({**fixed, param: v})
        out.append((v, holder_exponent(member, **kw)))
        if progress:
            progress(i + 1, len(values))
    return out


def best_on_grid(scheme_family, param: str, values: Iterable, fixed: Mapping[str, Any] | None = None,
                 progress: Progress | None = None, **kw) -> GridBest:
    """The grid value p* with the largest certified lower bound L* of α, and what that proves.

    Certified: α(p*) ≥ L* and α(p_i) ≤ U_i at every other grid point. p* is the certified best of the grid
    exactly when L* > U_i for every i ≠ *; otherwise ``not_excluded`` lists the grid points that may be
    better. Nothing is claimed between grid points.
    """
    curve = holder_curve(scheme_family, param, values, fixed, progress=progress, **kw)
    return best_of(curve, param, fixed)


def best_of(curve: list[tuple[Fraction, HolderResult]], param: str, fixed: Mapping[str, Any] | None = None) -> GridBest:
    """best_on_grid's conclusion for already computed (value, result) pairs (e.g. the union of refined grids)."""
    conv = [(v, r) for v, r in curve if r.convergent and r.lower is not None]
    if not conv:
        return GridBest(param, None, None, False, [], "no grid point gives a convergent scheme", curve)
    v_best, r_best = max(conv, key=lambda t: t[1].lower)
    L = r_best.lower
    others = [(v, r) for v, r in curve if v != v_best]
    not_excl = [v for v, r in others if r.convergent and (r.upper is None or r.upper >= L)]
    fixed_s = ", ".join(f"{k} = {v}" for k, v in (fixed or {}).items())
    grid = f"the grid of {len(curve)} values of {param}" + (f" (with {fixed_s})" if fixed_s else "")
    if not not_excl:
        st = (f"on {grid}, alpha({param} = {v_best}) >= {L} (~{float(L):.7f}) and every other grid point p_i has "
              f"alpha(p_i) <= U_i < {L}; so {param} = {v_best} is the best grid point. Nothing is claimed between grid points.")
    else:
        st = (f"on {grid}, alpha({param} = {v_best}) >= {L} (~{float(L):.7f}); the grid points "
              f"{', '.join(str(v) for v in not_excl)} have upper bounds >= {L} and are not excluded. "
              "Nothing is claimed between grid points.")
    return GridBest(param, v_best, r_best, not not_excl, not_excl, st, curve)


def refined_curve(scheme_family, param: str, lo: Fraction, hi: Fraction, points: int, refine: int = 0,
                  fixed: Mapping[str, Any] | None = None, progress=None, **kw) -> tuple[GridBest, Fraction]:
    """Certified Hölder bounds on an equally spaced grid of ``points`` values of ``param`` in [lo, hi], then
    ``refine`` rounds, each a grid of the same size spanning the best point's two neighbours. Returns the
    conclusion over every point computed (best_of) and the last grid step. ``progress(i, n, round)``."""
    curve: dict = {}
    h = (hi - lo) / (points - 1)
    for rnd in range(refine + 1):
        h = (hi - lo) / (points - 1)
        grid = [lo + h * i for i in range(points)]
        best = best_on_grid(scheme_family, param, grid, fixed,
                            progress=(lambda i, n, r=rnd: progress(i, n, r)) if progress else None, **kw)
        curve.update(dict(best.curve))
        if best.value is None:
            break
        lo, hi = max(lo, best.value - h), min(hi, best.value + h)
    return best_of(sorted(curve.items()), param, fixed), h
