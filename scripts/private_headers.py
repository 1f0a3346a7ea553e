#!/usr/bin/python3
"""Lists the public headers (LIB/include/reachlab/LIB/...) that no other library uses: neither
included by another library's (or app's) file, nor by a public header that another library
uses. Such a header belongs in LIB/src/ (issue 19: include/ is the API). Exit 1 when any.

    /usr/bin/python3 scripts/private_headers.py
"""
import os
import re
import subprocess
import sys

LIBRARIES = ["ik", "pipeline", "sessions", "widgets"]


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    files = subprocess.check_output(["git", "-C", root, "ls-files", "*.h", "*.cpp"], text=True).split()
    includes = {}
    for f in files:
        text = open(os.path.join(root, f), errors="replace").read()
        includes[f] = [f"{m.group(1)}/include/reachlab/{m.group(1)}/{m.group(2)}"
                       for m in re.finditer(r'#include "reachlab/([a-z]+)/([^"]+)"', text)]
    public = [f for f in files if any(f.startswith(f"{lib}/include/") for lib in LIBRARIES)]
    used = set()
    for f in files:
        if f.startswith("tests/"):
            continue  # a library's tests reach its src/ anyway
        used.update(h for h in includes[f] if h in public and h.split("/")[0] != f.split("/")[0])
    grown = True
    while grown:  # what a used public header includes is used too
        grown = False
        for h in list(used):
            for g in includes.get(h, []):
                if g in public and g not in used:
                    used.add(g)
                    grown = True
    private = sorted(h for h in public if h not in used)
    for h in private:
        print(h)
    print(f"{len(public)} public headers, {len(private)} used by no other library")
    return 1 if private else 0


if __name__ == "__main__":
    sys.exit(main())
