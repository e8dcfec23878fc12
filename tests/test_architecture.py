"""The add-on's shape, checked: no import cycle (lazy imports included), and the pure packages
(core/, frame/) never import bpy, so they import and run without Blender."""
import ast
import os
import subprocess
import sys

ADDON = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon", "livecanvas")
PACKAGE = "livecanvas"
BLENDER_MODULES = {"bpy", "bmesh", "mathutils", "gpu", "gpu_extras", "addon_utils", "bpy_extras", "idprop"}


def modules():
    """{module name: path} of every add-on module (tests excluded)."""
    found = {}
    for folder, dirs, files in os.walk(ADDON):
        dirs[:] = [d for d in dirs if d not in ("tests", "__pycache__")]
        for name in files:
            if name.endswith(".py"):
                rel = os.path.relpath(os.path.join(folder, name), ADDON)[:-3].split(os.sep)
                if rel[-1] == "__init__":
                    rel = rel[:-1]
                found[".".join([PACKAGE] + rel)] = os.path.join(folder, name)
    return found


def imports(name, path, known):
    """Module names this module imports anywhere in its body (inside functions too)."""
    is_package = path.endswith("__init__.py")
    package = name if is_package else name.rpartition(".")[0]
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            # `from pkg import module` imports the module; `from module import name` the module.
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                out.add(sub if sub in known else target)
    return out


NATIVE_EXTENSION = f"{PACKAGE}.livecanvas_native"  # built, not in the source tree: a leaf


def import_graph():
    known = modules()
    names = set(known) | {NATIVE_EXTENSION}
    graph = {name: {m for m in imports(name, path, names) if m in names and m != name} for name, path in known.items()}
    graph[NATIVE_EXTENSION] = set()
    return graph, known


def find_cycle(graph):
    """One import cycle as a list of module names, or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_the_add_on_has_no_import_cycle():
    graph, _ = import_graph()
    assert len(graph) > 40, "the walk found too few modules to be looking at the add-on"
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " → ".join(cycle)


def test_the_cycle_check_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_only_native_py_imports_the_native_extension():
    _, known = import_graph()
    importers = set()
    for name, path in known.items():
        with open(path, encoding="utf-8") as f:
            tree = ast.parse(f.read(), path)
        for node in ast.walk(tree):
            names = [a.name for a in node.names] if isinstance(node, (ast.Import, ast.ImportFrom)) else []
            if isinstance(node, ast.ImportFrom) and node.module:
                names.append(node.module)
            if any(n.split(".")[-1] == "livecanvas_native" for n in names) and name != f"{PACKAGE}.native":
                importers.add(name)
    assert not importers, f"these import the native extension besides native.py: {sorted(importers)}"


def test_pure_packages_never_import_blender():
    _, known = import_graph()
    offenders = {}
    for name, path in known.items():
        if not (name.startswith(f"{PACKAGE}.core") or name.startswith(f"{PACKAGE}.frame")
                or name == f"{PACKAGE}.native" or name == PACKAGE):
            continue
        used = {m.split(".")[0] for m in imports(name, path, known)} & BLENDER_MODULES
        if used:
            offenders[name] = sorted(used)
    assert not offenders, f"pure modules import Blender: {offenders}"


def test_frame_package_imports_without_bpy():
    """In a fresh interpreter where importing bpy fails, every frame/ module still imports."""
    names = sorted(n for n in modules() if n.startswith(f"{PACKAGE}.frame"))
    script = ("import sys\n"
              "class NoBlender:\n"
              "    def find_spec(self, name, path=None, target=None):\n"
              f"        if name.split('.')[0] in {sorted(BLENDER_MODULES)!r}:\n"
              "            raise ImportError('no ' + name + ' outside Blender')\n"
              "sys.meta_path.insert(0, NoBlender())\n"
              f"sys.path.insert(0, {os.path.dirname(ADDON)!r})\n"
              "import importlib\n"
              f"for name in {names!r}:\n"
              "    importlib.import_module(name)\n"
              "print('imported', len(sys.modules))\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "bpy" not in proc.stdout
