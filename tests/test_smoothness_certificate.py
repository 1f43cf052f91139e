"""The checker's holder_interval rule (certify/holder_interval.py, standard library only) on the steps that
`subcert smoothness --cert` writes: every genuine step is accepted, and mutated steps are rejected."""

from __future__ import annotations

import copy
import os
from fractions import Fraction as F

import pytest

from subcert.analysis.smoothness import certificate_steps, smoothness_region
from subcert.certify.holder_interval import HolderIntervalError, check_holder_interval
from subcert.scheme import load_scheme

from .conftest import DLG_C1_GROUP, LITERATURE, PROOFS, dlg_c1_region

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
SEED = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")
pytestmark = DLG_C1_GROUP  # the worker of test_smoothness: dlg_c1_region is made once


@pytest.fixture(scope="module")
def dlg_steps():
    # a window across the C^1 crossing w* ~ 0.19273: both verdicts occur; the region of
    # smoothness_region(dlg, 1, (19/100, 39/200), tol=1/10^4, max_seconds=60), made once per process (conftest)
    r, _ = dlg_c1_region()
    return r, certificate_steps(r)


@pytest.fixture(scope="module")
def seed_steps():
    # the seed's rational family (a pole at 48 + 99 omega + 128 mu3 = 0, outside the window), C^2 in mu3
    r = smoothness_region(load_scheme(SEED), 2, (F(373, 1000), F(3735, 10000)), at={"omega": F(3, 1000)},
                          tol=F(1, 10**5), max_seconds=60)
    return r, certificate_steps(r)


def rejects(step) -> bool:
    try:
        check_holder_interval(step)
    except HolderIntervalError:
        return True
    return False


def test_genuine_steps_accepted(dlg_steps, seed_steps):
    for r, steps in (dlg_steps, seed_steps):
        assert {s["verdict"] for s in steps} == {"below", "above"}
        for s in steps:
            check_holder_interval(s)


def _near_crossing(steps, verdict):
    """The step of this verdict whose piece is nearest to the undecided gap (the tightest margin)."""
    cands = [s for s in steps if s["verdict"] == verdict]
    return min(cands, key=lambda s: F(s["radius"]))


@pytest.mark.parametrize("which", ["dlg", "seed"])
def test_mutated_steps_rejected(which, dlg_steps, seed_steps):
    r, steps = dlg_steps if which == "dlg" else seed_steps
    below, above = _near_crossing(steps, "below"), _near_crossing(steps, "above")
    mutants = []
    for s in (below, above):
        t = copy.deepcopy(s)  # a much wider interval: the perturbation bound no longer holds
        t["radius"] = str(F(t["radius"]) * 1000)
        t["upper"] = str(F(t["centre"]) + F(t["radius"]))
        mutants.append(t)
        t = copy.deepcopy(s)  # the other verdict with the other data missing
        t["verdict"] = "above" if s["verdict"] == "below" else "below"
        mutants.append(t)
        t = copy.deepcopy(s)  # a piece outside [c − δ, c + δ]
        t["upper"] = str(F(t["centre"]) + 2 * F(t["radius"]) + 1)
        mutants.append(t)
        t = copy.deepcopy(s)  # the mask no longer sums to m
        t["family"] = copy.deepcopy(t["family"])
        t["family"]["mask_numerators"][0] = [str(F(x) + 1) for x in t["family"]["mask_numerators"][0]] or ["1"]
        mutants.append(t)
    for s_, other in ((below, above), (above, below)):
        # the proof data moved to an interval where the opposite is proved: accepting it would prove a
        # false statement, so the rule must reject it
        t = copy.deepcopy(s_)
        for key in ("centre", "radius", "lower", "upper"):
            t[key] = other[key]
        mutants.append(t)
    t = copy.deepcopy(below)  # a vertex moved: beta no longer inverts the basis
    t["polytope"]["vertices"][t["polytope"]["basis"][0]][0] = str(F(t["polytope"]["vertices"][t["polytope"]["basis"][0]][0]) + F(1, 3))
    mutants.append(t)
    t = copy.deepcopy(below)  # one combination dropped
    t["polytope"]["combinations"] = t["polytope"]["combinations"][1:]
    mutants.append(t)
    t = copy.deepcopy(above)  # a polynomial that is not the determinant
    t["product"]["polynomials"][0][0] = str(F(t["product"]["polynomials"][0][0]) + 1)
    mutants.append(t)
    t = copy.deepcopy(above)  # a bracket below the threshold
    t["product"]["bracket"] = [str(F(x) / 10**6) for x in t["product"]["bracket"]]
    mutants.append(t)
    t = copy.deepcopy(above)  # a claim for C^(n+1) ... or beyond the sigma multiplicity
    t["smoothness"] = t["smoothness"] + 5
    mutants.append(t)
    t = copy.deepcopy(above)  # hostile data: an unbounded string
    t["centre"] = "1" * 5000
    mutants.append(t)
    for i, t in enumerate(mutants):
        assert rejects(t), i


