"""Every command the README and docs/ show, extracted from the pages and run as
written, with the venv's bin first on PATH (what the README's
``. .venv/bin/activate`` gives), in a fresh copy of the workflow.

What "run" means per kind of command is the table CHECKS: a cheap command runs
for real; a workflow run is planned (``-n`` appended, which parses the
Snakefile, the config and the preset and builds the whole job graph; runs that
differ only in ``--cores`` or ``-n`` share one plan); a test command collects
its tests; a bench prints its usage.  Reports and the scene page's steps are
built for real by the tests named in ELSEWHERE.  A command no entry of CHECKS
covers fails the test, so a page cannot show a command nobody ran."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, copy_workflow, workflow_env

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PROGRAMS = ("snakemake", "python", "python3", "granular-gas", "pip", ".venv/bin/", "profiles/", ".")


def _commands_of(page):
    text = page.read_text()
    found = []
    for block in re.findall(r"```(?:bash|sh)\n(.*?)```", text, re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = " ".join(re.sub(r"\s+#.*$", "", line).split())
            if line and not line.startswith("#"):
                found.extend(part.strip() for part in line.split("&&"))
    # commands inside prose: a code span that starts with a program and has arguments
    for span in re.findall(r"(?<!`)`([^`\n]+)`(?!`)", text):
        if " " in span and span.split()[0].startswith(PROGRAMS) and not span.startswith(". "):
            found.extend(part.strip() for part in span.split("&&"))
    return found


def page_commands():
    out = []
    for page in PAGES:
        for cmd in _commands_of(page):
            if (page.name, cmd) not in out:
                out.append((page.relative_to(ROOT).as_posix(), cmd))
    return out


# (pattern, how it is checked): the first pattern that matches a command decides
CHECKS = [
    (r"^python3 -m venv \.venv$", "setup"),
    (r"^\.venv/bin/pip install -c constraints\.txt uv$", "setup"),
    (r"^\.venv/bin/uv pip install --compile-bytecode -c constraints\.txt -e '\.\[(workflow|test)\]'$", "setup"),
    (r"^\.venv/bin/python -m pytest$", "setup"),
    (r"^\. \.venv/bin/activate$", "activate"),
    (r"^pip install snakemake-executor-plugin-slurm$", "installed"),
    (r"^snakemake .*--report \S+\.html$", "report"),
    (r"^snakemake (-n |--cores all )?--configfile workflow/presets/quick\.yaml my-scene\.yaml$", "scene"),
    (r"^(\.venv/bin/)?snakemake --unlock$", "run"),
    (r"^(\.venv/bin/)?snakemake --cores all results/runs/\.\.\.nc$", "placeholder"),
    (r"^(\.venv/bin/)?snakemake( .*)?$", "plan"),
    (r"^SNAKEMAKE_OUTPUT_CACHE=\S+ snakemake( .*)?$", "plan"),
    (r"^granular-gas \S+ --help$", "run"),
    (r"^granular-gas (simulate .* --out run\.nc|show run\.nc( .*)?)$", "engine-block"),
    (r"^python -m pytest( .*)?$", "collect"),
    (r"^python bench/\S+\.py$", "help"),
    (r"^python bench/bench_engine\.py --readme RUN1\.json RUN2\.json$", "speed-block"),
    (r"^profiles/slurm/local-cluster\.sh start\|status\|stop$", "cluster-status"),
]
# setup: what .ci/run does on a fresh machine (tests/test_readme.py checks it runs
# the README's line); placeholder: a pattern the page fills in with a file name.
NOT_RUN_HERE = {"setup", "placeholder", "report", "scene", "engine-block", "speed-block"}
# kinds run for real by another test
ELSEWHERE = {"report": "test_report.py", "scene": "test_adding_a_scene.py", "engine-block": "test_examples.py",
             "speed-block": "test_readme.py"}


def how(cmd):
    for pattern, kind in CHECKS:
        if re.match(pattern, cmd):
            return kind
    return None


def test_every_command_of_the_pages_has_a_check():
    commands = page_commands()
    assert len(commands) > 15, commands  # the extraction found the pages' commands
    unchecked = [(page, cmd) for page, cmd in commands if how(cmd) is None]
    assert not unchecked, f"commands no entry of CHECKS covers (add how they are checked): {unchecked}"


def test_the_commands_run_elsewhere_are_run_by_their_tests():
    import test_adding_a_scene
    import test_examples

    engine_block = next(b for b in test_examples.readme_block("bash") if "granular-gas simulate --n" in b)
    for page, cmd in page_commands():
        if how(cmd) == "report":  # tests/test_report.py builds the quick run's report
            assert '"--report"' in (ROOT / "tests" / ELSEWHERE["report"]).read_text(), (page, cmd)
        elif how(cmd) == "scene":  # the scene fixture runs each of the page's quick-preset commands
            assert cmd in test_adding_a_scene.page_commands(), (page, cmd)
        elif how(cmd) == "speed-block":  # test_readme renders the README's speed block as --readme does
            assert "bench.readme_block(paths)" in (ROOT / "tests" / ELSEWHERE["speed-block"]).read_text(), (page, cmd)
        elif how(cmd) == "engine-block":  # test_examples runs the README's engine block, command by command
            block = [" ".join(line.split("#")[0].split()) for line in engine_block.replace("\\\n", " ").splitlines()]
            assert any(line.startswith(cmd) for line in block), (page, cmd, block)


def plan_key(cmd):
    """The options that decide a plan: --cores and -n do not."""
    words = shlex.split(cmd)
    env = [w for w in words[: next(i for i, w in enumerate(words) if "=" not in w)]]
    words = words[len(env) + 1:]
    kept, skip = [], False
    for w in words:
        if skip:
            skip = False
        elif w == "--cores":
            skip = True
        elif w != "-n":
            kept.append(w)
    return " ".join([*env, "snakemake", *kept])


def runs_here():
    out = set()
    for _, cmd in page_commands():
        kind = how(cmd)
        if kind is not None and kind not in NOT_RUN_HERE:
            out.add(plan_key(cmd) if kind == "plan" else cmd)
    return sorted(out)


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    wd = tmp_path_factory.mktemp("fresh") / "wf"
    wd.mkdir()
    copy_workflow(wd)
    bin_dir = str(Path(sys.executable).parent)
    env = workflow_env(wd, {"PATH": bin_dir + os.pathsep + os.environ.get("PATH", "")})
    return wd, env


def _run(cmd, cwd, env, timeout=600):
    proc = subprocess.run(["bash", "-c", cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{cmd!r} failed ({proc.returncode}):\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
    return proc


@pytest.mark.workflow
@pytest.mark.parametrize("cmd", runs_here())
def test_the_command_runs_as_written(cmd, fresh):
    wd, env = fresh
    kind = how(cmd)
    if kind == "plan":
        scene = ROOT / "docs" / "adding-a-scene.md"
        if "my-scene.yaml" in cmd:  # the page's own scene file, as the page says to write it
            (wd / "my-scene.yaml").write_text(re.findall(r"```yaml\n(.*?)```", scene.read_text(), re.S)[0])
        proc = _run(f"{cmd} -n", wd, env)
        assert "Job stats:" in proc.stdout or "Nothing to be done" in proc.stdout, proc.stdout[-2000:]
    elif kind == "run":
        proc = _run(cmd, wd, env)
        assert proc.stdout or proc.stderr
    elif kind == "collect":
        proc = _run(f"{cmd} --collect-only -q -p no:randomly -n0", ROOT, dict(os.environ, PATH=env["PATH"]))
        assert re.search(r"^(\d+) tests? collected|^tests/\S+::", proc.stdout, re.M), proc.stdout[-2000:]
    elif kind == "help":
        proc = _run(f"{cmd} --help", ROOT, dict(os.environ, PATH=env["PATH"]))
        assert "usage:" in proc.stdout
    elif kind == "installed":
        from importlib.metadata import version

        assert version(cmd.split()[-1])
    elif kind == "activate":
        activate = ROOT / ".venv" / "bin" / "activate"
        if not activate.exists():
            pytest.skip("no .venv in this checkout (the tests run from another environment)")
        assert Path(sys.executable).parent.resolve() == activate.parent.resolve(), "the tests do not run in the README's venv"
    elif kind == "cluster-status":
        proc = subprocess.run([str(ROOT / "profiles/slurm/local-cluster.sh"), "status"], capture_output=True, text=True,
                              env=dict(os.environ, GG_SLURM_DIR=str(wd / "no-cluster")), timeout=60)
        assert "slurmctld: stopped" in proc.stdout and proc.returncode == 1, proc.stdout
    else:  # pragma: no cover - how() returns one of the kinds above
        raise AssertionError(kind)
