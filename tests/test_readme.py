"""The README's first screen stays true: CI runs exactly its test command."""

import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    command = [line for line in ci if line.startswith("python3 -m venv")]
    assert len(command) == 1
    first_screen = "\n".join((ROOT / "README.md").read_text().splitlines()[:30])
    assert command[0] in first_screen


def test_readme_shows_the_figures_command_first():
    first_screen = "\n".join((ROOT / "README.md").read_text().splitlines()[:30])
    assert "snakemake --cores all" in first_screen
    for name in ("fig2_temperature", "fig7_velocity_distributions"):
        assert (ROOT / "docs" / "figures" / f"{name}.png").exists()
