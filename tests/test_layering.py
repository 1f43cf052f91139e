"""The architecture of src/subcert, kept by a test: layers, no cycles, no private names across packages.

The import graph is read with ``ast`` from every module of src/subcert, counting module-level imports and
imports inside functions alike (a lazy import is still a dependency). Layers, lowest first; a module may import
from its own layer or a lower one, never from a higher one:

| layer    | modules                                   | what lives there                                          |
|----------|-------------------------------------------|-----------------------------------------------------------|
| base     | subcert, errors, atomic, layout           | errors, atomic writing and safe reading; README layout    |
| exact    | exact/                                    | exact numbers: expressions, Q(params), Laurent, algebraic |
| inputs   | scheme/, options                          | scheme files and command-line values read into exact data |
| analysis | analysis/                                 | the exact and certified computations on one scheme        |
| steps    | certify/writer                            | certificate steps built from exact data, and their writer |
| claims   | claims/, facts                            | papers' claims and schemes' stated facts, with verdicts   |
| certify  | certify/                                  | certificates: producers, the writer, the stdlib checker   |
| report   | report/                                   | LaTeX report, table fragments and figures for papers      |
| views    | views/                                    | terminal and JSON renderings of computed results          |
| commands | commands/, review, verify                 | one module per command: read options, compute, print      |
| cli      | cli, __main__                             | the argument parser and the dispatch to a command module  |

certify/writer.py (the step builders, certificate assembly and the canonical writer) is a layer of its own, below
claims: it imports only flint, the standard library and the exact layer, so that each claim kind can build the
certificate steps of its verdict from the objects that decided it (claims/kinds/), with no producer recomputing it.

The trusted checker (certify/check.py and what it imports: problem, obligations, obligations_kinds, holder_interval, kernel
and stability) imports the standard library only, and nothing from subcert outside itself, so that
a reader can audit it alone.

cli.py imports its command modules in one declared place only (:data:`LAZY_DISPATCH`): `subcert analyze` must
not pay for the imports of `subcert audit`.
"""

from __future__ import annotations

import ast
import functools
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from subcert import layout

# one pytest-xdist worker runs this file (--dist loadgroup): graph() is read there once, not once per worker
pytestmark = pytest.mark.xdist_group("tests/test_layering.py")

SRC = Path(__file__).resolve().parent.parent / "src"
PKG = SRC / "subcert"

LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("base", ("subcert", "subcert.errors", "subcert.atomic", "subcert.layout")),
    ("exact", ("subcert.exact",)),
    ("inputs", ("subcert.scheme", "subcert.options")),
    ("analysis", ("subcert.analysis",)),
    ("steps", ("subcert.certify.writer",)),  # below claims: a claim kind builds its steps with its verdict
    ("claims", ("subcert.claims", "subcert.facts")),
    ("certify", ("subcert.certify",)),
    ("report", ("subcert.report",)),
    ("views", ("subcert.views",)),
    ("commands", ("subcert.commands", "subcert.review", "subcert.verify")),
    ("cli", ("subcert.cli", "subcert.__main__")),
)

TRUSTED = frozenset({"subcert.certify.check", "subcert.certify.problem", "subcert.certify.obligations",
                     "subcert.certify.obligations_kinds", "subcert.certify.holder_interval", "subcert.certify.kernel", "subcert.certify.stability"})

# The one place allowed to import command modules: cli.py's dispatch function.
LAZY_DISPATCH = ("subcert.cli", "run_command")
COMMANDS_SHARED = "subcert.commands.common"  # exit codes and helpers: cli.py and every command import it

# Edges that break the rules today, each with why it is not fixed yet. The test fails when a listed edge is
# gone (delete it from here) as well as when a new one appears: the list can only shrink.
KNOWN_DEBTS: dict[tuple[str, str], str] = {}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_module(name: str) -> bool:
    rel = Path(*name.split("."))
    return (SRC / rel).with_suffix(".py").is_file() or (SRC / rel / "__init__.py").is_file()


