"""The package's layers import downward only, and no module imports itself round a circle
(docs/architecture.md, "Layers"): every `import` of the package is read from the source, at module
level and inside functions alike (those under `if TYPE_CHECKING:`, for annotations, never run)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "cppomdp_rl"

# Bottom to top: a module may import its own layer's modules and those of the layers below.
LAYERS = (
    ("machine", ("machine",)),  # what the CPU or GPU can do
    ("sim", ("envs", "senders", "planners")),  # the CP-POMDP: env, channels, scenarios, senders, planners
    ("learners", ("learners",)),
    ("config", ("config",)),  # the schema of a run, which names the sim's and the learners' configs
    ("viz", ("viz",)),
    ("training", ("training",)),
    ("interop", ("interop",)),  # the env's faces for other stacks; a finished run's sender, SB3 as a reference
    ("studies", ("studies",)),
    ("commands", ("cli", "bench", "__main__")),
)


def module_name(path: Path) -> str:
    parts = ["cppomdp_rl", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path, text: str | None = None) -> list[tuple[str, int]]:
    """(imported module of the package, line) for every import statement in `path` (or in `text`, read
    as the module at `path`)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text() if text is None else text)
    typing_only = {id(n) for block in ast.walk(tree) if isinstance(block, ast.If) and ast.unparse(block.test) == "TYPE_CHECKING"
                   for n in ast.walk(block)}  # annotations' imports: they never run
    out = []
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("cppomdp_rl"):
                continue
            # `from X import y`: the submodule X.y where there is one, else X (resolve)
            out += [(f"{target}.{a.name}", node.lineno) for a in node.names]
        elif isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names if a.name.startswith("cppomdp_rl")]
    return out


def layer_of(module: str) -> int | None:
    rest = module.split(".")[1:]
    for i, (_, tops) in enumerate(LAYERS):
        if rest and rest[0] in tops:
            return i
    return None  # the package itself (cppomdp_rl/__init__.py re-exports the env)


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def resolve(name: str) -> str:
    """The package's module an imported name lives in: `cppomdp_rl.studies.page` is a module,
    `cppomdp_rl.config.TrainConfig` lives in cppomdp_rl.config."""
    return name if name in MODULES else name.rsplit(".", 1)[0]


def graph() -> dict[str, list[tuple[str, int]]]:
    return {m: [(resolve(t), line) for t, line in imports(p)] for m, p in MODULES.items()}


def test_every_module_has_a_layer():
    assert [m for m in graph() if layer_of(m) is None] == ["cppomdp_rl"]


def test_no_module_imports_from_a_layer_above_its_own():
    upward = []
    for module, targets in graph().items():
        own = layer_of(module)
        for target, line in targets:
            if own is not None and layer_of(target) is not None and layer_of(target) > own:
                upward.append(f"{module}:{line} imports {target} ({LAYERS[own][0]} → {LAYERS[layer_of(target)][0]})")
    assert not upward, "\n".join(upward)


def test_no_import_cycle():
    g = {m: {t for t, _ in targets} for m, targets in graph().items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    cycles = []

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for t in sorted(g.get(m, ())):
            if state.get(t) == 1:
                cycles.append(" → ".join(path[path.index(t):] + [t]))
            elif t not in state:
                visit(t, path + [t])
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m, [m])
    assert not cycles, "\n".join(cycles)


def test_the_checker_reads_relative_imports_and_imports_inside_functions():
    text = ("from typing import TYPE_CHECKING\nfrom ..studies import page\n\ndef f():\n    from .trainer import Trainer\n"
            "if TYPE_CHECKING:\n    from ..cli import train\n")
    found = [(resolve(t), line) for t, line in imports(PACKAGE / "training" / "example.py", text)]
    assert found == [("cppomdp_rl.studies.page", 2), ("cppomdp_rl.training.trainer", 5)]
    assert layer_of("cppomdp_rl.studies.page") > layer_of("cppomdp_rl.training.example")
