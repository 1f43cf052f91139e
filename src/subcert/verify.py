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
import sys
import time
from collections import Counter

from .analysis import analyze
from .atomic import safe_filename as _safe
from .atomic import write_text
from .claims.audit import run_audit
from .errors import InputError, SubcertError
from .facts import check_facts
from .scheme import scheme_from_dict
from .scheme.io import read_toml


def write_json_atomic(path: str, data, *, key: str | None = None) -> None:
    """Write JSON to ``path`` with :func:`subcert.atomic.write_text` (atomic for a regular file, direct for a
    device or FIFO): never a half-written report; OutputError naming ``path`` (and ``key``) on failure."""
    write_text(path, json.dumps(data, indent=2, sort_keys=True, ensure_ascii=False) + "\n", key=key)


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

    def say(self, line: str) -> None:
        print(line, file=self.stream)

    def write_certificate(self, path: str, cert: dict) -> None:
        from .certify.writer import dumps

        write_text(path, dumps(cert))  # the project's one atomic writer, the writer's canonical bytes
        self.certificates.append(path)


def _clear_certificates(folder: str) -> None:
    """Certificates of an earlier run must not be re-checked as if this run had written them."""
    if os.path.isdir(folder):
        for f in os.listdir(folder):
            if f.endswith(".cert.json") or f == "index.json":
                os.unlink(os.path.join(folder, f))


def verify(proofs: str, out: str, stream=sys.stdout, tex: bool = True) -> int:
    """Analyse, audit, certify and report every paper under ``proofs``; write everything under ``out``.

    Returns 0 when every fact holds (or is honestly not checkable, with the reason), every file reads, every
    certificate checks and every report compiles where TeX is installed; 1 otherwise. ``tex=False`` skips
    the PDF (the .tex is still written)."""
    t0 = time.perf_counter()
    run = _Run(out, stream)
    for paper in _paper_dirs(proofs):
        pdir = os.path.join(proofs, paper)
        cert_dir = os.path.join(out, paper, "certificates")
        _clear_certificates(cert_dir)
        index: dict[str, str] = {}
        for fname in sorted(f for f in os.listdir(pdir) if f.endswith(".toml")):
            path = os.path.join(pdir, fname)
            t = time.perf_counter()
            try:
                data = read_toml(path)
                if "claim" in data:
                    _audit(run, path, paper, fname, index, tex)
                elif "arity" in data:
                    _scheme(run, path, paper, fname, data, index)
                else:
                    run.say(f"  {path}: neither a scheme nor a claims file; skipped")
                    continue
            except SubcertError as e:
                run.failures.append(f"{path}: {e}")
                run.say(f"  FAIL {path}: {e}")
                continue
            run.say(f"    ({time.perf_counter() - t:.2f} s)")
        if index:
            write_json_atomic(os.path.join(cert_dir, "index.json"), index)
    n_ok = _check_all(run)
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


