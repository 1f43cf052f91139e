"""`subcert audit` as a reviewer runs it: --only, certificates claim by claim, a progress line per claim on a
terminal, --pdf/--tex (and --pdf without TeX: exit 2 naming the Debian packages, nothing written)."""

from __future__ import annotations

import io
import json
import os
import shutil

import pytest

from subcert.claims import audit as A
from subcert.cli import main

from .conftest import PROOFS

LIT = os.path.join(PROOFS, "literature", "claims.toml")
HAVE_TEX = shutil.which("pdflatex") is not None


def test_only_audits_the_named_claims_in_file_order(tmp_path, capsys):
    out = tmp_path / "a.json"
    assert main(["audit", LIT, "--quiet", "--json", str(out), "--only", "dlg-tau,dlg-C1-L2", "--only", "dd4-C1"]) == 0
    ids = [c["id"] for c in json.loads(out.read_text())["claims"]]
    assert ids == ["dlg-C1-L2", "dlg-tau", "dd4-C1"]  # file order, not the order given
    text = capsys.readouterr().out
    assert "dlg-tau" in text and "planted-C1-L2-too-wide" not in text


def test_only_with_an_unknown_id_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "a.json"
    assert main(["audit", LIT, "--quiet", "--json", str(out), "--only", "dlg-tau,no-such-claim"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("subcert: error: ")
    assert "key '--only'" in err and "'no-such-claim'" in err and "dlg-tau" in err  # the known ids are listed
    assert not out.exists()
    assert main(["audit", LIT, "--quiet", "--only", " , "]) == 2
    assert "key '--only'" in capsys.readouterr().err


def test_certificates_are_written_as_each_verdict_is_reached(tmp_path, monkeypatch, capsys):
    """An audit interrupted at the third claim keeps the certificates of the first two."""
    real = dict(A.CHECKS)
    seen = []

    def interrupting(kind):
        def check(claim, ctx):
            seen.append(claim.id)
            if len(seen) == 3:
                raise KeyboardInterrupt
            return real[kind](claim, ctx)
        return check

    monkeypatch.setattr(A, "CHECKS", {k: interrupting(k) for k in real})
    certs = tmp_path / "certs"
    assert main(["audit", LIT, "--quiet", "--certificates", str(certs)]) == 130
    written = sorted(os.listdir(certs))
    assert written == ["dlg-C1-L2.cert.json", "planted-C1-L2-too-wide.cert.json"]
    assert not any(f.endswith(".tmp") for f in written)


def test_certificates_index_says_which_verdicts_have_none_and_why(tmp_path, monkeypatch, capsys):
    from subcert.certify import assemble

    real = assemble.claim_certificate

    def fewer(result, report, path):
        if result.claim.id == "dlg-tau":
            return assemble.NoCertificate("planted: no form for this one")
        return real(result, report, path)

    monkeypatch.setattr(assemble, "claim_certificate", fewer)
    certs = tmp_path / "certs"
    assert main(["audit", LIT, "--quiet", "--certificates", str(certs), "--only", "dlg-tau,dlg-C1-L2"]) == 0
    index = json.loads((certs / "index.json").read_text())
    assert index == {"dlg-C1-L2": "dlg-C1-L2.cert.json", "dlg-tau": "no certificate: planted: no form for this one"}
    err = capsys.readouterr().err
    assert "1 of 2 verdicts written" in err and "no certificate for dlg-tau: planted: no form for this one" in err
    assert main(["check", str(certs / "dlg-C1-L2.cert.json")]) == 0


class _Tty(io.StringIO):
    def __init__(self, tty):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


def test_a_progress_line_per_claim_on_a_terminal_only():
    tty = _Tty(True)
    rep = A.run_audit(LIT, progress=A.claim_progress(tty), only=["dlg-tau", "planted-cubic-reproduction"])
    lines = tty.getvalue().splitlines()
    assert len(lines) == 2 and len(rep.results) == 2
    assert lines[0].startswith("[1/2] dlg-tau ... confirmed (") and lines[0].endswith(" s)")
    assert lines[1].startswith("[2/2] planted-cubic-reproduction ... refuted (")
    assert A.claim_progress(_Tty(False)) is None  # a pipe or a log gets nothing


def test_pdf_without_tex_exits_2_naming_the_package_and_writes_nothing(tmp_path, monkeypatch, capsys):
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))  # pdflatex hidden
    pdf, js, certs = tmp_path / "r.pdf", tmp_path / "a.json", tmp_path / "certs"
    code = main(["audit", LIT, "--quiet", "--pdf", str(pdf), "--json", str(js), "--certificates", str(certs)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"subcert: error: {pdf}: key '--pdf': TeX is not installed")
    assert "apt-get install texlive-latex-base" in err and "texlive-latex-extra" in err
    assert not pdf.exists() and not js.exists() and not certs.exists()
    assert list(tmp_path.iterdir()) == [empty]


def test_report_paths_need_their_extensions(tmp_path, capsys):
    assert main(["audit", LIT, "--quiet", "--tex", str(tmp_path / "r.txt")]) == 2
    assert "key '--tex'" in capsys.readouterr().err
    assert main(["audit", LIT, "--quiet", "--pdf", str(tmp_path / "r.tex")]) == 2
    assert "key '--pdf'" in capsys.readouterr().err


def test_tex_report_for_a_claims_file_anywhere(tmp_path, capsys):
    """--tex alone needs no TeX: the document names each claim's certificate relative to itself."""
    tex, certs = tmp_path / "out" / "review.tex", tmp_path / "certs"
    assert main(["audit", LIT, "--quiet", "--tex", str(tex), "--certificates", str(certs), "--only", "dlg-tau"]) == 0
    text = tex.read_text()
    assert r"\begin{document}" in text and "dlg-tau" in text and "planted-cubic" not in text.replace(r"\allowbreak{}", "")
    assert "../certs/dlg-tau.cert.json" in text.replace(r"\allowbreak{}", "")
    assert not [f for f in os.listdir(tex.parent) if f.startswith(".")]


@pytest.mark.skipif(not HAVE_TEX, reason="pdflatex not installed")
def test_pdf_report_is_written_whole_and_deterministic(tmp_path, capsys):
    """`audit --pdf` twice: the same bytes, no build folder or temporary file left, the PDF's missing folder made.
    Two claims of the literature file (one confirmed, one refuted) make the report: what is tested is how the
    command writes its PDF, which the number of claims does not change; that the report of all seven is the same
    PDF on every run is test_verify's determinism test (its tree has this claims file). About 1 CPU-s of TeX
    fewer."""
    a, b = tmp_path / "a.pdf", tmp_path / "new" / "b.pdf"
    two = ["--only", "dlg-C1-L2,planted-C1-L2-too-wide"]
    assert main(["audit", LIT, "--quiet", *two, "--pdf", str(a)]) == 0
    assert main(["audit", LIT, "--quiet", *two, "--pdf", str(b)]) == 0
    assert a.read_bytes().startswith(b"%PDF") and a.read_bytes() == b.read_bytes()
    assert sorted(os.listdir(tmp_path)) == ["a.pdf", "new"] and os.listdir(tmp_path / "new") == ["b.pdf"]
    # no build folder, no temporary file left; a missing folder of the PDF is created


def _one_claim_paper(tmp_path, claim_fields: str) -> str:
    import shutil as sh

    d = tmp_path / "p"
    d.mkdir()
    sh.copy(os.path.join(PROOFS, "literature", "dubuc-deslauriers-4point.toml"), d / "dd4.toml")
    (d / "claims.toml").write_text('[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "dd4"\nfile = "dd4.toml"\n'
                                   '[[claim]]\nid = "bad"\nlocation = "l"\nstatement = "s"\nkind = "value"\n'
                                   'scheme = "dd4"\n' + claim_fields)
    return str(d / "claims.toml")


def test_a_bad_claim_is_refused_before_any_progress_line(tmp_path):
    """The claims schema validates the whole file before the first claim is checked."""
    path = _one_claim_paper(tmp_path, 'quantity = "nonsense"\nexpected = 1\n')
    tty = _Tty(True)
    with pytest.raises(A.InputError, match="quantity"):
        A.run_audit(path, progress=A.claim_progress(tty))
    assert tty.getvalue() == ""


def test_an_error_while_checking_ends_the_progress_line_before_the_error(tmp_path, monkeypatch):
    path = _one_claim_paper(tmp_path, 'quantity = "generation_degree"\nexpected = 3\n')

    def refuse(claim, ctx):
        raise A.InputError("an engine limit")

    monkeypatch.setitem(A.CHECKS, "value", refuse)
    tty = _Tty(True)
    with pytest.raises(A.InputError, match="engine limit"):
        A.run_audit(path, progress=A.claim_progress(tty))
    assert tty.getvalue() == "[1/1] bad ... stopped\n"
