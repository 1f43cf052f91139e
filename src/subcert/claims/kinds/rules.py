"""The ``rules`` kind: printed refinement rules p^{k+1}_{m i + r} = Σ a_idx p^k_{i + off} against the convention
p^{k+1}_i = Σ_j a_{i−mj} p^k_j, with the rules the check accepted as the certificate's refinement_rules step."""

from __future__ import annotations

from ...certify import writer as W
from ..model import Claim, Verdict
from ..registry import kind
from .common import fam_or_mask, proved, unproved

REFUTED = unproved("refuted refinement rules have no certificate form yet")


@kind("rules", required={"rules", "support"})
def check_rules(claim: Claim, ctx) -> Verdict:
    """The printed refinement rules p^{k+1}_{m i + r} = Σ a_idx p^k_{i + off} against p^{k+1}_i = Σ_j a_{i−mj} p^k_j.

    Proof of a confirmed verdict: one refinement_rules step of the printed rules on the stored mask (its range
    the printed support). A refuted verdict has no certificate form yet."""
    s = ctx.scheme(claim)
    m = s.arity
    seen: dict[int, tuple[int, int]] = {}
    for rule in claim.fields["rules"]:
        r = int(rule["residue"])
        for idx, off in rule["terms"]:
            if idx != r - m * off:
                return Verdict("refuted", f"rule {m}i+{r}: a_{idx} multiplies p_(i{off:+d}), but the convention "
                               f"p^(k+1)_i = sum_j a_(i-{m}j) p^k_j puts a_{r - m * off} there",
                               {"residue": r, "term": [idx, off], "expected_index": r - m * off}, proof=REFUTED)
            if idx in seen:
                return Verdict("refuted", f"a_{idx} occurs twice", {"index": idx}, proof=REFUTED)
            seen[idx] = (r, off)
    lo, hi = claim.fields["support"]
    printed = set(range(lo, hi + 1))
    if set(seen) != printed:
        missing = sorted(printed - set(seen))
        return Verdict("refuted", f"the rules do not use exactly the indices {lo}..{hi}", {"missing": missing},
                       proof=REFUTED)
    support = s.support()
    nz = [i for i, c in zip(range(support[0], support[1] + 1), s.mask()) if not c.is_zero()]
    if support != (lo, hi) or len(nz) != hi - lo + 1:
        return Verdict("refuted", f"the scheme's mask has support {list(support)}, not [{lo}, {hi}]",
                       {"support": list(support)}, proof=REFUTED)
    return Verdict("confirmed", f"{len(seen)} coefficients a_{lo}..a_{hi}, each once, each where the convention "
                   f"puts it; the rules use {sorted(len([1 for v in seen.values() if v[0] == r]) for r in range(m))} "
                   "points per residue; the mask has exactly this support",
                   {"points_per_rule": {str(r): sum(1 for v in seen.values() if v[0] == r) for r in range(m)}},
                   proof=_rules_step(claim, s))


def _rules_step(claim: Claim, s):
    is_fam, obj, shift = fam_or_mask(s)
    if [int(x) for x in claim.fields["support"]] != [shift, shift + len(obj.numerators if is_fam else obj) - 1]:
        return unproved("the printed support is not the stored mask's range")
    rules = [(int(r["residue"]), [(int(i), int(o)) for i, o in r["terms"]]) for r in claim.fields["rules"]]
    return proved([W.refinement_rules_step(obj, s.arity, rules, shift=shift)], [claim.scheme])