def _scheme(run: _Run, path: str, paper: str, fname: str, data: dict, index: dict) -> None:
    from .certify import producers
    from .report.tables import write_tables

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
                      {"analysis": an.as_dict(), "facts": [r.as_dict() for r in results]})
    cert_dir = os.path.join(run.out, paper, "certificates")
    holder_rows = []
    for what, make in (("analysis", lambda: producers.analysis_certificate(scheme, an, path)),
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
    from .analysis.regularity import holder_exponent
    from .certify import producers

    h = holder_exponent(scheme)
    rows.append((scheme.name, h.lower if h.lower is not None else "-inf", h.upper if h.upper is not None else "inf"))
    return producers.regularity_certificate(scheme, h, path)


def _split(made):
    """A producer returns a certificate (a dict), or something falsy with a ``reason`` (NoCertificate), or
    None (nothing to certify)."""
    if isinstance(made, dict):
        return made, None
    return None, getattr(made, "reason", None)


def _audit(run: _Run, path: str, paper: str, fname: str, index: dict, tex: bool) -> None:
    from .certify import producers

    report = run_audit(path)
    stem = fname[: -len(".toml")].replace("claims", "audit")
    write_json_atomic(os.path.join(run.out, paper, f"{stem}.json"), report.as_dict())
    counts = report.counts()
    run.verdicts.update(counts)
    summary = ", ".join(f"{v} {k}" for k, v in counts.items())
    run.audits.append(f"{paper}: {summary}")
    cert_dir = os.path.join(run.out, paper, "certificates")
    made = producers.audit_certificates(report, path)
    n_cert = 0
    for r in report.results:
        cid = r.claim.id
        cert, why = _split(made.get(cid))
        if cert is None:
            index[cid] = f"no certificate: {why or 'none produced'}"
            run.uncertified["audit"] += 1
            continue
        out = os.path.join(cert_dir, f"{_safe(cid)}.cert.json")
        run.write_certificate(out, cert)
        index[cid] = os.path.basename(out)
        n_cert += 1
    figures = _figures(report, os.path.join(run.out, paper))
    _tex_report(run, report, paper, figures, tex, {k: v for k, v in index.items() if k in {r.claim.id for r in report.results}})
    run.say(f"  {path}: audited {len(report.results)} claims: {summary}; {n_cert} certificates")


def _figures(report, paper_out: str) -> list:
    """The claims file's [[figure]] entries and one picture per pencil region claim, as report Figures."""
    from .report.figures import make_figures
    from .report.latex import Figure

    figdir = os.path.join(paper_out, "figures")
    out = []
    for f in report.figures:
        scheme = report.context.schemes[f["scheme"]]
        if f.get("curve"):
            out.append(_holder_curve(f, scheme, figdir, paper_out))
            continue
        paths = make_figures(scheme, figdir, [(f["id"], dict(f["at"]))], steps=f["steps"])
        for p in paths:
            if not p.endswith(".pdf"):
                continue
            base = os.path.basename(p)
            what = ("limit curve after %d step(s) against the control polygon" % f["steps"] if base.startswith("limit")
                    else "the basic limit function" if base.startswith("phi-" + f["id"])
                    else "a derivative of the basic limit function (drawn where the criterion proves it exists)")
            out.append(Figure(os.path.relpath(p, paper_out), f"{f['caption']}: {what}", f.get("claim")))
    out.extend(_region_figures(report, figdir, paper_out))
    return out


def _holder_curve(f: dict, scheme, figdir: str, paper_out: str):
    """The certified Hölder exponent along one parameter (a [[figure]] with ``curve``), with the best point."""
    from .analysis.regularity import refined_curve
    from .report.latex import Figure
    from .report.region_figures import holder_curve_figure

    c = f["curve"]
    best, h = refined_curve(scheme, c["param"], c["lo"], c["hi"], c["points"], c["refine"], dict(f["at"]))
    paths = holder_curve_figure(best, c["param"], os.path.join(figdir, f"holder-{_safe(f['id'])}"))
    return Figure(os.path.relpath(paths[0], paper_out), f"{f['caption']}. Certified: {best.statement}", f.get("claim"))


def _region_figures(report, figdir: str, paper_out: str) -> list:
    from .claims.checks import _branches
    from .report.latex import Figure
    from .report.region_figures import pencil_region_figure

    ctx, out = report.context, []
    for r in report.results:
        if r.claim.kind != "region" or "certified_t_region" not in r.verdict.evidence:
            continue
        s = ctx.schemes[r.claim.scheme]
        eff = ctx.effective(r.claim.scheme)
        n, L = int(r.claim.fields["smoothness"]), int(r.claim.fields["L"])
        reg, _ = ctx.t_region(r.claim.scheme, n + 1, L)
        x, y = s.params
        stem = _safe(r.claim.id, dots=False)  # no dots: the stem must not look like an extension
        paths = pencil_region_figure(os.path.join(figdir, f"region-{stem}"), s.params,
                                     (eff.apex[x], eff.apex[y]), _branches(r.claim, s.params),
                                     [(iv.lower, iv.upper) for iv in reg.intervals], eff.invariant_str(),
                                     f"{r.claim.id}: C^{n}, L = {L}")
        out.append(Figure(os.path.relpath(paths[0], paper_out),
                          f"{r.claim.id}: the printed set (red) and the exact criterion region (green) in the "
                          f"coordinates ({x}, t), t the invariant of the pencil", r.claim.id))
    return out


def _tex_report(run: _Run, report, paper: str, figures: list, tex: bool, certificates: dict) -> None:
    from .report.latex import compile_pdf, render_certificate

    folder = os.path.join(run.out, paper)  # beside audit.json, whatever the paper's id says
    path = os.path.join(folder, "certificate.tex")
    write_text(path, render_certificate(report, figures, tex_dir=os.path.abspath(folder),
                                                certificates=certificates, folder="."))
    if not tex:
        run.tex.append(f"{path} written (PDF not requested)")
        return
    ok, msg = compile_pdf(path)
    if ok:
        run.tex.append(msg)
    elif msg.startswith("TeX is not installed"):
        run.tex.append(msg + " (install latexmk and texlive-latex-extra for the PDF)")
    else:
        run.failures.append(f"{path}: {msg}")


def _check_all(run: _Run) -> int:
    """Re-check every certificate this run wrote with the independent checker; count those that hold."""
    from .certify import check

    ok = 0
    for path in run.certificates:
        try:
            failures = check.check_certificate(check.load(path))
        except check.Malformed as e:
            failures = [f"not a certificate: {e}"]
        if failures:
            run.failures.append(f"{path}: certificate does not check: {failures[0]}")
        else:
            ok += 1
    return ok
