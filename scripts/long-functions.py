#!/usr/bin/env python3
"""Lists C++ function bodies longer than a limit (issue 13: no core function over ~80 lines).

    scripts/long-functions.py [--limit 80] [--allow FILE] DIR...

A function is a top-level (or namespace-level, or class-member) brace block whose opening line
looks like a definition: `name(...) ... {`, not `struct`/`class`/`namespace`/`enum`, not a lambda
or an initialiser. Its length is the count of lines from the signature's first line to the closing
brace. Strings, character literals and comments are skipped when matching braces.

With --allow FILE (lines `path:function max_lines`), a listed function may be as long as its
entry says and no longer; the exit status is 1 when any other function is over the limit or a
listed one grew. Without it, every function over the limit is printed and the status is 1 if any.
"""
import argparse
import os
import re
import sys

KEYWORDS_NOT_FUNCTIONS = re.compile(r"^\s*(?:template\s*<.*>\s*)?(struct|class|union|namespace|enum|extern)\b")
CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else|return)\b\s*\(?")


def strip_code(text):
    """Replaces the contents of comments, strings and char literals with spaces (keeps newlines)."""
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
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                if text[j] == "\\":
                    j += 1
                if j < n and text[j] == "\n":
                    break
                j += 1
            out.append(c + " " * (j - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """Yields (name, first_line, line_count) for each function definition in the file."""
    code = strip_code(open(path, encoding="utf-8", errors="replace").read())
    lines = code.split("\n")
    # Walk braces; a block is a function when the text before its '{' (since the previous ';', '{'
    # or '}' at the same depth) looks like a signature.
    depth = 0
    scopes = []  # (kind, start_line) for each open brace: kind 'func', 'ns' (transparent), 'other'
    last_stop = 0  # offset after the last ; { } at the current position
    pos = 0
    line_of = []
    for ln, text in enumerate(lines):
        line_of.extend([ln] * (len(text) + 1))
    in_func = 0
    for i, c in enumerate(code):
        if c == "{":
            head = code[last_stop:i]
            kind = "other"
            if in_func == 0:
                h = " ".join(head.split())
                if KEYWORDS_NOT_FUNCTIONS.match(h):
                    kind = "ns"
                elif re.search(r"\)\s*(const|noexcept|override|final|mutable|->\s*[\w:<>,\s\*&]+|\s)*$", h) \
                        and not re.search(r"=\s*\[", h) and not re.match(r"^\s*[\]\)]", h) \
                        and not CONTROL.match(h):
                    m = re.search(r"([~\w:]+(?:operator\s*[^\s(]+)?)\s*\(", h)
                    if m and not re.search(r"(^|\s)=\s*$", h.split("(")[0]):
                        kind = "func"
                        name = m.group(1)
                        first = line_of[last_stop + (len(head) - len(head.lstrip()))]
            scopes.append((kind, name if kind == "func" else None, first if kind == "func" else None))
            if kind == "func":
                in_func += 1
            elif in_func:
                in_func += 1
            last_stop = i + 1
        elif c == "}":
            if scopes:
                kind, name, first = scopes.pop()
                if in_func:
                    in_func -= 1
                if kind == "func":
                    yield name, first + 1, line_of[i] - first + 1
            last_stop = i + 1
        elif c == ";":
            last_stop = i + 1
        elif c == ":" and in_func == 0:
            # `public:` and the like end a head; `a::b` and initialiser lists do not.
            before = code[last_stop:i].strip()
            if before in ("public", "private", "protected"):
                last_stop = i + 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("--allow")
    ap.add_argument("--root", default=".", help="paths are printed relative to this folder")
    ap.add_argument("dirs", nargs="+")
    args = ap.parse_args()
    allowed = {}
    if args.allow:
        for line in open(args.allow):
            line = line.split("#")[0].strip()
            if line:
                key, n = line.rsplit(None, 1)
                allowed[key] = int(n)
    bad = 0
    found = []
    for d in args.dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(root, f)
                rel = os.path.relpath(path, args.root)
                for name, first, count in functions(path):
                    if count <= args.limit:
                        continue
                    key = f"{rel}:{name}"
                    found.append((count, key, first))
    for count, key, first in sorted(found, reverse=True):
        cap = allowed.get(key)
        if cap is None:
            print(f"{key} (line {first}): {count} lines, over {args.limit}")
            bad += 1
        elif count > cap:
            print(f"{key} (line {first}): {count} lines, grew past its allowance of {cap}")
            bad += 1
        elif not args.allow:
            print(f"{key} (line {first}): {count} lines")
    if not args.allow:
        print(f"{len(found)} functions over {args.limit} lines", file=sys.stderr)
        return 1 if found else 0
    stale = set(allowed) - {k for _, k, _ in found}
    for key in sorted(stale):
        print(f"{key}: listed in {args.allow} but no longer over {args.limit}; remove its line",
              file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
