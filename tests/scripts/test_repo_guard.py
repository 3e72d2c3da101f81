#!/usr/bin/env python3
"""The repository describes the software, not how it was made, and stands on its own.

Fails when a tracked file (README, docs, configs, scripts, checkpoints, code) holds a work-log label
("stop 12", "issue 4") or refers to a path outside the repository (a "../" that climbs above the
root, or an absolute path into a developer's machine).

  test_repo_guard.py REPO_ROOT
"""
import os
import re
import subprocess
import sys

LABEL = re.compile(r"\b(stops?|issues?)[\s-]+#?\d+", re.IGNORECASE)
CLIMB = re.compile(r"(?<![\w/.])((?:\.\./)+)[\w.-]+")
ABSOLUTE = re.compile(r"(?<![\w.])/(?:work|home|root|Users)/[\w.-]+")
TEXT = re.compile(r"\.(md|ya?ml|sh|py|h|hpp|cpp|txt|cmake|json|supp)$|(^|/)(Makefile|CMakeLists\.txt|run)$")
SKIP = ("tests/fuzz/corpus/", "LICENSE")


def tracked(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-co", "--exclude-standard"], capture_output=True, text=True, check=True).stdout
        return out.split()
    except (OSError, subprocess.CalledProcessError):  # a source tree without .git
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith((".", "build", "runs", "datasets"))]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
        return files


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    problems = []
    for f in tracked(root):
        if f.startswith(SKIP) or not TEXT.search(f) or f == "tests/scripts/test_repo_guard.py":
            continue
        path = os.path.join(root, f)
        if not os.path.isfile(path):
            continue
        with open(path, errors="replace") as fh:
            for n, line in enumerate(fh, 1):
                for m in LABEL.finditer(line):
                    problems.append(f"{f}:{n}: work-log label '{m.group(0)}'")
                for m in CLIMB.finditer(line):
                    # Paths in the docs are written from the root, in scripts often from the file's folder.
                    from_file = os.path.normpath(os.path.join(os.path.dirname(path), m.group(0)))
                    from_root = os.path.normpath(os.path.join(root, m.group(0)))
                    inside = lambda t: (t + os.sep).startswith(root + os.sep)
                    if not inside(from_file) or (not inside(from_root) and not os.path.exists(from_file)):
                        problems.append(f"{f}:{n}: path outside the repository '{m.group(0)}'")
                for m in ABSOLUTE.finditer(line):
                    problems.append(f"{f}:{n}: absolute path of a developer's machine '{m.group(0)}'")
    for p in problems:
        print(p, file=sys.stderr)
    print(f"{len(problems)} problem(s)")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
