#!/usr/bin/env python3
"""Fails when a file includes a header from a layer above its own (docs/ARCHITECTURE.md, "Layers").

Usage: check_layers.py [ROOT]      scan ROOT/src and ROOT/tests (ROOT defaults to the repository)
       check_layers.py --self-test  run the check on small fake trees, one of them with an upward
                                    include that must be rejected

The table below is the single statement of the layering; the check also fails when it disagrees
with the libraries of src/CMakeLists.txt (their DIRS and DEPS), so the two cannot drift apart.
"""
import os
import re
import sys
import tempfile

# Layer -> (folders of src/ it holds, layers directly below it that it may include).
# A file may include its own layer and everything reachable through the "below" lists.
LAYERS = {
    "neu_core": (["core", "math", "geometry"], []),
    "neu_accel": (["accel"], ["neu_core"]),
    "neu_io": (["scene/loaders", "film/io"], ["neu_core"]),
    "neu_materials": (["materials"], ["neu_core"]),
    "neu_samplers": (["samplers"], ["neu_core"]),
    "neu_lights": (["lights"], ["neu_core"]),
    "neu_range_search": (["range_search"], ["neu_core"]),
    "neu_film": (["film"], ["neu_core", "neu_io"]),
    "neu_scene": (["scene"], ["neu_accel", "neu_materials", "neu_lights"]),
    "neu_scene_file": (["scene_file", "scene_file/pbrt", "scene_file/mitsuba", "scene_file/gltf"], ["neu_scene", "neu_io", "neu_samplers", "neu_film"]),
    "neu_integrators": (["integrators", "integrators/photon", "integrators/vcm", "integrators/many_lights", "integrators/mlt"], ["neu_scene_file", "neu_range_search"]),
    "neu_preview": (["preview"], ["neu_film"]),
    "neu_distributed": (["distributed"], ["neu_core"]),
    "app": (["app"], ["neu_integrators", "neu_preview", "neu_distributed"]),
}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.MULTILINE)
SOURCE_EXTENSIONS = (".h", ".hpp", ".cpp", ".cc", ".inl")


def allowed(layers):
    """Each layer's own name plus every layer below it, transitively."""
    closure = {}

    def below(name):
        if name not in closure:
            closure[name] = {name}
            for dep in layers[name][1]:
                closure[name] |= below(dep)
        return closure[name]

    for name in layers:
        below(name)
    return closure


def layer_of(rel_path, layers):
    """The layer whose folder is the longest prefix of a path relative to src/ (None if none)."""
    best, best_len = None, -1
    for name, (folders, _) in layers.items():
        for folder in folders:
            if (rel_path == folder or rel_path.startswith(folder + "/")) and len(folder) > best_len:
                best, best_len = name, len(folder)
    return best


def source_files(top):
    for folder, _, files in os.walk(top):
        for f in sorted(files):
            if f.endswith(SOURCE_EXTENSIONS):
                yield os.path.join(folder, f)


