"""Values of the basic limit function on the lattice (1/T)Z, exactly, and the interpolation property.

Convention (docs/conventions.md): φ(x) = Σ_k a_k φ(m x − k + τ), τ = a'(1)/m, T the denominator of τ. For x = j/T,
m x − k + τ = (m j + τT − kT)/T, so v_j = φ(j/T) satisfies v = M v with M[j, i] = a_k for
i = m j + τT − kT. φ is supported in [(f − τ)/(m − 1), (l − τ)/(m − 1)] (f, l the ends of the mask), and a
continuous φ vanishes at the ends, so the unknowns are the j strictly inside. The partition of unity
Σ_n φ(n) = 1 normalises the eigenvector.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq, fmpz_mat

from ..exact.ratfunc import RatFunc, Ring
from ..scheme.model import Scheme


@dataclass(frozen=True)
class LatticeValues:
    """v_j = φ(j/T) for the j in ``indices``, when the eigenspace of M for eigenvalue 1 has dimension 1.

    ``values`` is None when that dimension is not 1 (``nullity`` says which) or the normalisation
    Σ_n v_(nT) vanishes. The values are those of φ wherever the scheme converges to a continuous limit.
    """

    T: int
    indices: tuple[int, ...]
    nullity: int
    values: tuple[RatFunc, ...] | None

    def at_integers(self) -> dict[int, RatFunc]:
        if self.values is None:
            return {}
        return {j // self.T: v for j, v in zip(self.indices, self.values) if j % self.T == 0}


def lattice_indices(first: int, last: int, m: int, tau: Fraction) -> tuple[int, list[int]]:
    T = tau.denominator
    lo = (first - tau) * T / (m - 1)
    hi = (last - tau) * T / (m - 1)
    return T, [j for j in range(math.floor(lo), math.ceil(hi) + 1) if lo < j < hi]


def transfer_rows(scheme: Scheme, tau: Fraction) -> tuple[int, list[int], list[dict[int, int]]]:
    """The matrix M − I as sparse rows {column: index k of a_k, or -1 for the identity}."""
    first, last = scheme.support()
    m = scheme.arity
    T, idx = lattice_indices(first, last, m, tau)
    pos = {j: c for c, j in enumerate(idx)}
    tT = int(tau * T)
    rows = []
    for j in idx:
        row: dict[int, int] = {}
        for k in range(first, last + 1):
            i = m * j + tT - k * T
            if i in pos:
                row[pos[i]] = k
        rows.append(row)
    return T, idx, rows


def lattice_values(scheme: Scheme, tau: Fraction) -> LatticeValues:
    """The exact eigenvector of M for eigenvalue 1, normalised by the partition of unity.

    For a scheme without parameters the nullspace is FLINT's (fmpz_mat); for a family it is computed by
    Gauss–Jordan elimination over Q(params) with exact rational functions.
    """
    T, idx, rows = transfer_rows(scheme, tau)
    mask = scheme.mask()
    first = scheme.support()[0]
    ring = scheme.ring
    n = len(idx)
    if n == 0:
        return LatticeValues(T, (), 0, None)

    def entry(r: int, c: int) -> RatFunc:
        k = rows[r].get(c)
        val = mask[k - first] if k is not None else RatFunc.const(ring, 0)
        return val - 1 if r == c else val

    matrix = [[entry(r, c) for c in range(n)] for r in range(n)]
    if not ring.nparams:
        basis = _nullspace_q(matrix)
    else:
        basis = _nullspace_field(ring, matrix)
    if len(basis) != 1:
        return LatticeValues(T, tuple(idx), len(basis), None)
    v = basis[0]
    total = RatFunc.const(ring, 0)
    for j, x in zip(idx, v):
        if j % T == 0:
            total = total + x
    if total.is_zero():
        return LatticeValues(T, tuple(idx), 1, None)
    return LatticeValues(T, tuple(idx), 1, tuple(x / total for x in v))


def _nullspace_q(matrix: list[list[RatFunc]]) -> list[list[RatFunc]]:
    ring = matrix[0][0].ring
    vals = [[x.constant_value() for x in row] for row in matrix]
    den = 1
    for row in vals:
        for x in row:
            den = den * int(x.q) // math.gcd(den, int(x.q))
    n = len(vals)
    M = fmpz_mat(n, n, [int(x * den) for row in vals for x in row])
    X, nullity = M.nullspace()
    return [[RatFunc.const(ring, fmpq(X[r, c])) for r in range(n)] for c in range(nullity)]


def _nullspace_field(ring: Ring, matrix: list[list[RatFunc]]) -> list[list[RatFunc]]:
    """A basis of the nullspace over the fraction field (exact Gauss–Jordan; pivots nonzero identically)."""
    A = [row[:] for row in matrix]
    n_rows, n_cols = len(A), len(A[0])
    pivots: list[int] = []
    r = 0
    for c in range(n_cols):
        cand = [i for i in range(r, n_rows) if not A[i][c].is_zero()]
        if not cand:
            continue
        p = min(cand, key=lambda i: len(str(A[i][c])))
        A[r], A[p] = A[p], A[r]
        inv = 1 / A[r][c]
        A[r] = [x * inv for x in A[r]]
        for i in range(n_rows):
            if i != r and not A[i][c].is_zero():
                f = A[i][c]
                A[i] = [x - f * y for x, y in zip(A[i], A[r])]
        pivots.append(c)
        r += 1
        if r == n_rows:
            break
    free = [c for c in range(n_cols) if c not in pivots]
    zero, one = RatFunc.const(ring, 0), RatFunc.const(ring, 1)
    basis = []
    for fc in free:
        v = [zero] * n_cols
        v[fc] = one
        for i, pc in enumerate(pivots):
            v[pc] = -A[i][fc]
        basis.append(v)
    return basis


def interpolation_kind(tau: Fraction) -> str:
    """The name of an interpolatory scheme with this τ: primal (τ ∈ Z), dual (τ ∈ Z + 1/2), else shifted."""
    if tau.denominator == 1:
        return "primal"
    if tau.denominator == 2:
        return "dual"
    return "shifted"


def is_interpolatory(lv: LatticeValues) -> bool | None:
    """φ(n) = δ_(n,0) for every integer n, exactly (None when the lattice values are not determined)."""
    if lv.values is None:
        return None
    ints = lv.at_integers()
    return all((v - (1 if n == 0 else 0)).is_zero() for n, v in ints.items()) and 0 in ints
