"""`subcert audit`: every claim of a claims file checked, one verdict each, in one data structure.

Guarantees: :func:`run_audit` decides the claims in file order (or only those named in ``only``, still in file
order) and hands each result to ``on_result`` as soon as its verdict is reached, so a caller can write that
claim's certificate before the next claim starts (a long audit interrupted half-way keeps what it decided).
With ``workers`` > 1 the long searches (:func:`ahead_tasks`) are shared with other processes, and the verdicts,
their evidence (but the seconds a search took) and the order are those of one process.

The searches done ahead (:func:`ahead_tasks`, :func:`search_ahead`, :func:`spawn_context`) are also what
`verify --workers` hands to its workers: the results are memoised (analysis.smoothness, analysis.regularity
.engine) and handed over, so that the process that audits the claim gets the same answers without a second
search.
"""

from __future__ import annotations

import multiprocessing
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Callable, Iterable

from ..analysis import smoothness as _smoothness
from ..analysis.regularity import engine as _engine
from ..analysis.regularity import refined_curve
from ..errors import DomainError, InputError, SubcertError
from .checks import CHECKS, KINDS, Context
from .conditions import Undecided
from .io import load_claims
from .model import AuditReport, ClaimResult, Verdict


def parse_only(text: str | Iterable[str] | None, file: str | None = None) -> list[str] | None:
    """The claim ids of ``--only ID,ID,...`` (a comma-separated string or a list of them), in the order given and
    without repeats; None for no selection. Raises InputError (key '--only') for an empty selection."""
    if text is None:
        return None
    items = [text] if isinstance(text, str) else list(text)
    ids: list[str] = []
    for item in items:
        for part in str(item).split(","):
            part = part.strip()
            if part and part not in ids:
                ids.append(part)
    if not ids:
        raise InputError("expected one or more claim ids separated by commas", file=file, key="--only")
    return ids


def run_audit(path: str, progress=None, only: Iterable[str] | None = None,
              on_result: Callable[[ClaimResult, AuditReport], None] | None = None, workers: int = 1) -> AuditReport:
    """Audit the claims file at ``path``. A claim whose check cannot decide gets 'undetermined' with the reason;
    a malformed claims file raises InputError (nothing is audited).

    ``only``: claim ids to audit (the others are skipped; the report holds the selected ones, in file order); an
    id the file does not have raises InputError (key '--only') naming the known ids, before anything is checked.
    ``progress``: called as ``progress(i, n, claim_id)`` before claim i of n and, when it has a ``done``
    attribute, ``progress.done(i, n, result, seconds)`` after it. ``on_result(result, report)``: called after
    each verdict with the report so far (its ``context`` holds the computations a certificate producer needs).
    ``workers`` > 1: that many processes in all (this one and ``workers - 1`` others) share the searches of
    the selected claims of AHEAD_KINDS, when there are at least MIN_AHEAD of them; see :class:`_Ahead`. The
    results are those of ``workers=1``."""
    cf = load_claims(path, KINDS)
    claims = cf.claims
    if only is not None:
        wanted = list(only)
        known = [c.id for c in claims]
        missing = [w for w in wanted if w not in known]
        if missing:
            raise InputError(f"no claim {', '.join(repr(m) for m in missing)} in the file (claims: "
                             f"{', '.join(known)})", file=path, key="--only")
        claims = [c for c in claims if c.id in set(wanted)]
    ctx = Context(cf.schemes, cf.designs)
    results: list[ClaimResult] = []
    report = AuditReport(cf.paper, cf.files, results, {}, figures=cf.figures, context=ctx)
    chosen = {c.id for c in claims}
    tasks = [t for t in _claim_tasks(cf) if t[1] in chosen] if int(workers) > 1 else []
    ahead = _Ahead(path, tasks, int(workers) - 1, cf, ctx) if len(tasks) >= MIN_AHEAD else None
    try:
        _decide_all(path, claims, ctx, results, report, progress, on_result, ahead)
    finally:
        if ahead is not None:
            ahead.close()
    for sid in cf.schemes:
        if cf.schemes[sid].is_parametric:
            eff = ctx.effective(sid)
            report.derived[sid] = {"effective_parameters": eff.rank, "invariant": eff.invariant_str()}
    if only is not None:  # the figures of claims not audited are not drawn
        report.figures = [f for f in cf.figures if f.get("claim") is None or f["claim"] in {c.id for c in claims}]
    return report


