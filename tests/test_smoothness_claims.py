"""The claim kind `smoothness` (claims/smoothness.py): confirmed, corrected (with an exact point of the printed
set where C^n is refuted and the true region), undetermined; compared with the point engine at the witness."""

from __future__ import annotations

import os
import shutil
from fractions import Fraction as F

import pytest

from subcert.analysis.regularity import holder_exponent
from subcert.claims.audit import run_audit
from subcert.scheme import load_scheme

from .conftest import LITERATURE

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")

CLAIMS = '''
[paper]
id = "t"
title = "smoothness claims on the four-point family"
source = "test"

[[scheme]]
id = "dlg"
file = "dlg.toml"

[[claim]]
id = "true"
location = "test"
statement = "C^1 for 1/20 <= w <= 1/10"
kind = "smoothness"
scheme = "dlg"
smoothness = 1
condition = ["1/20 <= w <= 1/10"]

[[claim]]
id = "too-wide"
location = "test"
statement = "C^1 for 1/10 < w < 1/4"
kind = "smoothness"
scheme = "dlg"
smoothness = 1
condition = ["1/10 < w < 1/4"]

[[claim]]
id = "no-time"
location = "test"
statement = "C^1 for 1/20 <= w <= 1/10, with no time to decide"
kind = "smoothness"
scheme = "dlg"
smoothness = 1
condition = ["1/20 <= w <= 1/10"]
max_seconds = 0.001
'''


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("claims")
    shutil.copy(DLG, d / "dlg.toml")
    (d / "claims.toml").write_text(CLAIMS)
    return {r.claim.id: r.verdict for r in run_audit(str(d / "claims.toml")).results}


def test_verdicts(report):
    assert report["true"].verdict == "confirmed"
    assert report["too-wide"].verdict == "corrected"
    assert report["no-time"].verdict == "undetermined"


def test_corrected_carries_an_exact_witness_and_the_true_region(report):
    v = report["too-wide"]
    w = F(v.evidence["counterexample"]["w"])
    a, b = (F(x) for x in v.evidence["refuted_interval"])
    assert F(1, 10) < w < F(1, 4) and a < w < b
    # the point engine, independently: alpha < 1 at the witness
    h = holder_exponent(load_scheme(DLG).at({"w": w}), max_seconds=10)
    assert h.upper is not None and h.upper < 1
    # the true region's end: the undecided gap contains w* ~ 0.1927292 (Hechler-Moessner-Reif)
    (lo, hi), = [tuple(F(x) for x in iv) for iv in v.evidence["undecided"]]
    assert lo < F(1927292, 10**7) < hi and "C^1 exactly on" in v.correction
