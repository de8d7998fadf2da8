"""The docs name the modules there are: README.md's Layout list and docs/architecture.md's module
table each name exactly the modules of src/cfgail (the folders with a CMakeLists.txt), so that
neither goes stale when a module is added, split or removed.

usage: module_docs_test.py SOURCE_DIR
"""
import os
import re
import sys


def source_modules(root):
    """The folders of src/cfgail that build a library."""
    src = os.path.join(root, "src", "cfgail")
    return {m for m in os.listdir(src) if os.path.isfile(os.path.join(src, m, "CMakeLists.txt"))}


def readme_modules(root):
    """The backticked names in README.md's 'one static library per module (...)' list."""
    text = open(os.path.join(root, "README.md")).read()
    found = re.search(r"one static library per module \(([^)]*)\)", text)
    if not found:
        sys.exit("README.md: expected a list 'one static library per module (`core`, ...)'")
    return set(re.findall(r"`(\w+)`", found.group(1)))


def architecture_modules(root):
    """The first cells of docs/architecture.md's module table (the one under '| module |')."""
    lines = open(os.path.join(root, "docs", "architecture.md")).read().splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith("| module |")), None)
    if start is None:
        sys.exit("docs/architecture.md: expected a table whose header starts '| module |'")
    modules = set()
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        modules |= set(re.findall(r"^\| `(\w+)` \|", line))
    return modules


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    modules = source_modules(root)
    problems = []
    for doc, named in (("README.md", readme_modules(root)),
                       ("docs/architecture.md", architecture_modules(root))):
        for m in sorted(modules - named):
            problems.append(f"{doc}: does not name the module {m}")
        for m in sorted(named - modules):
            problems.append(f"{doc}: names {m}, which is no module of src/cfgail")
    for p in problems:
        print(p)
    print(f"module_docs_test: {len(modules)} modules, {len(problems)} problems")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
