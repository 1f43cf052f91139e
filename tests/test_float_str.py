"""float_str (the 17-digit decimals of analyze) prints what mpmath's nstr prints, without loading mpmath."""

from __future__ import annotations

import random

import pytest
from flint import fmpq
from mpmath import mp, mpf

from subcert.views.analysis_json import float_str


def _mpmath(q: fmpq) -> str:
    with mp.workprec(80):
        return mp.nstr(mpf(int(q.p)) / int(q.q), 17)


def _samples(seed: int, n: int):
    rng = random.Random(seed)
    for _ in range(n):
        kind = rng.randrange(5)
        if kind == 0:
            p, q = rng.randint(-10**6, 10**6), rng.randint(1, 10**6)
        elif kind == 1:  # more bits than 80 in both
            p, q = rng.randint(-2**200, 2**200), rng.randint(1, 2**200)
        elif kind == 2:  # fixed point and scientific notation, both sides of the switch
            p, q = rng.randint(-10**30, 10**30), 10 ** rng.randint(0, 40)
        elif kind == 3:  # exact binary fractions
            p, q = rng.randint(-2**90, 2**90), 2 ** rng.randint(0, 300)
        else:  # within one unit of a half at the 18th digit: the rounding of the digits decides
            p, q = (rng.randint(10**16, 10**17) * 10 + 5) * 10 ** rng.randint(0, 5) + rng.choice([-1, 0, 1]), \
                10 ** rng.randint(10, 30)
        yield fmpq(p, q)


@pytest.mark.parametrize("seed", range(4))
def test_the_digits_are_mpmaths(seed):
    for q in _samples(seed, 3000):
        assert float_str(q) == _mpmath(q), q


@pytest.mark.parametrize("p, q", [(0, 1), (1, 1), (-1, 1), (1, 3), (-2, 3), (3, 4), (1, 10**5), (1, 10**6),
                                  (10**17 - 1, 1), (10**17, 1), (10**18 - 5, 1), (10**18 - 5, 10),
                                  (2**5000, 3), (-1, 2**4000)])
def test_edges(p, q):
    x = fmpq(p, q)
    assert float_str(x) == _mpmath(x)


def test_a_changed_digit_is_seen():
    assert float_str(fmpq(1, 3)) == "0.33333333333333333" and float_str(fmpq(2, 3)) == "0.66666666666666667"
    assert float_str(fmpq(10**20)) == "1.0e+20" and float_str(fmpq(1, 10**6)) == "1.0e-6"
