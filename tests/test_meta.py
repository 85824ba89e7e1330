"""Meta-tests on the installed package's source, read with :mod:`ast` (in the manner of
python-control's ``kwargs_test.py`` and ``docstrings_test.py``).

Rules checked over every module of ``gyrostab`` (the package root is the folder of
``gyrostab.__file__``; its subpackages are ``models``, ``mpc``, ``sizing`` and ``studies``):

* Layering: ``models`` imports none of ``mpc``, ``sizing``, ``studies``; ``mpc`` and ``sizing``
  import only ``models`` (and themselves); ``studies`` may import all. Module-level and
  function-local imports both count.
* No import cycle between modules (module-level and function-local imports both count).
* A function-local import (any ``import`` inside a ``def`` or ``lambda``) is allowed only with
  a comment on the same line or the line before it that contains "optional" or "lazy" and
  says why the import is deferred (an optional dependency, or a slow import kept off the
  command line's start-up).
* No mutable default argument in any ``def`` or ``lambda``: no list, dict or set literal or
  comprehension, and no call of ``list``, ``dict``, ``set`` (and the like) or of a numpy array
  constructor.
* Every public (no leading underscore) module-level function and class, and every public
  method of a public class, has a docstring.

Each checker is also run on small planted sources, so that a checker that stops finding
anything fails too.
"""
from __future__ import annotations

import ast
import functools
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

import gyrostab

PACKAGE = "gyrostab"
SUBPACKAGES = ("models", "mpc", "sizing", "studies")

#: Layer -> the layers it may import (the root ``gyrostab`` itself holds only the version).
ALLOWED_LAYERS = {
    "models": {"models", PACKAGE},
    "mpc": {"models", "mpc", PACKAGE},
    "sizing": {"models", "sizing", PACKAGE},
    "studies": {"models", "mpc", "sizing", "studies", PACKAGE},
    PACKAGE: {"models", "mpc", "sizing", "studies", PACKAGE},
}

DEFER_COMMENT = re.compile(r"#.*\b(optional|lazy)", re.IGNORECASE)

MUTABLE_CALLS = {"list", "dict", "set", "bytearray", "defaultdict", "OrderedDict", "Counter",
                 "deque"}
NUMPY_ARRAY_CALLS = {"array", "asarray", "arange", "linspace", "zeros", "ones", "empty",
                     "full", "eye", "zeros_like", "ones_like"}


@dataclass(frozen=True)
class Import:
    """One import statement's target module, where it is, and whether it is function-local
    and excused by a deferral comment."""

    source: str
    target: str
    lineno: int
    local: bool
    excused: bool


# ---------------------------------------------------------------------------- source files


def package_root() -> Path:
    """The installed package's root folder (holds ``models/``, ``mpc/``, ...)."""
    return Path(gyrostab.__file__).resolve().parent


def package_sources(root: Path | None = None) -> dict[str, tuple[Path, str]]:
    """Module name -> (path, source text) for every module of the package under ``root``."""
    root = package_root() if root is None else root
    files = [p for p in root.glob("*.py")]
    for sub in SUBPACKAGES:
        files += sorted((root / sub).rglob("*.py"))
    out = {}
    for path in files:
        rel = path.relative_to(root).with_suffix("")
        parts = [PACKAGE, *rel.parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = (path, path.read_text(encoding="utf-8"))
    return out


def layer(module: str) -> str:
    """``gyrostab.models.x`` -> ``models``; the root package and its own modules -> gyrostab."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in SUBPACKAGES else PACKAGE


# ---------------------------------------------------------------------------- imports


def _resolve_from(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _local_nodes(tree: ast.AST) -> set[int]:
    """ids of the import nodes inside a function or lambda."""
    local: set[int] = set()
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            for node in ast.walk(fn):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    local.add(id(node))
    return local


@functools.lru_cache(maxsize=None)
def parsed(source: str) -> ast.Module:
    """``ast.parse(source)``, once per source text in this process: the checks here and in
    tests/test_architecture.py walk the same modules' trees, none changes them."""
    return ast.parse(source)


def imports_of(module: str, source: str, known: set[str], is_package: bool = False,
               internal_only: bool = True) -> list[Import]:
    """Imports in ``source`` of module ``module``; ``known`` names the package's modules
    (``from pkg import name`` targets the submodule ``pkg.name`` when it is one)."""
    tree = parsed(source)
    lines = source.splitlines()
    local = _local_nodes(tree)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _resolve_from(module, is_package, node)
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base
                       for a in node.names]
        else:
            continue
        near = lines[max(0, node.lineno - 2):node.lineno]
        excused = any(DEFER_COMMENT.search(line) for line in near)
        for target in dict.fromkeys(targets):
            if internal_only and not (target == PACKAGE or target.startswith(PACKAGE + ".")):
                continue
            out.append(Import(module, target, node.lineno, id(node) in local, excused))
    return out


