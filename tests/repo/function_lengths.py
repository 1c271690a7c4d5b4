#!/usr/bin/env python3
"""The longest function and the largest file of each module (C++ outside tests/).

A function's length runs from the line of its name to its closing brace, lambdas counted inside
the function that holds them, as universal-ctags (Debian: universal-ctags) reports them; a file's
is its line count. The targets (docs/design.md "Conventions"): no function over 150 lines, no file
over 800.

    tests/repo/function_lengths.py [SOURCE_DIR] [--over N] [--check]

--over N also lists every function of more than N lines and every file over the file target;
--check exits with status 1 when any function or file is over its target.
"""
import argparse
import collections
import json
import os
import shutil
import subprocess
import sys

MAX_FUNCTION, MAX_FILE = 150, 800

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("source_dir", nargs="?", default=".")
parser.add_argument("--over", type=int, default=0, metavar="N")
parser.add_argument("--check", action="store_true")
args = parser.parse_args()
if shutil.which("ctags") is None:
    sys.exit("function_lengths: needs universal-ctags (apt-get install universal-ctags)")
os.chdir(args.source_dir)
listed = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard",
                         "*.cpp", "*.h"], capture_output=True, text=True, check=True).stdout
files = [f for f in listed.split() if not f.startswith("tests/") and os.path.exists(f)]
tags = subprocess.run(["ctags", "--output-format=json", "--fields=+ne", "--c++-kinds=f",
                       "--language-force=C++", "-o", "-"] + files,
                      capture_output=True, text=True, check=True).stdout
functions = []  # (lines, path, line, name)
for text in tags.splitlines():
    t = json.loads(text)
    if t.get("_type") != "tag" or t["name"].startswith("__anon") or "end" not in t:
        continue
    owner = t.get("scope", "").split("::")[-1] if t.get("scopeKind") in ("class", "struct") else ""
    name = (owner + "::" if owner else "") + t["name"]
    functions.append((t["end"] - t["line"] + 1, t["path"], t["line"], name))
sizes = {}
for f in files:
    with open(f, encoding="utf-8", errors="replace") as handle:
        sizes[f] = sum(1 for _ in handle)

longest = collections.defaultdict(lambda: (0, "", 0, ""))
largest = collections.defaultdict(lambda: (0, ""))
for fn in functions:
    module = fn[1].split("/")[0]
    longest[module] = max(longest[module], fn)
for f, n in sizes.items():
    module = f.split("/")[0]
    largest[module] = max(largest[module], (n, f))
print(f"{'module':9} {'longest function':58} {'lines':>5}   {'largest file':30} {'lines':>5}")
for module in sorted(set(longest) | set(largest)):
    n, path, line, name = longest[module]
    size, file = largest[module]
    print(f"{module:9} {f'{name} ({path}:{line})':58} {n:5}   {file:30} {size:5}")
if args.over:
    print(f"\nfunctions of more than {args.over} lines:")
    for n, path, line, name in sorted(functions, reverse=True):
        if n > args.over:
            print(f"  {n:5}  {path}:{line}  {name}")
    print(f"files of more than {MAX_FILE} lines:")
    for f, n in sorted(sizes.items(), key=lambda kv: -kv[1]):
        if n > MAX_FILE:
            print(f"  {n:5}  {f}")
if args.check:
    over = [fn for fn in functions if fn[0] > MAX_FUNCTION]
    big = [f for f, n in sizes.items() if n > MAX_FILE]
    for n, path, line, name in over:
        print(f"function_lengths: {path}:{line}: {name} has {n} lines (at most {MAX_FUNCTION})",
              file=sys.stderr)
    for f in big:
        print(f"function_lengths: {f} has {sizes[f]} lines (at most {MAX_FILE})", file=sys.stderr)
    sys.exit(1 if over or big else 0)
