"""The README and the manual name files that exist: every repository path they quote (in
backticks or as a link) is there, so a moved page or a renamed module cannot leave a stale
reference behind. `make docs` checks the links between the pages (mkdocs --strict)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
# a path inside the repository: one of its top folders, then a file or folder name
QUOTED = re.compile(r"`((?:docs|cases|csph_cli|tests|sweeps|\.ci)/[\w./-]*[\w/])`")
LINKED = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
PLACEHOLDER = re.compile(r"[<>*{}]|NNNNN|\bX\b")


def _quoted(text: str) -> set[str]:
    return {m for m in QUOTED.findall(text) if not PLACEHOLDER.search(m)}


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_quoted_path_exists(page):
    text = page.read_text()
    missing = sorted(p for p in _quoted(text) if not (ROOT / p.rstrip("/")).exists())
    assert not missing, f"{page.relative_to(ROOT)} names paths that do not exist: {missing}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_exists(page):
    links = [link for link in LINKED.findall(page.read_text())
             if "://" not in link and not link.startswith("mailto:")]
    missing = [link for link in links if not (page.parent / link).exists()]
    assert not missing, f"{page.relative_to(ROOT)} links to files that do not exist: {missing}"


SCRIPTS = sorted((ROOT / "docs" / "scripts").glob("*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_every_docs_script_loads_against_todays_api(script):
    """The scripts that regenerate the manual's figures import what they use from csph as it is
    now (a renamed function or module fails here, not on the day a figure is remade); their
    work runs only under `__main__`."""
    import importlib.util

    text = script.read_text()
    assert 'if __name__ == "__main__":' in text
    spec = importlib.util.spec_from_file_location(f"docs_script_{script.stem}", script)
    spec.loader.exec_module(importlib.util.module_from_spec(spec))


def test_the_case_file_page_has_a_row_for_every_sph_key_and_none_other():
    """docs/user/case-file.md's `sph.KEY` rows name exactly the keys the schema takes (a key
    added to case/schema.py without its row, or a row left for a key that went, fails)."""
    from csph_cli.case.schema import SPH

    text = (ROOT / "docs" / "user" / "case-file.md").read_text()
    rows = set()
    for line in text.splitlines():
        if line.startswith("| `sph."):
            first_cell = line.split("|")[1]
            rows |= {m.split(".")[1] for m in re.findall(r"`(sph\.[\w.]+)`", first_cell)}
    assert rows == set(SPH.model_fields)


def test_the_case_file_pages_preset_table_is_the_ingredient_table():
    """The table of each preset's values and where each key reaches the compiled code is the
    one csph_cli/ingredients.py makes (a preset changed there, or a row edited by hand here,
    fails)."""
    from csph_cli.ingredients import preset_table

    assert preset_table() in (ROOT / "docs" / "user" / "case-file.md").read_text()
