#!/usr/bin/python3
"""Sums JUnit XML results under a folder and prints the closing line 'N passed, N failed'.

Exit code 1 when anything failed or errored, or when no test ran at all."""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main(root: str) -> int:
    passed = failed = skipped = 0
    failures = []
    for xml in sorted(Path(root).rglob("*.xml")):
        try:
            tree = ET.parse(xml)
        except ET.ParseError as e:
            failed += 1
            failures.append(f"{xml}: unreadable result file ({e})")
            continue
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failures.append(f"{xml.name}: {name}")
            elif case.find("skipped") is not None:
                skipped += 1
            else:
                passed += 1
    for f in failures:
        print(f"FAILED: {f}")
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
