"""Claims of a paper and the verdicts of the audit: one data structure, rendered as JSON, text and LaTeX."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

VERDICTS = ("confirmed", "refuted", "corrected", "undetermined")


@dataclass(frozen=True)
class Claim:
    """One printed statement: where it is, what it says, what kind of check decides it, and its fields.

    ``fields`` (read by :func:`.io.load_claims`) are exactly the fields the kind declares in :mod:`.schema`,
    validated there: of the declared types and ranges, cross-references resolved, integer fields as ``int``."""

    id: str
    location: str
    statement: str
    kind: str
    scheme: str | None
    fields: dict[str, Any]
    note: str | None = None


@dataclass(frozen=True)
class Proof:
    """The certificate steps of a verdict, built by its claim kind's check from the very objects that decided it
    (claims/kinds/): ``steps`` are step dicts of :mod:`subcert.certify.writer` (each builder recomputed its
    statement and refused a false one), ``schemes`` the ids of the scheme files they bind to (in order),
    ``scope`` what the steps certify when it is less than the printed statement (appended to it), or None.
    ``reason`` instead of steps: why this verdict has no certificate form. Nothing here is trusted: the
    certificate assembled from it is re-checked by certify/check.py."""

    steps: tuple = ()
    schemes: tuple = ()
    scope: str | None = None
    reason: str | None = None


@dataclass
class Verdict:
    """confirmed: proved by exact arithmetic or rigorous enclosures; refuted: an exact witness is in
    ``evidence``; corrected: refuted, and ``correction`` is proved instead; undetermined: ``reason`` says why.
    ``proof``: the certificate steps the check built with the verdict (a :class:`Proof`), or None for a verdict
    the audit made of an error the check raised."""

    verdict: str
    reason: str
    evidence: dict[str, Any] = field(default_factory=dict)
    correction: str | None = None
    proof: Proof | None = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"unknown verdict {self.verdict!r}")


@dataclass
class ClaimResult:
    claim: Claim
    verdict: Verdict

    def as_dict(self) -> dict:
        d = {"id": self.claim.id, "location": self.claim.location, "kind": self.claim.kind,
             "statement": self.claim.statement, "verdict": self.verdict.verdict, "reason": self.verdict.reason,
             "evidence": self.verdict.evidence}
        if self.claim.scheme:
            d["scheme"] = self.claim.scheme
        if self.verdict.correction is not None:
            d["correction"] = self.verdict.correction
        for key in ("effective_parameters", "invariant"):  # the parameter analysis, at the top of its entry
            if key in self.verdict.evidence:
                d[key] = self.verdict.evidence[key]
        return d


@dataclass
class AuditReport:
    paper: dict[str, str]
    schemes: dict[str, str]  # id -> file
    results: list[ClaimResult]
    derived: dict[str, Any] = field(default_factory=dict)  # shared findings (effective parameters, ...)
    figures: list[dict] = field(default_factory=list)  # [[figure]] tables of the claims file, for the report
    context: Any = field(default=None, repr=False, compare=False)  # the audit's cached computations

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in VERDICTS}
        for r in self.results:
            out[r.verdict.verdict] += 1
        return out

    def as_dict(self) -> dict:
        return {"paper": self.paper, "schemes": self.schemes, "summary": self.counts(),
                "derived": self.derived, "claims": [r.as_dict() for r in self.results]}

    def to_text(self) -> str:
        lines = [f"audit: {self.paper.get('title', '')}"]
        width = max((len(r.claim.id) for r in self.results), default=10)
        for r in self.results:
            lines.append(f"  {r.claim.id.ljust(width)}  {r.verdict.verdict:<12}  {r.verdict.reason}")
        c = self.counts()
        lines.append("  " + ", ".join(f"{v} {k}" for k, v in c.items()))
        return "\n".join(lines)
