"""The house: ``gearlib/`` holds the packages of the design table, and the imports between them point one way
(each package imports only from the packages before it in ``ORDER``, at module top or inside a function)."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

import gearlib

PKG = Path(gearlib.__file__).resolve().parent
#: The packages in dependency order (docs/design.md): a module may import from its own package and the ones
#: before it. ``_environment`` (the process environment of the programs, importing nothing) and ``_validate``
#: (one clear error per bad value) are the shared foundation.
ORDER = ("_environment", "_validate", "model", "kernels", "analysis", "engine", "runs", "beyond", "scorecard", "plots", "explore",
         "bench", "cli")


def _top(path: Path) -> str:
    rel = path.relative_to(PKG)
    return rel.parts[0].removesuffix(".py") if rel.parts[0] not in ("__init__.py", "__main__.py") else ""


def _imports(path: Path, root: Path = PKG):
    """(line, imported gearlib top-level package) of every import in the module, relative or absolute."""
    tree = ast.parse(path.read_text())
    here = path.relative_to(root).with_suffix("").parts
    package = here[:-1] if here[-1] != "__init__" else here[:-1]
    if path.name == "__init__.py":
        package = here[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(package)[: len(package) - (node.level - 1)] if node.level > 1 else list(package)
                target = base + (node.module.split(".") if node.module else [])
                names = [a.name for a in node.names] if not target else []
                if target:
                    yield node.lineno, target[0]
                else:
                    for n in names:
                        yield node.lineno, n
            elif node.module and node.module.split(".")[0] == "gearlib":
                parts = node.module.split(".")
                if len(parts) > 1:
                    yield node.lineno, parts[1]
                else:
                    for a in node.names:
                        yield node.lineno, a.name
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if parts[0] == "gearlib" and len(parts) > 1:
                    yield node.lineno, parts[1]


def test_the_top_level_reads_as_the_design():
    entries = {p.name.removesuffix(".py") for p in PKG.iterdir()
               if (p.is_dir() and (p / "__init__.py").exists()) or (p.suffix == ".py" and p.stem not in
                                                                    ("__init__", "__main__"))}
    assert entries == set(ORDER) | {"explore"}, sorted(entries)
    for name in ORDER:  # every package (explore may be a module) has a docstring naming its modules
        init = PKG / name / "__init__.py"
        if init.exists():
            assert ast.get_docstring(ast.parse(init.read_text())), name


def test_imports_point_one_way():
    rank = {name: i for i, name in enumerate(ORDER)}
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        top = _top(f)
        if not top:
            continue
        for line, target in _imports(f):
            if target in rank and rank[target] > rank[top]:
                bad.append(f"{f.relative_to(PKG)}:{line} imports {target} (after {top})")
    assert not bad, "\n".join(bad)


def test_the_rule_catches_a_backward_import(tmp_path):
    """The check above fails for a module that imports a later package (the model importing the engine at its
    top, or the plots inside a function)."""
    root = tmp_path / "gearlib"
    (root / "model").mkdir(parents=True)
    f = root / "model" / "probe.py"
    f.write_text("from ..engine import run_batch\nfrom .params import Params\n\ndef g():\n    import gearlib.plots\n")
    rank = {name: i for i, name in enumerate(ORDER)}
    found = [t for _, t in _imports(f, root) if rank.get(t, -1) > rank["model"]]
    assert found == ["engine", "plots"]


@pytest.mark.subprocess
def test_building_the_parser_imports_nothing_heavy():
    """``python -m gearlib --help`` and every ``<subcommand> --help`` build the whole parser: in a fresh
    interpreter that imports no numba, xarray, pandas, matplotlib, scipy or dask (measured: 0.09 s for
    ``--help`` on the AVX-512 EPYC host, against 0.45 s when every subcommand module imported its machinery)."""
    code = ("import sys\nfrom gearlib.cli import build_parser\nbuild_parser()\n"
            "heavy = ('numba', 'llvmlite', 'xarray', 'pandas', 'matplotlib', 'scipy', 'dask', 'distributed', 'zarr')\n"
            "print(','.join(sorted(m for m in sys.modules if m.split('.')[0] in heavy)))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "", r.stdout


@pytest.mark.subprocess
def test_every_subcommand_help_answers():
    from gearlib.cli import SUBCOMMANDS

    for name in SUBCOMMANDS:
        r = subprocess.run([sys.executable, "-m", "gearlib", name, "--help"], capture_output=True, text=True,
                           timeout=60)
        assert r.returncode == 0 and r.stdout.startswith(f"usage: python -m gearlib {name}"), (name, r.stderr)
