#!/usr/bin/python3
"""The API key stays out of every log and of the parameter server when it comes from a key
file, and a key file that others can read is refused. The test starts llm_client itself, so
that it can write the key file first; the loopback server records what reached it."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import unittest
import urllib.request
from pathlib import Path

import rosgraph
import rospy
import rostest
from adm.srv import RequestPlan

KEY = "sk-test-SECRET123"
SERVER = "http://127.0.0.1:18185"
PKG_DIR = Path(__file__).resolve().parents[1]


def start_llm_client(name: str, key_file: str) -> subprocess.Popen:
    env = {k: v for k, v in os.environ.items() if k != "OPENAI_API_KEY"}
    # The node's own entry point (rosrun would find the script twice: in the sources and in
    # devel space).
    args = [sys.executable, "-c", "import sys; from adm_llm.node import main; sys.exit(main())",
            f"__name:={name}", f"_api_key_file:={key_file}",
            f"_base_url:={SERVER}", f"_plan_schema:={PKG_DIR / 'config' / 'plan.schema.json'}",
            f"_system_prompt:={PKG_DIR / 'config' / 'llm_system_prompt.txt'}", "_timeout:=5.0"]
    return subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


class LlmClientKey(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_llm_client_key")
        cls.folder = tempfile.mkdtemp()

    def key_file(self, mode: int) -> str:
        path = os.path.join(self.folder, f"key_{mode:o}")
        with open(path, "w", encoding="utf-8") as f:
            f.write(KEY + "\n")
        os.chmod(path, mode)
        return path

    def test_the_key_reaches_the_server_and_no_log_or_parameter(self) -> None:
        process = start_llm_client("llm_key", self.key_file(0o600))
        try:
            rospy.wait_for_service("/llm_key/request_plan", timeout=30)
            query = json.dumps({"records": [], "robot": {"holding": None},
                                "static": {"stations": []}})
            rospy.ServiceProxy("/llm_key/request_plan", RequestPlan)(
                backend="openai_chat", query_json=query, feedback=[])
            with urllib.request.urlopen(SERVER + "/requests", timeout=5) as response:
                requests = json.load(response)["requests"]
            self.assertTrue(requests)
            self.assertTrue(requests[-1]["authorized"])  # a Bearer key reached the server
        finally:
            process.terminate()
            output, _ = process.communicate(timeout=20)
        self.assertNotIn(KEY, output)
        params = json.dumps(rosgraph.Master("/test").getParam("/"))
        self.assertNotIn(KEY, params)
        log_dir = Path(os.environ.get("ROS_LOG_DIR", Path.home() / ".ros" / "log"))
        leaks = [str(p) for p in log_dir.rglob("*.log")
                 if p.is_file() and KEY in p.read_text(errors="replace")]
        self.assertEqual(leaks, [])

    def test_a_key_file_that_others_can_read_is_refused(self) -> None:
        process = start_llm_client("llm_open_key", self.key_file(0o644))
        output, _ = process.communicate(timeout=30)
        self.assertNotEqual(process.returncode, 0)
        self.assertIn("readable by others", output)
        self.assertNotIn(KEY, output)


if __name__ == "__main__":
    rostest.rosrun("adm", "llm_client_key", LlmClientKey, sys.argv)
