"""Prints the pass/fail/skip counts of each JUnit XML report and their total."""

import sys
import xml.etree.ElementTree as ET


def counts(path: str) -> tuple[int, int, int]:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"{path}: no report ({e})")
        return 0, 1, 0
    suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
    tests = failed = skipped = 0
    for s in suites:
        tests += int(s.get("tests", 0))
        failed += int(s.get("failures", 0)) + int(s.get("errors", 0))
        skipped += int(s.get("skipped", 0))
    return tests - failed - skipped, failed, skipped


total = [0, 0, 0]
for path in sys.argv[1:]:
    p, f, s = counts(path)
    name = path.rsplit("/", 1)[-1].removesuffix(".xml")
    print(f"{name}: {p} passed, {f} failed, {s} skipped")
    total = [total[0] + p, total[1] + f, total[2] + s]
print(f"total: {total[0]} passed, {total[1]} failed, {total[2]} skipped")
sys.exit(1 if total[1] or total[0] == 0 else 0)
