"""The README's two set-up commands are the ones CI and users run."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    command = ci[ci.index("# --- the README's test command (keep in sync with README.md) ---") + 1]
    assert command in (ROOT / "README.md").read_text()


def test_readme_names_the_main_command():
    assert "pip install -e . && lwa check" in (ROOT / "README.md").read_text()
