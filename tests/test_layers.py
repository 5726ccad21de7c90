"""Every import inside csph_cli goes down the floors of docs/developer/architecture.md: cli and
api; workflows; run; scene; model, output, analysis and case (none importing another); the
ingredient table; the package's __init__, its version, under everything."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "csph_cli"
# the package's __init__ holds its version only and imports nothing
FLOOR = {"cli": 6, "api": 6, "__init__": 0, "workflows": 5, "run": 4, "scene": 3, "model": 2,
         "output": 2, "analysis": 2, "case": 2, "ingredients": 1}


def _imported(path: Path, node: ast.ImportFrom) -> str | None:
    """The top-level part of csph_cli that an import names (None: outside csph_cli)."""
    if node.level == 0:
        parts = (node.module or "").split(".")
        return parts[1] if parts[0] == "csph_cli" and len(parts) > 1 else None
    here = list(path.relative_to(PACKAGE).parts[:-1])
    base = here[:len(here) - (node.level - 1)]
    parts = base + (node.module.split(".") if node.module else [node.names[0].name])
    return parts[0] if parts[0] in FLOOR else "__init__"  # a name of the package's own


def test_every_import_goes_down_the_floors():
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        mine = path.relative_to(PACKAGE).parts[0].removesuffix(".py")
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                assert not any(a.name.startswith("csph_cli") for a in node.names), path
            if not isinstance(node, ast.ImportFrom):
                continue
            top = _imported(path, node)
            if top is None or top == mine:
                continue
            if FLOOR[top] >= FLOOR[mine]:
                wrong.append(f"{path.relative_to(PACKAGE)} imports {top}")
    assert not wrong, wrong
