"""A self-contained repository: nothing under README.md, docs/, src/ or proofs/ names a path outside the
repository (a sibling ../shared folder, /tmp scratch files, the machine's /work tree), and every relative
link of the documentation resolves to a file of the repository."""

from __future__ import annotations

import os
import re

from .conftest import ROOT

OUTSIDE = re.compile(r"\.\./shared|(?<![\w.~-])/tmp/|(?<![\w.~-])/work/")
TEXT = (".md", ".py", ".toml", ".json", ".tex", ".txt", ".cfg", ".sh")
LINK = re.compile(r"\]\(([\w./-]+\.(?:md|toml|py|json|tex|pdf|png))(?:#[^)]*)?\)")  # a Markdown link to a file


def _files() -> list[str]:
    out = [os.path.join(ROOT, "README.md")]
    for top in ("docs", "src", "proofs"):
        for root, dirs, files in os.walk(os.path.join(ROOT, top)):
            dirs[:] = [d for d in dirs if d != "__pycache__" and not d.endswith(".egg-info")]
            out += [os.path.join(root, f) for f in sorted(files) if f.endswith(TEXT)]
    return out


def outside_references(path: str) -> list[str]:
    """'file:line: text' for every line of ``path`` that names a path outside the repository."""
    hits = []
    with open(path, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            if OUTSIDE.search(line):
                hits.append(f"{os.path.relpath(path, ROOT)}:{n}: {line.strip()[:120]}")
    return hits


def test_no_file_names_a_path_outside_the_repository():
    files = _files()
    assert len(files) > 50  # the walk found the tree
    hits = [h for f in files for h in outside_references(f)]
    assert hits == []


def test_the_scan_finds_what_it_must_and_only_that(tmp_path):
    bad = tmp_path / "bad.md"
    bad.write_text("see ../shared/DESIGN.md\nscripts in /tmp/derivation\nrun /work/main/.venv/bin/python\n")
    assert len(outside_references(str(bad))) == 3
    good = tmp_path / "good.md"
    good.write_text("see docs/conventions.md; write to reports/he2025/; a ratio 1/tmp/2 is not a path\n"
                    "tempfile.mkdtemp() and os.path.join(tmp_path, 'x')\n")
    assert outside_references(str(good)) == []


def broken_links(docs: list[str], root: str = ROOT) -> list[str]:
    """'doc: target' for every Markdown link to a file that is missing or outside ``root``."""
    broken = []
    for doc in docs:
        text = open(doc, encoding="utf-8").read()
        for target in LINK.findall(text):
            full = os.path.normpath(os.path.join(os.path.dirname(doc), target))
            if not full.startswith(root + os.sep) or not os.path.exists(full):
                broken.append(f"{os.path.basename(doc)}: {target}")
    return broken


def test_documentation_links_resolve_inside_the_repository(tmp_path):
    docs = [os.path.join(ROOT, "README.md")] + [os.path.join(ROOT, "docs", f)
                                                 for f in sorted(os.listdir(os.path.join(ROOT, "docs")))
                                                 if f.endswith(".md")]
    assert broken_links(docs) == []
    assert "docs/conventions.md" in open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    (tmp_path / "here.md").write_text("x")
    planted = tmp_path / "doc.md"
    planted.write_text("[ok](here.md) [gone](missing.md) [out](../../etc/x.md) and mask[i](p) is not a link\n")
    assert broken_links([str(planted)], str(tmp_path)) == ["doc.md: missing.md", "doc.md: ../../etc/x.md"]


def test_no_process_notes_in_the_code_or_the_proofs():
    """Reasons, messages and comments say what is true, not which ticket it came from."""
    note = re.compile(r"\(issue #?\d+\)|\bissue #\d+|\bsessions?\b", re.IGNORECASE)
    hits = []
    for f in _files():
        if "/src/" in f or "/proofs/" in f:
            with open(f, encoding="utf-8") as fh:
                hits += [f"{os.path.relpath(f, ROOT)}:{n}" for n, line in enumerate(fh, 1) if note.search(line)]
    assert hits == []
