"""The package's layers import downward only (DESIGN section 2): a walk over every import statement of
golf_env (module level and inside functions, by AST) finds no upward import, no import cycle, no
private name taken from another module and no duck typing by hasattr / getattr-with-default. The
checker is tested on copies of the package with each fault planted."""

import ast
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: layers from the bottom; a module may import its own group or any group of a lower layer (the
#: ground, layer 0, may also import within itself); groups of one layer do not import each other
LAYERS = [
    ["golf_env", "golf_env.errors", "golf_env.constants", "golf_env.geometry", "golf_env.files", "golf_env.jit"],
    ["golf_env.club"],
    ["golf_env.dynamics"],
    ["golf_env.motion"],
    ["golf_env.simulate"],
    ["golf_env.impact", "golf_env.frequency"],
    ["golf_env.robots", "golf_env.mocap", "golf_env.ball"],
    ["golf_env.viz"],
    ["golf_env.envs"],
    ["golf_env.evaluation", "golf_env.validation"],
    ["golf_env.cli"],
]


#: the one upward import: the package registers its Gymnasium environments when imported (the
#: registration module imports nothing of the package and no Gymnasium until Gymnasium is imported)
ALLOWED_UPWARD = {("golf_env", "golf_env.envs.registration")}


def group_of(module: str):
    """(layer, group) of a module: the longest group name it is or lies under ("golf_env" only itself)."""
    best = None
    for layer, groups in enumerate(LAYERS):
        for g in groups:
            if module == g or (g != "golf_env" and module.startswith(g + ".")):
                if best is None or len(g) > len(best[1]):
                    best = (layer, g)
    if best is None:
        raise AssertionError(f"module {module} is in no layer: add it to LAYERS")
    return best


def modules(pkg_root: Path) -> dict:
    """Module name -> path for every .py file of the package rooted at pkg_root (the golf_env folder)."""
    out = {}
    for p in pkg_root.rglob("*.py"):
        parts = p.relative_to(pkg_root.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = p
    return out


def _type_checking(node) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (isinstance(t, ast.Attribute) and
                                                                     t.attr == "TYPE_CHECKING")


def imports(name: str, path: Path, known: dict):
    """(target module, imported names, line) of every golf_env import in a module, resolving relative
    imports and ``from package import submodule``; the ``if TYPE_CHECKING:`` blocks are skipped."""
    tree = ast.parse(path.read_text())
    is_pkg = path.name == "__init__.py"
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and _type_checking(node):
            skip.update(id(n) for b in node.body for n in ast.walk(b))
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "golf_env":
                    yield a.name, [], node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.split(".")[0] != "golf_env":
                continue
            subs = [a.name for a in node.names if f"{mod}.{a.name}" in known]
            rest = [a.name for a in node.names if f"{mod}.{a.name}" not in known]
            for s in subs:
                yield f"{mod}.{s}", [], node.lineno
            if rest:
                yield mod, rest, node.lineno


def check_layers(pkg_root: Path) -> list:
    """Every violation of the rules of the module docstring, as readable lines."""
    known = modules(pkg_root)
    bad, edges = [], {m: set() for m in known}
    for name, path in sorted(known.items()):
        src = group_of(name)
        for target, names, line in imports(name, path, known):
            if target not in known:
                bad.append(f"{name}:{line} imports {target}, which does not exist")
                continue
            dst = group_of(target)
            if (name, target) in ALLOWED_UPWARD:
                continue
            if dst[1] != src[1] and (dst[0] > src[0] or (dst[0] == src[0] and src[0] > 0)):
                bad.append(f"{name}:{line} imports {target} (layer {dst[0]}, {dst[1]}) from layer {src[0]} ({src[1]}): "
                           "imports must point down")
            for n in names:
                if n.startswith("_") and not n.startswith("__"):
                    bad.append(f"{name}:{line} imports the private name {n} from {target}")
            if target != name:
                edges[name].add(target)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                if node.func.id == "hasattr" or (node.func.id == "getattr" and len(node.args) == 3):
                    bad.append(f"{name}:{node.lineno} duck-types with {node.func.id}(); use a base class or protocol")
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.attr.startswith("_")
                    and not node.attr.startswith("__") and node.value.id not in ("self", "cls")
                    and f"golf_env.{node.value.id}" in known):
                bad.append(f"{name}:{node.lineno} uses the private {node.value.id}.{node.attr}")
    # cycles (depth-first search over the module graph)
    state, stack = {}, []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                bad.append("import cycle: " + " -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m)
    return bad


def test_the_package_imports_downward_only():
    assert check_layers(ROOT / "golf_env") == []


@pytest.fixture
def planted(tmp_path):
    def plant(rel: str, line: str):
        dst = tmp_path / "golf_env"
        if dst.exists():
            shutil.rmtree(dst)
        shutil.copytree(ROOT / "golf_env", dst, ignore=shutil.ignore_patterns("__pycache__"))
        p = dst / rel
        p.write_text(p.read_text() + "\n" + line + "\n")
        return check_layers(dst)

    return plant


def test_the_checker_finds_a_planted_upward_import(planted):
    bad = planted("club/head.py", "def _f():\n    from golf_env.simulate import simulate")
    assert any("golf_env.club.head" in b and "golf_env.simulate" in b and "down" in b for b in bad)
    bad = planted("motion/base.py", "from golf_env.impact import find_impact")
    assert any("golf_env.motion.base" in b and "golf_env.impact" in b for b in bad)


def test_the_checker_finds_a_planted_private_import_and_duck_typing(planted):
    bad = planted("simulate.py", "from golf_env.dynamics.integrator import _stage")
    assert any("private name _stage" in b for b in bad)
    bad = planted("impact.py", "def f(x):\n    return hasattr(x, 'member')")
    assert any("hasattr" in b for b in bad)
    bad = planted("impact.py", "import golf_env.simulate as simulate\ndef f():\n    return simulate._head_point")
    assert any("private simulate._head_point" in b for b in bad)
    bad = planted("mocap/pipeline.py", "from golf_env.robots import load_profile")
    assert any("golf_env.mocap.pipeline" in b and "golf_env.robots" in b for b in bad)  # siblings of one layer
    bad = planted("geometry.py", "import golf_env.constants")
    assert bad == []  # the same layer, and no cycle: allowed


def test_the_checker_finds_a_two_module_cycle(tmp_path):
    dst = tmp_path / "golf_env"
    shutil.copytree(ROOT / "golf_env", dst, ignore=shutil.ignore_patterns("__pycache__"))
    for a, b in (("constants.py", "geometry"), ("geometry.py", "constants")):
        p = dst / a
        p.write_text(p.read_text() + f"\nimport golf_env.{b}\n")
    bad = check_layers(dst)
    assert any("cycle" in b and "golf_env.constants" in b and "golf_env.geometry" in b for b in bad)


def test_import_golf_env_stays_light():
    """The core imports none of the heavy optional packages (DESIGN section 2)."""
    import subprocess
    import sys

    heavy = ["torch", "stable_baselines3", "meshcat", "ezc3d", "dask", "exudyn", "matplotlib", "gymnasium"]
    code = ("import sys, golf_env, golf_env.simulate, golf_env.impact, golf_env.robots, golf_env.mocap; "
            f"print([m for m in {heavy!r} if m in sys.modules])")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]", r.stdout
