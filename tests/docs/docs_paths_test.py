#!/usr/bin/env python3
"""Every file or folder the docs name exists (issue 13: docs true to the code).

Reads README.md and every docs/**/*.md, takes each `code span` and each
markdown link target that reads as a path in this repository (it starts with
one of the tree's top-level folders, is `granflow/<header>` (a public header
in core/include), or is a link relative to the doc) and checks that it is
there. Paths that a build or a run makes (build/, runs/, build-fuzz/ ...) and
templates (<name>, NNNNNN, *, ...) are not checked. Prints DOC:LINE: PATH for
each one missing and exits 1.

  python3 tests/docs/docs_paths_test.py [ROOT]
"""
import glob
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
TOP = ("core/", "plugins/", "scenarios/", "tests/", "docs/", "tools/", "bench/", "apps/", "examples/", "cmake/",
       ".ci/")
ROOT_FILES = ("CMakeLists.txt", "README.md", ".clang-format", ".clang-tidy", ".gitignore")
MADE = ("build", "runs/", "build-fuzz", "build-check", "build-sanitize")  # made by builds and runs
TEMPLATE = re.compile(r"[<>*{}$]|\.\.\.|NNN|\bN\b|\s|(^|/)[A-Z_]{3,}(/|\.|$)")  # (also TARGET, FILE: placeholders)

code_span = re.compile(r"`([^`\n]+)`")
link = re.compile(r"\]\(([^)\s]+)\)")


def candidates(line):
  for m in code_span.finditer(line):
    yield m.group(1), False
  for m in link.finditer(line):
    yield m.group(1), True


def normalise(text):
  text = text.strip().strip("'\"")
  text = re.sub(r"#.*$", "", text)  # an anchor
  text = re.sub(r":\d+(-\d+)?$", "", text)  # FILE:LINE
  text = re.sub(r"\(\)$", "", text)
  return text.rstrip(".,;:")


checked = 0


def missing_paths(doc):
  global checked
  rel_doc = os.path.relpath(doc, ROOT)
  found = []
  with open(doc, encoding="utf-8") as f:
    in_fence = False
    for number, line in enumerate(f, 1):
      if line.lstrip().startswith("```"):
        in_fence = not in_fence
        continue
      if in_fence:
        continue
      for raw, is_link in candidates(line):
        path = normalise(raw.split(" ")[0] if not is_link else raw)
        if not path or "://" in path or path.startswith("mailto:"):
          continue
        if path.startswith("../shared") or path.startswith(MADE):
          continue
        if path.startswith("granflow/") and path.endswith((".hpp", ".h")):
          target = os.path.join(ROOT, "core", "include", path)
        elif path.startswith(TOP) or path in ROOT_FILES:
          target = os.path.join(ROOT, path)
        elif is_link and not path.startswith(("#", "/")):
          target = os.path.normpath(os.path.join(os.path.dirname(doc), path))
        else:
          continue
        if TEMPLATE.search(path):
          continue
        checked += 1
        if not os.path.exists(target):
          found.append(f"{rel_doc}:{number}: {path}")
  return found


def main():
  docs = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "**", "*.md"), recursive=True))
  missing = [m for d in docs for m in missing_paths(d)]
  for m in missing:
    print(m)
  print(f"docs_paths: {len(docs)} docs read, {checked} paths checked, {len(missing)} missing")
  # (a reader that finds no path at all has stopped reading them)
  return 1 if missing or checked < 50 else 0


if __name__ == "__main__":
  sys.exit(main())
