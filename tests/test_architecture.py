"""The architecture of docs/architecture.md, held against the installed package's source.

* Rooms: every module belongs to one room (a subpackage, or a module of its own such as
  ``models/craft.py``); a room imports only the rooms its row of the table allows.
* Physics never sees a scenario: the physics rooms import neither ``models.config`` nor the craft
  nor the simulator.
* No private name is imported from another module, and no private attribute is read off an
  object of another module.
* No issue numbers in the package or in ``docs/``.
* ``docs/architecture.md`` names every room of the tree, and nothing that is not one.

Each checker also runs on planted sources, so that a checker that stops finding anything fails.
"""
from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import pytest

from tests.test_meta import all_imports, package_root, package_sources, parsed

BASE = "base"
PHYSICS = ("hull", "hydro", "damping", "sea", "dynamics")
MPC_INNER = ("mpc.limits", "mpc.linear", "mpc.locked", "mpc.brake", "mpc.observer",
             "mpc.nmpc")
STUDIES_LOW = ("studies.output", "studies.plots", "studies.tuning", "studies.analyses",
               "studies.replication", "studies.study.parts")

#: Module prefix -> room; the longest prefix wins.
ROOMS = {
    "gyrostab": BASE, "gyrostab._lazy": BASE, "gyrostab.models": BASE,
    "gyrostab.models.errors": BASE, "gyrostab.models.constants": BASE,
    "gyrostab.models.util": BASE, "gyrostab.models.config": "config",
    **{f"gyrostab.models.{p}": p for p in PHYSICS},
    "gyrostab.models.craft": "craft", "gyrostab.models.sim": "sim",
    "gyrostab.models.operability": "operability",
    "gyrostab.mpc": "mpc", **{f"gyrostab.{r}": r for r in MPC_INNER},
    "gyrostab.mpc.registry": "mpc.registry", "gyrostab.mpc.export": "mpc.export",
    "gyrostab.sizing": "sizing",
    "gyrostab.studies": "studies",
    **{f"gyrostab.{r}": r for r in STUDIES_LOW},
    "gyrostab.studies.batch": "studies.batch", "gyrostab.studies.study": "studies.study",
    "gyrostab.studies.study.operability": "studies.study.parts",
    "gyrostab.studies.benchmarks": "studies.benchmarks", "gyrostab.studies.cli": "cli",
    "gyrostab.__main__": "cli",
}

MODELS = {BASE, "config", *PHYSICS, "craft", "sim", "operability"}
#: Room -> the rooms it may import (its own always).
ALLOWED = {
    BASE: {BASE},
    "config": {BASE, "operability"},
    "hull": {BASE},
    "hydro": {BASE, "hull"},
    "damping": {BASE, "hull"},
    "sea": {BASE},
    "dynamics": {BASE},
    "operability": {BASE, "sea"},
    "craft": {BASE, "config", *PHYSICS},
    "sim": {BASE, *PHYSICS, "craft"},
    "mpc": {BASE},
    "mpc.limits": MODELS,
    "mpc.linear": MODELS | {"mpc.limits"},
    "mpc.locked": MODELS,
    "mpc.brake": MODELS,
    "mpc.observer": MODELS,
    "mpc.nmpc": MODELS | {"mpc.limits", "mpc.observer"},
    "mpc.registry": MODELS | {"mpc", *MPC_INNER},
    "mpc.export": MODELS | {"mpc", *MPC_INNER, "mpc.registry"},
    "sizing": MODELS,
    "studies": {BASE},
    "studies.output": {BASE},
    "studies.plots": MODELS | {"studies.output"},
    "studies.tuning": MODELS | {"mpc", *MPC_INNER, "mpc.registry", "sizing", "studies.output",
                                "studies.plots"},
    "studies.analyses": MODELS | {"mpc", *MPC_INNER, "mpc.registry", "sizing",
                                  "studies.output", "studies.plots", "studies.tuning"},
    "studies.replication": MODELS | {"mpc", *MPC_INNER, "mpc.registry", "sizing",
                                     "studies.output", "studies.analyses"},
}
ALLOWED["studies.study.parts"] = ALLOWED["studies.analyses"] | {"studies.analyses",
                                                                "studies.replication"}
ALLOWED["studies.batch"] = ALLOWED["studies.study.parts"] | {"studies.study.parts"}
ALLOWED["studies.study"] = ALLOWED["studies.batch"] | {"studies.batch"}
ALLOWED["studies.benchmarks"] = ALLOWED["studies.study"] | {"studies.study", "mpc.export"}
ALLOWED["cli"] = set(ROOMS.values())

#: Rooms whose modules compute physics and must never see a scenario.
SCENARIO_FREE = (BASE, *PHYSICS)
SCENARIO_MODULES = ("gyrostab.models.config", "gyrostab.models.craft", "gyrostab.models.sim")