def includes_of(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    for m in INCLUDE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group(1)


def check_tree(files_and_layers, src, layers):
    """Errors for the includes of each (path, layer) that reach above that layer."""
    reach = allowed(layers)
    errors = []
    for path, layer in files_and_layers:
        for line, header in includes_of(path):
            # Only headers of src/ have a layer; tests' own helpers and system headers do not.
            if not os.path.isfile(os.path.join(src, header)):
                continue
            target = layer_of(header, layers)
            if target is None or target in reach[layer]:
                continue
            errors.append(f"{path}:{line}: includes \"{header}\" ({target}), above {layer}, "
                          f"which may include only {', '.join(sorted(reach[layer]))}")
    return errors


def check_src(root, layers):
    src = os.path.join(root, "src")
    errors, files = [], []
    for path in source_files(src):
        rel = os.path.relpath(path, src).replace(os.sep, "/")
        if "/" not in rel:
            continue  # src/CMakeLists.txt and the like
        layer = layer_of(rel, layers)
        if layer is None:
            errors.append(f"{path}: folder '{os.path.dirname(rel)}' has no layer in the table of "
                          f"tools/check_layers.py")
            continue
        files.append((path, layer))
    return errors + check_tree(files, src, layers)


def test_folder_layers(root):
    """tests/<folder> -> the library it links: neu_add_test_folder(folder layer) in
    tests/CMakeLists.txt, or the neu_ library a folder's own CMakeLists.txt links (tests/fuzz)."""
    tests = os.path.join(root, "tests")
    path = os.path.join(tests, "CMakeLists.txt")
    if not os.path.isfile(path):
        return {}
    with open(path, encoding="utf-8") as f:
        text = f.read()
    folders = dict(re.findall(r"^\s*neu_add_test_folder\(\s*(\S+)\s+(\S+)\s*\)", text, re.MULTILINE))
    for folder in sorted(os.listdir(tests)):
        own = os.path.join(tests, folder, "CMakeLists.txt")
        if folder in folders or not os.path.isfile(own):
            continue
        with open(own, encoding="utf-8") as f:
            linked = re.findall(r"target_link_libraries\([^)]*?\b(neu_\w+)", f.read())
        if linked:
            folders[folder] = linked[0]
    return folders


def check_tests(root, layers):
    src, tests = os.path.join(root, "src"), os.path.join(root, "tests")
    files = []
    for folder, layer in test_folder_layers(root).items():
        if layer not in layers:
            return [f"{os.path.join(tests, 'CMakeLists.txt')}: test folder '{folder}' links "
                    f"'{layer}', which is not in the table of tools/check_layers.py"]
        # tests/<folder> tests src/<folder> when there is one (tests/app: the app, linked against
        # neu_integrators), otherwise the library it links (tests/io: neu_io).
        own = layer_of(folder, layers) if os.path.isdir(os.path.join(src, folder)) else None
        files += [(p, own or layer) for p in source_files(os.path.join(tests, folder))]
    return check_tree(files, src, layers)


def check_cmake_agrees(root, layers):
    """The table's folders and direct dependencies must be those of src/CMakeLists.txt."""
    path = os.path.join(root, "src", "CMakeLists.txt")
    if not os.path.isfile(path):
        return []
    with open(path, encoding="utf-8") as f:
        text = f.read()
    errors = []
    for name, args in re.findall(r"^\s*neu_layer\(\s*(\w+)\s+([^)]*)\)", text, re.MULTILINE):
        words = args.split()
        groups, key = {"DIRS": [], "DEPS": [], "PRIVATE_DEPS": []}, None
        for w in words:
            if w in groups:
                key = w
            elif key:
                groups[key].append(w)
        deps = sorted(d for d in groups["DEPS"] if d.startswith("neu_"))
        if name not in layers:
            errors.append(f"{path}: library {name} is not in the table of tools/check_layers.py")
            continue
        folders, below = layers[name]
        if sorted(groups["DIRS"]) != sorted(folders):
            errors.append(f"{path}: {name} builds {groups['DIRS']}, the table says {folders}")
        if deps != sorted(below):
            errors.append(f"{path}: {name} links {deps}, the table says {sorted(below)}")
    return errors


def run(root, layers=LAYERS):
    return check_cmake_agrees(root, layers) + check_src(root, layers) + check_tests(root, layers)


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def self_test():
    """A clean fake tree passes; each upward include (src, tests) and a table drift is rejected."""
    failures = []
    with tempfile.TemporaryDirectory() as clean, tempfile.TemporaryDirectory() as bad:
        for root in (clean, bad):
            write(root, "src/core/read_file.h", "#pragma once\n")
            write(root, "src/film/io/image_io.cpp", '#include "core/read_file.h"\n#include <vector>\n')
            write(root, "src/scene/loaders/obj.h", "#pragma once\n")
            write(root, "src/integrators/path.cpp", '#include "scene/loaders/obj.h"\n')
            write(root, "tests/CMakeLists.txt", "neu_add_test_folder(io neu_io)\n")
            write(root, "tests/io/obj_test.cpp", '#include "scene/loaders/obj.h"\n#include "helper.h"\n')
        # Upward includes: io -> integrators in src, and a neu_io test reaching neu_integrators.
        write(bad, "src/scene/loaders/obj.cpp", '#include "integrators/path.h"\n')
        write(bad, "src/integrators/path.h", "#pragma once\n")
        write(bad, "tests/io/obj_test.cpp", '#include "integrators/path.h"\n')
        write(bad, "src/CMakeLists.txt", "neu_layer(neu_film DIRS film DEPS neu_core)\n")
        write(bad, "tests/fuzz/CMakeLists.txt", "target_link_libraries(fuzz_obj PRIVATE neu_io)\n")
        write(bad, "tests/fuzz/fuzz_obj.cpp", '#include "integrators/path.h"\n')

        if run(clean):
            failures.append("clean tree rejected: " + "; ".join(run(clean)))
        found = run(bad)
        for needle in ("obj.cpp:1", "obj_test.cpp:1", "fuzz_obj.cpp:1", "neu_film links"):
            if not any(needle in e for e in found):
                failures.append(f"not rejected: {needle} (got: {found})")
        # A folder the table does not know is an error, not silently unchecked.
        write(clean, "src/newfolder/x.cpp", "\n")
        if not any("no layer" in e for e in run(clean)):
            failures.append("a folder without a layer was accepted")
    for f in failures:
        print("self-test: " + f, file=sys.stderr)
    print("self-test: " + ("FAILED" if failures else "ok"))
    return 1 if failures else 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    errors = run(root)
    for e in errors:
        print(e, file=sys.stderr)
    print(f"layers: {len(errors)} violation(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