def all_imports(sources: dict[str, tuple[Path, str]], internal_only: bool = True) -> list[Import]:
    """The imports of every module in ``sources``."""
    known = set(sources)
    out = []
    for name, (path, text) in sources.items():
        out += imports_of(name, text, known, path.name == "__init__.py", internal_only)
    return out


def layer_violations(imports: list[Import]) -> list[str]:
    """An upward import per line: ``module:line imports target (layer a -> b)``."""
    out = []
    for imp in imports:
        a, b = layer(imp.source), layer(imp.target)
        if b not in ALLOWED_LAYERS[a]:
            out.append(f"{imp.source}:{imp.lineno} imports {imp.target} ({a} -> {b})")
    return sorted(set(out))


def local_import_violations(imports: list[Import]) -> list[str]:
    """Function-local imports without an "optional"/"lazy" comment."""
    return sorted({f"{i.source}:{i.lineno} imports {i.target} inside a function"
                   for i in imports if i.local and not i.excused})


def find_cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (or a self-import), each
    sorted; Tarjan's algorithm (iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    comps: list[list[str]] = []
    nodes = set(edges) | {t for ts in edges.values() for t in ts}
    counter = 0
    for start in sorted(nodes):
        if start in index:
            continue
        work = [(start, iter(sorted(edges.get(start, ()))))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(edges.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    n = stack.pop()
                    on_stack.discard(n)
                    comp.append(n)
                    if n == node:
                        break
                if len(comp) > 1 or node in edges.get(node, ()):
                    comps.append(sorted(comp))
    return sorted(comps)


def import_graph(imports: list[Import]) -> dict[str, set[str]]:
    """Module -> the package modules it imports."""
    graph: dict[str, set[str]] = {}
    for imp in imports:
        graph.setdefault(imp.source, set()).add(imp.target)
    return graph


# ---------------------------------------------------------------------------- defaults, docs


def _is_mutable(node: ast.AST) -> bool:
    if isinstance(node, (ast.List, ast.Dict, ast.Set, ast.ListComp, ast.DictComp, ast.SetComp)):
        return True
    if isinstance(node, ast.Call):
        f = node.func
        if isinstance(f, ast.Name):
            return f.id in MUTABLE_CALLS
        if isinstance(f, ast.Attribute):
            owner = f.value.id if isinstance(f.value, ast.Name) else ""
            if owner in ("np", "numpy"):
                return f.attr in NUMPY_ARRAY_CALLS
            return f.attr in MUTABLE_CALLS
    return False


def mutable_defaults(source: str, where: str = "<source>") -> list[str]:
    """``where:line name(arg)`` for every mutable default argument in ``source``."""
    out = []
    for node in ast.walk(parsed(source)):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            continue
        a = node.args
        positional = a.posonlyargs + a.args
        pairs = list(zip(positional[len(positional) - len(a.defaults):], a.defaults, strict=True))
        pairs += [(arg, d) for arg, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)
                  if d is not None]
        name = getattr(node, "name", "<lambda>")
        out += [(d.lineno, d.col_offset, f"{where}:{d.lineno} {name}({arg.arg}=...)")
                for arg, d in pairs if _is_mutable(d)]
    return [text for *_, text in sorted(out)]


def missing_docstrings(source: str, where: str = "<source>") -> list[str]:
    """``where:line name`` for each public module-level function or class, or public method
    of a public class, without a docstring."""
    out = []
    defs = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
    for node in parsed(source).body:
        if not isinstance(node, defs) or node.name.startswith("_"):
            continue
        if ast.get_docstring(node) is None:
            out.append(f"{where}:{node.lineno} {node.name}")
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if (isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef))
                        and not item.name.startswith("_") and ast.get_docstring(item) is None):
                    out.append(f"{where}:{item.lineno} {node.name}.{item.name}")
    return out


# ---------------------------------------------------------------------------- the package


@pytest.fixture(scope="module")
def sources():
    """The package's modules: name -> (path, source)."""
    return package_sources()


@pytest.fixture(scope="module")
def imports(sources):
    """Every internal import of the package."""
    return all_imports(sources)


def test_the_package_is_found(sources):
    assert {f"{PACKAGE}.{s}" for s in SUBPACKAGES} <= set(sources)
    assert len(sources) > 40


def test_no_upward_import_between_the_layers(imports):
    bad = layer_violations(imports)
    if bad:
        pytest.fail(f"{len(bad)} upward imports:\n" + "\n".join(bad), pytrace=False)


def test_no_import_cycle(imports):
    cycles = find_cycles(import_graph(imports))
    if cycles:
        pytest.fail(f"{len(cycles)} import cycles:\n"
                    + "\n".join(" <-> ".join(c) for c in cycles), pytrace=False)


