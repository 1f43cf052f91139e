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
* Hölder exponent (docs/conventions.md): α = k − 1 − log_m ρ. The engine proves ρ_lo ≤ ρ ≤ ρ_hi and hence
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

# The package's public names, each from the submodule that defines it. Private helpers are imported from their
# submodule (e.g. ``from subcert.analysis.regularity.engine import _norm_bound``), never through here.
from .numbers import clock, simplest_between
from .matrices import compound2, difference_mask, product, subdivision_norm, to_float, transition_matrices
from .results import GridBest, HolderResult
from .search import propose_products, word_rates
from .polytope import Facets, dominant_eigenvectors, invariant_polytope, is_complex_dominant, l1_combination
from .holder import best_below
from .engine import holder_exponent
from .curves import best_on_grid, holder_curve, refined_curve

__all__ = [
    "HolderResult",
    "GridBest",
    "holder_exponent",
    "holder_curve",
    "refined_curve",
    "best_on_grid",
    "best_below",
    "difference_mask",
    "transition_matrices",
    "subdivision_norm",
    "simplest_between",
    "clock",
    "compound2",
    "product",
    "to_float",
    "propose_products",
    "word_rates",
    "Facets",
    "dominant_eigenvectors",
    "invariant_polytope",
    "is_complex_dominant",
    "l1_combination",
]
