"""A loopback OpenAI-compatible server for tests: both wire formats, real JSON shapes, and
every failure the client must survive. It plans like the policy from the query it receives.

Behaviours (one per request, taken from a script, then `default`):
  valid, rate_limited (429 + Retry-After), server_error (500), stall (answers after the
  client's timeout), malformed (plan text is not JSON), schema_invalid, refusal,
  incomplete, hallucinated (names an entity memory does not hold), grasp_while_holding,
  onto_obstacle (first drives to --obstacle-pose, where the test put an obstacle).

Profiles (what the server accepts, beside the behaviour):
  openai            both APIs, every structured-output dialect (OpenAI, vLLM).
  llama_cpp_python  llama-cpp-python's server (0.3.36, observed on the real one): no
                    /v1/responses (404 {"detail": "Not Found"}); a response_format type other
                    than text or json_object is HTTP 500 with its pydantic validation error.

Control: POST /control {"script": [...], "default": "valid", "retry_after": "1",
"profile": "openai"}; GET /requests returns what was received (the Authorization header as a
boolean only).
"""
from __future__ import annotations

import argparse
import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, Dict, List, Optional, Tuple

PROFILES = ("openai", "llama_cpp_python")
BEHAVIOURS = ("valid", "rate_limited", "server_error", "stall", "malformed", "schema_invalid",
              "refusal", "incomplete", "hallucinated", "grasp_while_holding", "onto_obstacle")


def step(skill: str, entity: Optional[int] = None, station: Optional[str] = None) -> Dict[str, Any]:
    return {"skill": skill, "entity_id": entity, "station_id": station, "pose": None}


def station_for(query: Dict[str, Any], cls: str) -> Optional[str]:
    for station in query.get("static", {}).get("stations", []):
        if cls in station.get("accepts", []):
            return station["id"]
    return None


PILOT_SKILLS = {"navigate_to_container", "align_base", "extend_arm", "grasp", "retract_arm",
                "navigate_to_bin", "place_inside_bin"}


def pilot_plan(query: Dict[str, Any]) -> Dict[str, Any]:
    """The paper's pilot answer, in its shape (the seed's abbreviated exchange): the ten
    actions for the first record, or the second half of them for what is held."""
    holding = query.get("robot", {}).get("holding")
    if holding:
        bin_id = station_for(query, holding.get("class", ""))
        return {"rationale": "place the held container",
                "steps": [step("navigate_to_bin", station=bin_id), step("align_base", station=bin_id),
                          step("extend_arm", station=bin_id),
                          step("place_inside_bin", station=bin_id), step("retract_arm")]}
    for record in query.get("records", []):
        bin_id = station_for(query, record["class"])
        if bin_id:
            e = record["id"]
            return {"rationale": "closest high-confidence target",
                    "steps": [step("navigate_to_container", e), step("align_base", e),
                              step("extend_arm", e), step("grasp", e), step("retract_arm"),
                              step("navigate_to_bin", station=bin_id),
                              step("align_base", station=bin_id),
                              step("extend_arm", station=bin_id),
                              step("place_inside_bin", station=bin_id), step("retract_arm")]}
    return {"rationale": "nothing to fetch", "steps": [step("retract_arm")]}


def policy_plan(query: Dict[str, Any]) -> Dict[str, Any]:
    """What a competent planner answers: deliver what is held, else fetch the first record.
    A query that exposes the live pilot's skills gets the pilot's plan."""
    skills = {s.get("name") for s in query.get("static", {}).get("skills", [])}
    if PILOT_SKILLS <= skills:
        return pilot_plan(query)
    holding = query.get("robot", {}).get("holding")
    if holding:
        station = station_for(query, holding.get("class", ""))
        return {"rationale": "deliver the held container",
                "steps": [step("navigate", station=station), step("deliver", station=station)]}
    for record in query.get("records", []):
        station = station_for(query, record["class"])
        if station:
            e = record["id"]
            return {"rationale": f"entity {e} scores best",
                    "steps": [step("navigate", e), step("approach", e), step("grasp", e),
                              step("navigate", station=station), step("deliver", station=station)]}
    return {"rationale": "nothing to fetch", "steps": [step("verify", station="none")]}


def query_of(messages: List[Dict[str, Any]]) -> Dict[str, Any]:
    for message in messages:
        if message.get("role") == "user":
            text = message["content"].split("\n\nYour previous plan", 1)[0]
            try:
                return json.loads(text)
            except ValueError:
                return {}
    return {}


