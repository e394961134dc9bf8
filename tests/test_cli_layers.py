"""The house in order (issue 17 item 4, STYLE.md "The CLI is the top floor"): no module of
flexbiped outside ``flexbiped/cli`` imports the CLI, and plotting stays out of ``sweep/``.

Read from the source with ``ast`` (every ``import`` and ``from … import``, also those inside
functions), so a lazy import cannot hide.
"""

import ast
from pathlib import Path

import flexbiped

PACKAGE = Path(flexbiped.__file__).parent
#: The one exception: ``python -m flexbiped`` is the CLI's own launcher.
ENTRY_POINT = PACKAGE / "__main__.py"


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    pkg = parts[:-1] if path.name != "__init__.py" else parts[:-1]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the module's package
                base = ".".join(pkg[: len(pkg) - node.level + 1])
                mod = f"{base}.{node.module}" if node.module else base
            else:
                mod = node.module or ""
            out.append((node.lineno, mod))
            out += [(node.lineno, f"{mod}.{a.name}") for a in node.names]
    return out


def _modules(under: Path):
    return sorted(p for p in under.rglob("*.py") if "__pycache__" not in p.parts)


def test_the_scanner_sees_cli_imports():
    """The check can fail: the CLI's own modules do import flexbiped.cli."""
    hits = [m for p in _modules(PACKAGE / "cli") for _, m in _imports(p)
            if m == "flexbiped.cli" or m.startswith("flexbiped.cli.")]
    assert len(hits) > 10


def test_nothing_below_the_cli_imports_it():
    offenders = []
    for path in _modules(PACKAGE):
        if PACKAGE / "cli" in path.parents or path == ENTRY_POINT:
            continue
        offenders += [f"{path.relative_to(PACKAGE.parent)}:{line} imports {mod}"
                      for line, mod in _imports(path)
                      if mod == "flexbiped.cli" or mod.startswith("flexbiped.cli.")]
    assert offenders == []


def test_no_plotting_in_sweep():
    """The sweep runs and tabulates; its heat maps are drawn by analysis/plot_sweep.py."""
    offenders = [f"{p.name}:{line} {mod}" for p in _modules(PACKAGE / "sweep")
                 for line, mod in _imports(p) if mod.split(".")[0] == "matplotlib"]
    assert offenders == []
    assert not (PACKAGE / "sweep" / "heatmap.py").exists()
    assert (PACKAGE / "analysis" / "plot_sweep.py").exists()
