"""Certified upper bounds of the joint spectral radius: invariant polytopes (Guglielmi–Protasov), every inclusion decided exactly; floats only propose vertices, bases and combinations."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Callable

import numpy as np
from flint import fmpq, fmpq_mat

from .matrices import _to_float
from .numbers import _F, _q, clock


MAX_VERTICES = 400  # vertex budget of one invariant-polytope attempt
MAX_POLYGON = 16  # most starting points of one complex dominant eigenvector (a polygon of its plane)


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
            try:
                dcol = np.linalg.solve(B, A[:, j])
            except np.linalg.LinAlgError:
                return False, None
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
            try:  # a numerically singular basis: the proposal fails (never an error: floats only propose)
                Binv = np.linalg.inv(A[:, basis])
            except np.linalg.LinAlgError:
                return None
            row = Binv[i] @ A[:, : 2 * n]
            big = float(np.abs(row).max()) if row.size else 0.0
            for j in np.argsort(-np.abs(row)):
                # a pivot far from zero relative to the row keeps the next basis well conditioned
                if abs(row[j]) > max(1e-9, 1e-7 * big) and int(j) not in basis:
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


class Facets:
    """Facets of P = absconv{±v_k} met by earlier l1 LPs over the same (possibly growing) vertex set:
    normals π with π·(s_k v_k) = 1 on an optimal basis (signs s_k) and |π·v_j| ≤ 1 for every vertex.
    For a new x, the stored facet with the largest |π·x| is the LP's optimum when x lies in its cone
    (the basis coefficients have the facet's signs); then its columns are returned without a simplex.
    Floats only propose (the caller combines exactly); a normal no longer feasible for the grown vertex
    set is dropped. State lives in one object per vertex set, so answers do not depend on other searches."""

    MAX = 64  # normals kept

    def __init__(self):
        self.normals = np.zeros((0, 0))  # one normal per row, the most recently found first
        self.cols: list[tuple[int, ...]] = []
        self.signs: list[np.ndarray] = []
        # {id of a normal: (the number of vertices it was tested on, feasible)}: the vertex set only grows, so the
        # test of a normal on the same number of vertices is the same test (computed once)
        self.tested: dict[int, tuple[int, bool]] = {}

    def _feasible(self, k: int, V: np.ndarray) -> bool:
        pi = self.normals[k]
        key = id(self.signs[k])  # one array per stored normal, alive while it is stored
        got = self.tested.get(key)
        if got is None or got[0] != V.shape[1]:
            got = (V.shape[1], not float(np.abs(pi @ V).max()) > 1 + 1e-9)
            self.tested[key] = got
        return got[1]

    def solve(self, V: np.ndarray, x: np.ndarray):
        """(value, columns) as _l1_basis(V, x) (None when it fails), from a stored facet when one is optimal."""
        N = V.shape[0]
        if self.cols:
            vals = self.normals @ x
            order = np.argsort(-np.abs(vals))[:2] if len(self.cols) > 1 else (0,)
            for k in order:
                k = int(k)
                pi, cols, sg = self.normals[k], self.cols[k], self.signs[k]
                if max(cols) >= V.shape[1] or not self._feasible(k, V):
                    continue
                flip = -1.0 if vals[k] < 0 else 1.0
                try:
                    c = np.linalg.solve(V[:, list(cols)] * (sg * flip), x)
                except np.linalg.LinAlgError:
                    continue
                if float(c.min()) >= -1e-12 * (1.0 + float(np.abs(c).max())):
                    return float(np.abs(c).sum()), sorted(cols)
        res = _l1_basis(V, x)
        if res is not None and len(res[1]) == N:
            cols = tuple(res[1])
            B = V[:, list(cols)]
            try:
                c = np.linalg.solve(B, x)
                sg = np.where(c < 0, -1.0, 1.0)
                pi = np.linalg.solve((B * sg).T, np.ones(N))
            except np.linalg.LinAlgError:
                return res
            if float(np.abs(pi @ V).max()) <= 1 + 1e-9:
                self.normals = np.vstack([pi[None, :], self.normals[: self.MAX - 1]]) if self.cols else pi[None, :]
                self.cols = [cols] + self.cols[: self.MAX - 1]
                for gone in self.signs[self.MAX - 1:]:
                    self.tested.pop(id(gone), None)
                self.signs = [sg] + self.signs[: self.MAX - 1]
        return res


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
    facets = Facets()  # the LP's optima so far, for this vertex set
    added_complement = False
    while True:
        while pos < len(queue):
            if clock() > deadline:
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
                        try:
                            quick = (qb, np.linalg.inv(np.column_stack([vf[i] for i in qb])))
                        except np.linalg.LinAlgError:
                            quick = None
                c = _inside(u, verts, vf, quick, facets)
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


def _inside(u: fmpq_mat, verts: list[fmpq_mat], vf: list[np.ndarray], quick=None,
            facets: Facets | None = None) -> list[tuple[int, fmpq]] | None:
    """An exact combination u = Σ c_k v_k with Σ|c_k| ≤ 1, or None (float LP proposes the columns;
    ``facets``, when given, remembers the LP's optima for this growing vertex set)."""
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
    res = facets.solve(V, x) if facets is not None else _l1_basis(V, x)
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


# public names for the other analysis modules (the smoothness-region engine)
Polytope = _Polytope
invariant_polytope = _polytope
dominant_eigenvectors = _eigvec_float
is_complex_dominant = _is_complex_dominant


def l1_combination(u: fmpq_mat, verts: list[fmpq_mat], vf: list[np.ndarray],
                   facets: Facets | None = None, V: np.ndarray | None = None) -> list[tuple[int, fmpq]] | None:
    """An exact combination u = Σ c_k verts[k] (so ‖u‖_P ≤ Σ|c_k| for P = absconv{±verts}), its columns
    proposed by a float l1-minimising LP; None when the proposal fails. Exact: Σ c_k verts[k] == u.
    ``facets`` (one Facets object per vertex set) skips the LP where an earlier optimum answers. ``V``:
    np.column_stack(vf) when the caller has it (the same proposal)."""
    if not verts:
        return None
    V = np.column_stack(vf) if V is None else V
    x = np.array([float(_F(t)) for t in u.entries()])
    res = facets.solve(V, x) if facets is not None else _l1_basis(V, x)
    if res is None:
        return None
    return _exact_combination(res[1], verts, u)
