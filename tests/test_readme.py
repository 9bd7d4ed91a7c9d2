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


def test_readme_is_a_front_page():
    # the manual lives in docs/, every number in docs/results.md: the README,
    # its generated table of headline numbers included, stays one page
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 150, len(lines)
    long = [line[:60] for line in lines if len(line) > 200 and not line.startswith("|")]
    assert not long, long


def test_the_generated_results_page_is_tables_and_short_lines():
    lines = (ROOT / "docs" / "results.md").read_text().splitlines()
    assert sum(line.startswith("|") for line in lines) > 20, "docs/results.md has few table rows"
    long = [line[:60] for line in lines if len(line) > 300]
    assert not long, long


def test_every_relative_link_of_the_readme_and_docs_exists():
    import re

    pages = [ROOT / "README.md", ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md"))]
    broken = []
    for page in pages:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            path = target.split("#", 1)[0]
            if path and not re.match(r"[a-z]+:", path) and not (page.parent / path).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken


def test_every_file_the_readme_and_docs_name_in_code_exists():
    """Paths written as code (`docs/benchmarks/x-run{1,2}.txt`, `bench/floor.py`) rot like links: a renamed
    or removed file must take its mention with it."""
    import re

    def expand(path):
        m = re.search(r"\{([^{}]*)\}", path)
        if not m:
            return [path]
        return [q for alt in m.group(1).split(",") for q in expand(path[: m.start()] + alt + path[m.end():])]

    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    named, missing = 0, []
    for page in pages:
        for target in re.findall(r"`((?:docs|bench|src|tests|workflow)/[^`\s]*)`", page.read_text()):
            if any(c in target for c in "*<"):  # a pattern, not a file
                continue
            for path in expand(target.split(":")[0]):
                named += 1
                if not (ROOT / path).exists():
                    missing.append(f"{page.relative_to(ROOT)}: {target}")
    assert named > 10 and not missing, missing


def test_the_first_screen_quotes_the_recorded_costs():
    # the two commands' costs come from docs/benchmarks/costs.json (bench/record_cost.py:
    # with the machine, its load and the commit), rounded to minutes
    import json
    import re

    costs = json.loads((ROOT / "docs" / "benchmarks" / "costs.json").read_text())
    lines = (ROOT / "README.md").read_text().splitlines()[:30]
    for key, command in (("default_run", "snakemake --cores all"), ("tests", "python -m pytest")):
        i = next(i for i, line in enumerate(lines) if line.startswith("python3 -m venv") and command in line)
        comment = lines[i - 1]
        minutes = re.search(r"about (\d+) minutes", comment)
        assert minutes and "docs/benchmarks/costs.json" in comment, comment
        assert int(minutes.group(1)) == round(costs[key]["wall_s"] / 60), (comment, costs[key])
        assert costs[key]["returncode"] == 0 and costs[key]["cpus"] >= 1 and "load_before" in costs[key]


def test_the_testing_page_states_the_worker_count_pyproject_sets():
    import re

    addopts = re.search(r'addopts = "([^"]*)"', (ROOT / "pyproject.toml").read_text()).group(1)
    workers = int(re.search(r"-n (\d+)", addopts).group(1))
    words = {2: "two", 3: "three", 4: "four"}[workers]
    assert f"the whole suite on {words}\npytest-xdist workers" in (ROOT / "docs" / "testing.md").read_text()


def _bench_engine():
    import sys

    sys.path.insert(0, str(ROOT / "bench"))
    import bench_engine

    return bench_engine


def test_the_speed_block_is_generated_from_the_records_it_names():
    # the speed figures' home is the benchmark records (bench_engine.py --json, with their machine and
    # load); the README's block is bench_engine.py --readme's rendering of the records it names
    import re

    bench = _bench_engine()
    text = (ROOT / "README.md").read_text()
    i, j = text.index(bench.README_BEGIN), text.index(bench.README_END) + len(bench.README_END)
    paths = re.findall(r"`(docs/benchmarks/[^`]+\.json)`", text[i:j])
    assert len(paths) >= 2, "two runs in a row"
    assert text[i:j] == bench.readme_block(paths), "README speed block stale: python bench/bench_engine.py --readme " + " ".join(paths)


def _record(tree_1e4, floor_1e4, small_s):
    return {
        "machine": {"cpu": "CPU X", "cores": 2, "python": "3.11", "commit": "abc", "date": "2026-01-01", "load": [0.5, 0.5, 0.5]},
        "rows": [{"case": "1e4", "n": 10**4, "engine_over_tree": [tree_1e4] * 3, "engine_over_floor": [floor_1e4] * 3},
                 {"case": "clustered", "n": 10**5, "engine_over_floor": [2.0] * 3}],
        "small": {"median_s": small_s}, "compile": {"compile_s": 10.0, "load_s": 1.0},
    }


def test_the_speed_block_marks_a_target_met_only_where_every_run_meets_it(tmp_path):
    import json

    bench = _bench_engine()
    (tmp_path / "a.json").write_text(json.dumps(_record(2.1, 1.4, 0.001)))
    (tmp_path / "b.json").write_text(json.dumps(_record(1.9, 1.45, 0.0025)))
    block = bench.readme_block(["a.json", "b.json"], root=tmp_path).splitlines()
    row = next(line for line in block if line.startswith("| n = 1e+04"))
    assert "| 2.10, 1.90 | ≥ 2 ✗ | 1.40, 1.45 | ≤ 1.5 ✓ | 29%, 31% |" in row, row
    clustered = next(line for line in block if "clustered" in line)
    assert "| (the tree has no ring) |  | 2.00, 2.00 | ≤ 1.5 ✗ | 50%, 50% |" in clustered, clustered
    small = next(line for line in block if line.startswith("| small call"))
    assert "1.00 ms, 2.50 ms | ≤ 2 ms ✗" in small, small
    assert block[0] == bench.README_BEGIN and block[-1] == bench.README_END
    assert "CPU X (2 cores; load average 0.5, 0.5 at their starts), commit abc" in " ".join(" ".join(block).split())
