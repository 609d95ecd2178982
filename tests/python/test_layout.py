"""The package's layout holds: each sub-package imports only the ones below it
(docs/architecture_python.md draws the order), so no library module imports a command
module, and the learning env does not import the learner."""
import ast
from pathlib import Path

import cpgwalk

# Lowest first. A module may import from its own layer and the layers below it.
LAYERS = ["base", "envs", "viz", "rl", "evaluation", "analysis", "bench", "cli"]
PACKAGE = Path(cpgwalk.__file__).resolve().parent
# The package's front door registers the Gymnasium ids, `python -m cpgwalk` runs the command.
FRONT = {("__init__", "envs"), ("__main__", "cli")}


def layer_of(module: str) -> str:
    """'cpgwalk.rl.trainer' -> 'rl'; top-level modules ('cpgwalk.paths') are 'base'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and parts[1] in LAYERS) else "base"


def imports_of(path: Path) -> set[str]:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    here = list(rel.parts)
    if here[-1] == "__init__":
        here = here[:-1]
        package = here
    else:
        package = here[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.split(".")[0] == "cpgwalk"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
                if node.module:
                    out.add(target)
                else:  # from . import x, y: each a module or a name of the package
                    out |= {f"{target}.{a.name}" for a in node.names}
            elif node.module and node.module.split(".")[0] == "cpgwalk":
                out.add(node.module)
    return out


def test_every_module_imports_only_the_layers_below_it():
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        mine = layer_of(module)
        for target in imports_of(path):
            theirs = layer_of(target)
            if (path.stem, theirs) in FRONT and path.parent == PACKAGE:
                continue
            if LAYERS.index(theirs) > LAYERS.index(mine):
                bad.append(f"{module} ({mine}) imports {target} ({theirs})")
    assert not bad, "\n".join(bad)


def test_the_sub_packages_are_all_known():
    found = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    assert found == set(LAYERS) - {"base"}, found
