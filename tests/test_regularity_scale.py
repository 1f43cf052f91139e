"""The Hölder engine at scale: transition matrices of dimension 14 and more (Dubuc–Deslauriers 16-point,
N = 14), which used to stop with a float LinAlgError inside the LP proposal. The certificate is re-checked by
the fractions-only checker of test_regularity."""

from __future__ import annotations

import os
from fractions import Fraction as F

import numpy as np
from flint import arb, fmpq

from subcert.analysis.regularity import holder_exponent, transition_matrices
from subcert.analysis.regularity.polytope import _l1_basis
from subcert.scheme import load_scheme

from .conftest import ROOT
from .test_regularity import check_certificate

BENCH = os.path.join(ROOT, "bench", "schemes")


def test_dd16_certified_to_1e6():
    s = load_scheme(os.path.join(BENCH, "dubuc-deslauriers-16point.toml"))
    h = holder_exponent(s, max_seconds=10)
    assert h.certificate["index_range"]["N"] == 14
    assert h.method == "invariant-polytope" and not h.partial
    assert h.upper - h.lower <= 1e-6
    # the spectrum-maximising product is T_0: α = k − 1 − log_2 ρ(T_0), ρ(T_0) from FLINT's exact charpoly roots
    d = [fmpq(F(x).numerator, F(x).denominator) for x in h.certificate["difference_mask"]]
    T0 = transition_matrices(d, 2)[0]
    rho = max(abs(r) for r, _ in T0.charpoly().complex_roots())
    alpha = arb(h.k - 1) - rho.log() / arb(2).log()
    assert h.lower <= float(alpha.upper()) and float(alpha.lower()) <= h.upper
    check_certificate(h.certificate, h)


def test_lp_proposal_never_raises_on_singular_data():
    """Floats only propose: a degenerate vertex matrix gives None or a proposal, never LinAlgError."""
    V = np.array([[1.0, 1.0, 0.0], [1.0, 1.0 + 1e-17, 0.0], [0.0, 0.0, 0.0]])
    for x in (np.array([1.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([1.0, -1.0, 0.0])):
        out = _l1_basis(V, x)
        assert out is None or (isinstance(out[0], float) and all(0 <= c < 3 for c in out[1]))
