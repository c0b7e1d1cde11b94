"""llm_client: a ROS service from query u_t to plan JSON over an OpenAI-compatible API."""
from __future__ import annotations

import argparse
import json
import os
import stat
import sys
import threading
from typing import Dict, List, Optional

import jsonschema
import rospy
from adm.srv import RequestPlan, RequestPlanRequest, RequestPlanResponse
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from adm_llm import wire
from adm_llm.client import ClientConfig, PlanClient, PlanResult
from adm_llm.wire import Usage, load_system_prompt

BACKEND_APIS = {"openai_responses": "responses", "openai_chat": "chat"}


def read_api_key(path: str) -> Optional[str]:
    """The key from `path` (a regular file that only its owner may read), else from
    OPENAI_API_KEY. Raises ValueError for a file that others could read."""
    if not path:
        return os.environ.get("OPENAI_API_KEY")
    info = os.stat(path)
    if not stat.S_ISREG(info.st_mode):
        raise ValueError(f"~api_key_file {path} is not a regular file")
    if info.st_mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise ValueError(f"~api_key_file {path} is readable by others: chmod 600 it")
    with open(path, encoding="utf-8") as f:
        return f.read().strip() or None


def missing_key_warning(planner_backend: str, base_url: str, api_key: Optional[str]) -> str:
    """What to tell a user whose chosen backend will be refused for want of a key, or "" when
    the key is there, the server needs none (a local one), or the planner calls no LLM."""
    if planner_backend not in BACKEND_APIS or api_key or "api.openai.com" not in base_url:
        return ""
    return (f"backend {planner_backend} needs an API key for {base_url}: set OPENAI_API_KEY, "
            "or pass api_key_file:=PATH (a file of mode 0600; roslaunch logs the environment)")


