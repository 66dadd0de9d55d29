"""A local HTTP stand-in for LLM APIs, speaking the OpenAI chat-completions protocol
(``POST /v1/chat/completions``) and the Anthropic messages protocol (``POST /v1/messages``).

Tests queue behaviours (``push``) that the next requests get, in order; with an empty queue
the server answers as a tiny rule-based "model" that reads the item list from the prompt and
returns heavy-on-fragile and frozen/cleaner no-contact pairs. Every request is recorded.

Run standalone for manual end-to-end checks: ``python -m tests.support.llm_server 8765``.
"""

from __future__ import annotations

import json
import re
import sys
import threading
import time
from collections import deque
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


class _Server(ThreadingHTTPServer):
    """A client that gives up on a slow answer (the timeout tests) hangs up mid-reply: that
    is expected, not an error to print from the server thread."""

    daemon_threads = True

    def handle_error(self, request: Any, client_address: Any) -> None:
        if isinstance(sys.exc_info()[1], ConnectionError):
            return
        super().handle_error(request, client_address)


FRAGILE = (
    "egg",
    "bread",
    "chip",
    "crisp",
    "berr",
    "banana",
    "tomato",
    "peach",
    "pear",
    "plum",
    "mug",
    "glass",
    "cake",
    "croissant",
    "cracker",
    "grape",
)
FROZEN = ("frozen", "ice", "pizza")
CHEMICAL = ("bleach", "detergent", "cleaner", "soap")


def _items_in(text: str) -> list[dict[str, Any]]:
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("{") and '"id"' in line:
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                pass
    return out


def rule_model(prompt: str) -> dict[str, Any]:
    """The stand-in's own answer: heavy (>= 0.4 kg) items must not rest on fragile ones."""
    items = _items_in(prompt)
    if "labelled regions are" in prompt:
        nums = [
            int(n) for n in re.findall(r"\d+", prompt.split("labelled regions are", 1)[1].split(".", 1)[0])
        ]
        return {
            "items": [
                {"number": n, "name": f"item {n}", "dims": [0.1, 0.08, 0.05], "mass": 0.3, "confidence": 0.5}
                for n in nums
            ]
        }
    name = {it["id"]: str(it.get("name", "")).lower() for it in items}
    fragile = [i for i in name if any(w in name[i] for w in FRAGILE)]
    heavy = [it["id"] for it in items if (it.get("mass") or 0) >= 0.4 and it["id"] not in fragile]
    stacks = [
        {"bottom": f, "top": h, "reason": "heavy item on a fragile one"}
        for f in fragile
        for h in heavy
        if f != h
    ]
    contacts = []
    for a in name:
        for b in name:
            if a < b:
                fa = any(w in name[a] for w in FROZEN) or any(w in name[b] for w in FROZEN)
                ca = any(w in name[a] for w in CHEMICAL) != any(w in name[b] for w in CHEMICAL)
                if fa and (a in fragile or b in fragile) or ca:
                    contacts.append({"a": a, "b": b, "reason": "keep apart"})
    return {"no_stack_on": stacks, "no_contact": contacts, "unstable_stacking": []}


class StandIn:
    """The server; ``url`` is its root (``http://127.0.0.1:<port>``)."""

    def __init__(self, port: int = 0):
        self.script: deque[dict[str, Any]] = deque()
        self.requests: list[dict[str, Any]] = []
        self.lock = threading.Lock()
        srv = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a: Any) -> None:
                pass

            def do_POST(self) -> None:
                n = int(self.headers.get("content-length", 0))
                body = json.loads(self.rfile.read(n) or b"{}")
                with srv.lock:
                    srv.requests.append(
                        {
                            "path": self.path,
                            "body": body,
                            "headers": {k.lower(): v for k, v in self.headers.items()},
                        }
                    )
                    beh = srv.script.popleft() if srv.script else {}
                srv._respond(self, body, beh)

        self.httpd = _Server(("127.0.0.1", port), Handler)
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}"

    def start(self) -> StandIn:
        self.thread.start()
        return self

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()

    def push(self, *behaviours: dict[str, Any]) -> None:
        """Queue behaviours: {"json": obj} | {"text": raw} | {"text": raw, "finish": "length"}
        | {"refusal": msg} | {"status": code, "headers": {...}} | {"sleep": s, ...}."""
        with self.lock:
            self.script.extend(behaviours)

    def _respond(self, h: BaseHTTPRequestHandler, body: dict[str, Any], beh: dict[str, Any]) -> None:
        if "sleep" in beh:
            time.sleep(beh["sleep"])
        if "status" in beh:
            payload = json.dumps(
                {"error": {"message": beh.get("message", "stand-in error"), "type": "error"}}
            ).encode()
            h.send_response(beh["status"])
            for k, v in beh.get("headers", {}).items():
                h.send_header(k, v)
            h.send_header("content-type", "application/json")
            h.send_header("content-length", str(len(payload)))
            h.end_headers()
            h.wfile.write(payload)
            return
        anthropic = h.path.endswith("/messages")
        prompt = _prompt_text(body, anthropic)
        obj = (
            beh.get("json")
            if "json" in beh
            else (None if "text" in beh or "refusal" in beh else rule_model(prompt))
        )
        text = beh.get("text", json.dumps(obj) if obj is not None else "")
        finish = beh.get("finish", "stop")
        usage_in, usage_out = len(prompt) // 4, len(text) // 4
        if anthropic:
            if "refusal" in beh:
                content = [{"type": "text", "text": beh["refusal"]}]
                stop = "refusal"
            elif obj is not None and body.get("tools") and finish == "stop":
                content = [
                    {"type": "tool_use", "id": "toolu_1", "name": body["tools"][0]["name"], "input": obj}
                ]
                stop = "tool_use"
            else:
                content = [{"type": "text", "text": text}]
                stop = "max_tokens" if finish == "length" else "end_turn"
            out = {
                "id": "msg_1",
                "type": "message",
                "role": "assistant",
                "model": body.get("model"),
                "content": content,
                "stop_reason": stop,
                "stop_sequence": None,
                "usage": {"input_tokens": usage_in, "output_tokens": usage_out},
            }
        else:
            msg: dict[str, Any] = {"role": "assistant", "content": text, "refusal": None}
            if "refusal" in beh:
                msg = {"role": "assistant", "content": None, "refusal": beh["refusal"]}
            out = {
                "id": "chatcmpl-1",
                "object": "chat.completion",
                "created": 0,
                "model": body.get("model"),
                "choices": [{"index": 0, "message": msg, "finish_reason": finish, "logprobs": None}],
                "usage": {
                    "prompt_tokens": usage_in,
                    "completion_tokens": usage_out,
                    "total_tokens": usage_in + usage_out,
                },
            }
        payload = json.dumps(out).encode()
        h.send_response(200)
        h.send_header("content-type", "application/json")
        h.send_header("content-length", str(len(payload)))
        h.end_headers()
        h.wfile.write(payload)


def _prompt_text(body: dict[str, Any], anthropic: bool) -> str:
    parts = []
    for m in body.get("messages", []):
        c = m.get("content")
        if isinstance(c, str):
            parts.append(c)
        elif isinstance(c, list):
            parts += [p.get("text", "") for p in c if p.get("type") == "text"]
    return "\n".join(parts)


if __name__ == "__main__":
    s = StandIn(int(sys.argv[1]) if len(sys.argv) > 1 else 8765).start()
    print(f"LLM stand-in at {s.url}  (OpenAI base_url {s.url}/v1, Anthropic base_url {s.url})", flush=True)
    try:
        s.thread.join()
    except KeyboardInterrupt:
        s.stop()
