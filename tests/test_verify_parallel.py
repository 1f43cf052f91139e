"""`subcert verify --workers N`: the same files and lines as one process; the float scan's cache and one
eigenvalue computation per level change no proposal."""

import json
import os
import shutil

import numpy as np
import pytest

from subcert.analysis.regularity import search
from subcert.cli import main

from .conftest import DLG_CLAIMS_HEAD, LITERATURE, VERIFY_GROUP, drop_seconds

pytestmark = VERIFY_GROUP

SMALL_CLAIMS = DLG_CLAIMS_HEAD + '''
[[figure]]
id = "dlg-curve"
scheme = "dlg"
curve = { w = "1/32:1/10" }
points = 3
refine = 1
caption = "The Hölder exponent of the 4-point family along w"
'''




def _tree(d):
    """Every file's bytes; JSON files without their "seconds" (time taken, the one field that varies)."""
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            data = open(p, "rb").read()
            if f.endswith(".json"):
                data = json.dumps(drop_seconds(json.loads(data)), sort_keys=True).encode()
            out[os.path.relpath(p, d)] = data
    return out


def _plain(lines):
    """The printed lines without times and without the output folder's name."""
    import re

    return [re.sub(r"/r[12]/", "/R/", re.sub(r"[0-9.]+ s\)?$", "", x)) for x in lines if not x.strip().startswith("(")]


