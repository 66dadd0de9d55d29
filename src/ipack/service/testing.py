"""Run the service on loopback in a background thread (tests, benchmarks)."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from ipack.errors import MissingDependencyError
from ipack.service.app import ServiceConfig, create_app


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextmanager
def running_server(config: ServiceConfig | None = None, port: int | None = None) -> Iterator[str]:
    """Serve ``create_app(config)`` with uvicorn; yields the base URL."""
    with serve_app(create_app(config), port) as url:
        yield url


@contextmanager
def serve_app(app: Any, port: int | None = None) -> Iterator[str]:
    """Serve any ASGI app with uvicorn on loopback in a thread; yields the base URL."""
    try:
        import uvicorn
    except ImportError:
        raise MissingDependencyError("uvicorn", "service", "serving over HTTP") from None
    port = port or free_port()
    server = uvicorn.Server(
        uvicorn.Config(
            # keep-alive well above any stall of a loaded machine: a server closing an idle
            # connection while the client reuses it is a ReadError on the client, not a test result
            app,
            host="127.0.0.1",
            port=port,
            log_level="warning",
            backlog=2048,
            timeout_keep_alive=60,
        )
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    t0 = time.monotonic()
    while not server.started:
        if time.monotonic() - t0 > 20 or not thread.is_alive():
            raise RuntimeError("the service did not start")
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10)
