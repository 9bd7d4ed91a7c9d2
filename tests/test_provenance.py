"""Prose quotes no measured number: those live in the README's generated block
(spliced from results/summary.json) and the tables under results/, and a copy
typed into the README, docs/ or config comments drifts from them (figure 6's
cluster-fraction deltas did).  A number that looks measured (two or more
significant digits, an error bar, a percentage, a cost in time or memory) is
allowed only if it is a parameter (a value in config.yaml or a preset), a
theory constant (granular_gas.theory) or listed below with its reason."""

import math
import re

import pytest
import yaml

from granular_gas import report, theory

from conftest import ROOT

# prose numbers that are neither measured nor a config value, each with why it may stay
ALLOWED = {
    "0.072": "McNamara & Young's three-grain threshold 7 - 4 sqrt(3), a theory constant",
    "1.5": "bench/bench_tree.py's TARGETS for the engine / tree ratio (a target, not a result)",
    "2.0": "bench/bench_tree.py's TARGETS for the engine / tree ratio (a target, not a result)",
    "0.1 s": "the driver's bound on how late budgets and Ctrl-C act (CHUNK_SECONDS), a design bound",
    "2 s": "the CLI's progress interval, a setting",
    "5 s": "max-jobs-per-timespan: 1000/5s in the profiles, a setting",
    "5s": "max-jobs-per-timespan: 1000/5s in the profiles, a setting",
    "3.10": "the Python version pyproject.toml requires",
    "5%": "the molecular-chaos scene's criterion for parting from the prediction, a setting",
    "95%": "the confidence level of the k-growth interval, a setting",
}


def _recorded_costs():
    """The README's first-screen costs, each checked against its record by tests/test_readme.py."""
    import json

    path = ROOT / "docs" / "benchmarks" / "costs.json"
    costs = json.loads(path.read_text()) if path.exists() else {}
    return {f"{round(c['wall_s'] / 60)} minutes": f"{key}: recorded in docs/benchmarks/costs.json" for key, c in costs.items()}


ALLOWED.update(_recorded_costs())

DECIMAL = re.compile(r"(?<![\w.·^⁻])[-+−]?(\d+\.\d+)(?:e[-+]?\d+)?(?![\w.])")
PERCENT = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)\s?%")
COST = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?:[–-]\d+(?:\.\d+)?)?\s?(CPU-s|CPU seconds|s wall|s\b|seconds|min\b|minutes|hours?"
                  r"|MB|GB|kB|B/grain|bytes per grain)")
PLUS_MINUS = re.compile(r"\d\s*(?:±|\+-|\+/-)\s*\d")  # a value with its error bar (not "± se")
CODE_BLOCK = re.compile(r"```.*?```", re.S)
INLINE_CODE = re.compile(r"`[^`\n]*`")


def _numbers(value):
    if isinstance(value, bool):
        return
    if isinstance(value, (int, float)):
        yield float(value)
    elif isinstance(value, dict):
        for v in value.values():
            yield from _numbers(v)
    elif isinstance(value, list):
        for v in value:
            yield from _numbers(v)


def _parameters():
    """Every number a config file sets, and the theory constants: quoting them is not copying a result."""
    values = set()
    for path in [ROOT / "config.yaml", *sorted((ROOT / "workflow" / "presets").glob("*.yaml"))]:
        values.update(_numbers(yaml.safe_load(path.read_text())))
    values.update(v for v in vars(theory).values() if isinstance(v, float))
    return values


def _significant(digits):
    return len(digits.replace(".", "").lstrip("0"))


def _is_parameter(text, parameters):
    value = float(text)
    return any(math.isclose(value, p, rel_tol=1e-9) for p in parameters)


