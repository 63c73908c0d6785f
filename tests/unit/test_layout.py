"""The package layout: a root that holds only the entry points, folders that say who may import them
(and no module of another folder that does otherwise), no import cycle, Exudyn only in the model and
the run, and every ``study/...`` path the README names existing. Static: reads the sources, imports
nothing."""
import ast
import functools
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "study"
#: Folders whose ``__init__`` docstring does not state its importers yet: their code is being changed
#: by the model work; add their "Imported by" line there, then drop them here.
WITHOUT_RULE = {"config", "terrain", "vehicle"}
#: Suffixes of the file names a README quotes (``study.json``), which are no module names.
FILE_SUFFIXES = {"json", "lock", "yaml", "csv", "log", "html", "xlsx"}
#: Where Exudyn may be imported: the model, and the run code that drives it.
EXUDYN_FOLDERS = {"vehicle", "run"}


def _modules() -> dict[str, Path]:
    """Every module of the package by dotted name (``study.run.simulate``; a folder by its own name)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(REPO).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


MODULES = _modules()


@functools.lru_cache(maxsize=None)
def _imports(path: Path, top_level_only: bool = False) -> frozenset[str]:
    """The modules ``path`` imports (``from study import x`` counts as ``study.x`` when that is a module).
    ``top_level_only``: only the imports run when the module is imported (not those inside functions
    or under ``if TYPE_CHECKING``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    nodes = _top_level(tree.body) if top_level_only else ast.walk(tree)
    found = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in MODULES}
    return frozenset(found)


def _top_level(body):
    for node in body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        if isinstance(node, (ast.If, ast.Try)):
            yield from _top_level(node.body + node.orelse + getattr(node, "finalbody", [])
                                  + [n for h in getattr(node, "handlers", []) for n in h.body])
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node


def _area(module: str) -> str:
    """The part of the package a module belongs to: its folder, or a root module's own name."""
    return module.split(".")[1]


def _rules() -> dict[str, set[str] | None]:
    """Per folder, the areas its ``__init__`` docstring says may import it (None: any module)."""
    rules = {}
    for init in sorted(PACKAGE.glob("*/__init__.py")):
        doc = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8"))) or ""
        line = next((l for l in doc.splitlines() if l.startswith("Imported by")), None)
        if line is None:
            continue
        rules[init.parent.name] = None if "any module" in line else set(re.findall(r"(?<!`)`study\.(\w+)`(?!`)", line))
    return rules


def test_the_root_holds_only_the_package_and_the_command_line():
    assert sorted(p.name for p in PACKAGE.glob("*.py")) == ["__init__.py", "cli.py"]


def test_every_folder_is_a_package_whose_docstring_says_what_it_holds_and_who_imports_it():
    folders = sorted(p.parent for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)
    assert all((folder / "__init__.py").is_file() for folder in folders)  # a non-editable install needs each
    rules = _rules()
    for folder in sorted(p.parent.name for p in PACKAGE.glob("*/__init__.py")):
        if folder in WITHOUT_RULE:
            continue
        assert folder in rules, f"study/{folder}/__init__.py: no 'Imported by' line"
        named = rules[folder] or set()
        unknown = {a for a in named if f"study.{a}" not in MODULES}
        assert not unknown, f"study/{folder}/__init__.py names areas that do not exist: {sorted(unknown)}"


def test_no_module_imports_a_folder_its_docstring_does_not_allow():
    """And a folder any module may import imports no other part of the package (else a cycle could close)."""
    rules = _rules()
    bad = []
    for module, path in MODULES.items():
        if module == "study":
            continue
        for target in _imports(path):
            if not target.startswith("study.") or _area(target) == _area(module):
                continue
            allowed = rules.get(_area(target), None)
            if allowed is not None and _area(module) not in allowed:
                bad.append(f"{module} imports {target}")
            if _area(module) in rules and rules[_area(module)] is None:
                bad.append(f"{module} (importable by any module) imports {target}")
    assert not bad, "imports the folders' docstrings do not allow:\n" + "\n".join(bad)


def test_no_import_cycle():
    graph = {m: {t for t in _imports(p, top_level_only=True) if t in MODULES and t != m} for m, p in MODULES.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(module, path):
        state[module] = 1
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                pytest.fail("import cycle: " + " -> ".join(path[path.index(target):] + [target]))
            if target not in state:
                visit(target, path + [target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def test_only_the_model_and_the_run_import_exudyn():
    importers = sorted(m for m, p in MODULES.items() if any(t.split(".")[0] == "exudyn" for t in _imports(p)))
    assert importers and all(m.count(".") >= 1 and _area(m) in EXUDYN_FOLDERS for m in importers), importers


@pytest.mark.parametrize("readme", ["README.md", "benchmarks/README.md"])
def test_every_path_and_module_a_readme_names_exists(readme):
    """Paths into the repository (``study/...``, ``tests/...``, ...) must exist; a quoted ``study.x...``
    name must begin with a module of the package."""
    text = (REPO / readme).read_text(encoding="utf-8")
    paths = sorted(set(re.findall(r"(?<![\w/.])(?:study|tests|benchmarks|scenarios|schemas)/[\w/.]*\w/?", text)))
    missing = [p for p in paths if not (REPO / p).exists()]
    names = sorted(set(re.findall(r"`(study(?:\.\w+)+)`", text)))
    modules = [n for n in names if n.split(".")[-1] not in FILE_SUFFIXES]  # not `study.json`, a file name
    unknown = [n for n in modules if ".".join(n.split(".")[:2]) not in MODULES]
    assert not missing and not unknown, f"{readme} names what does not exist: {missing + unknown}"
