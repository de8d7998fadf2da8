"""The module boundaries: every `#include "cfgail/<module>/..."` in src/cfgail/<m>/ names m itself
or a module that m's library depends on (its DEPS in src/cfgail/<m>/CMakeLists.txt, followed
transitively), so that the include graph is the link graph and has no cycles.

usage: module_includes_test.py SOURCE_DIR
"""
import os
import re
import sys


def module_deps(src):
    """{module: set of modules its cfgail_library DEPS name}, from each CMakeLists.txt."""
    deps = {}
    for module in sorted(os.listdir(src)):
        cmake = os.path.join(src, module, "CMakeLists.txt")
        if not os.path.isfile(cmake):
            continue
        text = open(cmake).read()
        found = re.search(r"cfgail_library\(cfgail_(\w+)(.*?)\)", text, re.S)
        if not found or found.group(1) != module:
            sys.exit(f"{cmake}: expected cfgail_library(cfgail_{module} ...)")
        listed = re.search(r"DEPS(.*)", found.group(2), re.S)
        deps[module] = set(re.findall(r"\bcfgail_(\w+)", listed.group(1))) if listed else set()
    return deps


def closure(deps):
    """{module: every module reachable through DEPS}; exits on a cycle."""
    reach = {}

    def visit(module, path):
        if module in path:
            sys.exit("a cycle of module dependencies: " + " -> ".join(path + [module]))
        if module not in reach:
            below = set()
            for d in deps.get(module, ()):
                below |= {d} | visit(d, path + [module])
            reach[module] = below
        return reach[module]

    for module in deps:
        visit(module, [])
    return reach


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    src = os.path.join(sys.argv[1], "src", "cfgail")
    deps = module_deps(src)
    reach = closure(deps)
    include = re.compile(r'^\s*#\s*include\s+"cfgail/(\w+)/')
    problems, checked = [], 0
    for module in deps:
        for folder, _, files in os.walk(os.path.join(src, module)):
            for name in files:
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(folder, name)
                for number, line in enumerate(open(path), 1):
                    found = include.match(line)
                    if not found:
                        continue
                    checked += 1
                    target = found.group(1)
                    if target != module and target not in reach[module]:
                        problems.append(f"{os.path.relpath(path, sys.argv[1])}:{number}: {module} "
                                        f"includes {target}, which its DEPS do not reach")
    for p in problems:
        print(p)
    print(f"module_includes_test: {checked} includes in {len(deps)} modules, "
          f"{len(problems)} across a boundary")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