ISSUE_NUMBER = re.compile(r"(\w+)?\s*\bissues?\s*#?\d+|\(#\d+\)", re.IGNORECASE)
#: Projects whose issue trackers a comment may cite as a source (an upstream bug report).
UPSTREAM = {"openblas", "scipy", "numpy", "casadi", "osqp", "capytaine", "acados", "matplotlib",
            "pytest", "python", "cpython", "github", "trimesh", "dask"}


def room(module: str) -> str:
    """The room of ``module``: the one of its longest prefix in :data:`ROOMS`."""
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        prefix = ".".join(parts[:n])
        if prefix in ROOMS:
            return ROOMS[prefix]
    raise KeyError(f"{module} belongs to no room of docs/architecture.md")


def room_violations(imports) -> list[str]:
    """``module:line imports target (room a -> b)`` for each import its room may not make."""
    out = []
    for imp in imports:
        a, b = room(imp.source), room(imp.target)
        if a != b and b not in ALLOWED[a]:
            out.append(f"{imp.source}:{imp.lineno} imports {imp.target} ({a} -> {b})")
    return sorted(set(out))


def scenario_violations(imports) -> list[str]:
    """Physics modules that import the scenario schema, the craft or the simulator."""
    return sorted({f"{i.source}:{i.lineno} imports {i.target}" for i in imports
                   if room(i.source) in SCENARIO_FREE and i.source.startswith("gyrostab.models.")
                   and any(i.target == m or i.target.startswith(m + ".")
                           for m in SCENARIO_MODULES)})


def _own_private_names(tree: ast.AST) -> set[str]:
    """Private names a module defines: its functions, classes, assignments and ``self._x``."""
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
        elif isinstance(node, ast.arg):
            names.add(node.arg)
    return {n for n in names if n.startswith("_")}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_reaches(module: str, source: str) -> list[str]:
    """``module:line name`` for each private name imported from another module and each
    private attribute read off an object that the module does not define it on."""
    tree = parsed(source)
    own = _own_private_names(tree)
    # modules of the standard library and of other packages: their documented private-looking
    # names (os._exit) are theirs to offer
    foreign = {(a.asname or a.name).split(".")[0] for n in ast.walk(tree)
               if isinstance(n, ast.Import) for a in n.names if not a.name.startswith("gyrostab")}
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            for a in node.names:
                if _private(a.name) and not a.name.startswith("__"):
                    out.append(f"{module}:{node.lineno} imports {node.module}.{a.name}")
        elif isinstance(node, ast.Attribute) and _private(node.attr) \
                and isinstance(node.ctx, ast.Load) and node.attr not in own \
                and not (isinstance(node.value, ast.Name) and node.value.id in foreign):
            out.append(f"{module}:{node.lineno} reads .{node.attr}")
    return out


def issue_numbers(where: str, text: str) -> list[str]:
    """``where:line`` for each line that cites an issue number of this project (an upstream
    project's issue, such as "SciPy issue 17919", is a source and passes)."""
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        for m in ISSUE_NUMBER.finditer(line):
            if (m.group(1) or "").lower() not in UPSTREAM:
                out.append(f"{where}:{i}: {line.strip()[:80]}")
                break
    return out


# ------------------------------------------------------------------------------ the tree
@pytest.fixture(scope="module")
def sources():
    return package_sources()


@pytest.fixture(scope="module")
def imports(sources):
    return all_imports(sources)


def test_every_module_is_in_a_room(sources):
    for name in sources:
        room(name)  # a KeyError names the module outside the table


def test_no_room_imports_what_its_row_does_not_allow(imports):
    bad = room_violations(imports)
    assert not bad, f"{len(bad)} imports against docs/architecture.md:\n" + "\n".join(bad)


def test_physics_never_sees_a_scenario(imports):
    bad = scenario_violations(imports)
    assert not bad, "physics modules importing the scenario, craft or simulator:\n" + \
        "\n".join(bad)


def test_no_private_cross_module_access(sources):
    bad = [v for name, (_, text) in sources.items() for v in private_reaches(name, text)]
    assert not bad, "private names used across modules:\n" + "\n".join(bad)


def test_no_issue_numbers_in_the_package_or_the_docs(sources):
    bad = [v for name, (path, text) in sources.items() for v in issue_numbers(str(path), text)]
    docs = Path(__file__).resolve().parents[1] / "docs"
    for page in sorted(docs.glob("*.md")):
        bad += issue_numbers(str(page), page.read_text(encoding="utf-8"))
    assert not bad, "issue numbers (say what the code does and why instead):\n" + "\n".join(bad)