def test_workers_write_the_same_files_and_lines(tmp_path, capfd):
    proofs = tmp_path / "proofs"
    (proofs / "lit").mkdir(parents=True)
    (proofs / "small").mkdir()
    for f in ("chaikin.toml", "dyn-levin-gregory-4point-family.toml", "claims.toml"):
        shutil.copy(os.path.join(LITERATURE, f), proofs / "lit" / f)
    shutil.copy(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"), proofs / "small")
    (proofs / "small" / "claims.toml").write_text(SMALL_CLAIMS)
    # one process here (main, its output read at the file descriptors), two spawned processes with --workers 2:
    # every figure is drawn in subcert's one style (test_figure_style), so what this process drew before does
    # not change the bytes. --no-pdf: the LaTeX sources are compared byte for byte; that TeX makes the same PDF
    # of the same source is test_verify's determinism test
    runs = []
    for n in (1, 2):
        capfd.readouterr()
        code = main(["verify", str(proofs), "--out", str(tmp_path / f"r{n}"), "--workers", str(n), "--no-pdf"])
        stdout, stderr = capfd.readouterr()
        assert code == 0, stdout + stderr
        runs.append([x for x in stdout.splitlines() if x])
    t1, t2 = _tree(tmp_path / "r1"), _tree(tmp_path / "r2")
    assert t1.keys() == t2.keys()
    assert [k for k in t1 if t1[k] != t2[k]] == []
    assert "small/figures/holder-dlg-curve.pdf" in t1 or any("holder-dlg-curve" in k for k in t1)
    assert "small/certificate.tex" in t1 and not any(k.endswith("certificate.pdf") for k in t1)
    audit = json.loads(t1["small/audit.json"])
    assert [c["verdict"] for c in audit["claims"]][:1] == ["confirmed"]
    assert _plain(runs[0]) == _plain(runs[1])


def _levels(seed):
    rng = np.random.default_rng(seed)
    for n, N in ((50, 2), (300, 3), (40, 5)):
        yield rng.standard_normal((n, N, N)) * rng.uniform(0.1, 10)
    yield np.zeros((7, 2, 2))  # every radius 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_eigenvalue_computation_gives_both_rate_arrays_bit_for_bit(seed):
    for level in _levels(seed):
        for L in (1, 3, 17):
            scaled, unscaled = search._level_rates(level, L, 3.7)
            assert scaled.tobytes() == search._rates(level, L, 3.7).tobytes()
            assert unscaled.tobytes() == search._rates(level, L, 1.0).tobytes()


def _old_scan(Tf, max_length, deadline, beam_length=None):
    """The scan as it was before the one-computation change: the beam re-computes the previous rates."""
    m, N = len(Tf), Tf[0].shape[0]
    beam_length = beam_length or 3 * max_length
    scale = max(max(float(np.max(np.abs(np.linalg.eigvals(t)))) for t in Tf),
                max(float(np.abs(t).sum(axis=0).max()) for t in Tf) * 1e-6, 1e-300)
    S = np.stack(Tf) / scale
    level, words, best, exhaustive = S.copy(), np.arange(m, dtype=np.int64).reshape(m, 1), {}, True
    for L in range(1, beam_length + 1):
        if L > 1:
            if exhaustive and (L > max_length or level.shape[0] * m * max(N * N, 4) > search.SCAN_LIMIT * 4):
                exhaustive = False
            if not exhaustive and level.shape[0] > search.BEAM:
                r = search._rates(level, L - 1, 1.0)
                nrm = np.abs(level).sum(axis=1).max(axis=1)
                keep = np.union1d(np.argsort(-r)[:search.BEAM // 2], np.argsort(-nrm)[:search.BEAM // 2])
                level, words = level[keep], words[keep]
            level = np.einsum("aij,bjk->abik", level, S).reshape(-1, N, N)
            words = np.hstack([np.repeat(words, m, axis=0), np.tile(np.arange(m), len(words)).reshape(-1, 1)])
            mx = np.abs(level).reshape(level.shape[0], -1).max(axis=1)
            if np.any(mx > 1e100) or np.any((mx > 0) & (mx < 1e-100)):
                break
        rates = search._rates(level, L, scale)
        for idx in np.argsort(-rates)[:12]:
            word = search._primitive_root(tuple(int(x) for x in words[idx]))
            if float(rates[idx]) > best.get(word, -1.0):
                best[word] = float(rates[idx])
    return sorted(((r, w) for w, r in best.items()), key=lambda t: (-t[0], len(t[1]), t[1]))


@pytest.mark.parametrize("seed", [3, 4])
def test_the_scan_proposes_what_it_did_and_remembers_only_complete_scans(seed):
    rng = np.random.default_rng(seed)
    Tf = [rng.standard_normal((3, 3)) for _ in range(3)]
    search._CACHE.clear()
    got, _ = search.propose_products(Tf, 6, search.clock() + 600)
    assert got == _old_scan(Tf, 6, None)
    assert len(search._CACHE) == 1
    again, _ = search.propose_products(Tf, 6, search.clock() + 600)
    assert again == got
    other = [t * 1.5 for t in Tf]  # other matrices: not answered from the cache
    cut, _ = search.propose_products(other, 6, search.clock() - 1)  # the deadline has passed: length 1 only
    assert len(search._CACHE) == 1
    assert cut != search.propose_products(other, 6, search.clock() + 600)[0]


def test_a_search_done_ahead_is_not_done_again(tmp_path, monkeypatch):
    """What a worker found for a smoothness claim and a Hölder curve answers the file's own audit and figure
    (no second search), and the verdict is the one a fresh search gives."""
    from subcert import verify as V
    from subcert.analysis import smoothness
    from subcert.analysis.regularity import engine
    from subcert.claims.audit import run_audit

    d = tmp_path / "small"
    d.mkdir()
    shutil.copy(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"), d)
    (d / "claims.toml").write_text(SMALL_CLAIMS)
    path = str(d / "claims.toml")
    assert V._ahead_tasks(path) == [("claim", "dlg-C0-true"), ("curve", "dlg-curve")]
    memo = {"smoothness": {}, "holder": {}}
    for what, ident in V._ahead_tasks(path):
        for k, v in V._ahead(path, what, ident).items():
            memo[k].update(v)
    assert len(memo["smoothness"]) == 1 and len(memo["holder"]) >= 3
    fresh = run_audit(path).results[0].verdict

    def no_search(*a, **k):
        raise AssertionError("searched again")

    monkeypatch.setattr(smoothness, "_search", no_search)
    monkeypatch.setattr(engine, "_holder", no_search)
    smoothness.use_memo(True), engine.use_memo(True)
    try:
        smoothness.install_memo(memo["smoothness"])
        engine.install_memo(memo["holder"])
        again = run_audit(path).results[0].verdict
        V._ahead(path, "curve", "dlg-curve")  # the figure's curve: every point answered by the memo
    finally:
        smoothness.use_memo(False), engine.use_memo(False)
    assert (again.verdict, again.evidence["proved"]) == (fresh.verdict, fresh.evidence["proved"])
    with pytest.raises(AssertionError, match="searched again"):
        run_audit(path)  # the memo is off again: a direct call searches
