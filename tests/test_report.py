"""The LaTeX certificate report, table fragments and figures (subcert.report)."""

from __future__ import annotations

import glob
import hashlib
import json
import os
import shutil
import subprocess
from fractions import Fraction

import pytest

from subcert.claims.model import AuditReport, Claim, ClaimResult, Verdict
from subcert.report import latex as R
from subcert.report.figures import make_figures
from subcert.report.tables import write_tables
from subcert.scheme.io import load_scheme

from .conftest import HE2025_GROUP, LITERATURE, PROOFS, ROOT

HAVE_TEX = shutil.which("pdflatex") is not None
HAVE_PDFTOTEXT = shutil.which("pdftotext") is not None
needs_tex = pytest.mark.skipif(not HAVE_TEX, reason="pdflatex not installed")

HOSTILE = r"see \input{/etc/passwd} and $\x$ & % # _ ^ ~ \end{document}"


def _small_report() -> AuditReport:
    c1 = Claim("thm-1", "Theorem 1 & § 2", HOSTILE, "value", "fam", {})
    c2 = Claim("norm_S1", "Proof of Theorem 1", "||(1/2) S_1||_inf = 3/4", "norm", "fam", {}, note="100% sure")
    c3 = Claim("odd#id", "Section 3", "C^1 for 0 < w < 1/5", "region", None, {})
    results = [
        ClaimResult(c1, Verdict("refuted", "the value is 5/7, not 3/4 {really}", {
            "counterexample": {"w": "1/3", "mu3": "3/4"}, "value": "5/7",
            "formula": "(1+z)^2*(w - 1/16)/(2*z)", "curve": "mu3 = (1 + sqrt(5))/8 + omega",
            "junk": r"__import__('os').system('rm -rf /') \input{x}", "floats": [0.5, 1.25], "flag": True,
            "nested": {"a": {"b": {"c": {"d": "too deep"}}}}})),
        ClaimResult(c2, Verdict("confirmed", "exact", {"computed": "3/4"})),
        ClaimResult(c3, Verdict("corrected", "the region is smaller", {"certified": [{"lower": "0", "upper": "(sqrt(5)-1)/8"}]},
                                correction="C^1 for 0 < w < (sqrt(5)-1)/8")),
    ]
    return AuditReport({"id": "toy_paper", "title": "A Toy & Its $Claims$", "source": "A. Uthor, J. ~Math~ 1 (2025)"},
                       {"fam": "scheme_file.toml"}, results, {"fam": {"effective_parameters": 1, "invariant": "w/2"}})


# ---------------------------------------------------------------------------------------------- fixtures

