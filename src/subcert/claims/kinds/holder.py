"""What the ``regularity`` and ``holder_order`` kinds (and certify/assemble.py's regularity_certificate) share:
the checker steps of the certified Hölder bounds of a :class:`~subcert.analysis.regularity.HolderResult` (its
engine certificate turned into spectral_lower, polytope_upper and norms_upper steps, alpha bounds rounded outward
to the denominators the checker accepts), and the evidence a verdict reports of them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq, fmpq_mat

from ...analysis.regularity import simplest_between
from ...certify import writer as W
from .common import F, numeric_mask

# an upper bound of the exponent is phi's only when phi's integer shifts are stable (docs/smoothness.md)
UNSTABLE = ("the certified upper bound {:.9f} is the difference scheme's; the integer shifts of phi are not proved "
            "stable (exact test on the symbol), so it does not bound phi's Hölder exponent")


@dataclass
class HolderSteps:
    m: int
    k: int
    steps: list
    said: list
    alpha_lower: Fraction | None = None  # proved α ≥ this (None: not certified)
    alpha_upper: Fraction | None = None  # proved α ≤ this
    exact: str | None = None

    def summary(self) -> str:
        head = f"alpha = {self.k} - 1 - log_{self.m} rho(T_0..T_{self.m - 1}) "
        if self.alpha_lower is not None and self.alpha_upper is not None:
            head += f"satisfies {self.alpha_lower} <= alpha <= {self.alpha_upper}"
        elif self.alpha_lower is not None:
            head += f"satisfies alpha >= {self.alpha_lower}"
        elif self.alpha_upper is not None:
            head += f"satisfies alpha <= {self.alpha_upper}"
        if self.exact:
            head += f"; the two rho bounds coincide, so alpha = {self.exact} exactly"
        return head + " (" + "; ".join(self.said) + ")"


def holder_steps(result, lower_side: bool = True, upper_side: bool = True) -> HolderSteps:
    """The checker steps of a convergent HolderResult: ``upper_side`` the ρ upper bound (α ≥ lower),
    ``lower_side`` the ρ lower bound (α ≤ upper)."""
    cert = result.certificate
    m, k = cert["m"], cert["k"]
    mask = [F(c) for c in cert["mask"]]
    N = cert["index_range"]["N"]
    T = W.transition_matrices(mask, m, k, N, 0)
    if [[[W.num(x) for x in row] for row in Te] for Te in T] != cert["matrices"]:
        raise ValueError("the engine's transition matrices differ from the certificate convention")
    out = HolderSteps(m, k, [], [])
    lower = cert.get("lower")
    if not lower_side:
        pass
    elif lower and lower.get("kind") == "real" and result.upper is not None:
        x0, x1 = (F(x) for x in lower["bracket"])
        if x0 == x1:  # a rational eigenvalue: chi(x0) = 0
            x0, x1 = (x0, x0 + 1) if x0 > 0 else (x0 - 1, x0)
        au = outward(result.upper, True)
        out.steps.append(W.spectral_lower_step(mask, m, k, N, 0, lower["product"], F(lower["rho"]), (x0, x1),
                                               alpha_upper=au))
        out.alpha_upper = au
        out.said.append(f"rho >= {lower['rho']} from an eigenvalue of the product {lower['product']}, so alpha <= "
                        f"{au}" + (f" (the engine's {result.upper} rounded up for the checker)" if au != result.upper
                                   else ""))
    elif lower:
        out.said.append(f"the engine's lower bound of rho (kind {lower.get('kind')!r}) has no checker step, so only "
                        "the lower bound of alpha is certified")
    else:
        out.said.append("no lower bound of rho was found, so only the lower bound of alpha is certified")
    upper = cert.get("upper") if upper_side else None
    if upper and upper.get("kind") == "polytope":
        K = len(upper["vertices"])
        dense = [[[Fraction(0)] * K for _ in range(K)] for _ in range(m)]
        for e, j, cs in upper["combinations"]:
            for t, c in cs:
                dense[e][j][t] = F(c)
        rho = F(upper["rho"])
        al = outward(result.lower, False)
        try:
            step = W.polytope_upper_step(mask, m, k, N, 0, rho, upper["vertices"], dense, alpha_lower=al)
        except ValueError:  # the writer's basis makes the residual test weaker: fall back to norms
            step = None
            upper = {"kind": "norms", "length": max(1, min(8, int(math.log(4000) / math.log(m))))}
        if step is not None:
            out.steps.append(step)
            out.alpha_lower = al
            out.said.append(f"rho <= {rho} by an invariant polytope with {K} vertices, so alpha >= {al}"
                            + (f" (the engine's {result.lower} rounded down for the checker)" if al != result.lower
                               else ""))
    if upper and upper.get("kind") == "norms":
        length = int(upper["length"])
        step = None
        if "rho" in upper:
            rho = F(upper["rho"])
            al = outward(result.lower, False)
            try:
                step = W.norms_upper_step(mask, m, k, N, 0, length, rho, alpha_lower=al)
                out.alpha_lower = al
            except ValueError:
                step = None
        if step is None:  # the checker takes max row sums: its own rho and alpha bounds
            rho = root_above(max_row_norm(T, length), length)
            out.alpha_lower = alpha_below(rho, k, m)
            step = W.norms_upper_step(mask, m, k, N, 0, length, rho, alpha_lower=out.alpha_lower)
        out.steps.append(step)
        out.said.append(f"rho <= {rho} by the norms of all products of length {length}, so alpha >= "
                        f"{out.alpha_lower}")
    rhos = {st["rho"] for st in out.steps}
    if out.alpha_lower is not None and out.alpha_upper is not None and result.exact and len(rhos) == 1:
        out.exact = result.exact
    return out


ALPHA_MAX_DEN = 10_000  # the checker refuses alpha bounds with larger denominators


def outward(x: Fraction, up: bool) -> Fraction:
    """The tightest simple rational beyond x (>= x if ``up``, else <=) with denominator <= ALPHA_MAX_DEN."""
    x = F(x)
    if x.denominator <= ALPHA_MAX_DEN:
        return x
    for e in range(9, 3, -1):
        w = Fraction(1, 10**e)
        c = simplest_between(x, x + w) if up else simplest_between(x - w, x)
        if c.denominator <= ALPHA_MAX_DEN:
            return c
    return Fraction(math.ceil(x * ALPHA_MAX_DEN) if up else math.floor(x * ALPHA_MAX_DEN), ALPHA_MAX_DEN)


def max_row_norm(T, length: int) -> fmpq:
    mats = [fmpq_mat(t) for t in T]
    N = len(T[0])
    level = [fmpq_mat(N, N, [int(i == j) for i in range(N) for j in range(N)])]
    for _ in range(length):
        level = [P * t for P in level for t in mats]
    return max(max(sum((abs(P[i, j]) for j in range(N)), fmpq(0)) for i in range(N)) for P in level)


def root_above(x, n: int) -> Fraction:
    """A simple rational r with r^n >= x (x >= 0), within a relative 1e-9."""
    x = F(x)
    if x == 0:
        return Fraction(1, 10**12)
    r = Fraction(float(x) ** (1.0 / n)).limit_denominator(10**9) * (1 + Fraction(1, 10**9))
    while r**n < x:
        r *= 1 + Fraction(1, 10**8)
    return r


def alpha_below(rho: Fraction, k: int, m: int) -> Fraction:
    """A rational a/b with rho^b <= m^((k−1)b − a), i.e. a/b <= k − 1 − log_m rho."""
    target = (k - 1) - math.log(rho) / math.log(m)
    for den in (10**4, 10**3, 100, 10):
        a = Fraction(math.floor(target * den) - 1, den)
        b = a.denominator
        lhs, rhs = rho**b, Fraction(m) ** ((k - 1) * b - a.numerator)
        if lhs <= rhs:
            return a
    return Fraction(math.floor(target) - 1)



def holder_mask(s, at):
    """(mask or Family, point or None) of the scheme ``s`` at the exact point ``at`` (all parameters fixed),
    or None when ``at`` does not fix every parameter."""
    if not s.is_parametric:
        return numeric_mask(s)[0], None
    fam, _ = W.family_from_laurent(s.symbol)
    if set(at) != set(fam.vars):
        return None
    return fam, {v: at[v] for v in fam.vars}


def holder_evidence(h) -> dict:
    """The certified Hölder bounds of ``h`` as a verdict's evidence."""
    return {"lower": None if h.lower is None else str(h.lower), "upper": None if h.upper is None else str(h.upper),
            "lower_float": h.lower_float, "upper_float": h.upper_float, "closed_form": h.exact,
            "method": h.method, "product": list(h.product), "smoothness_proved": h.smoothness_proved,
            "smoothness_refuted": h.smoothness_refuted}


def holder_at_witness(ctx, sid: str, point: dict, n: int) -> tuple[dict, str]:
    """What the regularity engine says at a witness of the norm criterion: is the printed C^n itself false
    there (certified α < n), true (α > n, beyond what the criterion proves), or undecided?"""
    h = ctx.holder(sid, {k: Fraction(v) for k, v in point.items()})
    ev = holder_evidence(h)
    if not h.convergent:
        return ev, " The scheme does not even converge there, so the printed C^%d is false at this point." % n
    if h.upper is not None and h.upper < n:
        return ev, (f" Beyond the criterion: the certified Hölder exponent there is at most {h.upper_float:.6f} < {n}, "
                    f"so the printed C^{n} is false at this point.")
    if h.lower is not None and h.lower > n:
        return ev, (f" Beyond the criterion: the certified Hölder exponent there is at least {h.lower_float:.6f} > {n}, "
                    f"so the scheme is C^{n} at this point; the print is true there but not proved by its criterion.")
    return ev, " The regularity engine does not decide C^%d at this point." % n