def imports_of(path: Path, name: str) -> list[tuple[str, str, int, str | None]]:
    """Every import in a module as (target module, imported name or None, line, enclosing function or None).

    ``from P import N`` names the submodule P.N when there is one (then N is None), else the module P."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: list[tuple[str, str | None, int, str | None]] = []

    def visit(node, func):
        for child in ast.iter_child_nodes(node):
            f = child.name if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)) else func
            if isinstance(child, ast.Import):
                out.extend((a.name, None, child.lineno, func) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")[: len(package.split(".")) - child.level + 1]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                for a in child.names:
                    sub = f"{target}.{a.name}"
                    if is_module(sub):
                        out.append((sub, None, child.lineno, func))
                    else:
                        out.append((target, a.name, child.lineno, func))
            visit(child, f)

    visit(tree, None)
    return out


def read_graph(root: Path = PKG) -> dict[str, list[tuple[str, str | None, int, str | None]]]:
    """{module: its imports} for every module under ``root``."""
    return {module_name(p): imports_of(p, module_name(p)) for p in sorted(root.rglob("*.py"))}


def layer_of(module: str) -> int:
    """The index in LAYERS of the layer a module belongs to (the longest matching entry); KeyError if none."""
    best, rank = -1, None
    for i, (_, entries) in enumerate(LAYERS):
        for e in entries:
            hit = module == e or (e != "subcert" and module.startswith(e + "."))
            if hit and len(e) > best:
                best, rank = len(e), i
    if rank is None:
        raise KeyError(module)
    return rank


def package_of(module: str) -> str:
    """The package a module belongs to for the private-name rule: subcert.<pkg>, or the top-level module itself."""
    parts = module.split(".")
    return ".".join(parts[:2])


def internal_edges(graph) -> set[tuple[str, str]]:
    return {(m, t) for m, imps in graph.items() for t, _, _, _ in imps if t == "subcert" or t.startswith("subcert.")}


def upward_edges(graph) -> list[str]:
    bad = []
    for m, imps in graph.items():
        for t, name, line, _ in imps:
            if (t == "subcert" or t.startswith("subcert.")) and layer_of(t) > layer_of(m) \
                    and (m, t) not in KNOWN_DEBTS:
                bad.append(f"{m}:{line} imports {t}{'.' + name if name else ''} "
                           f"({LAYERS[layer_of(m)][0]} -> {LAYERS[layer_of(t)][0]})")
    return bad


def cycles(graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), sorted, known debts left out."""
    edges: dict[str, set[str]] = {m: set() for m in graph}
    for m, t in internal_edges(graph):
        if (m, t) not in KNOWN_DEBTS and t in edges and t != m:
            edges[m].add(t)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def strong(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            strong(v)
    return sorted(out)


def private_imports(graph) -> list[str]:
    bad = []
    for m, imps in graph.items():
        for t, name, line, _ in imps:
            if name and name.startswith("_") and not name.startswith("__") \
                    and t.startswith("subcert") and package_of(t) != package_of(m):
                bad.append(f"{m}:{line} imports the private {t}.{name}")
    return bad


# -- the rules on the real package ---------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def graph() -> dict[str, list[tuple[str, str | None, int, str | None]]]:
    """read_graph() of the real package, read when a test first asks (not at import: every pytest-xdist worker
    imports this module to collect it, and only the one that runs these tests needs the graph)."""
    return read_graph()


def test_every_module_has_a_layer():
    missing = [m for m in graph() if not _has_layer(m)]
    assert not missing, f"modules with no layer (add them to LAYERS, with a line in the table): {missing}"


def _has_layer(m: str) -> bool:
    try:
        layer_of(m)
    except KeyError:
        return False
    return True


def test_no_upward_import():
    assert upward_edges(graph()) == []


def test_no_import_cycle():
    assert cycles(graph()) == []


def test_no_private_name_across_packages():
    assert private_imports(graph()) == []


def test_known_debts_still_exist():
    edges = internal_edges(graph())
    gone = [d for d in KNOWN_DEBTS if d not in edges]
    assert not gone, f"these debts are paid: delete them from KNOWN_DEBTS: {gone}"


def test_trusted_checker_is_stdlib_only():
    reached, todo = set(), ["subcert.certify.check"]
    while todo:
        m = todo.pop()
        if m in reached:
            continue
        reached.add(m)
        for t, name, line, _ in graph()[m]:
            if t.startswith("subcert"):
                assert t in TRUSTED, f"the checker {m}:{line} imports {t}, outside the trusted checker"
                todo.append(t)
            else:
                top = t.split(".")[0]
                assert top in sys.stdlib_module_names or top == "__future__", \
                    f"the checker {m}:{line} imports {t}, not the standard library"
    for m in TRUSTED & set(graph()):
        for t, _, line, _ in graph()[m]:
            assert not t.startswith("subcert") or t in TRUSTED, f"{m}:{line} imports {t}"
            assert t.startswith("subcert") or t.split(".")[0] in sys.stdlib_module_names | {"__future__"}, \
                f"{m}:{line} imports {t}, not the standard library"


# -- the rules catch what they are meant to (so that a green run means something) ----------------------------

def _fake(tmp_path: Path, files: dict[str, str]) -> dict:
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    graph = {}
    for p in sorted(tmp_path.rglob("*.py")):
        parts = list(p.relative_to(tmp_path).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        graph[".".join(parts)] = imports_of(p, ".".join(parts))
    return graph


@pytest.fixture
def fake(tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "SRC", tmp_path)
    return lambda files: _fake(tmp_path, files)


def test_rules_catch_an_upward_lazy_import(fake):
    g = fake({"subcert/__init__.py": "", "subcert/exact/__init__.py": "",
              "subcert/exact/a.py": "def f():\n    from ..views import b\n",
              "subcert/views/__init__.py": "", "subcert/views/b.py": "from ..exact import a\n"})
    assert upward_edges(g) == ["subcert.exact.a:2 imports subcert.views.b (exact -> views)"]
    assert cycles(g) == [["subcert.exact.a", "subcert.views.b"]]


def test_rules_catch_a_private_name_across_packages(fake):
    g = fake({"subcert/__init__.py": "", "subcert/analysis/__init__.py": "",
              "subcert/analysis/a.py": "from ..exact.b import _hidden, shown\nfrom .c import _same_package\n",
              "subcert/analysis/c.py": "_same_package = 1\n",
              "subcert/exact/__init__.py": "", "subcert/exact/b.py": "_hidden = shown = 1\n"})
    assert private_imports(g) == ["subcert.analysis.a:1 imports the private subcert.exact.b._hidden"]
    assert upward_edges(g) == [] and cycles(g) == []


def test_lazy_dispatch_is_the_only_import_of_commands():
    """cli.py reaches a command module only through its dispatch function (by import_module, so ast sees none
    of them), and no module imports one (commands/common.py, what they share, excepted)."""
    where, func = LAZY_DISPATCH
    for m, imps in graph().items():
        for t, _, line, _ in imps:
            if t.startswith("subcert.commands.") and t != COMMANDS_SHARED and not m.startswith("subcert.commands"):
                pytest.fail(f"{m}:{line} imports the command module {t}; only {where}.{func} may")
    tree = ast.parse((PKG / "cli.py").read_text(encoding="utf-8"))
    calls = [(f.name, n.lineno) for f in ast.walk(tree) if isinstance(f, ast.FunctionDef)
             for n in ast.walk(f) if isinstance(n, ast.Attribute) and n.attr == "import_module"]
    assert calls and all(name == func for name, _ in calls), calls


# -- commands import only what they use ----------------------------------------------------------------------

PROBE = """
import contextlib, io, json, sys
from subcert.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(sys.argv[1:])
loaded = sorted({m.split(".")[0] for m in sys.modules} & {"sympy", "matplotlib", "mpmath", "numpy", "flint"})
print(json.dumps({"code": code, "loaded": loaded}))
"""

REPO = SRC.parent


def _loaded_by(*argv: str) -> dict:
    """Run the command line in a fresh interpreter; which of the heavy packages did it import?"""
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    done = subprocess.run([sys.executable, "-X", "importtime", "-c", PROBE, *argv], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("argv", [
    ("analyze", "proofs/literature/dubuc-deslauriers-4point.toml"),
    ("analyze", "proofs/literature/dubuc-deslauriers-4point.toml", "--json"),
    ("region", "proofs/literature/dyn-levin-gregory-4point-family.toml", "--smoothness", "0"),
])
def test_commands_that_neither_typeset_nor_plot_load_no_sympy_matplotlib_or_mpmath(argv):
    got = _loaded_by(*argv)
    assert got["code"] == 0
    assert "flint" in got["loaded"]  # the probe sees what a command imports
    assert not {"sympy", "matplotlib", "mpmath"} & set(got["loaded"]), got


def test_the_probe_sees_sympy_when_a_command_loads_it():
    got = _loaded_by("check", "--help")  # argparse exits 0 before any command module is imported
    assert got == {"code": 0, "loaded": []}
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    done = subprocess.run([sys.executable, "-c", "import sys, subcert.views.analysis_latex; print('sympy' in sys.modules)"],
                          cwd=REPO, env=env, capture_output=True, text=True, timeout=300)
    assert done.stdout.strip() == "True"


# -- the README's layout section is generated from the docstrings ------------------------------------------

def test_readme_layout_is_current():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    assert layout.rewrite(readme) == readme, "the README's layout is stale: python -m subcert.layout README.md"


def test_every_package_and_top_level_module_says_what_it_is():
    assert [name for name, text in layout.entries() if not text] == []


def test_layout_follows_a_changed_docstring(tmp_path):
    (tmp_path / "alpha").mkdir()
    (tmp_path / "alpha" / "__init__.py").write_text('"""Alpha things. More detail."""\n', encoding="utf-8")
    (tmp_path / "beta.py").write_text('"""Beta, e.g. this. Then more."""\n', encoding="utf-8")
    text = f"intro\n{layout.BEGIN}\nold\n{layout.END}\nafter\n"
    new = layout.rewrite(text, tmp_path)
    assert "src/subcert/alpha/      Alpha things.\n" in new and "src/subcert/beta.py     Beta, e.g. this.\n" in new
    assert new.startswith("intro\n") and new.endswith("after\n") and "old" not in new
    with pytest.raises(ValueError):
        layout.rewrite("no markers", tmp_path)
