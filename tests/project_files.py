#!/usr/bin/python3
"""The project's licence, citation file and changelog: there, consistent with each other and
with the version CMakeLists.txt builds (< 1 s)."""
import re
import sys
from pathlib import Path

root = Path(sys.argv[1])
errors = []
version = re.search(r"project\(dunes VERSION ([0-9.]+)", (root / "CMakeLists.txt").read_text())[1]
licence = (root / "LICENSE").read_text() if (root / "LICENSE").exists() else ""
if not licence.startswith("BSD 3-Clause License") or "Neither the name of" not in licence:
    errors.append("LICENSE: not the BSD 3-Clause licence")
cff = (root / "CITATION.cff").read_text() if (root / "CITATION.cff").exists() else ""
for field, want in (("cff-version", None), ("title", None), ("license", "BSD-3-Clause"),
                    ("version", f'"{version}"')):
    found = re.search(rf"^{field}: (.+)$", cff, re.M)
    if not found or (want and found[1].strip() != want):
        errors.append(f"CITATION.cff: {field} is {found[1] if found else 'missing'}"
                      + (f", expected {want}" if want else ""))
changelog = (root / "CHANGELOG.md").read_text() if (root / "CHANGELOG.md").exists() else ""
if f"\n## {version}\n" not in changelog:
    errors.append(f"CHANGELOG.md: no section for version {version}")
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