# ---- the whole certificate, bound to its scheme file by the checker (subcert check --root) -----------------------

def _certificate(tmp_path, which, dlg_steps, seed_steps):
    """A copy of the scheme file under a fresh root and the certificate `subcert smoothness --cert` writes."""
    import shutil

    from subcert.commands.smoothness import _certificate as write

    r, _ = dlg_steps if which == "dlg" else seed_steps
    src = DLG if which == "dlg" else SEED
    shutil.copy(src, tmp_path / "scheme.toml")
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        cert = write(r, "scheme.toml")
    finally:
        os.chdir(cwd)
    return cert


def _verify(cert, root):
    from subcert.certify.check import verify

    return verify(copy.deepcopy(cert), str(root))


@pytest.mark.parametrize("which", ["dlg", "seed"])
def test_a_genuine_smoothness_certificate_is_bound_and_states_the_intervals(which, tmp_path, dlg_steps, seed_steps):
    cert = _certificate(tmp_path, which, dlg_steps, seed_steps)
    failures, label, statement = _verify(cert, tmp_path)
    assert failures == [] and "C^" in statement and "not C^" in statement
    if which == "seed":
        assert cert["subject"]["id"].endswith(" at omega=3/1000") and "omega = 3/1000" in statement


@pytest.mark.parametrize("which", ["dlg", "seed"])
def test_a_smoothness_certificate_of_another_family_or_point_is_rejected(which, tmp_path, dlg_steps, seed_steps):
    cert = _certificate(tmp_path, which, dlg_steps, seed_steps)
    # the same steps under another scheme file (its sha256 recorded, so only the binding can fail)
    import hashlib

    other = os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml" if which == "dlg" else "chaikin.toml")
    data = open(other, "rb").read()
    (tmp_path / "scheme.toml").write_bytes(data)
    moved = copy.deepcopy(cert)
    moved["inputs"][0]["sha256"] = hashlib.sha256(data).hexdigest()
    assert _verify(moved, tmp_path)[0]
    if which == "seed":  # the right file, the family claimed at another omega
        cert2 = _certificate(tmp_path, which, dlg_steps, seed_steps)
        cert2["subject"]["id"] = cert2["subject"]["id"].replace("omega=3/1000", "omega=1/1000")
        assert _verify(cert2, tmp_path)[0]
        cert3 = copy.deepcopy(cert2)
        cert3["subject"]["id"] = cert3["subject"]["id"].split(" at ")[0]  # no point: two free parameters
        assert _verify(cert3, tmp_path)[0]


def test_a_smoothness_certificate_with_another_step_kind_is_not_a_smoothness_result(tmp_path, dlg_steps, seed_steps):
    cert = _certificate(tmp_path, "dlg", dlg_steps, seed_steps)
    assert _verify(cert, tmp_path)[0] == []
    cert["steps"].append({"kind": "divides", "m": 2, "n": 1, "mask": ["1", "2", "1"]})
    assert any("holder_interval steps only" in f for f in _verify(cert, tmp_path)[0])
