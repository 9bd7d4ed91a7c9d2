"""The package's import graph has no cycle (issue: a run layer that does not leak).

Read from the sources (every import statement, also those inside functions,
which hide a cycle from Python but not from a reader), so the test needs no
import of the package and fails on the layout it replaced, where driver and
output imported each other and both the package root.
"""

import ast
import pathlib

SRC = pathlib.Path(__file__).resolve().parents[1] / "src" / "granular_gas"


def import_graph(root=SRC):
    """{module: set of package modules it imports}."""
    mods = {}
    for f in root.rglob("*.py"):
        parts = f.relative_to(root.parent).with_suffix("").parts
        mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        package = m if f.name == "__init__.py" else m.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                # "from . import x" imports the submodule x, not (only) the package
                names = [f"{target}.{a.name}" if f"{target}.{a.name}" in mods else target for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            edges[m].update(n for n in names if n in mods and n != m)
    return edges


def find_cycle(edges):
    """One import cycle as a list of modules, or None (depth-first search)."""
    state = {}

    def visit(m, path):
        state[m] = "open"
        for nxt in sorted(edges[m]):
            if state.get(nxt) == "open":
                return path[path.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt, path + [nxt])
                if found:
                    return found
        state[m] = "done"
        return None

    for m in sorted(edges):
        if m not in state:
            found = visit(m, [m])
            if found:
                return found
    return None


def test_the_checker_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"b"}}) is None


def test_the_package_has_no_import_cycle():
    edges = import_graph()
    assert "granular_gas.driver" in edges and "granular_gas.impl.engine" in edges
    assert find_cycle(edges) is None, " -> ".join(find_cycle(edges))


def test_the_run_layer_does_not_import_the_package_root():
    edges = import_graph()
    for m in ("granular_gas.driver", "granular_gas.output", "granular_gas.params", "granular_gas.state",
              "granular_gas.result", "granular_gas.runfile", "granular_gas.simulation"):
        assert "granular_gas" not in edges[m], m


# The layers, top to bottom: a module may import its own layer and those below.
LAYERS = [
    ("workflow front ends", ("granular_gas.cli", "granular_gas.config")),
    ("studies and the report", ("granular_gas.studies", "granular_gas.report")),
    ("analysis, plots, ensembles of runs, the workflow's plan", ("granular_gas.analysis", "granular_gas.plots", "granular_gas.workflow", "granular_gas.plan")),
    ("run layer", ("granular_gas",)),
    ("engine and constants", ("granular_gas.impl", "granular_gas.theory")),
]


def layer(module):
    """Index into LAYERS of a module: the longest prefix that names it wins."""
    best = None
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and (best is None or len(p) > best[1]):
                best = (i, len(p))
    return best[0]


def test_the_layer_of_a_module_is_its_longest_prefix():
    assert layer("granular_gas.impl.engine") == 4 and layer("granular_gas.driver") == 3
    assert layer("granular_gas.analysis.collapse") == 2 and layer("granular_gas.studies.entry") == 1


def test_imports_point_down_the_layers():
    edges = import_graph()
    up = sorted(f"{m} ({LAYERS[layer(m)][0]}) -> {d} ({LAYERS[layer(d)][0]})"
                for m, targets in edges.items() for d in targets if layer(d) < layer(m))
    assert not up, "\n".join(up)
