"""Long words of a claims file (slash-joined names, CamelCase identifiers) are text that can break, not
unbreakable formulas: a report with the dfh2005 locations compiles with no overfull line."""

from __future__ import annotations

import shutil

import pytest

from subcert.claims.model import AuditReport, Claim, ClaimResult, Verdict
from subcert.report import latex as R

HAVE_TEX = shutil.which("pdflatex") is not None
needs_tex = pytest.mark.skipif(not HAVE_TEX, reason="pdflatex not installed")

# the locations of proofs/dfh2005/claims.toml that gave overfull lines in the summary table, the contents and
# the section headings
LOCATIONS = (
    "the family at w = 0 (datahaki/sophus: the rules at w = 0 are 3/4 p_i + 1/4 p_(i+1))",
    "the member w = 1/128 (datahaki/sophus unit test of DualC2FourPointCurveSubdivision.cubic)",
    "the member w = 1/128 (datahaki/sophus unit test of DualC2FourPointCurveSubdivision.cubic: eight coefficients)",
    "the family (datahaki/sophus DualC2FourPointCurveSubdivision, whose javadoc cites the paper: a dual scheme)",
)


def test_slash_words_and_identifiers_are_text_formulas_stay_formulas():
    tex = R.prose_tex(LOCATIONS[3])
    assert r"\(" not in tex and r"\mathrm" not in tex
    assert r"Dual\allowbreak{}C2\allowbreak{}Four\allowbreak{}Point\allowbreak{}Curve\allowbreak{}Subdivision" in tex
    assert r"Subdivision.\allowbreak{}cubic" in R.prose_tex(LOCATIONS[1])
    assert R.prose_tex("w = 1/128 (datahaki/sophus") == r"\(w = 1/128\) (datahaki/sophus"
    # what is a formula stays one: single letters, Greek names, a subscripted name
    assert R.prose_tex("a/b and mu/omega and Phi_2") == r"\(a/b\) and \(\mu /\omega \) and \(\mathrm{Phi}_{2}\)"


def _report(locations) -> AuditReport:
    results = [ClaimResult(Claim(f"dfh-{i}", loc, "at w = 1/128 the scheme is C^2", "value", None, {}),
                           Verdict("confirmed", "exact", {})) for i, loc in enumerate(locations)]
    return AuditReport({"id": "breaks", "title": "Breaks", "source": "A. Uthor (2005)"}, {}, results, {})


@needs_tex
def test_the_dfh2005_locations_compile_without_overfull_lines(tmp_path):
    ok, msg = R.compile_pdf(R.audit_report(_report(LOCATIONS), str(tmp_path)))
    assert ok, msg
    assert "overfull" not in msg, msg


@needs_tex
def test_an_unbreakable_formula_is_reported_overfull(tmp_path):
    """The check above can fail: a 40-digit number in a formula cannot break in the location column."""
    ok, msg = R.compile_pdf(R.audit_report(_report(["the member w = " + "1234567890" * 4 + "/7"]), str(tmp_path)))
    assert ok, msg
    assert "overfull lines" in msg, msg
