#!/usr/bin/env python3
"""docs/configs.md's key table, made by `cdas config --describe --markdown`, and its check.

  config_docs.py CDAS_BIN           check that docs/configs.md holds what the binary describes
  config_docs.py CDAS_BIN --write   rewrite the table in docs/configs.md
"""
import os
import subprocess
import sys

from generated_section import update

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "configs.md")
BEGIN, END = "<!-- key table: scripts/config_docs.py build/bin/cdas --write -->", "<!-- end of key table -->"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    table = subprocess.run([sys.argv[1], "config", "--describe", "--markdown"], capture_output=True, text=True, check=True).stdout
    problems = update(DOC, BEGIN, END, table, "--write" in sys.argv[2:])
    if problems:
        sys.exit(problems[0] + "; run scripts/config_docs.py build/bin/cdas --write")
    if "--write" in sys.argv[2:]:
        print(f"{DOC}: {table.count(chr(10)) - 2} keys")

if __name__ == "__main__":
    main()