def _decide_all(path, claims, ctx, results, report, progress, on_result, ahead) -> None:
    """The verdicts of ``claims`` in order (run_audit's loop); ``ahead``: the searches shared with workers."""
    for i, claim in enumerate(claims):
        if progress:
            progress(i, len(claims), claim.id)
        t = time.perf_counter()
        if ahead is not None:
            ahead.before(claim.id)
        try:
            verdict = CHECKS[claim.kind](claim, ctx)
        except (Undecided, DomainError) as e:
            verdict = Verdict("undetermined", str(e))
        except InputError as e:
            if progress and hasattr(progress, "abort"):
                progress.abort()  # end the progress line: the error message gets a line of its own
            raise e.located(file=path, key=f"claim {claim.id}") from None
        results.append(ClaimResult(claim, verdict))
        if progress and hasattr(progress, "done"):
            progress.done(i, len(claims), results[-1], time.perf_counter() - t)
        if on_result:
            on_result(results[-1], report)


# the claim kinds whose cost is almost all in memoised searches: the true smoothness region
# (analysis.smoothness) and certified Hölder bounds (analysis.regularity.engine)
AHEAD_KINDS = ("smoothness", "example_interval", "regularity", "holder_order")
# the fewest such claims for which run_audit starts workers: a worker costs a fresh interpreter and its imports
# (about a second of CPU), which a claim or two of these kinds seldom pays back
MIN_AHEAD = 3


def _claim_tasks(cf) -> list[tuple[str, str]]:
    return [("claim", c.id) for c in cf.claims if c.kind in AHEAD_KINDS]


def ahead_tasks(path: str) -> list[tuple[str, str]]:
    """The longest searches of a claims file, in file order, each a task for :func:`search_ahead`:
    ("claim", id) for a claim of a kind in AHEAD_KINDS, then ("curve", id) for each figure with a Hölder
    curve; none if the file does not read (its audit says why)."""
    try:
        cf = load_claims(path, KINDS)
    except SubcertError:
        return []
    return _claim_tasks(cf) + [("curve", f["id"]) for f in cf.figures if f.get("curve")]


def search_ahead(path: str, what: str, ident: str) -> dict:
    """One claim checked, or one figure's Hölder curve computed, in this process, as the audit and
    review.build_figures do them; returns the results memoised ({"smoothness": ..., "holder": ...}: see
    install_memo) for another process, {} when an input error stops it (the audit of the whole file reports
    it). The memo is left as it was found (on: the entries stay here too). In a worker of :class:`_Ahead` the
    claims file is read once for all its tasks."""
    prev = _smoothness.use_memo(True), _engine.use_memo(True)
    try:
        cf, eff = _WORKER_FILES[path] if path in _WORKER_FILES else (load_claims(path, KINDS), {})
        if _IN_WORKER:
            _WORKER_FILES[path] = (cf, eff)
        if what == "claim":
            ctx = Context(cf.schemes, cf.designs)
            ctx._eff = eff  # exact and the same for every claim: computed once per file in a worker
            _search_claim(cf, ctx, ident)
        else:
            f = next(f for f in cf.figures if f["id"] == ident)
            c = f["curve"]
            refined_curve(cf.schemes[f["scheme"]], c["param"], c["lo"], c["hi"], c["points"], c["refine"],
                          dict(f["at"]))
        return {"smoothness": _smoothness.memo_entries(), "holder": _engine.memo_entries()}
    except SubcertError:
        return {}
    finally:
        _smoothness.use_memo(prev[0])
        _engine.use_memo(prev[1])


def _search_claim(cf, ctx: Context, ident: str) -> None:
    """Claim ``ident`` checked on ``ctx`` for its searches only (memoised; the verdict is the audit's). Whatever
    stops the check (an undecided claim, a bad field, a bug) is left to the claim's own check in the audit,
    which meets it again at that claim's turn, so that what the audit reports, and when, does not depend on
    the searches done ahead."""
    claim = next(c for c in cf.claims if c.id == ident)
    try:
        CHECKS[claim.kind](claim, ctx)
    except Exception:
        pass


_IN_WORKER = False  # set in the worker processes of _Ahead: they keep each claims file they read
_WORKER_FILES: dict[str, tuple] = {}  # {path: (the ClaimsFile, its effective parameters)} in such a worker


