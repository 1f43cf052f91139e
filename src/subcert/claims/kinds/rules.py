"""The ``rules`` kind: printed refinement rules p^{k+1}_{m i + r} = Σ a_idx p^k_{i + off} against the convention
p^{k+1}_i = Σ_j a_{i−mj} p^k_j. The checker decides the same from the claims and scheme files itself, so the
certificate carries no steps."""

from __future__ import annotations

from ..model import Claim, Verdict
from ..registry import kind
from .common import proved


@kind("rules", required={"rules", "support"})
def check_rules(claim: Claim, ctx) -> Verdict:
    """The printed refinement rules p^{k+1}_{m i + r} = Σ a_idx p^k_{i + off} against p^{k+1}_i = Σ_j a_{i−mj} p^k_j.

    Proof of a confirmed or refuted verdict: a certificate without steps, bound to the claims and scheme files (the
    checker compares the printed rules and support with the scheme file's mask itself)."""
    s = ctx.scheme(claim)
    m, proof = s.arity, proved([], [claim.scheme])
    seen: dict[int, tuple[int, int]] = {}
    for rule in claim.fields["rules"]:
        r = int(rule["residue"])
        for idx, off in rule["terms"]:
            if idx != r - m * off:
                return Verdict("refuted", f"rule {m}i+{r}: a_{idx} multiplies p_(i{off:+d}), but the convention "
                               f"p^(k+1)_i = sum_j a_(i-{m}j) p^k_j puts a_{r - m * off} there",
                               {"residue": r, "term": [idx, off], "expected_index": r - m * off}, proof=proof)
            if idx in seen:
                return Verdict("refuted", f"a_{idx} occurs twice", {"index": idx}, proof=proof)
            seen[idx] = (r, off)
    lo, hi = claim.fields["support"]
    printed = set(range(lo, hi + 1))
    if set(seen) != printed:
        missing = sorted(printed - set(seen))
        return Verdict("refuted", f"the rules do not use exactly the indices {lo}..{hi}", {"missing": missing},
                       proof=proof)
    support = s.support()
    nz = [i for i, c in zip(range(support[0], support[1] + 1), s.mask()) if not c.is_zero()]
    if support != (lo, hi) or len(nz) != hi - lo + 1:
        return Verdict("refuted", f"the scheme's mask has support {list(support)}, not [{lo}, {hi}]",
                       {"support": list(support)}, proof=proof)
    return Verdict("confirmed", f"{len(seen)} coefficients a_{lo}..a_{hi}, each once, each where the convention "
                   f"puts it; the rules use {sorted(len([1 for v in seen.values() if v[0] == r]) for r in range(m))} "
                   "points per residue; the mask has exactly this support",
                   {"points_per_rule": {str(r): sum(1 for v in seen.values() if v[0] == r) for r in range(m)}},
                   proof=proof)