def _input_digest() -> str:
    """The digest of what the he2025 audit reads: its files and the source of the modules the audit imports
    (not the whole tree: other modules change independently of the audit)."""
    import sys

    import subcert.claims.audit  # noqa: F401  (loads the checks and everything they import)

    files = sorted(glob.glob(os.path.join(PROOFS, "he2025", "*.toml"))
                   + [os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml")]
                   + [m.__file__ for name, m in list(sys.modules.items())
                      if name.startswith("subcert.") and not name.startswith("subcert.report")
                      and getattr(m, "__file__", None)])
    h = hashlib.sha256()
    for f in files:
        h.update(os.path.relpath(f, ROOT).encode())
        with open(f, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()


@pytest.fixture(scope="module")
def he2025_dict(request):
    """The he2025 audit as a dict: run once, cached across sessions by the digest of its inputs."""
    key = "subcert/report/he2025-audit"
    digest = _input_digest()
    cache = getattr(request.config, "cache", None)  # None under -p no:cacheprovider: then the session audit
    cached = cache.get(key, None) if cache is not None else None
    if cached and cached.get("digest") == digest:
        return cached["audit"]
    d = request.getfixturevalue("he2025_audit").as_dict()  # the session's one audit, not a second
    d = json.loads(json.dumps(d))  # as audit.json holds it
    if cache is not None:
        cache.set(key, {"digest": digest, "audit": d})
    return d


@pytest.fixture(scope="module")
def he2025_tex(he2025_dict, tmp_path_factory):
    """The he2025 report, with the claims' fields read back from the claims file (as `subcert audit` has them)."""
    out = tmp_path_factory.mktemp("reports")
    rep = R.report_from_dict(he2025_dict, os.path.join(PROOFS, "he2025", "claims.toml"))
    return R.audit_report(rep, str(out))


# ---------------------------------------------------------------------------------------------- escaping

def test_escape_hostile_strings():
    e = R.escape(HOSTILE)
    assert r"\input{" not in e and r"\end{document}" not in e and "$" not in e.replace(r"\$", "")
    for raw, esc in (("&", r"\&"), ("%", r"\%"), ("#", r"\#"), ("_", r"\_"), ("^", r"\textasciicircum{}"),
                     ("~", r"\textasciitilde{}"), ("\\", r"\textbackslash{}"), ("{", r"\{"), ("}", r"\}")):
        assert esc in R.escape(f"a{raw}b")
    # no character that LaTeX treats specially survives unescaped
    stripped = e
    for cmd in (r"\textbackslash{}", r"\textasciicircum{}", r"\textasciitilde{}", r"\{", r"\}", r"\$", r"\&", r"\%",
                r"\#", r"\_"):
        stripped = stripped.replace(cmd, "")
    assert not set(stripped) & set("\\{}$&%#_^~")
    assert R.escape("中文 ≈ ω") == r"[U+4E2D][U+6587] \ensuremath{\approx} \ensuremath{\omega}"
    assert "\x08" not in R.escape("a\x08b")


def test_hostile_strings_escaped_in_document():
    tex = R.render_certificate(_small_report())
    assert r"\input{/etc/passwd}" not in tex
    assert r"\textbackslash{}input\{/etc/passwd\}" in tex.replace(r"\allowbreak{}", "")
    assert r"\$\textbackslash{}x\$ \& \% \# \_ \textasciicircum{} \textasciitilde{}" in tex.replace(r"\allowbreak{}", "")
    assert tex.count(r"\end{document}") == 1
    assert "__import__" not in tex.replace(r"\_\_import\_\_", "")  # the junk string stays text


def test_formulas_parse_safely_or_fall_back():
    assert R.math_display("3/4") == r"\[ \frac{3}{4} \]"
    assert R.math_inline("mu3*omega^2") in (r"\(\mu_{3} \omega^{2}\)", r"\(\omega^{2} \mu_{3}\)")
    assert R.math_display("mu3 = (1 + sqrt(5))/8") is not None and r"\sqrt{5}" in R.math_display("mu3 = (1 + sqrt(5))/8")
    assert R.math_display("__import__('os')") is None  # not the grammar: verbatim
    assert R.math_display("dual") is None  # a word, not a formula
    assert r"\max" in R.math_display("max{|w/2| + |1/4 - w|, 3/8}")
    assert "root of" in R.math_display("root of 4*x^2 - 1 in [0, 1]")
    # a long polynomial is broken into lines of bounded width
    long = " + ".join(f"{i + 1234567}*mu3^{i}*omega" for i in range(30))
    d = R.math_display(long)
    assert d.startswith(r"\begin{multline*}") and d.count(r"\\") >= 3


def test_small_report_structure_and_determinism():
    rep = _small_report()
    tex = R.render_certificate(rep)
    assert tex == R.render_certificate(rep)
    assert tex.count(r"\section[") == 3
    for s in ("Summary", "Errata", "How to re-check", "subcert check reports/toy\\_paper/certificates/*.cert.json",
              "make verify", r"\begin{longtable}", r"\toprule", r"\midrule", r"\bottomrule", r"\item[Correction]",
              r"\item[Printed]", r"\item[Transcribed]", r"\item[Proof]"):
        assert s in tex
    assert r"Witness: \(\mu_{3} = \frac{3}{4}\), \(w = \frac{1}{3}\)" in tex  # the deciding point, inline
    assert "junk" not in tex and "too deep" not in tex  # the raw evidence stays in the JSON
    assert r"\pdftrailerid{}" in tex and r"\date{}" in tex


@HE2025_GROUP
def test_report_from_dict_round_trip(he2025_dict):
    rep = _small_report()
    assert R.report_from_dict(rep.as_dict()).as_dict() == rep.as_dict()
    assert R.report_from_dict(he2025_dict).as_dict() == he2025_dict
    with pytest.raises(Exception):
        R.report_from_dict({"claims": [{"id": "x"}]})


def test_figure_paths_are_checked(tmp_path):
    rep = _small_report()
    tex = R.render_certificate(rep, [R.Figure("figs/limit-C0.pdf", "Limit & curve", claim="thm-1"),
                                     R.Figure("figs/phi.pdf", "phi_1")])
    assert r"\includegraphics[width=\linewidth]{figs/limit-C0.pdf}" in tex and "Limit \\& curve" in tex
    assert r"\begin{figure}[H]" in tex  # placed where it is written, not floated into another claim's section
    assert tex.index(r"\section[\texorpdfstring{\texttt{thm-1}") < tex.index("figs/limit-C0.pdf") \
        < tex.index(r"\section[\texorpdfstring{\texttt{norm")  # in its claim's section
    with pytest.raises(ValueError):
        R.render_certificate(rep, [R.Figure("figs/evil}\\input{x}.pdf", "x")])


# ---------------------------------------------------------------------------------------------- he2025

@HE2025_GROUP
def test_he2025_renders(he2025_dict, he2025_tex):
    tex = open(he2025_tex, encoding="utf-8").read()
    assert he2025_tex.endswith(os.path.join("he2025", "certificate.tex"))
    assert tex.count(r"\section[") == len(he2025_dict["claims"])
    assert "A Six-" in tex and "Advances in Applied Mathematics" in tex
    assert r"\omega" in tex and r"\mu_{3}" in tex
    for c in he2025_dict["claims"]:
        assert R.escape(c["id"]) in tex
    # the printed statements typeset: no ASCII formula left in the headings, the summary or the TOC
    for typeset in (r"\sqrt{72756769}\,\omega", r"\(C^{1}\)", r"\(\|(1/6)\,S_{2}\|_\infty\)", r"\texorpdfstring{"):
        assert typeset in tex, typeset
    headings = [line for line in tex.splitlines() if line.startswith((r"\section", r"\subsection"))]
    assert headings and not any("||" in h or "\\_inf" in h or "sqrt(" in h for h in headings)
    # the errata: every refuted or corrected statement, the minimal change in the printed form
    errata = tex[tex.index(r"\section*{Errata}"):tex.index(r"\section*{Schemes}")]
    n_false = sum(c["verdict"] in ("refuted", "corrected") for c in he2025_dict["claims"])
    assert errata.count(r"\subsection*{") == n_false
    flat = errata.replace(r"\allowbreak{}", "").replace(r"\(", "").replace(r"\)", "")
    for change in ("42072096 should read 42072069", "4846 should read 4864", "4622208 should read 4373376",
                   "151072 should read 1510272", "lacks the factor", r"(\tau  - 1) should read (\tau  - l)"):
        assert change in flat, change
    # each scheme's symbol and (numeric) mask typeset
    assert r"Mask \((a_{-3}, \dots, a_{3})\)" in tex and r"\begin{multline*}" in tex


@HE2025_GROUP
@needs_tex
@pytest.mark.skipif(not HAVE_PDFTOTEXT, reason="pdftotext not installed")
def test_he2025_compiles(he2025_dict, he2025_tex):
    ok, msg = R.compile_pdf(he2025_tex)
    assert ok, msg
    assert "overfull" not in msg
    pdf = he2025_tex[:-4] + ".pdf"
    text = subprocess.run(["pdftotext", "-layout", pdf, "-"], capture_output=True, text=True, check=True).stdout
    for s in ("Referee report", "Summary", "Errata", "How to re-check", "make verify", "Printed statement", "Verdict"):
        assert s in text, s
    for c in he2025_dict["claims"]:
        assert c["id"] in text, c["id"]
    assert "15 corrected" in text
    if shutil.which("pdfinfo"):  # a document to attach, not a dump: the JSON-tree report had 39 pages
        info = subprocess.run(["pdfinfo", pdf], capture_output=True, text=True, check=True).stdout
        pages = int(next(line.split()[-1] for line in info.splitlines() if line.startswith("Pages:")))
        assert pages <= 26, pages


@needs_tex
def test_small_report_compiles_deterministically(tmp_path):
    rep = _small_report()
    pdfs = []
    for sub in ("a", "b"):
        tex = R.audit_report(rep, str(tmp_path / sub))
        ok, msg = R.compile_pdf(tex)
        assert ok, msg
        pdfs.append(open(tex[:-4] + ".pdf", "rb").read())
    assert pdfs[0] == pdfs[1]
    if HAVE_PDFTOTEXT:
        text = subprocess.run(["pdftotext", str(tmp_path / "a" / "toy_paper" / "certificate.pdf"), "-"],
                              capture_output=True, text=True, check=True).stdout
        assert r"\input{/etc/passwd}" in text  # printed literally, not executed
        assert "thm-1" in text and "How to re-check" in text


def test_compile_without_tex(tmp_path, monkeypatch):
    tex = tmp_path / "x.tex"
    tex.write_text("\\documentclass{article}\\begin{document}x\\end{document}\n")
    monkeypatch.setattr(R.shutil, "which", lambda name: None)
    ok, msg = R.compile_pdf(str(tex))
    assert not ok and msg.startswith("TeX is not installed: wrote") and str(tex) in msg


@needs_tex
def test_compile_reports_errors(tmp_path):
    tex = tmp_path / "bad.tex"
    tex.write_text("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}\n")
    ok, msg = R.compile_pdf(str(tex), timeout=60)
    assert not ok and "Undefined control sequence" in msg


# ---------------------------------------------------------------------------------------------- tables

def test_tables_fragments_compile(tmp_path):
    schemes = [
        ("dd4", load_scheme(os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml")), (), None),
        ("dlg", load_scheme(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")), (),
         [("w = 1/16", Fraction(2), Fraction(2)), ("w = 1/10", "1", 1.5)]),
        ("he", load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")),
         [{"omega": Fraction(3, 1000), "mu3": Fraction(3734, 10000)}], None),
    ]
    paths = []
    for name, s, pts, holder in schemes:
        ps = write_tables(s, str(tmp_path / name), points=pts, holder=holder)
        assert [os.path.basename(p) for p in ps] == ["mask.tex", "norms.tex", "region.tex", "holder.tex"]
        write_tables(s, str(tmp_path / (name + "2")), points=pts, holder=holder)
        for p in ps:
            assert open(p).read() == open(p.replace(os.sep + name + os.sep, os.sep + name + "2" + os.sep)).read()
        paths += ps
    dd4_norms = open(tmp_path / "dd4" / "norms.tex").read()
    assert r"\(S_{2}\) & \(C^{1}\)" in dd4_norms and r"^{\ast}" in dd4_norms
    dlg_region = open(tmp_path / "dlg" / "region.tex").read()
    assert r"\frac{-1 + \sqrt{5}}{8}" in dlg_region  # C^1 for 0 < w < (sqrt(5)-1)/8 at L = 2 (Dyn-Levin-Gregory)
    he_norms = open(tmp_path / "he" / "norms.tex").read()
    assert r"\omega = \frac{3}{1000}" in he_norms
    assert "2 parameters" in open(tmp_path / "he" / "region.tex").read()  # not a one-parameter family: a note
    assert "not computed" in open(tmp_path / "he" / "holder.tex").read()
    if not HAVE_TEX:
        pytest.skip("pdflatex not installed: fragments written, not compiled")
    doc = ("\\documentclass{article}\n\\usepackage[margin=2.2cm]{geometry}\n"
           "\\usepackage{amsmath,amssymb,booktabs,longtable,array}\n\\begin{document}\n"
           + "\n".join(f"\\input{{{os.path.relpath(p, tmp_path)}}}\n\\bigskip\n" for p in paths)
           + "\\end{document}\n")
    (tmp_path / "tables.tex").write_text(doc)
    ok, msg = R.compile_pdf(str(tmp_path / "tables.tex"))
    assert ok, msg
    assert "overfull" not in msg


# ---------------------------------------------------------------------------------------------- figures

def test_figures_deterministic_and_plausible(tmp_path):
    he = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"))
    dd4 = load_scheme(os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml"))
    runs = []
    for sub in ("a", "b"):
        out = str(tmp_path / sub)
        ps = make_figures(he, out, [("C2", {"omega": "0.003", "mu3": "0.3734"})], steps=2, phi_steps=3)
        ps += make_figures(dd4, out, [("dd4", {})], steps=3)
        runs.append(ps)
    a, b = runs
    assert [os.path.basename(p) for p in a] == [os.path.basename(p) for p in b]
    names = {os.path.basename(p) for p in a}
    assert {"limit-C2.pdf", "limit-C2.png", "phi-C2.pdf", "phi-d1-C2.pdf", "phi-d2-C2.pdf", "phi-d1-dd4.png"} <= names
    assert "phi-d2-dd4.pdf" not in names  # DD4 is C^1 by the criterion, not C^2: no second derivative drawn
    for p, q in zip(a, b):
        assert open(p, "rb").read() == open(q, "rb").read(), p
    pdf = open(tmp_path / "a" / "phi-C2.pdf", "rb").read()
    assert b"CreationDate" not in pdf and b"Producer" not in pdf


def test_basic_limit_function_values():
    """φ of an interpolatory scheme is 1 at 0 and 0 at the other integers, exactly, at every level."""
    from subcert.report.figures import basic_limit_values, subdivide_closed

    dd4 = load_scheme(os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml"))
    xs, ys = basic_limit_values(dd4, 4)
    vals = dict(zip(xs, ys))
    assert vals[Fraction(0)] == 1 and all(vals[Fraction(n)] == 0 for n in (-2, -1, 1, 2))
    he = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")).at(
        {"omega": Fraction(3, 1000), "mu3": Fraction(3734, 10000)})
    xs, ys = basic_limit_values(he, 2)
    assert sum(ys) == 36  # Σ_i p^k_i = m^k (the sum rules), exactly
    # a closed polygon keeps its centroid under a scheme with the sum rules
    pts = subdivide_closed(he, [(0, 0), (1, 0), (0, 1)], 1)
    assert len(pts) == 18 and sum(p[0] for p in pts) == 6 and sum(p[1] for p in pts) == 6
