#!/usr/bin/env python3
"""Checks the sizes a newcomer can read: no C++ file of the packages over MAX_FILE_LINES lines
and no function body over MAX_FUNCTION_LINES lines (issue 17).

Functions are found by brace matching on the source with comments and literals blanked: a `{`
whose head (the text since the previous `;`, `{` or `}`) ends in a parameter list, optionally
followed by qualifiers, a trailing return type or a constructor's initialiser list, and is not
a control statement (`if`, `for`, `while`, `switch`, `catch`). Lambdas count as functions of
their own (and within the function around them). Usage: check_sizes.py [junit.xml]; exit 1
naming each file and function over its limit.
"""
import os
import re
import sys

from check_report import report

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGES = ("am_mapping", "am_planning", "am_msgs", "am_bringup")
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80

CONTROL = re.compile(r"\b(if|for|while|switch|catch)\s*\($")
SIGNATURE_END = re.compile(r"\)\s*(?:const|override|noexcept|final|mutable|->\s*[\w:<>,\s*&]+|\s)*$")
INITIALISER = re.compile(r"\)\s*:\s*[\w:]+\s*[({]")


def blank(src):
    """The source with comments, string and character literals replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(src)
    while i < n:
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif src.startswith('R"(', i):
            j = src.find(')"', i)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif src[i] in "\"'":
            quote, j = src[i], i + 1
            while j < n and src[j] != quote:
                j += 2 if src[j] == "\\" else 1
            out.append(quote + re.sub(r"[^\n]", " ", src[i + 1:j]) + quote)
            i = j + 1
        else:
            out.append(src[i])
            i += 1
    return "".join(out)


def is_function_head(head):
    """True when `head` (text before a `{`) ends a function or lambda signature."""
    flat = " ".join(head.split())
    if not flat or flat.count(")") > flat.count("("):  # the tail of a for (...; ...; ...) header
        return False
    if not (SIGNATURE_END.search(flat) or INITIALISER.search(flat)):
        return False
    # The parenthesised list that ends the head: what stands before it decides.
    depth, k = 0, len(flat)
    for k in range(len(flat) - 1, -1, -1):
        if flat[k] == ")":
            depth += 1
        elif flat[k] == "(":
            depth -= 1
            if depth == 0:
                break
    before = flat[:k + 1]
    return not CONTROL.search(before)


def function_name(head):
    flat = " ".join(head.split())
    m = re.search(r"([~\w:]+|\])\s*\(", flat)
    return m.group(1) if m else flat[-40:]


def functions(path):
    """[(body lines, name, first line)] of every function body in the file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        s = blank(f.read())
    stack, last, found = [], 0, []
    for i, c in enumerate(s):
        if c == "{":
            head = s[last:i]
            stack.append((i, is_function_head(head), function_name(head)))
            last = i + 1
        elif c == "}":
            if stack:
                start, is_fn, name = stack.pop()
                if is_fn:
                    l0, l1 = s.count("\n", 0, start) + 1, s.count("\n", 0, i) + 1
                    found.append((l1 - l0 + 1, name, l0))
            last = i + 1
        elif c == ";":
            last = i + 1
    return found


def check():
    problems, files = [], 0
    for pkg in PACKAGES:
        for dirpath, _, names in os.walk(os.path.join(REPO, pkg)):
            for name in sorted(names):
                if not name.endswith((".h", ".hpp", ".cpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, REPO)
                files += 1
                with open(path, encoding="utf-8", errors="replace") as f:
                    lines = sum(1 for _ in f)
                if lines > MAX_FILE_LINES:
                    problems.append("%s: %d lines (at most %d)" % (rel, lines, MAX_FILE_LINES))
                for length, fn, line in functions(path):
                    if length > MAX_FUNCTION_LINES:
                        problems.append("%s:%d: function %s is %d lines (at most %d)"
                                        % (rel, line, fn, length, MAX_FUNCTION_LINES))
    return problems, files


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else None
    problems, files = check()
    return report("check_sizes", "file_and_function_sizes", problems, out, "files or functions over their size", "ok (%d files; files <= %d lines, functions <= %d lines)" % (files, MAX_FILE_LINES, MAX_FUNCTION_LINES))


if __name__ == "__main__":
    sys.exit(main())