def test_function_local_imports_say_why(sources):
    bad = local_import_violations(all_imports(sources, internal_only=False))
    if bad:
        pytest.fail(f"{len(bad)} function-local imports without an 'optional'/'lazy' "
                    "comment:\n" + "\n".join(bad), pytrace=False)


def test_no_mutable_default_argument(sources):
    bad = [m for name, (_, text) in sources.items() for m in mutable_defaults(text, name)]
    if bad:
        pytest.fail(f"{len(bad)} mutable default arguments:\n" + "\n".join(bad), pytrace=False)


def test_public_functions_and_classes_have_docstrings(sources):
    bad = [m for name, (_, text) in sources.items() for m in missing_docstrings(text, name)]
    if bad:
        pytest.fail(f"{len(bad)} missing docstrings:\n" + "\n".join(bad), pytrace=False)


# ---------------------------------------------------------------------------- test the tests

PLANTED_KNOWN = {"gyrostab.models.a", "gyrostab.models.b", "gyrostab.mpc.c",
                 "gyrostab.studies.d", "gyrostab.models"}


def _planted(modules: dict[str, str]) -> list[Import]:
    known = PLANTED_KNOWN | set(modules)
    return [i for name, text in modules.items() for i in imports_of(name, text, known)]


def test_checker_finds_an_upward_import():
    imps = _planted({"gyrostab.models.a": "from gyrostab.mpc import c\n",
                     "gyrostab.mpc.c": "import gyrostab.models.b\n",
                     "gyrostab.sizing.e": "from gyrostab.studies.d import run\n"})
    bad = layer_violations(imps)
    assert bad == ["gyrostab.models.a:1 imports gyrostab.mpc.c (models -> mpc)",
                   "gyrostab.sizing.e:1 imports gyrostab.studies.d (sizing -> studies)"]


def test_checker_resolves_relative_imports():
    imps = _planted({"gyrostab.models.a": "from ..studies import d\nfrom . import b\n"})
    assert [i.target for i in imps] == ["gyrostab.studies.d", "gyrostab.models.b"]
    assert len(layer_violations(imps)) == 1


def test_checker_finds_a_cycle_through_a_function_local_import():
    imps = _planted({
        "gyrostab.models.a": "import gyrostab.models.b\n",
        "gyrostab.models.b": "def f():\n    from gyrostab.models import a  # lazy: cycle\n",
        "gyrostab.mpc.c": "from gyrostab.models import a\n",
    })
    assert find_cycles(import_graph(imps)) == [["gyrostab.models.a", "gyrostab.models.b"]]
    assert find_cycles({"x": {"x"}, "y": {"x"}}) == [["x"]]
    assert find_cycles({"x": {"y"}, "y": {"z"}}) == []


def test_checker_wants_a_reason_on_a_function_local_import():
    src = ("import os\n\n\ndef f():\n    import json\n    # lazy: slow to import\n"
           "    import gyrostab.models.a\n    import csv  # optional dependency\n"
           "    return os, json, csv\n")
    imps = imports_of("gyrostab.models.b", src, PLANTED_KNOWN, internal_only=False)
    assert local_import_violations(imps) == [
        "gyrostab.models.b:5 imports json inside a function"]


def test_checker_finds_mutable_defaults():
    src = ("def f(a, b=[], *, c={}, d=None, e=(1, 2)):\n    pass\n"
           "g = lambda x=set(): x\n"
           "def h(x=np.arange(3), y=np.pi, z=dict(a=1), w=frozenset()):\n    pass\n"
           "def k(a={1, 2}, b=[i for i in 'ab']):\n    pass\n")
    assert mutable_defaults(src, "m") == ["m:1 f(b=...)", "m:1 f(c=...)", "m:3 <lambda>(x=...)",
                                          "m:4 h(x=...)", "m:4 h(z=...)", "m:6 k(a=...)",
                                          "m:6 k(b=...)"]
    assert mutable_defaults("def f(a=1, b='x', c=None, d=()):\n    pass\n") == []


def test_checker_finds_missing_docstrings():
    src = ('def public():\n    pass\n\n'
           'def _private():\n    pass\n\n'
           'def documented():\n    """Yes."""\n\n'
           'class Thing:\n    """A thing."""\n\n'
           '    def method(self):\n        pass\n\n'
           '    def _helper(self):\n        pass\n\n'
           '    def __len__(self):\n        return 0\n\n'
           'class Bare:\n    def ok(self):\n        """Fine."""\n\n'
           'class _Hidden:\n    def method(self):\n        pass\n')
    assert missing_docstrings(src, "m") == ["m:1 public", "m:13 Thing.method", "m:22 Bare"]
