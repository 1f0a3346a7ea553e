#!/usr/bin/python3
"""Functions longer than a limit in the product code (issue 19: none over 80 lines outside tests).

    /usr/bin/python3 scripts/long_functions.py [--limit 80] [DIR ...]

A function is a definition whose body opens at the end of a line at the file's top indentation
(namespace level, as clang-format writes them) and closes with a '}' in column 0; its length is
from the first line of its signature to that brace. Lambdas and class members defined inside a
class body count as part of what holds them. Prints one line per function over the limit, longest
first, and the count; exit status 1 when any is over.
"""
import argparse
import os
import re
import sys

SIGNATURE_END = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>, ]+)?\s*\{\s*$")


def continues_signature(line):
    """A line above a signature's last line that belongs to it (its start, wrapped)."""
    return (bool(line) and not line[0].isspace() and not line.rstrip().endswith((";", "}", "{"))
            and not line.startswith(("//", "#", "namespace", "template")))


def functions(path):
    lines = open(path, encoding="utf-8", errors="replace").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        top_level = line and not line[0].isspace()
        if top_level and SIGNATURE_END.search(line) and not line.startswith(
                ("namespace", "class", "struct", "enum", "}", "#", "//")):
            start = i
            # The signature may start a few lines up (wrapped parameters).
            while start > 0 and continues_signature(lines[start - 1]):
                start -= 1
            j = i + 1
            while j < len(lines) and not lines[j].startswith("}"):
                j += 1
            name = re.sub(r"\s+", " ", " ".join(l.strip() for l in lines[start:i + 1]))[:110]
            yield start + 1, j - start + 1, name
            i = j
        i += 1


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("dirs", nargs="*", default=["ik", "pipeline", "sessions", "widgets", "app"])
    a = parser.parse_args()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    over = []
    for d in a.dirs:
        for folder, _, files in os.walk(os.path.join(root, d)):
            for f in files:
                if f.endswith((".cpp", ".h")):
                    p = os.path.join(folder, f)
                    for line, length, name in functions(p):
                        if length > a.limit:
                            over.append((length, os.path.relpath(p, root), line, name))
    for length, p, line, name in sorted(over, reverse=True):
        print(f"{length:5d}  {p}:{line}  {name}")
    print(f"{len(over)} functions over {a.limit} lines")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
