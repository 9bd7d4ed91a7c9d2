"""The scenes of the study, one module each.

Every study module has the same parts, each a plain function:

``load(inputs, ...)``
    I/O only: open the files a Snakemake rule names (``inputs``: name -> paths).
``compute(data, **options) -> {name: DataFrame}``
    Pure: the study's tables from loaded data (unit-tested on synthetic data).
``summarise(tables) -> dict``
    The numbers the README quotes (the study's JSON under ``summaries/``).
``render(summary) -> str``
    Its Markdown paragraph of the README's block of numbers.
``plot(tables, outputs, style)``
    Its figures, from its tables only.

Engine steps (``stiff.run_group``, ``numerics.compute``) run simulations and
carry the engine's digest as well.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib
import io
import pathlib

from ..workflow import ENGINE_FILES

# README order
STUDIES = ("haff", "calibration", "clusters", "velocity", "k_windows", "chaos", "late", "shape", "regularization", "resolution", "stiff", "numerics", "cost")

# Where each study's outputs live; the workflow's rules are made from these.
# table name -> file (tables/<file>.csv); the study's compute returns these names
TABLES = {
    "haff": {
        "fits": "haff_fits", "k_model": "k_model", "k_residuals": "k_model_residuals", "k_growth": "k_growth",
        "k_old": "k_vs_n", "variance_model": "variance_model", "curves": "temperature_curves", "onsets": "collapse_onsets",
        "k_small_n": "k_small_n", "k_vs_largest": "k_vs_largest",
    },
    "calibration": {"calibration": "error_calibration", "numbers": "error_calibration_replicates", "model": "variance_calibration"},
    "clusters": {"clusters": "clusters", "snapshot": "cluster_snapshot", "runs": "cluster_runs"},
    "velocity": {"distributions": "velocity_distributions", "moments": "velocity_moments", "runs": "velocity_runs"},
    "k_windows": {"k": "k_windows"},
    "chaos": {"rates": "chaos_rates", "prediction": "chaos_prediction", "onsets": "chaos_onsets"},
    "late": {"exponents": "late_exponent", "curves": "late_curves", "clusters": "late_clusters", "profile": "late_profile"},
    "shape": {"shape": "velocity_shape", "distributions": "velocity_shape_distributions"},
    "regularization": {
        "convergence": "regularization_convergence", "paired": "regularization_paired",
        "curves": "regularization_curves", "sizes": "regularization_cluster_sizes",
    },
    "resolution": {"resolution": "resolution"},
    "stiff": {"cases": "stiff_cases"},
    "numerics": {"error": "numerics_error"},
    "cost": {"gamma": "gamma_error_vs_cost", "soonest": "soonest"},
}
# figure key (the study's plot) -> (file under figures/, caption under workflow/report/, report category)
FIGURES = {
    "haff": {
        "fig2": ("fig2_temperature", "fig2.rst", "Figures"),
        "fig3": ("fig3_log_temperature", "fig3.rst", "Figures"),
        "fig4": ("fig4_haff_fit", "fig4.rst", "Figures"),
        "fig5": ("fig5_k_vs_n", "fig5.rst", "Figures"),
    },
    "calibration": {"error_calibration": ("error_calibration", "calibration.rst", "Accuracy")},
    "clusters": {"fig6": ("fig6_clusters", "fig6.rst", "Figures")},
    "velocity": {"fig7": ("fig7_velocity_distributions", "fig7.rst", "Figures")},
    "k_windows": {"k_windows": ("k_windows", "k_windows.rst", "Beyond the paper")},
    "chaos": {"molecular_chaos": ("molecular_chaos", "chaos.rst", "Beyond the paper")},
    "late": {"late_regime": ("late_regime", "late_regime.rst", "Beyond the paper")},
    "shape": {"velocity_shape": ("velocity_shape", "velocity_shape.rst", "Beyond the paper")},
    "regularization": {"regularization_convergence": ("regularization_convergence", "regularization.rst", "Accuracy")},
    "resolution": {"resolution": ("resolution", "resolution.rst", "Accuracy")},
    "stiff": {"stiff_cases": ("stiff_cases", "stiff_cases.rst", "Accuracy")},
    "numerics": {"numerics_error": ("numerics_error", "numerics.rst", "Accuracy")},
    "cost": {"error_vs_cost": ("error_vs_cost", "error_vs_cpu.rst", "Accuracy")},
}

# the top-level functions of a study that belong to one step only; all else is shared by every step
STEP_FUNCTIONS = {"summarise": "summarise", "render": "render", "plot": "plot"}
# package sources that each step depends on besides its study module and what
# that imports (the engine's own files are covered by the engine digest: a
# changed engine reruns the simulations, and with them everything downstream)
STEP_SOURCES = {
    "compute": ("theory.py", "studies/tables.py"),
    "summarise": ("theory.py",),
    "render": ("theory.py", "report.py"),
    "plot": ("plots/__init__.py", "plots/style.py", "theory.py"),
}
ENGINE_SOURCES = tuple(pattern.removesuffix("*.py") for pattern in ENGINE_FILES)  # path prefixes

ROOT = pathlib.Path(__file__).resolve().parents[1]


def module(name):
    if name not in STUDIES:
        raise KeyError(f"no study {name!r}; the studies are {', '.join(STUDIES)}")
    return importlib.import_module(f"{__name__}.{name}")


def _module_files(parts):
    """The package files that importing module ``parts`` (relative to the package root) runs:
    each enclosing package's ``__init__.py`` and the module itself (``a/b.py`` or ``a/b/__init__.py``)."""
    found = []
    for k in range(1, len(parts) + 1):
        stem = "/".join(parts[:k])
        for path in (f"{stem}/__init__.py",) + ((f"{stem}.py",) if k == len(parts) else ()):
            if (ROOT / path).is_file():
                found.append(path)
    return found


