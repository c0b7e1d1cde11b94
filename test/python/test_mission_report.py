"""mission_report's judgements read SkillOutcome's failure kind, never its reason text."""
from __future__ import annotations

from adm.msg import SkillOutcome

from mission_report import failure_name, is_stale_target_visit


def test_a_stale_target_visit_is_an_approach_that_found_no_container_in_view():
    assert is_stale_target_visit("approach", SkillOutcome.TARGET_NOT_IN_VIEW)
    assert is_stale_target_visit("align_base", SkillOutcome.TARGET_NOT_IN_VIEW)
    # Seen but not centred is no stale target; a grasp that saw nothing is no arrival.
    assert not is_stale_target_visit("approach", SkillOutcome.TARGET_NOT_CENTRED)
    assert not is_stale_target_visit("grasp", SkillOutcome.TARGET_NOT_IN_VIEW)
    assert not is_stale_target_visit("approach", SkillOutcome.NONE)


def test_failures_are_named_as_the_message_names_them():
    assert failure_name(SkillOutcome.LOST_IN_TRANSIT) == "LOST_IN_TRANSIT"
    assert failure_name(SkillOutcome.NONE) == "NONE"
    assert failure_name(99) == "failure 99"  # a kind from a newer executor
