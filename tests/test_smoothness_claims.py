"""The claim kind `smoothness` (claims/kinds/smoothness.py): confirmed, corrected (with an exact point of the printed
set where C^n is refuted and the true region), undetermined; compared with the point engine at the witness."""

from __future__ import annotations

import functools
import os
import shutil
from fractions import Fraction as F

import pytest

from subcert.analysis.regularity import holder_exponent
from subcert.claims.audit import run_audit
from subcert.scheme import load_scheme

from .conftest import HE2025_GROUP, LITERATURE

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
# one worker makes dlg_audit once: the he2025 audit's, where test_smoothness_claim_certificates (which reads the
# he2025 audit too) uses the same dlg_audit
pytestmark = HE2025_GROUP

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


def claims_folder(tmp_path_factory) -> str:
    """The one folder of this test process that holds CLAIMS and its scheme file (see ``dlg_audit``)."""
    return str(tmp_path_factory.getbasetemp() / "dlg-smoothness-claims")


@functools.lru_cache(maxsize=None)
def dlg_audit(folder: str):
    """The audit of CLAIMS on a copy of the four-point family written to ``folder``, made once per process and
    shared read-only with test_smoothness_claim_certificates (the same audit, once instead of twice)."""
    os.makedirs(folder, exist_ok=True)
    shutil.copy(DLG, os.path.join(folder, "dlg.toml"))
    with open(os.path.join(folder, "claims.toml"), "w", encoding="utf-8") as fh:
        fh.write(CLAIMS)
    return run_audit(os.path.join(folder, "claims.toml"))


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    return {r.claim.id: r.verdict for r in dlg_audit(claims_folder(tmp_path_factory)).results}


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


SEED = os.path.join(os.path.dirname(LITERATURE), "he2025", "scheme-normalised.toml")

PENCIL = '''
[paper]
id = "p"
title = "the seed's pencil family in its invariant t"
source = "test"

[[scheme]]
id = "family4"
file = "scheme-normalised.toml"

[[claim]]
id = "thm-3.1-C2-print"
location = "test (Theorem 3.1, C^2, the printed t-interval; window = the printed hull)"
statement = "C^2 for t in the printed interval"
kind = "smoothness"
scheme = "family4"
invariant = true
condition = ["(-874510 + sqrt(74207136145))/1510272 <= t", "t <= (252571 - sqrt(68035735681))/20736"]
smoothness = 2
'''


def test_pencil_family_in_its_invariant(tmp_path):
    shutil.copy(SEED, tmp_path / "scheme-normalised.toml")
    (tmp_path / "claims.toml").write_text(PENCIL)
    (res,) = run_audit(str(tmp_path / "claims.toml")).results
    assert res.verdict.verdict == "confirmed" and res.verdict.evidence["param"] == "t"
    # independent point check inside: t = -0.39864 is mu3 = 75/64 + 2 t at omega = 0
    mu3 = F(75, 64) + 2 * F(-39864, 100000)
    h = holder_exponent(load_scheme(SEED).at({"omega": F(0), "mu3": mu3}), max_seconds=10)
    assert h.lower > 2
