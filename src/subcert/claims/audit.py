"""`subcert audit`: every claim of a claims file checked, one verdict each, in one data structure."""

from __future__ import annotations

import sys

from ..errors import DomainError, InputError
from .checks import CHECKS, KINDS, Context
from .conditions import Undecided
from .io import load_claims
from .model import AuditReport, ClaimResult, Verdict


def run_audit(path: str, progress=None) -> AuditReport:
    """Audit the claims file at ``path``. A claim whose check cannot decide gets 'undetermined' with the reason;
    a malformed claims file raises InputError (nothing is audited)."""
    cf = load_claims(path, KINDS)
    ctx = Context(cf.schemes, cf.designs)
    results = []
    for i, claim in enumerate(cf.claims):
        if progress:
            progress(i, len(cf.claims), claim.id)
        try:
            verdict = CHECKS[claim.kind](claim, ctx)
        except (Undecided, DomainError) as e:
            verdict = Verdict("undetermined", str(e))
        except InputError as e:
            raise e.located(file=path, key=f"claim {claim.id}") from None
        results.append(ClaimResult(claim, verdict))
    derived = {}
    for sid in cf.schemes:
        if cf.schemes[sid].is_parametric:
            eff = ctx.effective(sid)
            derived[sid] = {"effective_parameters": eff.rank, "invariant": eff.invariant_str()}
    return AuditReport(cf.paper, cf.files, results, derived, figures=cf.figures, context=ctx)


def progress_bar(stream=sys.stderr):
    """A one-line progress display for terminals (nothing when not a TTY)."""
    if not getattr(stream, "isatty", lambda: False)():
        return None

    def show(i, n, cid):
        width = 30
        done = int(width * i / max(n, 1))
        stream.write(f"\r[{'#' * done}{'.' * (width - done)}] {i}/{n} {cid[:40]:<40}")
        stream.flush()
        if i == n - 1:
            stream.write("\r" + " " * (width + 50) + "\r")
    return show

