"""Prints the pass/fail/skip counts of each JUnit XML report and their total, and each skipped test
with the reason its report gives (the tests also print why they skip as they start). Vitest's
report gives no skip message, so a test skipped by tests/support/skips.ts carries its reason in
its name, or in a parent suite's name (the testcase's name joins them with ' > '), as
'NAME (skipped: REASON)'; the reason is taken from there, the innermost where there are several."""

import sys
import xml.etree.ElementTree as ET

MARK = "(skipped: "


def reason_in_name(name: str) -> str:
    """The REASON of the last '(skipped: REASON)' in `name`, up to its matching parenthesis, or ''."""
    start = name.rfind(MARK)
    if start < 0:
        return ""
    depth = 1
    for i in range(start + len(MARK), len(name)):
        depth += {"(": 1, ")": -1}.get(name[i], 0)
        if depth == 0:
            return name[start + len(MARK) : i].strip()
    return name[start + len(MARK) :].strip()  # unbalanced: the rest of the name


def skips(root: ET.Element) -> list[str]:
    out = []
    for case in root.iter("testcase"):
        skipped = case.find("skipped")
        if skipped is not None:
            reason = (
                (skipped.get("message") or skipped.text or "").strip()
                or reason_in_name(case.get("name", ""))
                or "no reason in the report"
            )
            out.append(f"  skipped: {case.get('classname', '')} > {case.get('name', '')}: {reason}")
    return out


def counts(path: str) -> tuple[int, int, int]:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"{path}: no report ({e})")
        return 0, 1, 0
    for line in skips(root):
        print(line)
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
