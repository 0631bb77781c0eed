#!/usr/bin/env python3
"""Lists C++ function bodies longer than N lines (default 150), longest first.

Usage: scripts/long_functions.py [--max-lines N] [PATH ...]   (default: io solver nav apps)
Exit status 1 when any function is longer than N, so CI can hold the line.

A brace-counting scan, not a parser: comments, strings and character
literals are blanked first; a `{` at namespace or class scope whose
preceding text ends a parameter list `(...)` (optionally followed by const,
noexcept, override, a trailing return type or a constructor's initializer
list) opens a function. Lambdas and blocks inside a function count towards
it. A function's length runs from its signature's first line to its closing
brace.
"""
import argparse
import os
import re
import sys

CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else|return|sizeof|decltype)\s*$")
SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;()]*$")


def blank(text):
    """Comments, strings and char literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                j = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:j]))
                i = j
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    text = blank(open(path, encoding="utf-8", errors="replace").read())
    text = re.sub(r"^[ \t]*#.*$", "", text, flags=re.M)  # preprocessor lines
    stack = []  # (kind, start_line, name)
    found = []
    line = 1
    seg_start = 0  # start of the text since the last ; { }
    seg_line = 1
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
            continue
        if c not in "{};":
            continue
        seg = text[seg_start:i]
        if c == "{":
            outer_is_scope = all(k in ("ns", "class") for k, _, _ in stack)
            s = seg.strip()
            kind = "block"
            name = ""
            if SCOPE.search(s) and not s.endswith(")"):
                kind = "class" if outer_is_scope or not stack else "block"
                if re.search(r"\bnamespace\b", s):
                    kind = "ns"
            elif outer_is_scope and ")" in s:
                # Signature: strip a trailing initializer list / qualifiers.
                head = s
                m = re.search(r"\)\s*(const|noexcept|override|final|mutable|->[^{]*|\s)*$", head)
                init = re.search(r"\)\s*:\s*[\w:]+\s*[({]", head)
                if (m or init) and not CONTROL.search(head[: head.find("(")].strip() + " "):
                    kind = "func"
                    pre = head[: head.find("(")]
                    toks = re.findall(r"[~\w:<>]+", pre)
                    name = toks[-1] if toks else "?"
            if kind in ("ns", "class", "func"):
                start = seg_line + seg[: len(seg) - len(seg.lstrip())].count("\n")
            else:
                start = line
            stack.append((kind, start, name))
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "func":
                    found.append((line - start + 1, path, start, name))
        seg_start = i + 1
        seg_line = line
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-lines", type=int, default=150)
    ap.add_argument("paths", nargs="*", default=["io", "solver", "nav", "apps"])
    a = ap.parse_args()
    rows = []
    for p in a.paths:
        files = [p] if os.path.isfile(p) else [
            os.path.join(d, f) for d, _, fs in os.walk(p) for f in fs if f.endswith((".cpp", ".h"))]
        for f in sorted(files):
            rows += functions(f)
    long = sorted((r for r in rows if r[0] > a.max_lines), reverse=True)
    for n, path, start, name in long:
        print(f"{n:5d}  {path}:{start}  {name}")
    print(f"{len(long)} function(s) over {a.max_lines} lines among {len(rows)} scanned")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
