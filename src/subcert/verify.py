"""`make verify`: re-prove every paper under proofs/, write the reports, re-check every certificate.

Each paper directory holds scheme files and claims files. For ``out``/<paper>/:
- every scheme file: ``<stem>.analysis.json`` (exact analysis and its stated facts; a fact that fails fails
  the run), appendix tables ``tables/<stem>/*.tex``, and certificates of the analysis and, for a scheme
  without parameters, of its Hölder bounds;
- every claims file: ``audit.json`` (one verdict per claim; refuted or corrected claims are findings about
  the paper, not failures of the run), one certificate per certifiable verdict under ``certificates/``
  (``certificates/index.json`` says which verdict has none and why), the figures, and the LaTeX certificate
  report ``certificate.tex``, compiled to PDF where TeX is installed (said plainly where it is not).
Then every certificate written is re-checked by the independent checker (certify/check.py, standard library
only); a certificate that does not check fails the run. Files are written atomically and are byte-identical
across runs on the same inputs (sorted keys, no timestamps).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import subcert

from .analysis import analyze, smoothness
from .analysis.regularity import engine, holder_exponent
from .certify import assemble
from .certify.assemble import repo_root
from .certify.writer import dumps
from .atomic import safe_filename as _safe
from .atomic import write_text
from .claims.audit import ahead_tasks as _ahead_tasks  # the searches done ahead: one home, shared with audit
from .claims.audit import install_memo, run_audit, spawn_context
from .claims.audit import search_ahead as _ahead
from .errors import InputError, SubcertError
from .facts import check_facts
from .report.latex import compile_pdf, render_certificate
from .report.tables import write_tables
from .review import TEX_PACKAGES, CertificateSink, build_figures, write_json_atomic
from .scheme import scheme_from_dict
from .scheme.io import read_toml
from .views.analysis_json import analysis_dict


def _paper_dirs(proofs: str) -> list[str]:
    if not os.path.isdir(proofs):
        raise InputError("not a directory", file=proofs)
    return sorted(d for d in os.listdir(proofs) if os.path.isdir(os.path.join(proofs, d)))


class _Run:
    """What one `verify` run wrote and found (the summary is printed from it)."""

    def __init__(self, out: str, stream):
        self.out, self.stream = out, stream
        self.statuses: Counter = Counter()
        self.verdicts: Counter = Counter()
        self.failures: list[str] = []
        self.certificates: list[str] = []
        self.uncertified: Counter = Counter()
        self.audits: list[str] = []
        self.tex: list[str] = []
        self.n_schemes = 0
        self.roots: dict[str, str] = {}  # certificates folder -> the root its input paths are relative to

    def say(self, line: str) -> None:
        print(line, file=self.stream)

    def write_certificate(self, path: str, cert: dict) -> None:
        write_text(path, dumps(cert))  # the project's one atomic writer, the writer's canonical bytes
        self.certificates.append(path)


def _clear_certificates(folder: str) -> None:
    """Certificates of an earlier run must not be re-checked as if this run had written them."""
    if os.path.isdir(folder):
        for f in os.listdir(folder):
            if f.endswith(".cert.json") or f in ("index.json", "checked.json"):
                os.unlink(os.path.join(folder, f))


def verify(proofs: str, out: str, stream=sys.stdout, tex: bool = True, workers: int = 1) -> int:
    """Analyse, audit, certify and report every paper under ``proofs``; write everything under ``out``.

    Returns 0 when every fact holds (or is honestly not checkable, with the reason), every file reads, every
    certificate checks and every report compiles where TeX is installed; 1 otherwise. ``tex=False`` skips
    the PDF (the .tex is still written). ``workers`` > 1 processes share the work (the command's default is
    the number of cores): each long search (claims.audit.ahead_tasks) is done in a worker first, then every
    scheme and claims file is handled in a worker, and the results are merged in file order, so the files
    written and the lines printed are those of one process (``workers=1``) whatever the number."""
    t0 = time.perf_counter()
    workers = max(1, int(workers))
    run = _Run(out, stream)
    jobs = []  # (paper, fname, path) in the order of the report
    for paper in _paper_dirs(proofs):
        pdir = os.path.join(proofs, paper)
        cert_dir = os.path.join(out, paper, "certificates")
        _clear_certificates(cert_dir)
        run.roots[os.path.normpath(cert_dir)] = repo_root(os.path.join(pdir, "x"))  # as the producers record
        jobs += [(paper, f, os.path.join(pdir, f)) for f in sorted(x for x in os.listdir(pdir) if x.endswith(".toml"))]
    pool = spawn_context().Pool(workers) if workers > 1 and len(jobs) > 1 else None
    try:
        results = _run_jobs(jobs, out, tex, pool)
        indexes: dict[str, dict] = {}
        for (paper, _fname, _path), res in zip(jobs, results):
            _merge(run, res)
            indexes.setdefault(paper, {}).update(res["index"])
        for paper, index in indexes.items():
            if index:
                write_json_atomic(os.path.join(out, paper, "certificates", "index.json"), index)
    except BaseException:
        if pool is not None:
            pool.terminate()  # an interrupt or a bug: the other workers' tasks are not waited for
        raise
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    n_ok = _check_all(run, workers)
    dt = time.perf_counter() - t0
    facts = ", ".join(f"{v} {k}" for k, v in sorted(run.statuses.items())) or "none"
    verdicts = ", ".join(f"{run.verdicts[k]} {k}" for k in ("confirmed", "refuted", "corrected", "undetermined"))
    run.say(f"verify: {run.n_schemes} schemes analysed (facts: {facts}); "
            f"{sum(run.verdicts.values())} claims audited ({verdicts}); "
            f"{n_ok} of {len(run.certificates)} certificates re-checked by the independent checker"
            + (f"; {sum(run.uncertified.values())} results without a certificate form yet" if run.uncertified else "")
            + f"; {dt:.1f} s")
    for a in run.audits:
        run.say(f"  audit {a}")
    for line in run.tex:
        run.say(f"  report {line}")
    for f in run.failures:
        run.say(f"  FAILED: {f}")
    return 1 if run.failures else 0


class _Lines:
    """A stream that keeps what a job prints, to be printed in file order by the parent."""

    def __init__(self):
        self.lines: list[str] = []

    def write(self, text: str) -> None:
        self.lines.append(text)

    def flush(self) -> None:
        pass


def _run_file(paper: str, fname: str, path: str, out: str, tex: bool, memo: dict | None = None) -> dict:
    """One scheme or claims file, as verify does it, in this process: what it wrote and found (picklable).
    ``memo``: results already computed for this file in other processes ({"smoothness": regions, "holder":
    Hölder bounds}, see _ahead), the same answers the searches here would give."""
    lines = _Lines()
    run = _Run(out, lines)
    index: dict[str, str] = {}
    prev = smoothness.use_memo(True), engine.use_memo(True)
    install_memo(memo or {})
    t = time.perf_counter()
    try:
        data = read_toml(path)
        if "claim" in data:
            _audit(run, path, paper, fname, index, tex)
        elif "arity" in data:
            _scheme(run, path, paper, fname, data, index)
        else:
            run.say(f"  {path}: neither a scheme nor a claims file; skipped")
            t = None
    except SubcertError as e:
        run.failures.append(f"{path}: {e}")
        run.say(f"  FAIL {path}: {e}")
    else:
        if t is not None:
            run.say(f"    ({time.perf_counter() - t:.2f} s)")
    finally:
        smoothness.use_memo(prev[0])
        engine.use_memo(prev[1])
    return {"text": "".join(lines.lines), "statuses": dict(run.statuses), "verdicts": dict(run.verdicts),
            "failures": run.failures, "certificates": run.certificates, "uncertified": dict(run.uncertified),
            "audits": run.audits, "tex": run.tex, "n_schemes": run.n_schemes, "index": index}


def _merge(run: _Run, res: dict) -> None:
    run.stream.write(res["text"])
    if hasattr(run.stream, "flush"):
        run.stream.flush()  # a job's lines appear as soon as the jobs before it are done
    run.statuses.update(res["statuses"])
    run.verdicts.update(res["verdicts"])
    run.failures += res["failures"]
    run.certificates += res["certificates"]
    run.uncertified.update(res["uncertified"])
    run.audits += res["audits"]
    run.tex += res["tex"]
    run.n_schemes += res["n_schemes"]


def _run_jobs(jobs: list, out: str, tex: bool, pool) -> list[dict]:
    """Every file's result, in the order of ``jobs``. With a pool: the longest searches first
    (claims.audit.ahead_tasks: one task each), then the claims files without such searches,
    then the scheme files; a claims file with searches is handed to the pool (with their results) as soon as
    they are done."""
    if pool is None:
        return [_run_file(paper, fname, path, out, tex) for paper, fname, path in jobs]
    claims = {path: _ahead_tasks(path) for _, fname, path in jobs if _is_claims(path)}
    ahead = {path: [pool.apply_async(_ahead, (path, what, ident)) for what, ident in tasks]
             for path, tasks in claims.items() if tasks}
    pending: dict[str, Any] = {}
    for paper, fname, path in sorted(jobs, key=lambda j: j[2] not in claims):
        if path not in ahead:
            pending[path] = pool.apply_async(_run_file, (paper, fname, path, out, tex))

    def launch(paper: str, fname: str, path: str) -> None:
        memo: dict | None = {"smoothness": {}, "holder": {}}
        try:
            for r in ahead[path]:
                for k, v in r.get().items():
                    memo[k].update(v)
        except Exception:  # a search that broke (not an input error: those come back empty) is done again there
            memo = None
        pending[path] = pool.apply_async(_run_file, (paper, fname, path, out, tex, memo))

    threads = {path: threading.Thread(target=launch, args=(paper, fname, path), daemon=True)
               for paper, fname, path in jobs if path in ahead}
    for t in threads.values():
        t.start()
    results = []
    for _, _, path in jobs:
        if path in threads:
            threads[path].join()
        results.append(pending[path].get())
    return results


def _is_claims(path: str) -> bool:
    try:
        return "claim" in read_toml(path)
    except SubcertError:
        return False


def _scheme(run: _Run, path: str, paper: str, fname: str, data: dict, index: dict) -> None:
    scheme = scheme_from_dict(data, file=path)
    an = analyze(scheme)
    results = check_facts(scheme)
    run.n_schemes += 1
    for r in results:
        run.statuses[r.status] += 1
        if r.status == "fails":
            run.failures.append(f"{path}: {r.key} ({r.quantity}): expected {r.expected!r}, "
                                f"computed {r.computed!r} {r.detail}".rstrip())
    stem = fname[: -len(".toml")]
    write_json_atomic(os.path.join(run.out, paper, f"{stem}.analysis.json"),
                      {"analysis": analysis_dict(an), "facts": [r.as_dict() for r in results]})
    cert_dir = os.path.join(run.out, paper, "certificates")
    holder_rows = []
    for what, make in (("analysis", lambda: assemble.analysis_certificate(scheme, an, path)),
                       ("regularity", lambda: _regularity_certificate(scheme, path, holder_rows))):
        cert, why = _split(make())
        key = f"{stem}.{what}"
        if cert is None:
            if why:
                index[key] = f"no certificate: {why}"
                run.uncertified[what] += 1
            continue
        out = os.path.join(cert_dir, f"{_safe(key)}.cert.json")
        run.write_certificate(out, cert)
        index[key] = os.path.basename(out)
    write_tables(scheme, os.path.join(run.out, paper, "tables", _safe(stem)), holder=holder_rows or None)
    counts = Counter(r.status for r in results)
    summary = ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) or "no facts"
    run.say(f"  {path}: analysed; facts: {summary}")


def _regularity_certificate(scheme, path: str, rows: list):
    """Hölder bounds of a scheme without parameters, certified (None for a family: no point to take)."""
    if scheme.is_parametric:
        return None
    h = holder_exponent(scheme)
    rows.append((scheme.name, h.lower if h.lower is not None else "-inf", h.upper if h.upper is not None else "inf",
                 h.exact))
    return assemble.regularity_certificate(scheme, h, path)


def _split(made):
    """A producer returns a certificate (a dict), or something falsy with a ``reason`` (NoCertificate), or
    None (nothing to certify)."""
    if isinstance(made, dict):
        return made, None
    return None, getattr(made, "reason", None)


def _audit(run: _Run, path: str, paper: str, fname: str, index: dict, tex: bool) -> None:
    cert_dir = os.path.join(run.out, paper, "certificates")
    sink = CertificateSink(cert_dir, path)  # each verdict's certificate is written as soon as it is reached
    report = run_audit(path, on_result=sink)
    stem = fname[: -len(".toml")].replace("claims", "audit")
    write_json_atomic(os.path.join(run.out, paper, f"{stem}.json"), report.as_dict())
    counts = report.counts()
    run.verdicts.update(counts)
    summary = ", ".join(f"{v} {k}" for k, v in counts.items())
    run.audits.append(f"{paper}: {summary}")
    run.certificates.extend(sink.written)
    if sink.missing():
        run.uncertified["audit"] += len(sink.missing())
    index.update(sink.index)
    paper_out = os.path.join(run.out, paper)
    figures = build_figures(report, os.path.join(paper_out, "figures"), paper_out)
    _tex_report(run, report, paper, figures, tex, dict(sink.index), dict(sink.checked))
    run.say(f"  {path}: audited {len(report.results)} claims: {summary}; {len(sink.written)} certificates")


def _tex_report(run: _Run, report, paper: str, figures: list, tex: bool, certificates: dict,
                checked: dict | None = None) -> None:
    folder = os.path.join(run.out, paper)  # beside audit.json, whatever the paper's id says
    path = os.path.join(folder, "certificate.tex")
    write_text(path, render_certificate(report, figures, tex_dir=os.path.abspath(folder),
                                                certificates=certificates, folder=f"reports/{paper}/certificates",
                                                cert_folder="certificates", checked=checked))
    if not tex:
        run.tex.append(f"{path} written (PDF not requested)")
        return
    ok, msg = compile_pdf(path)
    if ok:
        run.tex.append(msg)
    elif msg.startswith("TeX is not installed"):
        run.tex.append(msg + f" (install {TEX_PACKAGES} for the PDF)")
    else:
        run.failures.append(f"{path}: {msg}")


def _check_all(run: _Run, workers: int = 1) -> int:
    """Re-check every certificate this run wrote with ``python -m subcert.certify.check --root ROOT --json``
    (the independent checker, in its own process, reading the claims and scheme files itself); write what
    it verified beside the certificates (``certificates/checked.json``: one object per certificate with
    ``certificate``, ``claim``, ``verdict``, ``ok`` and ``reason``, the statement verified); count those
    that hold. Up to ``workers`` folders are checked at once; the results are read in folder order."""
    env = dict(os.environ)
    src = os.path.dirname(os.path.dirname(os.path.abspath(subcert.__file__)))
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    ok, folders = 0, {}
    for path in run.certificates:
        folders.setdefault(os.path.dirname(path), []).append(path)

    def check(item):
        folder, paths = item
        root = run.roots.get(os.path.normpath(folder), ".")
        return subprocess.run([sys.executable, "-m", "subcert.certify.check", "--root", root, "--json", *paths],
                              capture_output=True, text=True, env=env)

    items = sorted(folders.items())
    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        done = list(ex.map(check, items))
    for (folder, paths), r in zip(items, done):
        if r.returncode == 2 or not r.stdout.strip():
            run.failures.append(f"{folder}: certificates not checked: {r.stderr.strip() or 'no output'}")
            continue
        results = json.loads(r.stdout)
        for res in results:
            if res["ok"]:
                ok += 1
            else:
                run.failures.append(f"{res['certificate']}: certificate does not check: {res['reason']}")
            res["certificate"] = os.path.basename(res["certificate"])
        write_json_atomic(os.path.join(folder, "checked.json"), sorted(results, key=lambda x: x["certificate"]))
    return ok
