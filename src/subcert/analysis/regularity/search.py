"""Float proposals of spectrum-maximising products (exhaustive scan, then a beam). Proposals only: nothing here decides."""

from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np

from .matrices import _primitive_root
from .numbers import clock


SCAN_LIMIT = 400_000  # most products of one length the float scan evaluates (times N^2 floats)


BEAM = 600  # products kept per length beyond the exhaustive scan
TOP = 12  # best words of each length kept as proposals
CACHE_SIZE = 256  # completed scans remembered (the same matrices recur across claims, figures and bisections)

_CACHE: "OrderedDict[tuple, tuple[list[tuple[float, tuple]], int]]" = OrderedDict()


def _rates(level: np.ndarray, L: int, scale: float) -> np.ndarray:
    rad = _radii(level)
    if rad is None:
        return np.zeros(level.shape[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(rad > 0, rad ** (1.0 / L), 0.0) * scale
    return np.nan_to_num(out)


def _level_rates(level: np.ndarray, L: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """(``_rates(level, L, scale)``, ``_rates(level, L, 1.0)``) bit for bit, from one spectral-radius
    computation (the beam keeps the products by the second; computing it again was half of a scan's time)."""
    rad = _radii(level)
    if rad is None:
        zero = np.zeros(level.shape[0])
        return zero, zero.copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.where(rad > 0, rad ** (1.0 / L), 0.0)
    return np.nan_to_num(root * scale), np.nan_to_num(root * 1.0)


def _radii(level: np.ndarray) -> np.ndarray | None:
    """Spectral radii of a stack of N×N float matrices (None if LAPACK fails). For N ≤ 2 in closed form
    (as accurate as eigvals: the only cancellation, in tr² − 4 det, is the ill-conditioned double
    eigenvalue for both), about 40 times faster than eigvals on the 2×2 stacks the scans of the
    six-ary families make."""
    N = level.shape[1]
    if N == 1:
        return np.abs(level[:, 0, 0])
    if N == 2:
        # each matrix scaled to max |entry| 1 first, so that tr² and det neither overflow nor underflow
        mx = _row_max_abs(level)
        with np.errstate(divide="ignore", invalid="ignore"):
            sc = np.where(mx > 0, mx, 1.0)
            a, b, c, d = (level[:, i, j] / sc for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
            tr, det = a + d, a * d - b * c
            disc = tr * tr - 4 * det
            real = (np.abs(tr) + np.sqrt(np.maximum(disc, 0.0))) / 2
            return np.where(disc >= 0, real, np.sqrt(np.abs(det))) * sc
    try:
        return np.abs(np.linalg.eigvals(level)).max(axis=1)
    except np.linalg.LinAlgError:
        return None


def _times(level: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Every product level[a] @ S[b], rows in the order a-major, as einsum("aij,bjk->abik") computes them
    (for N = 2 the same sums written out, bit for bit)."""
    n, N = level.shape[0], level.shape[1]
    if N == 2:  # written out: a quarter of the time of matmul's batched loop on 2×2 blocks
        A, B = level[:, None], S[None]
        out = np.empty((n, S.shape[0], 2, 2))
        out[..., 0, 0] = A[..., 0, 0] * B[..., 0, 0] + A[..., 0, 1] * B[..., 1, 0]
        out[..., 0, 1] = A[..., 0, 0] * B[..., 0, 1] + A[..., 0, 1] * B[..., 1, 1]
        out[..., 1, 0] = A[..., 1, 0] * B[..., 0, 0] + A[..., 1, 1] * B[..., 1, 0]
        out[..., 1, 1] = A[..., 1, 0] * B[..., 0, 1] + A[..., 1, 1] * B[..., 1, 1]
        return out.reshape(-1, 2, 2)
    return np.einsum("aij,bjk->abik", level, S).reshape(-1, N, N)


def _row_max_abs(level: np.ndarray) -> np.ndarray:
    """max |entry| of each matrix of the stack (a running maximum over the N² entries: numpy's reduction
    along a short last axis is several times slower)."""
    flat = level.reshape(level.shape[0], -1)
    out = np.abs(flat[:, 0])
    for j in range(1, flat.shape[1]):
        np.maximum(out, np.abs(flat[:, j]), out=out)
    return out


def _norms1(level: np.ndarray) -> np.ndarray:
    """‖P‖_1 (largest column sum of |entries|) of each matrix of the stack, as
    np.abs(level).sum(axis=1).max(axis=1) but by running sums and maxima for small N (faster)."""
    N = level.shape[1]
    if N > 8:
        return np.abs(level).sum(axis=1).max(axis=1)
    out = None
    for j in range(N):
        col = np.abs(level[:, 0, j])
        for i in range(1, N):
            col = col + np.abs(level[:, i, j])
        out = col if out is None else np.maximum(out, col)
    return out


def _digits(rows: np.ndarray, L: int, m: int) -> np.ndarray:
    """The words of the given rows of an exhaustive level of length L: row r is the word of r's L base-m
    digits, first letter most significant (the order _times makes); one row per word."""
    out = np.empty((len(rows), L), dtype=np.int64)
    r = np.asarray(rows, dtype=np.int64).copy()
    for i in range(L - 1, -1, -1):
        out[:, i] = r % m
        r //= m
    return out


def _largest(x: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k largest entries of x (all if fewer), in no particular order (introselect: linear
    time, where a full argsort of a 280k level cost more than its products)."""
    if k >= x.shape[0]:
        return np.arange(x.shape[0])
    return np.argpartition(-x, k)[:k]


def _scan(Tf: list[np.ndarray], max_length: int, deadline: float,
          beam_length: int | None = None) -> tuple[list[tuple[float, tuple]], int]:
    """Float proposals of spectrum-maximising products: [(rate, primitive word)] best first, with
    rate = ρ(T_w)^(1/|w|), and the exhaustively scanned length.

    ``deadline`` is a value of numbers.clock (CPU seconds). Every word of length ≤ the scanned length
    (≤ max_length, limited by SCAN_LIMIT and the deadline) is
    evaluated; beyond it, up to ``beam_length`` (default 3·max_length), a beam search keeps the BEAM
    products of each length with the largest spectral radius or norm and extends them. Proposals only.
    A scan that ran to its end (not cut by the deadline) is remembered for the same matrices and lengths:
    the answer is a function of them alone, so a repeated call returns the same list without recomputing.
    """
    key = (tuple((t.shape, t.tobytes()) for t in Tf), max_length, beam_length)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        out, scanned = _CACHE[key]
        return list(out), scanned
    out, scanned, complete = _scan_uncached(Tf, max_length, deadline, beam_length)
    if complete:
        _CACHE[key] = (list(out), scanned)
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    return out, scanned


def _scan_uncached(Tf, max_length, deadline, beam_length):
    m, N = len(Tf), Tf[0].shape[0]
    beam_length = beam_length or 3 * max_length
    scale = max(max(float(np.max(np.abs(np.linalg.eigvals(t)))) for t in Tf),
                max(float(np.abs(t).sum(axis=0).max()) for t in Tf) * 1e-6, 1e-300)
    S = np.stack(Tf) / scale
    level = S.copy()  # products of length L, row = word
    words = None  # the words of the rows; None while exhaustive: row r is then the word of r's base-m digits
    best: dict[tuple, float] = {}
    scanned = 0
    exhaustive = True
    complete = True
    base = None  # the unscaled rates of the current level (what the beam keeps)
    for L in range(1, beam_length + 1):
        if L > 1:
            if clock() > deadline:
                complete = False
                break
            if exhaustive and (L > max_length or level.shape[0] * m * max(N * N, 4) > SCAN_LIMIT * 4):
                exhaustive = False
            if not exhaustive and level.shape[0] > BEAM:
                r = base  # = _rates(level, L - 1, 1.0), computed with this level's rates
                nrm = _norms1(level)
                keep = np.union1d(_largest(r, BEAM // 2), _largest(nrm, BEAM // 2))
                level, words = level[keep], (_digits(keep, L - 1, m) if words is None else words[keep])
            level = _times(level, S)
            if words is not None or not exhaustive:
                if words is None:
                    words = _digits(np.arange(level.shape[0] // m), L - 1, m)
                words = np.hstack([np.repeat(words, m, axis=0), np.tile(np.arange(m), len(words)).reshape(-1, 1)])
            # keep the products away from overflow and underflow (rates use the true scale)
            mx = _row_max_abs(level)
            if np.any(mx > 1e100) or np.any((mx > 0) & (mx < 1e-100)):
                break
        rates, base = _level_rates(level, L, scale)
        if exhaustive:
            scanned = L
        for idx in _largest(rates, TOP):
            row = words[idx] if words is not None else _digits(np.array([idx]), L, m)[0]
            word = _primitive_root(tuple(int(x) for x in row))
            r = float(rates[idx])
            if r > best.get(word, -1.0):
                best[word] = r
    out = sorted(((r, w) for w, r in best.items()), key=lambda t: (-t[0], len(t[1]), t[1]))
    return out, scanned, complete


propose_products = _scan  # public name: float proposals of spectrum-maximising products


def word_rates(Tf: list[np.ndarray], words) -> list[tuple[float, tuple]]:
    """Float rates ρ(T_w)^(1/|w|) of the given words, [(rate, word)] best first in the order of
    propose_products (rate, then length, then word); words whose rate is not a positive finite float are
    left out. A few products instead of a scan (a warm start from words proposed nearby). Proposals only."""
    words = [w for w in dict.fromkeys(tuple(int(x) for x in w) for w in words) if w]
    if not words:
        return []
    # each partial product renormalised to max |entry| = 1, its logarithm kept: no overflow or underflow
    prods, logs, kept = [], [], []
    with np.errstate(all="ignore"):
        for w in words:
            P, lg = Tf[w[0]], 0.0
            for e in w[1:] + (None,):
                n = float(np.max(np.abs(P)))
                if not (n > 0 and math.isfinite(n)):
                    break
                P, lg = P / n, lg + math.log(n)
                if e is not None:
                    P = P @ Tf[e]
            else:
                prods.append(P)
                logs.append(lg)
                kept.append(w)
    words = kept
    if not words:
        return []
    with np.errstate(all="ignore"):
        rad = _radii(np.stack(prods))
        if rad is None:
            return []
        rates = [math.exp((math.log(float(x)) + lg) / len(w)) if x > 0 else 0.0
                 for x, lg, w in zip(rad, logs, words)]
    out = [(r, w) for r, w in zip(rates, words) if math.isfinite(r) and r > 0]
    return sorted(out, key=lambda t: (-t[0], len(t[1]), t[1]))