def _imports(relative, text):
    """Package files that the module at ``relative`` imports from the package,
    relative (``from .a import b``) or absolute (``from granular_gas.a import b``,
    ``import granular_gas.a.b``) imports alike, at any depth of the code."""
    package = pathlib.PurePosixPath(relative).parent.parts
    top = __name__.split(".")[0]
    found = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == top:
                    found += _module_files(parts[1:])
            continue
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level == 0:
            parts = (node.module or "").split(".")
            if parts[0] != top:
                continue
            base = parts[1:]
        else:
            base = list(package[: len(package) - (node.level - 1)] if node.level > 1 else package)
            base += node.module.split(".") if node.module else []
        found += _module_files(base)
        for alias in node.names:  # ``from .a import b``: b may be a module a/b.py
            found += _module_files(base + [alias.name])
    return [f for f in dict.fromkeys(found) if f != "__init__.py"]


def _closure(relative, text):
    """Every package file reachable from a module's relative imports, engine files excluded."""
    seen, todo = set(), _imports(relative, text)
    while todo:
        path = todo.pop()
        if path in seen or path.startswith(ENGINE_SOURCES):
            continue
        seen.add(path)
        stem = pathlib.PurePosixPath(path).stem
        # another study imported for its compute brings only its compute part
        text = _study_source(stem, "compute") if path.startswith("studies/") and stem in STUDIES else (ROOT / path).read_text()
        todo += _imports(path, text)
    return sorted(seen)


def _study_source(name, step):
    """The source of study ``name`` that ``step`` depends on: its own function
    (for summarise/render/plot) and everything not owned by another step."""
    path = ROOT / "studies" / f"{name}.py"
    text = path.read_text()
    others = {f for s, f in STEP_FUNCTIONS.items() if s != step}
    lines = io.StringIO(text).readlines()
    parts = []
    for node in ast.parse(text).body:
        if isinstance(node, ast.FunctionDef) and node.name in others:
            continue
        if step != "compute" and isinstance(node, ast.FunctionDef) and node.name in ("load", "compute"):
            continue
        parts.append(_segment(lines, node))
    return "\n".join(parts)


def _used_imports(source):
    """The import statements of ``source`` that bind a name its other code uses,
    with that code (a step's function and the module's shared code): the
    imports a summarise, render or plot step depends on, not those of compute."""
    tree = ast.parse(source)
    is_import = lambda node: isinstance(node, (ast.Import, ast.ImportFrom))  # noqa: E731
    code = [node for node in tree.body if not is_import(node)]
    used = {n.id for node in code for n in ast.walk(node) if isinstance(n, ast.Name)}
    kept = [node for node in tree.body if is_import(node) and any((a.asname or a.name).split(".")[0] in used for a in node.names)]
    return "\n".join(ast.unparse(node) for node in kept + code)


def _segment(lines, node):
    """``ast.get_source_segment(text, node)`` from the source split into lines once
    (ast splits the whole source again at every call: seconds per workflow start)."""
    first, last = node.lineno - 1, node.end_lineno - 1
    if first == last:
        return lines[first].encode()[node.col_offset:node.end_col_offset].decode()
    head = lines[first].encode()[node.col_offset:].decode()
    tail = lines[last].encode()[:node.end_col_offset].decode()
    return head + "".join(lines[first + 1:last]) + tail


@functools.lru_cache(maxsize=None)
def digest(name, step):
    """A hash of exactly the sources the output of ``step`` of study ``name`` depends on.

    Snakemake reruns a job when its params change but cannot see the modules
    its script imports; each rule carries this digest as a parameter, so that
    editing a study's render reruns only the README block, editing its
    compute reruns its tables, figures and summary (never a simulation).
    """
    source = _study_source(name, step)
    files = {p.relative_to(ROOT).as_posix() for pattern in STEP_SOURCES[step] for p in ROOT.glob(pattern)}
    files.update(_closure(f"studies/{name}.py", _used_imports(source) if step != "compute" else source))
    h = hashlib.sha256(source.encode())
    for path in sorted(files):
        stem = pathlib.PurePosixPath(path).stem
        if path.startswith("studies/") and stem in STUDIES:  # another study: its compute part only
            content = _study_source(stem, "compute").encode()
        else:
            content = (ROOT / path).read_bytes()
        h.update(path.encode() + b"\0" + content + b"\0")
    return h.hexdigest()[:16]
