#!/usr/bin/env python3
"""Function length and include-cycle checks for the given source folders.

  function_length.py MAX_LINES DIR...

Fails (exit 1) when a function body in a .cpp file under DIR is longer than
MAX_LINES lines, or when the files of one folder include each other in a
cycle. Function bodies are found by brace matching after comments and
string literals are blanked: a '{' that closes a ')' (optionally followed
by qualifiers such as const, noexcept, override, or a member-initialiser
list) at namespace or class level opens a function.
"""
import os
import re
import sys


def digit_separator(text, i):
    # The ' of 1'000'000 or 0xFF'FF: inside a token that starts with a digit
    # (a char literal's prefix, u8'a' or L'a', starts with a letter).
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_'"):
        j -= 1
    return j < i and text[j].isdigit() and i + 1 < len(text) and text[i + 1].isalnum()


def blank(text):
    # Comments, string and char literals become spaces (newlines kept).
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i)
            j = end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c == "'" and digit_separator(text, i):
            out.append(c); i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)


HEAD = re.compile(r"\)\s*(const|noexcept|override|final|mutable|->\s*[\w:<>&*, ]+|\s)*(:[^;{}]*)?$", re.S)


def functions(path):
    text = blank(open(path, encoding="utf-8").read())
    depth_kind = []  # stack: 'f' function body, 'o' other
    starts = []
    found = []
    for i, c in enumerate(text):
        if c == "{":
            inside_fn = any(k == "f" for k in depth_kind)
            before = text[max(0, i - 400):i]
            is_fn = not inside_fn and HEAD.search(before) is not None and not re.search(
                r"\b(if|for|while|switch|catch)\s*\([^()]*(\([^()]*\))*[^()]*\)\s*$", before)
            depth_kind.append("f" if is_fn else "o")
            starts.append(i)
        elif c == "}" and depth_kind:
            kind = depth_kind.pop()
            s = starts.pop()
            if kind == "f":
                first = text.count("\n", 0, s) + 1
                last = text.count("\n", 0, i) + 1
                line = text[text.rfind("\n", 0, text.rfind(")", 0, s)) + 1:s].strip()
                found.append((last - first + 1, first, line[:70]))
    return found


def include_cycles(folder):
    files = {}
    for root, _, names in os.walk(folder):
        for nm in names:
            if nm.endswith((".cpp", ".hpp")):
                p = os.path.join(root, nm)
                files[p] = re.findall(r'^\s*#include\s+"([^"]+)"', open(p, encoding="utf-8").read(), re.M)
    by_name = {}
    for p in files:
        by_name.setdefault(os.path.basename(p), []).append(p)
    graph = {p: [q for inc in incs for q in by_name.get(os.path.basename(inc), []) if q != p] for p, incs in files.items()}
    # A .cpp and its own header are one unit: fold x.cpp into x.hpp.
    unit = lambda p: re.sub(r"\.(cpp|hpp)$", "", os.path.basename(p))
    ug = {}
    for p, qs in graph.items():
        ug.setdefault(unit(p), set()).update(unit(q) for q in qs if unit(q) != unit(p))
    cycles, state = [], {}

    def visit(u, path):
        state[u] = 1
        for v in sorted(ug.get(u, ())):
            if state.get(v) == 1:
                cycles.append(path[path.index(v):] + [v])
            elif v not in state:
                visit(v, path + [v])
        state[u] = 2

    for u in sorted(ug):
        if u not in state:
            visit(u, [u])
    return cycles


def main():
    limit = int(sys.argv[1])
    bad = 0
    longest = (0, "", 0, "")
    for d in sys.argv[2:]:
        for root, _, names in os.walk(d):
            for nm in sorted(names):
                if not nm.endswith(".cpp"):
                    continue
                p = os.path.join(root, nm)
                for n, line, head in functions(p):
                    if n > longest[0]:
                        longest = (n, p, line, head)
                    if n > limit:
                        print(f"{p}:{line}: function of {n} lines (limit {limit}): {head}")
                        bad += 1
        for c in include_cycles(d):
            print(f"{d}: include cycle: {' -> '.join(c)}")
            bad += 1
    print(f"longest function: {longest[0]} lines, {longest[1]}:{longest[2]} ({longest[3]})")
    print("ok" if bad == 0 else f"{bad} problem(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
