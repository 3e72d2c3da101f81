#!/usr/bin/env python3
"""docs/configs.md's key table, made by `cdas config --describe --markdown`, and its check.

  config_docs.py CDAS_BIN           check that docs/configs.md holds what the binary describes
  config_docs.py CDAS_BIN --write   rewrite the table in docs/configs.md
"""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "configs.md")
BEGIN, END = "<!-- key table: scripts/config_docs.py build/bin/cdas --write -->", "<!-- end of key table -->"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    table = subprocess.run([sys.argv[1], "config", "--describe", "--markdown"], capture_output=True, text=True, check=True).stdout
    doc = open(DOC).read()
    if BEGIN not in doc or END not in doc:
        sys.exit(f"{DOC}: the markers of the key table are missing ({BEGIN} ... {END})")
    new = doc[:doc.index(BEGIN) + len(BEGIN)] + "\n" + table + doc[doc.index(END):]
    if "--write" in sys.argv[2:]:
        open(DOC, "w").write(new)
        print(f"{DOC}: {table.count(chr(10)) - 2} keys")
        return
    if new != doc:
        sys.exit(f"{DOC}: the key table is stale; run scripts/config_docs.py build/bin/cdas --write")


if __name__ == "__main__":
    main()
