"""divide_sigma, the one σ_m-division of the untrusted code, against products built by multiplication."""

from __future__ import annotations

import random

import pytest
from flint import fmpq, fmpq_poly

from subcert.analysis.differences import divide_sigma


def _times_sigma(c: list, m: int) -> list:
    out = [c[0] - c[0]] * (len(c) + m - 1)
    for i, a in enumerate(c):
        for t in range(m):
            out[i + t] = out[i + t] + a
    return out


@pytest.mark.parametrize("seed", range(20))
def test_the_multiplicity_and_quotient_of_a_product_are_recovered(seed):
    rng = random.Random(seed)
    m = rng.randint(2, 4)
    # coefficients in Q[p]: a cofactor q = σ_m s + r with r ≠ 0 of degree < m − 1, so σ_m does not divide q
    def rand():
        return fmpq_poly([fmpq(rng.randint(-4, 4), rng.randint(1, 3)) for _ in range(3)])
    r = [rand() for _ in range(m - 1)]
    while all(x == 0 for x in r):
        r = [rand() for _ in range(m - 1)]
    s = [rand() for _ in range(rng.randint(0, 3))]
    q = _times_sigma(s, m) if s else [fmpq_poly([])] * (m - 1)
    q = [x + (r[i] if i < len(r) else 0) for i, x in enumerate(q)]
    while q[-1] == 0:
        q.pop()
    k = rng.randint(0, 3)
    a = q
    for _ in range(k):
        a = _times_sigma(a, m)
    assert divide_sigma(a, m) == (q, k)
    assert divide_sigma(a, m, times=max(0, k - 1))[1] == max(0, k - 1)
    # a nonzero remainder is seen: σ_m divides a, so it does not divide a + 1
    if k:
        assert divide_sigma([a[0] + 1] + a[1:], m)[1] == 0


def test_rational_coefficients_and_the_zero_polynomial():
    assert divide_sigma([fmpq(1), fmpq(2), fmpq(1)], 2) == ([fmpq(1)], 2)  # (1 + z)^2
    assert divide_sigma([fmpq(1), fmpq(1), fmpq(0)], 3) == ([fmpq(1), fmpq(1)], 0)  # degree < m − 1
    with pytest.raises(ValueError):
        divide_sigma([fmpq(0)], 2)
