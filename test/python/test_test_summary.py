"""The summary line that CI reads must count every runner's cases correctly."""
from __future__ import annotations

from pathlib import Path

import test_summary

GTEST = """<?xml version="1.0"?>
<testsuites tests="3" failures="1" errors="0"><testsuite name="Belief" tests="3">
<testcase name="a" classname="Belief"/>
<testcase name="b" classname="Belief"><failure message="x"/></testcase>
<testcase name="c" classname="Belief"><skipped/></testcase>
</testsuite></testsuites>"""

ROSTEST_CRASH = """<?xml version="1.0"?>
<testsuite errors="1" failures="0" name="rostest" tests="1"></testsuite>"""


def test_counts_passed_failed_and_skipped(tmp_path: Path) -> None:
    (tmp_path / "gtest.xml").write_text(GTEST)
    summary = test_summary.summarize(tmp_path)
    assert (summary.passed, summary.failed, summary.skipped) == (1, 1, 1)
    assert summary.line() == "1 passed, 1 failed, 1 skipped"
    assert summary.failures == ["gtest.xml: Belief.b\n    x"]


def test_a_runner_that_died_counts_as_a_failure(tmp_path: Path) -> None:
    (tmp_path / "rostest.xml").write_text(ROSTEST_CRASH)
    (tmp_path / "broken.xml").write_text("<testsuite")
    assert test_summary.summarize(tmp_path).failed == 2


def test_write_check_round_trips(tmp_path: Path) -> None:
    test_summary.write_check("lint", 0, "", tmp_path / "ok.xml")
    test_summary.write_check("format", 1, "bad <file>", tmp_path / "bad.xml")
    summary = test_summary.summarize(tmp_path)
    assert (summary.passed, summary.failed) == (1, 1)


def test_exit_status_is_non_zero_without_tests(tmp_path: Path) -> None:
    assert test_summary.main([str(tmp_path)]) == 1
    test_summary.write_check("lint", 0, "", tmp_path / "ok.xml")
    assert test_summary.main([str(tmp_path)]) == 0


def test_a_suite_that_never_wrote_its_result_counts_as_failed_by_name(tmp_path: Path) -> None:
    results = tmp_path / "results"
    results.mkdir()
    (results / "gtest-test_sim.xml").write_text(GTEST)
    expect = tmp_path / "expected.txt"
    expect.write_text("gtest-test_sim.xml\nrostest-test_planner_policy.xml\n\n")
    summary = test_summary.summarize(results, test_summary.read_expected(expect))
    assert (summary.passed, summary.failed) == (1, 2)
    assert summary.failures[-1].startswith("rostest-test_planner_policy.xml: no result file")
    assert test_summary.main([str(results), "--expect", str(expect)]) == 1


ROSUNIT_FAILURE = """<?xml version="1.0"?>
<testsuite tests="1" failures="1"><testcase classname="__main__.TwinMission" name="test_mission">
<failure type="AssertionError">False is not true : planner: state: waiting
  File "/usr/lib/python3.11/unittest/case.py", line 57, in testPartExecutor
    yield
  File "test_twin_mission.py", line 130, in test_mission
    self.assertTrue(done, f"planner: {self.status}")
</failure></testcase></testsuite>"""


def test_a_failure_is_printed_with_its_reason(tmp_path: Path) -> None:
    (tmp_path / "rosunit.xml").write_text(ROSUNIT_FAILURE)
    [failure] = test_summary.summarize(tmp_path).failures
    name, *reason = failure.splitlines()
    assert name == "rosunit.xml: __main__.TwinMission.test_mission"
    assert reason == ["    False is not true : planner: state: waiting",
                      '    File "test_twin_mission.py", line 130, in test_mission',
                      '    self.assertTrue(done, f"planner: {self.status}")']
