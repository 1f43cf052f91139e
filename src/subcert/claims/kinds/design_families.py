"""The ``design_families`` kind: each printed solution family of a [[design]] table substituted into the design
equations, a failing one repaired by the least exact change, with one design_solution step per family (and per
repair) as the certificate, built from the relations and repairs the check decided with."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ...analysis.design import first_nonzero_point, fix_one_relation, resolved, solve_missing, substitute_all
from ...certify import writer as W
from ...exact import expr as _expr
from ...exact.ratfunc import RatFunc, RatFuncAlgebra, Ring, to_fraction
from ..model import Claim, Verdict
from ..registry import kind
from .common import correction, proved, unproved, witness
from .lemma24_lhs import design_values

SCOPE = ("each family is substituted into the design equations, which the checker recomputes from the printed "
         "ansatz, its elimination and the prescribed values; that the list holds every solution, and that a repair "
         "is the only one, is not certified")


@kind("design_families", required={"design", "families"})
def check_design_families(claim: Claim, ctx) -> Verdict:
    """Each printed solution family (relations var = expr) substituted into the design equations: a solution iff
    every equation vanishes identically. A family that fails is repaired, when possible, by the smallest exact
    change: one constant of a relation changed, or missing relations solved for (unique linear solution).

    Proof: per family a design_solution step (holds: a solution; fails: not one, a witness) and per repair one
    holding for the repaired relations (a correction); the checker recomputes the equations from the printed
    ansatz and the prescribed values. Completeness of the list and uniqueness of a repair are not certified."""
    did = str(claim.fields["design"])
    design, _ = ctx.design(did)
    ring = design.ring
    eqs = design.equations()
    params = [str(p) for p in ctx.designs[did]["parameters"]]
    rows, corrections, decided = [], [], []  # decided: (name, relations, solves, repaired relations or None, text)
    for fam in claim.fields["families"]:
        name = str(fam["name"])
        rel = {k: RatFunc.parse(ring, str(v), allow_z=False) for k, v in fam["relations"].items()}
        sub, target = substitute_all(eqs, ring, rel)
        bad = [e for e in sub if not e.is_zero()]
        row: dict[str, Any] = {"family": name, "relations": {k: str(v) for k, v in rel.items()}}
        if not bad:
            row["verdict"] = "solution"
            rows.append(row)
            decided.append((name, rel, True, None, None))
            continue
        row["verdict"] = "not a solution"
        w = first_nonzero_point(bad)
        if w:
            pt, e = w
            row["counterexample"] = {k: str(v) for k, v in pt.items()}
            row["value"] = str(e.value(pt))
        good = None
        fix = fix_one_relation(eqs, ring, rel)
        if fix is not None:
            row["correction"] = f"{fix[0]} = {fix[1]} (printed {rel[fix[0]]})"
            good = {**rel, fix[0]: RatFunc.const(ring, fix[1])}
        else:
            missing = solve_missing(eqs, ring, rel, [p for p in params if p not in rel])
            if missing is not None:
                row["correction"] = "add " + ", ".join(f"{k} = {v}" for k, v in missing.items())
                good = resolved(ring, {**rel, **missing})  # a printed relation may use a solved variable
        if "correction" in row:
            corrections.append(f"family {name}: {row['correction']}")
        rows.append(row)
        decided.append((name, rel, False, good, row.get("correction")))
    ev = {"families": rows, "equations": len(eqs)}
    proof = _steps(ctx, did, decided)
    wrong = [r for r in rows if r["verdict"] != "solution"]
    if not wrong:
        return Verdict("confirmed", "every printed family satisfies every design equation identically", ev,
                       proof=proof)
    names = f"famil{'y' if len(wrong) == 1 else 'ies'} " + ", ".join(r["family"] for r in wrong)
    first = next((r for r in wrong if "counterexample" in r), None)
    if first:
        ev["counterexample"], ev["value"] = first["counterexample"], first["value"]
    if len(corrections) == len(wrong):
        return Verdict("corrected", f"{names} do not solve the design equations as printed; each is repaired exactly "
                       "as stated", ev, correction="; ".join(corrections), proof=proof)
    return Verdict("refuted", f"{names} do not solve the design equations", ev, proof=proof)


def _steps(ctx, did: str, decided: list):
    """The design_solution steps of the families as decided (a repaired family: its repair as a correction)."""
    design, elim = ctx.design(did)
    d = ctx.designs[did]
    names = [str(x) for x in d["unknowns"]] + [str(x) for x in d["parameters"]]
    values = design_values(ctx, did, design)
    if isinstance(values, str):
        return unproved(values)
    read = ansatz_product(str(d["ansatz"]), names)
    if isinstance(read, str):
        return unproved(read)
    shift, factors = read
    src = (f"; the checker recomputes the equations from the printed ansatz (one product of its factors, "
           f"z^{shift}), the elimination {', '.join(f'{k} = {v}' for k, v in elim.items())} and the prescribed "
           f"values, phi(-x) = phi(x) as the [[design]] table prescribes them, phi = 0 at the other lattice points")

    def step(rel, note, expect="holds"):
        st = W.design_solution_step(names, design.m, design.tau, shift, [factors], values, rel,
                                    eliminate=elim, expect=expect)
        return {**st, "note": note + src}

    steps = []
    for name, rel, solves, good, text in decided:
        try:
            if solves:
                steps.append(step(rel, f"family {name} as printed solves every design equation"))
                continue
            steps.append(witness(step(rel, f"family {name} as printed: some design equation does not vanish "
                                           "identically", "fails")))
            if good is not None:
                steps.append(correction(step(good, f"family {name} repaired: {text}")))
        except ValueError as exc:
            return unproved(f"family {name}: the design_solution step does not agree with the verdict ({exc})")
    return proved(steps, [], SCOPE)


def ansatz_product(text: str, names: list[str]) -> tuple[int, list] | str:
    """(shift, factors) with the printed ansatz = z^shift · Π factors exactly (polynomials over z and ``names``),
    read from its parse tree: the rational constant first (omitted when 1), then each other factor of the
    top-level product in printed order, a power f^e as e copies of f (nested products and powers flattened);
    or the reason it is not such a product (a factor other than z^k that is not a polynomial, or a power
    of a factor beyond the degree limit)."""
    algebra = RatFuncAlgebra(Ring(tuple(names)))
    const, shift, factors = Fraction(1), 0, []

    def walk(tree, e: int) -> str | None:
        nonlocal const, shift
        op = tree[0]
        if e == 0:  # f^0 = 1
            return None
        if abs(e) > _expr.MAX_DEGREE:
            return "a factor of the ansatz is raised to a power beyond the degree limit"
        if op == "prod":
            for sym, sub in tree[1]:
                why = walk(sub, e if sym == "*" else -e)
                if why:
                    return why
            return None
        if op == "pow":
            return walk(tree[1], e * tree[2])
        if op == "neg":
            const *= (-1) ** e
            return walk(tree[1], e)
        if tree == ("name", "z"):
            shift += e
            return None
        v = _expr.evaluate(tree, algebra)
        if v.is_constant():
            if v.is_zero() and e < 0:
                return "the ansatz divides by zero"
            const *= to_fraction(v.constant_value()) ** e
            return None
        if e < 0 or not v.den.is_constant():
            return "a factor of the ansatz is not a polynomial"
        factors.extend([v.num * (1 / v.den.leading_coefficient())] * e)
        return None

    why = walk(_expr.parse(text, algebra.ring.names), 1)
    if why:
        return why
    return shift, ([{(0,) * (len(names) + 1): const}] if const != 1 else []) + factors
