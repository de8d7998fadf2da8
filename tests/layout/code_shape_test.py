"""The shape of the C++ code: every tracked .cc/.h file is as clang-format (with the committed
.clang-format) writes it, and no function body in src/ or apps/ is longer than 60 lines.

usage: code_shape_test.py SOURCE_DIR [CLANG_FORMAT]
"""
import os
import re
import subprocess
import sys

MAX_FUNCTION_LINES = 60
# blocks that hold functions rather than being one: their bodies are searched further
CONTAINER = re.compile(r"^\s*(namespace\b|(template\s*<.*>\s*)?(struct|class|union)\b|extern\s+\"C\")")


def tracked_sources(root):
    """Every tracked C++ file of the repository, relative to it."""
    out = subprocess.run(["git", "-C", root, "ls-files", "*.cc", "*.h"], check=True,
                         capture_output=True, text=True).stdout
    return [p for p in out.split() if p]


def unformatted(root, files, clang_format):
    """The files clang-format would change, each with its first differing line."""
    bad = []
    for path in files:
        text = open(os.path.join(root, path)).read()
        formatted = subprocess.run([clang_format, "--style=file", "--assume-filename=" + path],
                                   input=text, cwd=root, check=True, capture_output=True,
                                   text=True).stdout
        if formatted != text:
            ours, theirs = text.splitlines(), formatted.splitlines()
            line = next((i for i, (a, b) in enumerate(zip(ours, theirs)) if a != b),
                        min(len(ours), len(theirs)))
            bad.append(f"{path}:{line + 1}: not as clang-format writes it")
    return bad


def code_only(text):
    """`text` with comments, string and character literals blanked (line breaks kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|R"(\w*)\(.*?\)\1"|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'',
                         re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def long_functions(source):
    """(line, length) of each function body in C++ `source` longer than MAX_FUNCTION_LINES: a
    brace block opened outside any other function (namespace, class and struct blocks are looked
    into; initialiser braces after '=' are not functions)."""
    text = code_only(source)
    found = []
    stack = []  # per open brace: "container", "function" (line opened) or "other"
    statement = ""  # code since the last ; { or } at the current level
    line = 1
    for ch in text:
        if ch == "\n":
            line += 1
        if ch == "{":
            inside_function = any(kind[0] == "function" for kind in stack)
            if inside_function:
                stack.append(("other", line))
            elif CONTAINER.match(statement.strip() + " ") or re.search(r"\benum\b", statement):
                stack.append(("container" if not re.search(r"\benum\b", statement) else "other", line))
            elif re.search(r"\)\s*(const|override|final|noexcept|mutable|->[^{]*|:[^{]*)*\s*$",
                           statement) and not re.search(r"=\s*[^=]*$", statement.split(")")[0]):
                stack.append(("function", line))
            else:
                stack.append(("other", line))
            statement = ""
        elif ch == "}":
            if stack:
                kind, opened = stack.pop()
                if kind == "function" and not any(k[0] == "function" for k in stack):
                    length = line - opened - 1
                    if length > MAX_FUNCTION_LINES:
                        found.append((opened, length))
            statement = ""
        elif ch == ";":
            statement = ""
        else:
            statement += ch
    return found


def check_the_checker():
    """long_functions finds a long function at namespace level and in a class, and nothing else:
    not a long initialiser, an enum or a long function's lambdas."""
    body = "\n".join(["  x += 1;"] * (MAX_FUNCTION_LINES + 1))
    short = "\n".join(["  x += 1;"] * MAX_FUNCTION_LINES)
    sample = (f"namespace a {{\nint Long(int x) {{\n{body}\n  return x;\n}}\n"
              f"int Short(int x) const {{\n{short[:-1]}\n}}\n"
              f"struct S {{\n  void Member() override {{\n{body}\n  }}\n}};\n"
              f"const int table[] = {{\n{body}\n}};\nenum class E {{\n{body}\n}};\n}}\n")
    found = [length for _, length in long_functions(sample)]
    if found != [MAX_FUNCTION_LINES + 2, MAX_FUNCTION_LINES + 1]:
        sys.exit(f"code_shape_test: the function finder is broken (found {found})")


def main():
    check_the_checker()
    root = sys.argv[1]
    clang_format = sys.argv[2] if len(sys.argv) > 2 else "clang-format"
    files = tracked_sources(root)
    try:
        problems = unformatted(root, files, clang_format)
    except FileNotFoundError:
        sys.exit(f"code_shape_test: {clang_format} not found (scripts/setup.sh installs Debian's "
                 "clang-format)")
    for path in files:
        if path.startswith(("src/", "apps/")):
            for opened, length in long_functions(open(os.path.join(root, path)).read()):
                problems.append(f"{path}:{opened}: a function of {length} lines "
                                f"(at most {MAX_FUNCTION_LINES}: split it)")
    for p in problems:
        print("FAIL ", p)
    print(f"code_shape_test: {len(files)} files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
