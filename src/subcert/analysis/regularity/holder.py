"""Hölder exponents as certified rationals: α = k − 1 − log_m ρ bounded by rationals with small denominators, checked by integer-power inequalities; closed forms."""

from __future__ import annotations

from fractions import Fraction

from flint import arb, ctx

from .numbers import _arb_of, _arb_to_bounds, _floor, _pow_ge, _pow_le, simplest_between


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


def _alpha_bound(rho: Fraction, k: int, m: int, w: Fraction, upper: bool) -> Fraction:
    """A rational a/b (b ≤ ALPHA_DEN) bounding k − 1 − log_m ρ, checked exactly: from below, ρ^b ≤ m^((k−1)b − a);
    from above (``upper``), ρ^b ≥ m^((k−1)b − a)."""
    old = ctx.prec
    ctx.prec = 200
    try:
        lo, hi = _arb_to_bounds(_alpha_arb(rho, k, m))
    finally:
        ctx.prec = old
    # the upper bound is the lower bound of the negated quantity
    s, edge, holds = (-1, -hi, _pow_ge) if upper else (1, lo, _pow_le)
    while True:
        a = s * _holder_rational_below(edge, w)
        if holds(rho, a.denominator, m, (k - 1) * a.denominator - a.numerator):
            return a
        edge, w = edge - w, w * 2  # never expected (arb's endpoint is a valid bound)


def _alpha_lower(rho_hi: Fraction, k: int, m: int, w: Fraction) -> Fraction:
    """A rational a/b ≤ k − 1 − log_m ρ_hi (b ≤ ALPHA_DEN), checked exactly: ρ_hi^b ≤ m^((k−1)b − a)."""
    return _alpha_bound(rho_hi, k, m, w, upper=False)


def _alpha_upper(rho_lo: Fraction, k: int, m: int, w: Fraction) -> Fraction:
    """A rational a/b ≥ k − 1 − log_m ρ_lo (b ≤ ALPHA_DEN), checked exactly: ρ_lo^b ≥ m^((k−1)b − a)."""
    return _alpha_bound(rho_lo, k, m, w, upper=True)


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