def measured_numbers(text, parameters):
    """The numbers in ``text`` that look measured and are not allowed, with some context."""
    found = []

    def hit(source, m):
        found.append(source[max(0, m.start() - 40): m.end() + 20].replace("\n", " "))

    for m in COST.finditer(text):  # costs everywhere, code comments included
        if m.group(0) not in ALLOWED:
            hit(text, m)
    prose = INLINE_CODE.sub(" ", CODE_BLOCK.sub(" ", text))
    for m in PLUS_MINUS.finditer(prose):
        hit(prose, m)
    for m in PERCENT.finditer(prose):
        if f"{m.group(1)}%" not in ALLOWED and _significant(m.group(1)) >= 2:
            hit(prose, m)
    for m in DECIMAL.finditer(prose):
        if _significant(m.group(1)) >= 2 and m.group(1) not in ALLOWED and not _is_parameter(m.group(1), parameters):
            hit(prose, m)
    return found


def _outside_block(text):
    """``text`` without its generated blocks: the results (from results/summaries) and the speed figures
    (from the benchmark records, tests/test_readme.py)."""
    import sys

    sys.path.insert(0, str(ROOT / "bench"))
    import bench_engine

    for begin, end in ((report.BEGIN, report.END), (bench_engine.README_BEGIN, bench_engine.README_END)):
        i, j = text.find(begin[: begin.index("(")]), text.find(end)
        assert 0 <= i < j, f"the README's markers {begin[:20]}..."
        text = text[:i] + text[j + len(end):]
    return text


def _comments(path):
    return "\n".join(line.split("#", 1)[1] for line in path.read_text().splitlines() if "#" in line)


GENERATED_PAGE = "results.md"


def test_the_results_page_is_the_workflows_own():
    # docs/results.md is published whole by the workflow, never edited: it starts with report.PAGE_HEADER
    assert (ROOT / "docs" / GENERATED_PAGE).read_text().startswith(report.PAGE_HEADER)


def _scanned():
    yield "README.md", _outside_block((ROOT / "README.md").read_text())
    for path in sorted((ROOT / "docs").glob("*.md")):
        if path.name != GENERATED_PAGE:  # written whole by the workflow (report.results_page)
            yield str(path.relative_to(ROOT)), path.read_text()
    for path in [ROOT / "config.yaml", *sorted((ROOT / "workflow" / "presets").glob("*.yaml"))]:
        yield f"{path.relative_to(ROOT)} (comments)", _comments(path)


def test_prose_quotes_no_measured_number():
    parameters = _parameters()
    bad = [f"{name}: ...{context}..." for name, text in _scanned() for context in measured_numbers(text, parameters)]
    assert not bad, "measured numbers typed into prose (quote the results block or a table instead):\n" + "\n".join(bad)


@pytest.mark.parametrize("line", [
    "k is 0.8973 ± 0.0016 here",                 # a fit result with its error
    "the kurtosis reaches 3.07 by tau = 100",     # a measured value, no error bar
    "0.150% of collisions took zero time",        # a measured fraction
    "compiling takes about 27 s",                 # a cost without machine or load
    "```bash\nsnakemake --cores 2  # about 500 CPU-s\n```",  # a cost in a code comment
    "memory is about 100 MB per 10⁶ grains",
])
def test_a_typed_in_measurement_is_caught(line):
    assert measured_numbers(line, _parameters())


@pytest.mark.parametrize("line", [
    "α = 0.95 and 0.98 at n = 10⁴",               # parameters from config.yaml
    "k = 0.9 for the uniform start, kurtosis 1.8",  # theory constants
    "below α < 7 − 4√3 ≈ 0.072",                  # listed with its reason
    "t_c = 10⁻⁸, δ = 1e-2, τ = 2000",             # one significant digit, integers
    "`python -m pytest -n0 tests/test_report.py` and `GRANULAR_GAS_MEMORY_LIMIT=500G`",
    "about N minutes on 2 cores",                 # the lead's placeholder
])
def test_parameters_and_constants_pass(line):
    assert not measured_numbers(line, _parameters())