class FakeLlm:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.script: List[str] = []
        self.default = "valid"
        self.retry_after = "1"
        self.stall_seconds = 3.0
        self.profile = "openai"
        self.renamed: Dict[str, str] = {}  # skill names of its plans -> the names it answers
        self.obstacle_pose = {"x": 1.0, "y": 1.0, "yaw": 0.0}  # where onto_obstacle drives
        self.requests: List[Dict[str, Any]] = []

    def next_behaviour(self) -> str:
        with self.lock:
            return self.script.pop(0) if self.script else self.default

    def plan_text(self, behaviour: str, query: Dict[str, Any]) -> str:
        plan = policy_plan(query)
        if behaviour == "malformed":
            return '{"steps": [{"skill": "navigate", '
        if behaviour == "schema_invalid":
            return json.dumps({"steps": [{"skill": "navigate"}]})
        if behaviour == "hallucinated":
            plan["steps"] = [step("navigate", 999), step("approach", 999), step("grasp", 999)]
        if behaviour == "grasp_while_holding":
            e = (query.get("records") or [{"id": 1}])[0]["id"]
            plan["steps"] = [step("navigate", e), step("approach", e), step("grasp", e),
                             step("grasp", e)]
        if behaviour == "onto_obstacle":
            plan["steps"].insert(0, dict(step("navigate"), pose=dict(self.obstacle_pose)))
        for planned in plan["steps"]:
            planned["skill"] = self.renamed.get(planned["skill"], planned["skill"])
        return json.dumps(plan)

    def profile_refusal(self, path: str,
                        body: Dict[str, Any]) -> Optional[Tuple[int, Dict[str, str], Dict[str, Any]]]:
        """What the profile's server answers to a request it cannot take, else None."""
        if self.profile != "llama_cpp_python":
            return None
        if path.endswith("/responses"):
            return 404, {}, {"detail": "Not Found"}
        kind = (body.get("response_format") or {}).get("type", "text")
        if kind in ("text", "json_object"):
            return None
        message = ("1 validation error:\n  {'type': 'literal_error', 'loc': ('body', "
                   "'response_format', 'type'), 'msg': \"Input should be 'text' or "
                   f"'json_object'\", 'input': '{kind}', 'ctx': {{'expected': \"'text' or "
                   "'json_object'\"}}\n\n  File \"llama_cpp/server/app.py\", line 376, in "
                   "create_chat_completion\n    POST /v1/chat/completions")
        return 500, {}, {"error": {"message": message, "type": "internal_server_error",
                                   "param": None, "code": None}}

    def answer(self, path: str, body: Dict[str, Any]) -> Tuple[int, Dict[str, str], Dict[str, Any]]:
        with self.lock:
            refusal = self.profile_refusal(path, body)
        if refusal is not None:
            return refusal
        behaviour = self.next_behaviour()
        api = "responses" if path.endswith("/responses") else "chat"
        messages = body.get("input") if api == "responses" else body.get("messages")
        query = query_of(messages or [])
        prompt_tokens = max(1, len(json.dumps(messages)) // 4)
        if behaviour == "rate_limited":
            return 429, {"Retry-After": self.retry_after}, {"error": {"message": "Rate limit reached",
                                                                      "type": "requests"}}
        if behaviour == "server_error":
            return 500, {}, {"error": {"message": "The server had an error", "type": "server_error"}}
        if behaviour == "stall":
            time.sleep(self.stall_seconds)
        text = self.plan_text(behaviour, query)
        output_tokens = max(1, len(text) // 4)
        if api == "responses":
            return 200, {}, self.responses_body(behaviour, body, text, prompt_tokens, output_tokens)
        return 200, {}, self.chat_body(behaviour, body, text, prompt_tokens, output_tokens)

    @staticmethod
    def responses_body(behaviour: str, request: Dict[str, Any], text: str, tin: int,
                       tout: int) -> Dict[str, Any]:
        content: List[Dict[str, Any]] = [{"type": "output_text", "text": text, "annotations": []}]
        if behaviour == "refusal":
            content = [{"type": "refusal", "refusal": "I can't help with that request."}]
        output: List[Dict[str, Any]] = [{"type": "reasoning", "id": "rs_1", "summary": []}]
        body: Dict[str, Any] = {"id": "resp_1", "object": "response", "created_at": int(time.time()),
                                "status": "completed", "model": request.get("model"),
                                "output": output,
                                "usage": {"input_tokens": tin,
                                          "input_tokens_details": {"cached_tokens": 0},
                                          "output_tokens": tout,
                                          "output_tokens_details": {"reasoning_tokens": 0},
                                          "total_tokens": tin + tout}}
        if behaviour == "incomplete":
            body["status"] = "incomplete"
            body["incomplete_details"] = {"reason": "max_output_tokens"}
        else:
            output.append({"type": "message", "id": "msg_1", "status": "completed",
                           "role": "assistant", "content": content})
        return body

    @staticmethod
    def chat_body(behaviour: str, request: Dict[str, Any], text: str, tin: int,
                  tout: int) -> Dict[str, Any]:
        message: Dict[str, Any] = {"role": "assistant", "content": text, "refusal": None}
        finish = "stop"
        if behaviour == "refusal":
            message = {"role": "assistant", "content": None,
                       "refusal": "I can't help with that request."}
        if behaviour == "incomplete":
            finish = "length"
            message["content"] = text[: len(text) // 2]
        return {"id": "chatcmpl-1", "object": "chat.completion", "created": int(time.time()),
                "model": request.get("model"),
                "choices": [{"index": 0, "message": message, "finish_reason": finish}],
                "usage": {"prompt_tokens": tin, "completion_tokens": tout,
                          "total_tokens": tin + tout}}


def make_handler(state: FakeLlm):
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, *args: Any) -> None:  # quiet
            pass

        def send(self, status: int, headers: Dict[str, str], body: Dict[str, Any]) -> None:
            data = json.dumps(body).encode()
            try:
                self.send_response(status)
                for key, value in headers.items():
                    self.send_header(key, value)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)
            except (BrokenPipeError, ConnectionResetError):
                pass  # the client timed out and went away

        def do_GET(self) -> None:
            with state.lock:
                self.send(200, {}, {"requests": state.requests})

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length", "0"))
            try:
                body = json.loads(self.rfile.read(length) or b"{}")
            except ValueError:
                self.send(400, {}, {"error": {"message": "invalid JSON body"}})
                return
            if self.path == "/control":
                with state.lock:
                    state.script = list(body.get("script", []))
                    state.default = body.get("default", "valid")
                    state.retry_after = str(body.get("retry_after", "1"))
                    state.stall_seconds = float(body.get("stall_seconds", state.stall_seconds))
                    state.profile = body.get("profile", "openai")
                    state.requests.clear()
                self.send(200, {}, {"ok": True})
                return
            if self.path not in ("/v1/responses", "/v1/chat/completions"):
                self.send(404, {}, {"error": {"message": f"unknown path {self.path}"}})
                return
            with state.lock:
                state.requests.append({"path": self.path, "body": body,
                                       "authorized": self.headers.get("Authorization", "").startswith("Bearer "),
                                       "time": time.monotonic()})
            self.send(*state.answer(self.path, body))

    return Handler


class FakeLlmServer:
    """Runs FakeLlm on 127.0.0.1 in a background thread."""

    def __init__(self, port: int = 0) -> None:
        self.state = FakeLlm()
        self.httpd = ThreadingHTTPServer(("127.0.0.1", port), make_handler(self.state))
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}"

    def start(self) -> "FakeLlmServer":
        self.thread.start()
        return self

    def script(self, behaviours: List[str], default: str = "valid", retry_after: str = "1",
               stall_seconds: float = 3.0, profile: str = "openai") -> None:
        with self.state.lock:
            self.state.profile = profile
            self.state.script = list(behaviours)
            self.state.default = default
            self.state.retry_after = retry_after
            self.state.stall_seconds = stall_seconds
            self.state.requests.clear()

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--port", type=int, default=18080)
    parser.add_argument("--script", default="", help="comma-separated behaviours")
    parser.add_argument("--default", default="valid", choices=BEHAVIOURS)
    parser.add_argument("--profile", default="openai", choices=PROFILES)
    parser.add_argument("--rename", default="",
                        help="comma-separated OLD=NEW: answer NEW where a plan names skill OLD "
                             "(for a skills file that adds its own)")
    parser.add_argument("--obstacle-pose", type=float, nargs=2, default=(1.0, 1.0),
                        metavar=("X", "Y"), help="where the onto_obstacle plan drives first")
    args, _ = parser.parse_known_args()
    server = FakeLlmServer(args.port)
    server.script([b for b in args.script.split(",") if b], args.default, profile=args.profile)
    try:
        server.state.renamed = dict(pair.split("=", 1) for pair in args.rename.split(",") if pair)
    except ValueError:
        parser.error(f"--rename {args.rename!r}: each entry is OLD=NEW")
    server.state.obstacle_pose = {"x": args.obstacle_pose[0], "y": args.obstacle_pose[1],
                                  "yaw": 0.0}
    print(f"fake LLM server on {server.base_url}", flush=True)
    try:
        server.httpd.serve_forever()
    except KeyboardInterrupt:  # roslaunch stops nodes with SIGINT
        pass
    finally:
        server.httpd.server_close()


if __name__ == "__main__":
    main()
