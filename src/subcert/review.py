"""`subcert audit CLAIMS --pdf/--tex/--json/--certificates/--only`: a reviewer's audit of any claims file.

Guarantees:
- nothing half-written: every output (JSON, certificates, .tex, PDF) is written to a temporary file in its
  folder and renamed into place; a failed TeX run leaves no PDF;
- certificates are written claim by claim, as each verdict is reached (an interrupted audit keeps the
  certificates of the claims it decided), with ``index.json`` saying, for each audited claim, its certificate
  file or why it has none;
- ``--pdf`` is refused (InputError, exit 2) before anything is audited when TeX is not installed, naming the
  Debian packages to install;
- the report (figures, .tex, PDF) is a deterministic function of the claims file and the files it names.

The same report builder serves ``make verify`` (:func:`build_figures`, :func:`write_report`).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile

from .atomic import make_folder, safe_filename, write_text, write_text_atomic
from .certify.check import Malformed as CheckMalformed
from .certify.check import parse as parse_certificate
from .certify.check import verify as verify_certificate
from .certify.assemble import repo_root
from .claims.audit import claim_progress, parse_only, run_audit
from .errors import InputError

TEX_PACKAGES = "texlive-latex-base texlive-latex-recommended texlive-latex-extra"


def tex_installed() -> bool:
    """True when pdflatex is on PATH."""
    return shutil.which("pdflatex") is not None


def write_json_atomic(path: str, data, *, key: str | None = None) -> None:
    """Write JSON to ``path`` with :func:`subcert.atomic.write_text` (atomic for a regular file, direct for a
    device or FIFO): never a half-written report; OutputError naming ``path`` (and ``key``) on failure."""
    write_text(path, json.dumps(data, indent=2, sort_keys=True, ensure_ascii=False) + "\n", key=key)


def _split(made):
    """A producer returns a certificate (a dict), or something falsy with a ``reason`` (NoCertificate)."""
    if isinstance(made, dict):
        return made, None
    return None, getattr(made, "reason", None)


class CertificateSink:
    """Writes each verdict's certificate into ``folder`` as soon as it is reached (``__call__`` is run_audit's
    ``on_result``); ``index`` maps claim id -> certificate file name or "no certificate: reason"; ``checked``
    maps claim id -> what the trusted checker verified of the written bytes, reading the claims and scheme
    files itself ("does not check: ..." when it fails), for the report to print beside the certificate."""

    def __init__(self, folder: str, claims_path: str):
        self.folder, self.claims_path = folder, claims_path
        self.root = repo_root(claims_path)  # the folder the certificate's input paths are relative to
        self.index: dict[str, str] = {}
        self.checked: dict[str, str] = {}
        self.written: list[str] = []

    def __call__(self, result, report) -> None:
        from .certify.assemble import claim_certificate
        from .certify.writer import dumps

        cid = result.claim.id
        cert, why = _split(claim_certificate(result, report, self.claims_path))
        if cert is None:
            self.index[cid] = f"no certificate: {why or 'none produced'}"
            return
        path = os.path.join(self.folder, f"{safe_filename(cid)}.cert.json")
        text = dumps(cert)
        write_text(path, text, key="--certificates")  # the project's one writer, canonical bytes
        self.written.append(path)
        self.index[cid] = os.path.basename(path)
        try:
            failures, _, statement = check_certificate_text(text, self.root)
        except (CheckMalformed, OSError, ValueError, RecursionError) as exc:  # as `subcert check` reports them
            failures, statement = [str(exc) or type(exc).__name__], ""
        self.checked[cid] = statement if not failures else "does not check: " + failures[0]

    def missing(self) -> dict[str, str]:
        """Claim id -> why it has no certificate."""
        return {k: v[len("no certificate: "):] for k, v in self.index.items() if v.startswith("no certificate")}


def audit_command(claims: str, *, json_out: str | None = None, pdf: str | None = None, tex: str | None = None,
                  only: str | list[str] | None = None, certificates: str | None = None, quiet: bool = False,
                  stream=None, workers: int = 1):
    """Audit ``claims`` and write what was asked for; return (the AuditReport, None or the report's (ok, message)).

    Raises InputError (exit 2, nothing written) for a bad claims file, an unknown ``--only`` id, a ``--pdf``
    or ``--tex`` path with the wrong extension, or ``--pdf`` without TeX. Returns normally when TeX fails on
    the document (the caller reports it); see :func:`write_report`. ``workers``: processes sharing the audit's
    searches (claims.audit.run_audit), the same report whatever the number."""
    if pdf is not None:
        if not pdf.endswith(".pdf"):
            raise InputError("the report file must end in .pdf", file=pdf, key="--pdf")
        if not tex_installed():
            raise InputError(f"TeX is not installed (pdflatex is needed); on Debian or Ubuntu: "
                             f"apt-get install {TEX_PACKAGES}", file=pdf, key="--pdf")
    stream = stream if stream is not None else sys.stderr
    if tex is not None and not tex.endswith(".tex"):
        raise InputError("the LaTeX file must end in .tex", file=tex, key="--tex")
    ids = parse_only(only, claims)
    sink = CertificateSink(certificates, claims) if certificates else None
    if sink:
        make_folder(certificates, key="--certificates")
    report = run_audit(claims, progress=None if quiet else claim_progress(stream), only=ids, on_result=sink,
                       workers=workers)
    if json_out:
        write_json_atomic(json_out, report.as_dict(), key="--json")
    if sink:
        write_json_atomic(os.path.join(certificates, "index.json"), sink.index)
        missing = sink.missing()
        print(f"subcert: {len(sink.written)} of {len(report.results)} verdicts written as certificates to "
              f"{certificates} (re-check: subcert check {os.path.join(certificates, '*.cert.json')})", file=stream)
        for cid, why in missing.items():
            print(f"subcert:   no certificate for {cid}: {why}", file=stream)
    status = None
    if pdf or tex:
        status = write_report(report, claims, pdf=pdf, tex=tex,
                              certificates=sink.index if sink else None,
                              cert_folder=certificates, checked=sink.checked if sink else None)
    return report, status


def write_report(report, claims_path: str, *, pdf: str | None, tex: str | None,
                 certificates: dict[str, str] | None = None, cert_folder: str | None = None,
                 checked: dict[str, str] | None = None) -> tuple[bool, str]:
    """Write the referee report of ``report``: ``tex`` (with its figures in ``<tex stem>-figures/`` beside it)
    and/or ``pdf``. Returns (ok, message). Without ``tex`` the document is built in a temporary folder that is
    removed afterwards."""
    from .report.latex import compile_pdf, render_certificate

    keep = tex is not None
    if keep:
        folder = os.path.dirname(os.path.abspath(tex))
        stem = os.path.splitext(os.path.basename(tex))[0]
        os.makedirs(folder, exist_ok=True)
    else:
        os.makedirs(os.path.dirname(os.path.abspath(pdf)), exist_ok=True)
        folder = tempfile.mkdtemp(dir=os.path.dirname(os.path.abspath(pdf)), prefix=".subcert-report-")
        stem = "report"
    try:
        figdir = os.path.join(folder, f"{stem}-figures")
        figures = build_figures(report, figdir, folder)
        # each section names its certificate relative to the .tex (or as typed, when the .tex is not kept);
        # "How to re-check" names the folder as the user typed it
        cert_label = None
        if cert_folder:
            cert_label = os.path.relpath(os.path.abspath(cert_folder), folder) if keep else cert_folder
        text = render_certificate(report, figures, tex_dir=folder, certificates=certificates,
                                  folder=cert_folder or "certificates", cert_folder=cert_label, checked=checked)
        tex_path = os.path.join(folder, f"{stem}.tex")
        write_text_atomic(tex_path, text)
        if not pdf:
            return True, f"wrote {tex_path}"
        ok, msg = compile_pdf(tex_path)
        if not ok:
            return False, msg
        built = os.path.join(folder, f"{stem}.pdf")
        dest = os.path.abspath(pdf)
        if built != dest:
            tmp = dest + ".tmp"
            shutil.copyfile(built, tmp)
            os.replace(tmp, dest)
            if keep:
                os.unlink(built)
        return True, f"wrote {pdf}" + (f" and {tex}" if keep else "")
    finally:
        if not keep:
            shutil.rmtree(folder, ignore_errors=True)


# ---- figures of a report ------------------------------------------------------------------------------------

def build_figures(report, figdir: str, paper_out: str) -> list:
    """The claims file's [[figure]] entries and one picture per pencil region claim, as report Figures (paths
    relative to ``paper_out``, the folder of the .tex)."""
    from .report.figures import make_figures
    from .report.latex import Figure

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
    paths = holder_curve_figure(best, c["param"], os.path.join(figdir, f"holder-{safe_filename(f['id'])}"))
    return Figure(os.path.relpath(paths[0], paper_out), f"{f['caption']}. Certified: {best.statement}", f.get("claim"))


def _region_figures(report, figdir: str, paper_out: str) -> list:
    from .claims.kinds.branches import claim_branches as _branches
    from .claims.kinds.region import chosen_L
    from .report.latex import Figure
    from .report.region_figures import pencil_region_figure

    ctx, out = report.context, []
    for r in report.results:
        if r.claim.kind != "region" or "certified_t_region" not in r.verdict.evidence:
            continue
        s = ctx.schemes[r.claim.scheme]
        eff = ctx.effective(r.claim.scheme)
        n, L = int(r.claim.fields["smoothness"]), chosen_L(r.claim, r.verdict)
        reg, _ = ctx.t_region(r.claim.scheme, n + 1, L)
        x, y = s.params
        stem = safe_filename(r.claim.id, dots=False)  # no dots: the stem must not look like an extension
        paths = pencil_region_figure(os.path.join(figdir, f"region-{stem}"), s.params,
                                     (eff.apex[x], eff.apex[y]), _branches(r.claim, s.params),
                                     [(iv.lower, iv.upper) for iv in reg.intervals], eff.invariant_str(),
                                     f"{r.claim.id}: C^{n}, L = {L}")
        out.append(Figure(os.path.relpath(paths[0], paper_out),
                          f"{r.claim.id}: the printed set (red) and the exact criterion region (green) in the "
                          f"coordinates ({x}, t), t the invariant of the pencil", r.claim.id))
    return out


def check_certificate_text(text: str, root: str) -> tuple:
    """(failures, label, statement) of the trusted checker on a certificate's bytes, inputs read under ``root``."""
    return verify_certificate(parse_certificate(text), root)
