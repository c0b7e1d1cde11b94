#!/usr/bin/python3
"""Sum JUnit XML results (gtest, rostest/rosunit, pytest, checks) into one line.

    test_summary.py RESULTS_DIR [--expect LIST]
        prints each failed case with the last lines of its failure message (CI shows only
        the tail of its output, so the reason must stand next to the name), then
        "N passed, N failed" (", N skipped" if any);
        exits 1 when a case failed or none ran. LIST names, one a line, the result files
        that must exist (the build writes it: adm_expected_results.txt); each missing one
        counts as a failed suite, with its name.
    test_summary.py --write-check NAME STATUS OUTPUT FILE
        writes a one-case JUnit file for a check such as catkin_lint.
"""
from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence
from xml.sax.saxutils import escape


@dataclass
class Summary:
    passed: int = 0
    failed: int = 0
    skipped: int = 0
    failures: List[str] = field(default_factory=list)

    def line(self) -> str:
        text = f"{self.passed} passed, {self.failed} failed"
        return text + (f", {self.skipped} skipped" if self.skipped else "")


def failure_reason(element: ET.Element, width: int = 300) -> str:
    """A failure's message attribute, the first line of its text (rosunit puts the
    assertion's message there) and the text's last two lines (a traceback's assertion), each
    cut to `width`, without repeats."""
    text = [line.strip() for line in (element.text or "").splitlines() if line.strip()]
    message = (element.get("message") or "").strip().splitlines()[:1]
    lines: List[str] = []
    for line in message + text[:1] + text[-2:]:
        if line[:width] not in lines:
            lines.append(line[:width])
    return "\n".join(f"    {line}" for line in lines)


def summarize_file(path: Path, summary: Summary) -> None:
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        summary.failed += 1
        summary.failures.append(f"{path.name}: unreadable result file ({error})")
        return
    cases = list(root.iter("testcase"))
    if not cases and root.get("errors", "0") not in ("0", ""):
        summary.failed += 1  # a runner that died before reporting any case
        summary.failures.append(f"{path.name}: {root.get('errors')} errors, no test cases")
    for case in cases:
        name = f"{case.get('classname', '')}.{case.get('name', '')}".strip(".")
        problem = case.find("failure")
        if problem is None:
            problem = case.find("error")
        if problem is not None:
            summary.failed += 1
            reason = failure_reason(problem)
            summary.failures.append(f"{path.name}: {name}" + (f"\n{reason}" if reason else ""))
        elif case.find("skipped") is not None:
            summary.skipped += 1
        else:
            summary.passed += 1


def summarize(directory: Path, expected: Sequence[str] = ()) -> Summary:
    summary = Summary()
    paths = sorted(directory.rglob("*.xml"))
    for path in paths:
        summarize_file(path, summary)
    present = {path.name for path in paths}
    for name in expected:
        if name not in present:
            summary.failed += 1
            summary.failures.append(f"{name}: no result file (the suite did not build, "
                                    "crashed or never reported)")
    return summary


def read_expected(path: Path) -> List[str]:
    return [line.strip() for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]


def write_check(name: str, status: int, output: str, path: Path) -> None:
    body = "" if status == 0 else (
        f'<failure message="exit status {status}">{escape(output[-20000:])}</failure>')
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f'<?xml version="1.0" encoding="utf-8"?>\n'
                    f'<testsuite name="checks" tests="1" failures="{int(status != 0)}">'
                    f'<testcase classname="checks" name="{escape(name)}">{body}</testcase>'
                    f'</testsuite>\n', encoding="utf-8")


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write-check", nargs=4, metavar=("NAME", "STATUS", "OUTPUT", "FILE"))
    parser.add_argument("results", nargs="?", type=Path)
    parser.add_argument("--expect", type=Path, help="file listing the result files that must exist")
    args = parser.parse_args(argv)
    if args.write_check:
        name, status, output, path = args.write_check
        write_check(name, int(status), output, Path(path))
        return 0
    if args.results is None:
        parser.error("RESULTS_DIR is required")
    expected = read_expected(args.expect) if args.expect else []
    summary = summarize(args.results, expected)
    for failure in summary.failures:
        print(f"FAILED {failure}")
    print(summary.line())
    return 1 if summary.failed or summary.passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
