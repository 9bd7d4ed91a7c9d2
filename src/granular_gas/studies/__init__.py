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

and it declares what the workflow's compute rule reads and passes (made into
rules by :func:`compute_rule`; absent parts are empty):

``rule_inputs(cfg, out) -> {name: [paths]}``
    The files its ``load`` opens, from the expanded config and the output folder.
``rule_load(cfg, out) -> dict``
    Further arguments of ``load`` (e.g. which run files make up each point).
``rule_options(cfg) -> dict``
    The arguments of ``compute``: exactly the config values it uses.
``ENGINE_STEP``
    True if compute runs its own simulations (calibration, resolution,
    numerics): the rule then carries the engine's digest, waits for the
    compiled kernels, and may run on a cluster node.

Beside ``plot`` it keeps its figures' captions, the one home of their words:
``CAPTIONS`` (figure key -> the report's caption, a ``str.format`` template
of the expanded config) and, for the paper's figures, ``GALLERY`` (figure
key -> the README gallery's two cells).

Engine steps besides these (``stiff.run_group``, ``late.run_sticky``) are
rules of their own.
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
# figure key (the study's plot) -> (file under figures/, its caption's file in the report, report category);
# the caption's words are the study module's CAPTIONS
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
    "cost": {"error_vs_cost": ("error_vs_cost", "error_vs_cost.rst", "Accuracy")},
}

# a study's declarations for the workflow: their effect is all in a rule's
# inputs and params
# (and its captions, which draw nothing), so they belong to no step's digest
DECLARATIONS = frozenset({"rule_inputs", "rule_load", "rule_options", "ENGINE_STEP", "CAPTIONS", "GALLERY"})
# the top-level functions of a study that belong to one step only; all else is shared by every step
STEP_FUNCTIONS = {"summarise": ("summarise",), "render": ("render", "headline"), "plot": ("plot",)}
# package sources that each step depends on besides its study module and what
# that imports (the engine's own files are covered by the engine digest: a
# changed engine reruns the simulations, and with them everything downstream)
STEP_SOURCES = {
    "compute": ("theory.py", "studies/tables.py"),
    "summarise": ("theory.py",),
    "render": ("theory.py", "report.py"),
    "plot": ("plots/__init__.py", "plots/style.py", "theory.py"),
}
# run by every import of a study or of the package, yet computing nothing a
# step writes: the package's root (its version, the engine's front door: the
# engine digest covers it) and this file (the studies' registry of file names,
# which the rules' outputs name anyway, and the digest code)
PACKAGE_INITS = ("__init__.py", "studies/__init__.py")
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
    for level, name, names in _import_statements(text):
        if level is None:  # ``import a.b``
            parts = name.split(".")
            if parts[0] == top:
                found += _module_files(parts[1:])
            continue
        if level == 0:
            parts = (name or "").split(".")
            if parts[0] != top:
                continue
            base = parts[1:]
        else:
            base = list(package[: len(package) - (level - 1)] if level > 1 else package)
            base += name.split(".") if name else []
        found += _module_files(base)
        for alias in names:  # ``from .a import b``: b may be a module a/b.py
            found += _module_files(base + [alias])
    return [f for f in dict.fromkeys(found) if f not in PACKAGE_INITS]


@functools.lru_cache(maxsize=None)
def _import_statements(text):
    """``(level, module, names)`` of every import statement in ``text``, at any depth
    (``level`` None for ``import a.b``, one entry per name): a pure function of the
    text, kept once per text, as a workflow start digests every step of every study."""
    found = []
    for node in _statements(ast.parse(text).body):
        if isinstance(node, ast.Import):
            found += [(None, alias.name, ()) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            found.append((node.level, node.module, tuple(alias.name for alias in node.names)))
    return tuple(found)


def _statements(body):
    """Every statement in ``body``, nested ones included (an import is a statement:
    walking statements alone finds them all, and skips the expressions that make
    up most of a module's nodes)."""
    for node in body:
        yield node
        for value in ast.iter_fields(node):
            block = value[1]
            if isinstance(block, list) and block and isinstance(block[0], (ast.stmt, ast.excepthandler, ast.match_case)):
                yield from _statements(block)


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
    return _step_source((ROOT / "studies" / f"{name}.py").read_text(), step)


@functools.lru_cache(maxsize=None)
def _step_source(text, step):
    """:func:`_study_source` of a study's source ``text`` (a pure function of the text)."""
    others = {f for s, names in STEP_FUNCTIONS.items() if s != step for f in names}
    lines = io.StringIO(text).readlines()
    parts = []
    for node in ast.parse(text).body:
        if _declared(node):
            continue
        if isinstance(node, ast.FunctionDef) and node.name in others:
            continue
        if step != "compute" and isinstance(node, ast.FunctionDef) and node.name in ("load", "compute"):
            continue
        parts.append(_segment(lines, node))
    return "\n".join(parts)


def _declared(node):
    """Whether a top-level statement of a study defines one of its :data:`DECLARATIONS`."""
    if isinstance(node, ast.FunctionDef):
        return node.name in DECLARATIONS
    targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
    return bool(targets) and all(isinstance(t, ast.Name) and t.id in DECLARATIONS for t in targets)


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


def compute_rule(name, cfg, out):
    """The compute rule of study ``name`` from its declarations: ``{"input": {name: [paths]},
    "params": {...}, "engine": bool}`` (``cfg`` the expanded config, ``out`` the output folder).

    ``params`` holds the step, the study, its ``load`` and ``options`` (each only
    when not empty), the engine's digest for an engine step, and the digest of
    the study's compute sources; Snakemake reruns the rule when any of them changes.
    """
    from ..workflow import engine_digest

    mod = module(name)
    engine = bool(getattr(mod, "ENGINE_STEP", False))
    params = {"step": "compute", "study": name}
    for key, declared in (("load", getattr(mod, "rule_load", None)), ("options", getattr(mod, "rule_options", None))):
        value = (declared(cfg, out) if key == "load" else declared(cfg)) if declared else {}
        if value:
            params[key] = value
    if engine:
        params["engine"] = engine_digest()
    params["code"] = digest(name, "compute")
    inputs = mod.rule_inputs(cfg, out) if hasattr(mod, "rule_inputs") else {}
    return {"input": inputs, "params": params, "engine": engine}


def captions(name, cfg):
    """{figure key: caption} of study ``name``: its module's ``CAPTIONS`` filled in from the expanded config."""
    return {key: text.format_map(cfg) for key, text in module(name).CAPTIONS.items()}


def write_captions(cfg, folder):
    """Each figure's caption as the file Snakemake's report reads (``folder``/<FIGURES' caption file>),
    rewritten only where its text changed; returns {caption file: absolute path}."""
    import os

    from ..atomic import write_text

    paths = {}
    for name in STUDIES:
        texts = captions(name, cfg)
        for key, (_, file, _) in FIGURES[name].items():
            path = os.path.abspath(os.path.join(folder, file))
            text = texts[key] + "\n"
            if not os.path.exists(path) or pathlib.Path(path).read_text(encoding="utf-8") != text:
                os.makedirs(folder, exist_ok=True)
                write_text(path, text)
            paths[file] = path
    return paths


def gallery():
    """The README gallery's table (figures under docs/figures/), from the studies' ``GALLERY``."""
    rows = ["| | this work | what the paper showed |", "|---|---|---|"]
    for name in STUDIES:
        for key, (work, paper) in getattr(module(name), "GALLERY", {}).items():
            rows.append(f"| ![{key}](docs/figures/{FIGURES[name][key][0]}.png) | {work} | {paper} |")
    return "\n".join(rows)
