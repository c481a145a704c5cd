"""Every course notebook is a jupytext pair whose two files hold the same cells."""

from pathlib import Path

import jupytext
import pytest

ROOT = Path(__file__).resolve().parent.parent
FOLDERS = ("notebooks", "exercises", "solutions")
NOTEBOOKS = sorted(p for folder in FOLDERS for p in (ROOT / folder).glob("*.ipynb"))
SCRIPTS = sorted(p for folder in FOLDERS for p in (ROOT / folder).glob("*.py") if p.name != "__init__.py")


def cells(path: Path) -> list[tuple[str, str]]:
    return [(cell.cell_type, cell.source.strip()) for cell in jupytext.read(path).cells]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: str(p.relative_to(ROOT)))
def test_ipynb_and_py_hold_the_same_cells(notebook):
    script = notebook.with_suffix(".py")
    assert script.is_file(), f"{notebook.name} has no paired {script.name}"
    assert cells(notebook) == cells(script), f"{notebook.name} and {script.name} differ: run jupytext --sync"


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_script_has_its_notebook(script):
    assert script.with_suffix(".ipynb").is_file(), f"{script.name} has no paired .ipynb"


def test_pairing_is_configured():
    assert 'formats = "ipynb,py:percent"' in (ROOT / "jupytext.toml").read_text()


@pytest.mark.parametrize("notebook", [p for p in NOTEBOOKS if p.parent.name in ("notebooks", "exercises")],
                         ids=lambda p: str(p.relative_to(ROOT)))  # fmt: skip
def test_readme_lists_every_notebook_and_exercise(notebook):
    """The README's course and exercise tables are how learners find a notebook."""
    link = f"]({notebook.relative_to(ROOT).as_posix()})"
    assert link in (ROOT / "README.md").read_text(), f"README.md has no link to {notebook.relative_to(ROOT)}"
