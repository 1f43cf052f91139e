"""Corrections in the paper's form: the minimal change to a printed formula (a missing factor, a digit, a
coefficient, a sign), stated on the printed formula itself, factored where the print is factored.

The audit (the checks of claims/kinds/) proves what is true; this module only says how little of the print has to change
to say it. Guarantees of :func:`erratum`:
- a change found here (a missing denominator factor, one integer of a printed term) is re-checked exactly here,
  with FLINT rational functions: the corrected printed formula equals the exact value the audit computed
  (``verified`` is then True); a change read off the audit's own corrections (boundary digits, rounded
  decimals, family relations) rests on the audit's proof, and ``verified`` says it was not re-derived here;
- nothing is guessed: where no minimal change is found the erratum carries the audit's correction as it stands;
- formulas are ASCII strings in the claims-file syntax (the report typesets them); nothing is evaluated except
  by the safe parser.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

from ..errors import DomainError, InputError
from ..exact.ratfunc import RatFunc, Ring, to_fraction
from .model import ClaimResult


@dataclass(frozen=True)
class Erratum:
    """One refuted or corrected statement: where, what to change (words with ASCII formulas), the printed
    formula and the corrected one (None when the statement is not a formula), and whether the change was
    re-checked exactly here."""

    claim_id: str
    location: str
    verdict: str
    change: str
    printed: str | None
    corrected: str | None
    verified: bool = False


_NAME = re.compile(r"[A-Za-z_]\w*")
_INT = re.compile(r"(?<![\w^.])\d+(?![\w.])")  # an integer literal: not an exponent, not part of a name/decimal


def _ring_for(*texts: str) -> Ring:
    names = set()
    for t in texts:
        names |= set(_NAME.findall(t))
    return Ring(tuple(sorted(names - {"z", "sqrt"})))


def _rf(ring: Ring, text: str) -> RatFunc:
    return RatFunc.parse(ring, text)


def _matching_paren(text: str, start: int) -> int | None:
    depth = 0
    for i in range(start, len(text)):
        if text[i] == "(":
            depth += 1
        elif text[i] == ")":
            depth -= 1
            if depth == 0:
                return i
    return None


def insert_denominator_factor(text: str, factor: str, sep: str = "*") -> str | None:
    """``text`` with ``factor`` appended to its first parenthesised denominator ``/(…)`` (the printed form kept:
    ``-1/(10368*z^13*(48 + …))`` becomes ``-1/(10368*z^13*(48 + …)*(F))``), or None when it has none."""
    i = text.find("/(")
    if i < 0:
        return None
    j = _matching_paren(text, i + 1)
    if j is None:
        return None
    return text[:j] + f"{sep}({factor})" + text[j:]


def _symbol_erratum(r: ClaimResult) -> Erratum | None:
    ev, c = r.verdict.evidence, r.claim
    R = ev.get("printed_over_actual")
    expected = c.fields.get("expected")
    if not isinstance(R, str) or not isinstance(expected, str):
        return None
    expected = " ".join(expected.split())
    corrected = insert_denominator_factor(expected, R)
    if corrected is None:
        return None
    try:  # the corrected print is the printed one divided by R, exactly
        ring = _ring_for(expected, R)
        ok = _rf(ring, corrected) * _rf(ring, R) == _rf(ring, expected)
    except (InputError, DomainError, ZeroDivisionError):
        return None
    if not ok:
        return None
    short_p = _statement_formula(c.statement)
    short_c = insert_denominator_factor(short_p, R, " ") if short_p else None
    return Erratum(c.id, c.location, r.verdict.verdict,
                   f"the denominator lacks the factor ({R}); with it, a(1) = m as the sum rules require",
                   short_p or expected, short_c or corrected, True)


def _statement_formula(statement: str) -> str | None:
    """The formula of a statement ``lhs = rhs`` (the printed right-hand side, abbreviations kept)."""
    if " = " not in statement:
        return None
    lhs, _, rhs = statement.partition(" = ")
    return lhs.strip() + " = " + rhs.strip() if len(lhs) <= 12 else None


def _boundary_erratum(r: ClaimResult) -> Erratum | None:
    parts, printed, corrected = [], [], []
    for b in r.verdict.evidence.get("branches", []):
        diffs = b.get("differences")
        if not diffs or "corrected_curve" not in b:
            continue
        where = " and ".join(b.get("where", []))
        for d in diffs:
            m = re.fullmatch(r"(\w+): printed (\S+), correct (\S+)", d)
            parts.append(f"for {where}: the {m.group(1)} {m.group(2)} should read {m.group(3)}" if m
                         else f"for {where}: {d}")
        printed.append(b["curve"])
        corrected.append(b["corrected_curve"])
    if not parts:
        return None
    c = r.claim
    return Erratum(c.id, c.location, r.verdict.verdict, "; ".join(parts), "; ".join(printed), "; ".join(corrected))


def _term_fix(term: str, monomial: str, printed: Fraction, exact: Fraction) -> tuple[str, str, str] | None:
    """One integer of the printed ``term`` whose change moves the coefficient of ``monomial`` from ``printed``
    to ``exact`` and changes nothing else: (old literal, new literal, corrected term), re-checked exactly."""
    try:
        ring = _ring_for(term, monomial)
        P = _rf(ring, term)
        M = _rf(ring, monomial) if monomial != "1" else RatFunc.const(ring, 1)
    except (InputError, DomainError, ZeroDivisionError):
        return None
    pd, md, mn = P.den.to_dict(), M.den.to_dict(), M.num.to_dict()
    if len(pd) != 1 or len(md) != 1 or len(mn) != 1 or list(mn.values())[0] != 1:
        return None  # a polynomial term and a bare monomial only
    (exps, _), = mn.items()
    have = to_fraction(P.num.to_dict().get(exps, 0)) / to_fraction(list(pd.values())[0])
    if have != printed:
        return None  # not the printed term the audit's difference is about
    delta = exact - printed
    for mt in _INT.finditer(term):
        v = int(mt.group())
        bumped = term[:mt.start()] + str(v + 1) + term[mt.end():]
        try:
            A = _rf(ring, bumped) - P  # the term is affine in this literal: A is its coefficient
        except (InputError, DomainError, ZeroDivisionError):
            continue
        q = A / M
        if A.is_zero() or not q.is_constant():
            continue
        step = Fraction(int(q.constant_value().p), int(q.constant_value().q))
        new = Fraction(v) + delta / step
        if new.denominator != 1 or new < 0:
            continue
        fixed = term[:mt.start()] + str(new.numerator) + term[mt.end():]
        try:
            if _rf(ring, fixed) - P == M * RatFunc.const(ring, delta):
                return mt.group(), str(new.numerator), fixed
        except (InputError, DomainError, ZeroDivisionError):
            continue
    return None


_NORM_DIFF = re.compile(r"in the printed term (.+): ([^:]+): printed (-?\d+), exact (-?\d+)")


def _norm_erratum(r: ClaimResult) -> Erratum | None:
    c, ev = r.claim, r.verdict.evidence
    terms = [t[1] for cl in c.fields.get("classes", []) if isinstance(cl, dict)
             for t in cl.get("terms", []) if isinstance(t, (list, tuple)) and len(t) == 2 and isinstance(t[1], str)]
    parts, printed, corrected, verified = [], [], [], True
    for d in ev.get("differences", []):
        for msg in d.get("terms", []) if isinstance(d, dict) else []:
            m = _NORM_DIFF.fullmatch(msg)
            if not m:
                continue
            mono, p, e = m.group(2).strip(), Fraction(m.group(3)), Fraction(m.group(4))
            for term in terms:
                fix = _term_fix(term, mono, p, e)
                if fix is None:
                    continue
                old, new, fixed = fix
                where = "the constant term" if mono == "1" else f"the coefficient of {mono}"
                parts.append(f"in the numerator {term}: {old} should read {new} ({where} is {e}, not {p})")
                printed.append(term)
                corrected.append(fixed)
                break
            else:
                verified = False
                parts.append(msg)
    if not parts:
        return None
    return Erratum(c.id, c.location, r.verdict.verdict, "; ".join(parts),
                   "; ".join(printed) or None, "; ".join(corrected) or None, verified and bool(printed))


_DEC_INTERVAL = re.compile(r"\s*(-?\d+(?:\.\d+)?) < (\w+) < (-?\d+(?:\.\d+)?)")


def _interval_erratum(r: ClaimResult) -> Erratum | None:
    c, corr = r.claim, r.verdict.correction or ""
    m = _DEC_INTERVAL.match(corr)
    iv = c.fields.get("interval")
    if not m or not isinstance(iv, (list, tuple)) or len(iv) != 2:
        return None
    lo, p, hi = m.groups()
    changes = [f"the {side} end {old} should read {new}" for side, old, new in
               (("lower", str(iv[0]), lo), ("upper", str(iv[1]), hi)) if old != new]
    rest = corr[m.end():].strip()
    why = " " + rest if rest.startswith("(") else ""
    return Erratum(c.id, c.location, r.verdict.verdict, "; ".join(changes) + why,
                   f"{iv[0]} < {p} < {iv[1]}", f"{lo} < {p} < {hi}")


def _families_erratum(r: ClaimResult) -> Erratum | None:
    c, parts, printed, corrected = r.claim, [], [], []
    for f in r.verdict.evidence.get("families", []):
        corr = f.get("correction")
        if not corr:
            continue
        m = re.fullmatch(r"(\w+) = (.+) \(printed (.+)\)", corr)
        if m:
            parts.append(f"solution {f['family']}): {m.group(1)} = {m.group(3)} should read "
                         f"{m.group(1)} = {m.group(2)}")
            printed.append(f"solution {f['family']}): {m.group(1)} = {m.group(3)}")
            corrected.append(f"solution {f['family']}): {m.group(1)} = {m.group(2)}")
        else:
            parts.append(f"solution {f['family']}): {corr}")
    if not parts:
        return None
    return Erratum(c.id, c.location, r.verdict.verdict, "; ".join(parts),
                   "; ".join(printed) or None, "; ".join(corrected) or None)


def _skeleton(text: str) -> tuple[str, list[str]]:
    norm = " ".join(text.replace("*", " ").split())
    parts = re.split(r"(\d+)", norm)
    return "#".join(parts[::2]), parts[1::2]


def number_changes(printed: str, corrected: str) -> list[tuple[str, str]] | None:
    """The integers that differ between two formulas that are the same but for integers (at most two
    changed), as (printed, corrected) pairs; None when they differ otherwise."""
    sp, np_ = _skeleton(printed)
    sc, nc = _skeleton(corrected)
    if sp != sc:
        return None
    changed = [(a, b) for a, b in zip(np_, nc) if a != b]
    return changed if 0 < len(changed) <= 2 else None


def _region_erratum(r: ClaimResult) -> Erratum | None:
    c, corr = r.claim, r.verdict.correction or ""
    anys = c.fields.get("any_of")
    if not isinstance(anys, list) or "exactly for: " not in corr:
        return None
    bounds = [side.strip() for branch in anys if isinstance(branch, list) for cond in branch
              if isinstance(cond, str) for side in cond.split(" < ")]
    new = [side.strip() for part in corr.split("exactly for: ", 1)[1].split(", or ") for cond in part.split(" and ")
           for side in cond.split(" < ")]
    changes: list[str] = []
    for b in bounds:
        if b in new:
            continue
        for n in new:
            ch = number_changes(b, n)
            if ch:
                text = ", ".join(f"{x} should read {y}" for x, y in ch)
                if text not in changes:
                    changes.append(text)
                break
    if not changes:
        return None
    printed = " or ".join("(" + " and ".join(branch) + ")" for branch in anys)
    return Erratum(c.id, c.location, r.verdict.verdict,
                   "in the printed bounds: " + "; ".join(changes) + " (every other bound as printed)",
                   printed, corr.split("exactly for: ", 1)[1])


def _rule_erratum(r: ClaimResult) -> Erratum | None:
    """A printed product formula whose factor differs from the proven one by one symbol, e.g. (tau - 1) for
    (tau - l): the change is that symbol, stated on the printed product."""
    c, corr = r.claim, r.verdict.correction or ""
    factor = c.fields.get("factor")
    m = re.search(r"prod_\{(\w)=0\}\^\{[^}]*\} \(([^()]*)\)", corr)
    if not isinstance(factor, str) or not m:
        return None
    new = m.group(2).strip()
    pm = re.search(r"(\S+ = m\*? ?prod_\{\w=0\}\^\{[^}]*\}) \(" + re.escape(factor) + r"\)", c.statement)
    if not pm or new == factor.strip():
        return None
    head = pm.group(1)
    return Erratum(c.id, c.location, r.verdict.verdict, f"the factor ({factor}) should read ({new})",
                   f"{head} ({factor})", f"{head} ({new})")


_BUILDERS = {"reproduction_rule": _rule_erratum, "boundary": _boundary_erratum, "norm_classes": _norm_erratum, "example_interval": _interval_erratum,
             "design_families": _families_erratum, "region": _region_erratum}


def erratum(r: ClaimResult) -> Erratum | None:
    """The erratum of a refuted or corrected verdict (None for confirmed and undetermined ones)."""
    v, c = r.verdict, r.claim
    if v.verdict not in ("refuted", "corrected"):
        return None
    build = _symbol_erratum if (c.kind == "value" and "printed_over_actual" in v.evidence) else _BUILDERS.get(c.kind)
    e = build(r) if build else None
    if e is not None:
        return e
    if v.correction:
        return Erratum(c.id, c.location, v.verdict, v.correction, c.statement, v.correction)
    return Erratum(c.id, c.location, v.verdict, "false as printed: " + v.reason, c.statement, None)


def errata(results) -> list[Erratum]:
    """The errata of an audit's results, in the order of the claims file."""
    return [e for e in (erratum(r) for r in results) if e is not None]