def _worker_start() -> None:
    global _IN_WORKER
    _IN_WORKER = True


def install_memo(found: dict) -> None:
    """Make what :func:`search_ahead` returned (in another process) the answers to the same searches here."""
    _smoothness.install_memo(found.get("smoothness", {}))
    _engine.install_memo(found.get("holder", {}))


def spawn_context():
    """The multiprocessing context of the worker processes: spawn, not fork (a fresh interpreter per worker,
    no inherited BLAS threads or open files)."""
    return multiprocessing.get_context("spawn")


class _Ahead:
    """The searches of ``tasks`` (("claim", id), in file order) shared between this process and ``workers``
    others. The workers take the tasks from the last claim backwards; this process audits the claims in order
    and, before a claim with a task (:meth:`before`), takes the task back when no worker has started it (the
    claim's own check then searches here), or else waits for the worker's result, doing meanwhile the first
    task no worker has started (checked on the audit's own context, for its searches), and installs the
    result in its memo. The memo (on while the audit runs) makes every answer the one a search in this process
    gives; a worker that fails (an error, a lost process) leaves the search to the claim's own check. No
    verdict is decided in a worker."""

    def __init__(self, path: str, tasks: list[tuple[str, str]], workers: int, cf, ctx: Context):
        self.path, self.cf, self.ctx = path, cf, ctx
        self.order = [ident for _, ident in tasks]
        self.prev = _smoothness.use_memo(True), _engine.use_memo(True)
        self.pool = ProcessPoolExecutor(max(1, workers), mp_context=spawn_context(), initializer=_worker_start)
        self.futures = {}
        # the workers start with Ctrl-C ignored (inherited), so that an interrupt reaches this process only,
        # which ends them (close), instead of each printing a traceback
        main = threading.current_thread() is threading.main_thread()
        prev = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
        try:
            for what, ident in reversed(tasks):
                self.futures[ident] = self.pool.submit(search_ahead, path, what, ident)
        finally:
            if main:
                signal.signal(signal.SIGINT, prev)

    def before(self, cid: str) -> None:
        """Make the searches of claim ``cid`` answered here (see the class)."""
        fut = self.futures.pop(cid, None)
        if fut is None or fut.cancel():
            return
        while not fut.done():
            mine = next((i for i in self.order if i in self.futures and self.futures[i].cancel()), None)
            if mine is None:
                wait([fut], return_when=FIRST_COMPLETED)
                break
            del self.futures[mine]
            _search_claim(self.cf, self.ctx, mine)  # memo on: its results stay here for the claim
        try:
            found = fut.result()
        except Exception:  # a worker that broke: the claim's own check searches here
            return
        install_memo(found)

    def close(self) -> None:
        """Stop the workers (those still searching are ended: nothing they find is needed any more) and put the
        memo back as it was."""
        busy = [f for f in self.futures.values() if not f.cancel() and not f.done()]
        procs = list((getattr(self.pool, "_processes", None) or {}).values()) if busy else []
        self.pool.shutdown(wait=not busy, cancel_futures=True)
        for p in procs:  # only after an error or an interrupt: a search whose claim was not reached
            p.terminate()
            p.join()
        _smoothness.use_memo(self.prev[0])
        _engine.use_memo(self.prev[1])


class ClaimProgress:
    """One line per claim on a terminal: ``[i/n] id ... verdict (seconds)`` on stderr; nothing when the stream
    is not a TTY (so logs and pipes stay clean). Use through :func:`claim_progress`."""

    def __init__(self, stream):
        self.stream = stream

    def __call__(self, i: int, n: int, cid: str) -> None:
        self.stream.write(f"[{i + 1}/{n}] {cid} ...")
        self.stream.flush()

    def done(self, i: int, n: int, result: ClaimResult, seconds: float) -> None:
        self.stream.write(f" {result.verdict.verdict} ({seconds:.1f} s)\n")
        self.stream.flush()

    def abort(self) -> None:
        self.stream.write(" stopped\n")
        self.stream.flush()


def claim_progress(stream=sys.stderr) -> ClaimProgress | None:
    """A per-claim progress reporter for ``run_audit`` when ``stream`` is a terminal, else None."""
    if not getattr(stream, "isatty", lambda: False)():
        return None
    return ClaimProgress(stream)
