"""`make verify`'s engine: reports written atomically, byte-identical across runs, failures fail."""

import os
import shutil

from subcert.verify import verify

from .conftest import LITERATURE, VERIFY_GROUP

pytestmark = VERIFY_GROUP


def _tree(d):
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            out[os.path.relpath(p, d)] = open(p, "rb").read()
    return out


def test_verify_is_deterministic_and_passes(tmp_path):
    """Two runs on the same inputs write byte-identical trees: analyses, audit, certificates, tables,
    figures and (where TeX is installed) the PDF report; every certificate checks."""
    proofs = tmp_path / "proofs"
    (proofs / "lit").mkdir(parents=True)
    for f in ("dubuc-deslauriers-4point.toml", "chaikin.toml", "dyn-levin-gregory-4point-family.toml", "claims.toml"):
        shutil.copy(os.path.join(LITERATURE, f), proofs / "lit" / f)
    log = []
    assert verify(str(proofs), str(tmp_path / "r1"), stream=_Sink(log)) == 0
    assert verify(str(proofs), str(tmp_path / "r2"), stream=_Sink(log)) == 0
    t1, t2 = _tree(tmp_path / "r1"), _tree(tmp_path / "r2")
    assert t1.keys() == t2.keys()
    assert [k for k in t1 if t1[k] != t2[k]] == []
    assert not any(k.endswith(".tmp") or ".tex-build" in k or k.endswith((".log", ".aux")) for k in t1)
    certs = [k for k in t1 if k.endswith(".cert.json")]
    assert len(certs) >= 12  # 3 analyses, 2 regularity, the 7 audit verdicts
    assert "lit/certificate.tex" in t1 and "lit/tables/chaikin/holder.tex" in t1
    if shutil.which("pdflatex"):
        assert "lit/certificate.pdf" in t1
    if shutil.which("pdffonts"):  # no bitmap fonts made on first use by mktexpk: they depend on the machine
        import subprocess

        fonts = subprocess.run(["pdffonts", str(tmp_path / "r1" / "lit" / "certificate.pdf")], capture_output=True,
                               text=True).stdout
        assert "[none]" not in fonts, fonts
    summary = next(line for line in log if line.startswith("verify:"))
    assert f"{len(certs)} of {len(certs)} certificates re-checked" in summary


def test_a_tampered_certificate_fails_verify(tmp_path, monkeypatch):
    """verify re-checks what it wrote with the independent checker: a producer bug (here, a tampered step) fails
    the run and names the file."""
    from subcert.certify import assemble

    real = assemble.analysis_certificate

    def tampered(scheme, an, path=None):
        cert = real(scheme, an, path)
        for step in cert["steps"]:
            if step["kind"] == "norm":
                step["value"] = "1/7"  # a wrong exact norm
                break
        return cert

    monkeypatch.setattr(assemble, "analysis_certificate", tampered)
    proofs = tmp_path / "proofs" / "lit"
    proofs.mkdir(parents=True)
    shutil.copy(os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml"), proofs)
    log = []
    assert verify(str(tmp_path / "proofs"), str(tmp_path / "out"), stream=_Sink(log)) == 1
    assert any("FAILED" in line and "analysis.cert.json" in line and "does not check" in line for line in log)


def test_a_false_fact_fails_verify(tmp_path):
    proofs = tmp_path / "proofs" / "planted"
    proofs.mkdir(parents=True)
    (proofs / "s.toml").write_text(
        'name = "Chaikin"\narity = 2\nsymbol = "(1+z)^3/4"\n'
        '[[fact]]\nquantity = "reproduction_degree"\nvalue = 2\nsource = "planted falsehood"\n'
    )
    log = []
    assert verify(str(tmp_path / "proofs"), str(tmp_path / "out"), stream=_Sink(log)) == 1
    assert any("FAILED" in line and "reproduction_degree" in line for line in log)


def test_a_bad_file_fails_verify_with_its_name(tmp_path):
    proofs = tmp_path / "proofs" / "bad"
    proofs.mkdir(parents=True)
    (proofs / "s.toml").write_text('name = "x"\narity = 1\nsymbol = "1"\n')
    log = []
    assert verify(str(tmp_path / "proofs"), str(tmp_path / "out"), stream=_Sink(log)) == 1
    assert any("s.toml" in line and "arity" in line for line in log)
    assert not (tmp_path / "out" / "bad").exists()


class _Sink:
    def __init__(self, log):
        self.log = log

    def write(self, s):
        self.log.extend(x for x in s.splitlines() if x)

    def flush(self):
        pass