class LlmClientNode:
    def __init__(self) -> None:
        schema_path = rospy.get_param("~plan_schema")
        with open(schema_path, encoding="utf-8") as f:
            self.schema = json.load(f)
        self.system_prompt = load_system_prompt(rospy.get_param("~system_prompt"))
        self.base = ClientConfig(
            dialect=rospy.get_param("~dialect", ClientConfig.dialect),
            base_url=rospy.get_param("~base_url", ClientConfig.base_url),
            model=rospy.get_param("~model", ClientConfig.model),
            timeout=float(rospy.get_param("~timeout", ClientConfig.timeout)),
            max_retries=int(rospy.get_param("~max_retries", ClientConfig.max_retries)),
            backoff_base=float(rospy.get_param("~backoff_base", ClientConfig.backoff_base)),
            backoff_max=float(rospy.get_param("~backoff_max", ClientConfig.backoff_max)),
            max_output_tokens=int(rospy.get_param("~max_output_tokens",
                                                  ClientConfig.max_output_tokens)),
            max_retry_after=float(rospy.get_param("~max_retry_after",
                                                  ClientConfig.max_retry_after)),
            deadline=float(rospy.get_param("~deadline", ClientConfig.deadline)),
            max_response_bytes=int(rospy.get_param("~max_response_bytes",
                                                   ClientConfig.max_response_bytes)),
        )
        # Never from the parameter server, which anyone on the ROS master can read. A key file
        # (mode 0600) keeps it out of every log; roslaunch writes the environment of each
        # process it starts into its own log, so OPENAI_API_KEY set for roslaunch lands there.
        self.api_key = read_api_key(rospy.get_param("~api_key_file", ""))
        if rospy.has_param("~max_reasks"):
            rospy.logwarn("~max_reasks is ignored: the planner's max_reasks is the one re-ask "
                          "budget (one request to llm_client is one ask)")
        wire.dialects_to_try("chat", self.base.dialect)  # refuse an unknown dialect at start
        if rospy.has_param("~api_key"):
            rospy.logwarn("~api_key is ignored: use ~api_key_file or OPENAI_API_KEY")
        warning = missing_key_warning(rospy.get_param("~planner_backend", "openai_responses"),
                                      self.base.base_url, self.api_key)
        if warning:
            rospy.logwarn(warning)
        self.lock = threading.Lock()
        self.clients: Dict[str, PlanClient] = {}  # per backend: each remembers its dialect
        self.usage = Usage()
        self.calls = 0
        self.failed_calls = 0
        self.posts = 0
        self.retries = 0
        self.failures: Dict[str, int] = {}
        self.latency_total = 0.0
        self.diagnostics = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=1)
        self.service = rospy.Service("~request_plan", RequestPlan, self.on_request)
        rospy.Timer(rospy.Duration(1.0), self.publish_diagnostics)
        rospy.loginfo("llm_client ready: %s, model %s, dialect %s", self.base.base_url,
                      self.base.model, self.base.dialect)

    def client_for(self, backend: str) -> PlanClient:
        api = BACKEND_APIS.get(backend or "openai_responses")
        if api is None:
            raise ValueError(f"unknown backend {backend!r} (openai_responses or openai_chat)")
        with self.lock:
            client = self.clients.get(api)
            if client is None:
                config = ClientConfig(**{**self.base.__dict__, "api": api})
                client = PlanClient(config, self.schema, self.system_prompt, self.api_key,
                                    log=rospy.loginfo)
                self.clients[api] = client
            return client

    def on_request(self, request: RequestPlanRequest) -> RequestPlanResponse:
        response = RequestPlanResponse()
        try:
            client = self.client_for(request.backend)
        except ValueError as error:
            response.success = False
            response.errors = [str(error)]
            return response
        schema = None
        if request.schema_json:
            try:
                schema = json.loads(request.schema_json)
                jsonschema.Draft7Validator.check_schema(schema)
            except (ValueError, jsonschema.SchemaError) as error:
                with self.lock:
                    self.calls += 1
                    self.failed_calls += 1
                    self.failures["invalid_schema"] = self.failures.get("invalid_schema", 0) + 1
                response.success = False
                response.failure = "invalid_request"
                response.errors = [f"invalid_schema: the request's schema_json is not a JSON "
                                   f"Schema ({str(error).splitlines()[0][:200]})"]
                return response
        try:
            result = client.request_plan(request.query_json, list(request.feedback), schema)
        except Exception as error:  # noqa: BLE001 - request_plan does not raise; belt and braces
            result = PlanResult(success=False, errors=[f"internal: {type(error).__name__}"],
                                failure="internal")
        with self.lock:
            self.calls += 1
            self.failed_calls += 0 if result.success else 1
            self.posts += result.posts
            self.retries += result.retries
            self.usage.add(result.usage)
            self.latency_total += result.latency
            for error in result.errors:
                kind = error.split(":", 1)[0]
                self.failures[kind] = self.failures.get(kind, 0) + 1
        if not result.success:
            # The planner warns for the fallback it takes; this says what the server did.
            rospy.logwarn_throttle(10.0, "llm_client: no plan (%s) after %d posts: %s",
                                   result.failure, result.posts, "; ".join(result.errors))
        response.success = result.success
        response.plan_json = result.plan_json
        response.errors = result.errors
        response.failure = result.failure
        response.posts = result.posts
        response.retries = result.retries
        response.api = result.api
        response.dialect = result.dialect
        response.input_tokens = result.usage.input_tokens
        response.output_tokens = result.usage.output_tokens
        response.total_tokens = result.usage.total_tokens
        response.latency = result.latency
        return response

    def publish_diagnostics(self, _event: rospy.timer.TimerEvent) -> None:
        with self.lock:
            status = DiagnosticStatus(name="llm_client: usage", hardware_id="adm_llm",
                                      level=DiagnosticStatus.OK,
                                      message=f"{self.calls} asks, {self.failed_calls} without a plan")
            values: List[KeyValue] = [
                KeyValue("asks", str(self.calls)),
                KeyValue("asks without a plan", str(self.failed_calls)),
                KeyValue("http posts", str(self.posts)),
                KeyValue("http retries", str(self.retries)),
                KeyValue("input tokens", str(self.usage.input_tokens)),
                KeyValue("output tokens", str(self.usage.output_tokens)),
                KeyValue("total tokens", str(self.usage.total_tokens)),
                KeyValue("latency total [s]", f"{self.latency_total:.3f}"),
            ]
            values += [KeyValue(f"errors/{kind}", str(n)) for kind, n in sorted(self.failures.items())]
            values += [KeyValue(f"dialect/{api}", f"{c.api} {c.dialect}")
                       for api, c in sorted(self.clients.items())]
            status.values = values
        msg = DiagnosticArray()
        msg.header.stamp = rospy.Time.now()
        msg.status = [status]
        self.diagnostics.publish(msg)


def main(argv: List[str] = sys.argv) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("llm_client")
    try:
        LlmClientNode()
    except (OSError, ValueError) as error:
        print(f"llm_client: refusing to start: {error}", file=sys.stderr)
        rospy.logfatal("llm_client: refusing to start: %s", error)
        return 1
    rospy.spin()
    return 0
