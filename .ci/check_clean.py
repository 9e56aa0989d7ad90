#!/usr/bin/env python3
"""After `make reproduce` on a clean clone: the working tree must be unchanged unless a result changed.

Prints `git status --porcelain` and, for every changed notebook, whether its change is only metadata
that bitlab.runs.execution.strip_volatile should have removed (a bug) or a real output change (a finding).
Exit status 0 when the tree is clean, 1 otherwise.
"""
import json
import subprocess
import sys
from pathlib import Path

root = Path(__file__).resolve().parent.parent
status = subprocess.run(["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True).stdout
if not status.strip():
    print("check-clean: the working tree is clean after the reproduce")
    sys.exit(0)
sys.path.insert(0, str(root))
from bitlab.runs.execution import strip_volatile  # noqa: E402

for line in status.splitlines():
    path = line[3:]
    note = ""
    if path.endswith(".ipynb") and line[:2].strip() == "M":
        old = json.loads(subprocess.run(["git", "show", f"HEAD:{path}"], cwd=root, capture_output=True,
                                        text=True).stdout)
        new = json.loads((root / path).read_text())
        same = [c.get("outputs") for c in strip_volatile(old)["cells"]] == \
               [c.get("outputs") for c in strip_volatile(new)["cells"]]
        note = " (outputs equal: only metadata changed)" if same else " (outputs changed)"
    print(f"check-clean: {line}{note}")
sys.exit(1)
