"""The referee report as a document: prose and formulas typeset safely, the Errata of a paper outside proofs/,
the figures in place, and a PDF a person can read (where TeX is installed)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import pytest
from hypothesis import given
from hypothesis import strategies as st

from subcert.certify import writer
from subcert.cli import main
from subcert.report import latex as R

from .conftest import ROOT

HIDS = os.path.join(ROOT, "tests", "data", "hids2002", "claims.toml")
HAVE_TEX = shutil.which("pdflatex") is not None


@pytest.mark.parametrize("ascii_, tex", [
    ("C^1", r"\(C^{1}\)"),
    ("||(1/6) S_2||_inf", r"\(\|(1/6)\,S_{2}\|_\infty\)"),
    ("sqrt(72756769) omega", r"\(\sqrt{72756769}\,\omega \)"),
    ("a^(k)(1) = m prod_{l=0}^{k-1} (tau - l)", r"\(a^{(k)}(1) = m\,\prod_{l=0}^{k-1}\,(\tau  - l)\)"),
    ("Section 2 (symmetry)", r"Section \(2\) (symmetry)"),
    ("the one-parameter family", "the one-parameter family"),
])
def test_prose_formulas_are_typeset(ascii_, tex):
    assert R.prose_tex(ascii_) == tex


def test_what_cannot_be_typeset_safely_stays_escaped_text():
    for bad in (r"x^2 \input{/etc/passwd}", "a_ + 1", "x^2^3", "{a} }", "$x$ & y", "phi' (x)^2'", "C^max{}",
                "x^-3_inf^-3", "prod_{z^x^2}", "z^a''"):
        assert R.ascii_math(bad) is None, bad
    t = R.prose_tex(r"see \input{/etc/passwd} and $x$ with C^1")
    assert r"\input{" not in t and "$x$" not in t and r"\(C^{1}\)" in t


_ALPHABET = st.sampled_from(list("az019 +-*/^_()[]{}|<>=.,;:'\"\\$&%#~") + ["omega", "mu3", "sqrt(", "||", "_inf"])


@given(st.lists(_ALPHABET, max_size=30).map("".join))
def test_prose_never_lets_latex_through(text):
    """Whatever the input, the output has no backslash command, brace or special character of the input's own:
    every '\\' of the output starts one of the commands the typesetter writes."""
    out = R.prose_tex(text)
    assert "$" not in out.replace(r"\$", "")
    assert "#" not in out.replace(r"\#", "") and "%" not in out.replace(r"\%", "") and "&" not in out.replace(r"\&", "")
    depth = 0
    plain = out.replace(r"\{", "").replace(r"\}", "")
    for ch in plain:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        assert depth >= 0
    assert depth == 0
    assert out.count(r"\(") == out.count(r"\)")


def test_headings_carry_a_plain_form_for_the_bookmarks():
    h = R.heading_tex("Proof of Theorem 3.1, ||(1/6) S_1||_inf")
    assert h.startswith(r"\texorpdfstring{") and r"\|(1/6)\,S_{1}\|_\infty" in h
    assert h.endswith("{Proof of Theorem 3.1, norm (1/6) S 1}")


def test_report_of_a_paper_outside_proofs_lists_its_errata(tmp_path, capsys):
    tex = tmp_path / "review.tex"
    assert main(["audit", HIDS, "--quiet", "--tex", str(tex), "--certificates", str(tmp_path / "certs")]) == 0
    text = tex.read_text()
    errata = text[text.index(r"\section*{Errata}"):text.index(r"\section*{Schemes}")]
    assert errata.count(r"\subsection*{") == 2  # the two planted falsehoods, nothing else
    flat = errata.replace(r"\allowbreak{}", "")
    assert "planted-C2-wider" in flat and "planted-sigma4" in flat and "thm-C2" not in flat
    assert r"\(1/16 < \mu  < 1/9\)" in errata  # as printed, typeset
    assert r"Witness: \(\mu = \frac{2}{31}\)" in text  # the deciding point, exact
    # the deciding numbers of a region claim: the exact criterion region, with decimals
    assert r"The exact region where \(\|(1/3\,S_{3})^{1}\|_\infty < 1\) is \(1/15 < \mu  < 1/9\)" in text
    assert r"C^{2}\) ternary" in text.split(r"\begin{document}")[0] + text  # the title typeset
    assert r"Mask \((a_{-5}, \dots, a_{5})\)" in text  # the family's mask, typeset
    assert "certs/thm-C2.cert.json" in text.replace(r"\allowbreak{}", "")


@pytest.mark.skipif(not HAVE_TEX or not shutil.which("pdftotext"), reason="TeX or pdftotext not installed")
def test_report_pdf_reads_as_a_report(tmp_path, capsys):
    pdf = tmp_path / "review.pdf"
    assert main(["audit", HIDS, "--quiet", "--pdf", str(pdf)]) == 0
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout
    for s in ("Referee report", "Errata", "Printed", "Transcribed", "Verdict", "Proof", "How to re-check",
              "planted-C2-wider", "Witness"):
        assert s in text, s
    summary = text[text.index("7 claims:"):]
    summary = summary[:summary.index("Errata")]
    assert "||" not in summary and "_inf" not in summary and "C^2" not in summary  # typeset, not ASCII
    assert "||(1/3) S 3|| inf" in text  # only the verbatim transcriptions keep the ASCII (pdftotext drops _)


@pytest.mark.skipif(not HAVE_TEX, reason="pdflatex not installed")
def test_random_prose_always_compiles(tmp_path):
    """Two hundred random strings of formula and LaTeX characters, typeset as prose and as printed forms, in one
    document: TeX accepts every one (a string the typesetter cannot set safely falls back to escaped text)."""
    import random

    rng = random.Random(20250118)
    pieces = list("az019 +-*/^_()[]{}|<>=.,;:'\"\\$&%#~") + ["omega", "mu3", "sqrt(", "||", "_inf", "C^", "a^(k)",
                                                             "prod_{", "max{", "...", " and ", " for "]
    lines = []
    for _ in range(200):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(1, 25)))
        lines.append(R.prose_tex(text) + r"\par")
        lines.append(R.printed_form(text))
    tex = tmp_path / "fuzz.tex"
    tex.write_text(R.PREAMBLE + "\\begin{document}\n" + "\n".join(lines) + "\n\\end{document}\n")
    ok, msg = R.compile_pdf(str(tex), timeout=120)
    assert ok, msg


def _literature_audit(tmp_path, capsys):
    lit = tmp_path / "proofs" / "literature"
    shutil.copytree(os.path.join(ROOT, "proofs", "literature"), lit)
    (tmp_path / "pyproject.toml").write_text("")  # the root the certificates' input paths are relative to
    certs, tex = tmp_path / "certs", tmp_path / "review.tex"
    code = main(["audit", str(lit / "claims.toml"), "--quiet", "--certificates", str(certs), "--tex", str(tex)])
    capsys.readouterr()
    return code, certs, tex.read_text()


def test_report_says_what_the_checker_verified_of_each_certificate(tmp_path, capsys):
    """Beside each certificate the report prints the statement the trusted checker verified, and it is the one
    `subcert check --json` gives in its own run for the same file."""
    code, certs, text = _literature_audit(tmp_path, capsys)
    assert code == 0
    paths = sorted(str(p) for p in certs.glob("*.cert.json"))
    assert main(["check", *paths, "--root", str(tmp_path), "--json"]) == 0
    reasons = [r["reason"] for r in json.loads(capsys.readouterr().out)]
    shown = [line[len(r"\item[Checked] "):] for line in text.splitlines() if line.startswith(r"\item[Checked] ")]
    assert len(shown) == len(paths) == len(reasons) > 0
    for reason in reasons:  # the verdict word and the claim's own words open each checked statement
        assert any(s.startswith(R.prose_tex(reason)[:20]) for s in shown), reason
    assert not any(s.startswith("does not check") for s in shown)


def test_report_says_when_a_certificate_does_not_check(tmp_path, capsys, monkeypatch):
    """A certificate whose verdict word was changed on its way to the file is reported as not checking."""
    real = writer.dumps
    monkeypatch.setattr(writer, "dumps", lambda c: real(c).replace('"verdict": "refuted"', '"verdict": "confirmed"'))
    _, _, text = _literature_audit(tmp_path, capsys)
    assert r"\item[Checked] does not check" in text
