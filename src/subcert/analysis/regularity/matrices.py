"""The difference mask, the transition matrices and the exact subdivision norms (conventions: the package docstring)."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from flint import fmpq, fmpq_mat, fmpq_poly

from ...errors import InputError
from ..differences import divide_sigma
from .numbers import _F, _q


def _mask_input(obj) -> tuple[list[fmpq], int, str]:
    """(coefficients from the first nonzero one, arity, label) of a Scheme or of (coefficients, m)."""
    from ...scheme.model import Scheme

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
    q, k = divide_sigma(a.coeffs(), m)
    d = [c * fmpq(m) ** k / m for c in q]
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


# public names for the other analysis modules (the smoothness-region engine)
product = _product
compound2 = _compound2
to_float = _to_float