@functools.lru_cache(maxsize=None)
def _top_level_names(text: str) -> frozenset[str]:
    """Names a module's source defines or imports at its top level (each source parsed once,
    however many exports name it)."""
    out = set()
    for node in parsed(text).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                out.update(n.id for n in ast.walk(t) if isinstance(n, ast.Name))
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            out.update((a.asname or a.name).split(".")[0] for a in node.names)
    return frozenset(out)


def _lazy_exports(text: str) -> dict:
    """The ``_EXPORTS`` table (name -> module) of a package face, or {}."""
    if "_EXPORTS" not in text:  # not a face: no need to parse it
        return {}
    for node in parsed(text).body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "_EXPORTS"
                                                for t in node.targets):
            return {k: v for k, v in ast.literal_eval(node.value).items()}
    return {}


def test_every_lazy_export_names_a_definition_of_its_module(sources):
    # A face that lists a name its module no longer defines fails only when someone asks for it.
    bad = []
    for name, (_, text) in sources.items():
        for export, module in _lazy_exports(text).items():
            if not module:     # "": the subpackage of that name
                if f"{name}.{export}" not in sources:
                    bad.append(f"{name}: subpackage {export}")
            elif module not in sources or export not in _top_level_names(sources[module][1]):
                bad.append(f"{name}: {export} from {module}")
    assert not bad, "package faces naming what their modules do not define:\n" + "\n".join(bad)


def _tree_rooms() -> set[str]:
    """The rooms of the installed tree: every subpackage folder, and the modules that are rooms
    of their own, as repository paths (``models/hull``, ``models/craft.py``)."""
    root = package_root()
    out = set()
    for top in ("models", "mpc", "studies"):
        for p in sorted((root / top).iterdir()):
            if p.is_dir() and (p / "__init__.py").exists() and p.name != "__pycache__":
                out.add(f"{top}/{p.name}")
    for name in ("models/craft.py", "mpc/limits.py", "mpc/locked.py", "mpc/brake.py",
                 "mpc/registry.py", "studies/output.py"):
        if (root / name).exists():
            out.add(name)
    return out


def test_architecture_doc_names_every_room_of_the_tree():
    doc = (Path(__file__).resolve().parents[1] / "docs" / "architecture.md").read_text()
    named = set(re.findall(r"`((?:models|mpc|studies)/[\w./]+?)`", doc))
    tree = _tree_rooms()
    missing = sorted(r for r in tree if r not in named)
    assert not missing, f"rooms docs/architecture.md does not name: {missing}"
    data = {r for r in named if r.split("/")[-1] in ("data", "presets")}
    stale = sorted(r for r in named - data
                   if not (package_root() / r.split(" ")[0]).exists() and not r.endswith("/"))
    assert not stale, f"docs/architecture.md names what the tree does not hold: {stale}"


# ------------------------------------------------------------------ the checkers, planted
def _planted(modules: dict[str, str]):
    from tests.test_meta import Import, imports_of  # lazy: the planted checks only

    assert Import
    known = set(modules)
    return [i for name, text in modules.items() for i in imports_of(name, text, known)]


def test_checker_finds_a_physics_module_importing_the_scenario():
    imps = _planted({"gyrostab.models.hull.x": "from gyrostab.models.config.schema import "
                                                "Scenario\n",
                     "gyrostab.models.config.schema": ""})
    assert scenario_violations(imps) == [
        "gyrostab.models.hull.x:1 imports gyrostab.models.config.schema"]
    assert any("hull -> config" in v for v in room_violations(imps))


def test_checker_finds_an_import_against_the_table():
    imps = _planted({"gyrostab.models.sea.x": "from gyrostab.mpc.registry import f\n",
                     "gyrostab.mpc.registry": ""})
    assert room_violations(imps) == [
        "gyrostab.models.sea.x:1 imports gyrostab.mpc.registry (sea -> mpc.registry)"]


def test_checker_finds_private_imports_and_reaches():
    src = ("import os\nfrom gyrostab.models.util.jsonout import _clean\n"
           "def f(q):\n    os._exit(0)\n    return q._A_const\n"
           "class C:\n    def __init__(self):\n        self._own = 1\n"
           "    def g(self, other):\n        return other._own\n")
    found = private_reaches("gyrostab.x", src)
    assert found == ["gyrostab.x:2 imports gyrostab.models.util.jsonout._clean",
                     "gyrostab.x:5 reads ._A_const"]


def test_checker_finds_an_issue_number():
    text = "a = 1  # see issue 13\nb = 2 (issue 5)\nc = 3  # SciPy issue 17919\n"
    assert issue_numbers("x.py", text) == ["x.py:1: a = 1  # see issue 13",
                                           "x.py:2: b = 2 (issue 5)"]
