"""Headless Chromium (Debian's package) driven by Playwright's Python package."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest

ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
]


def chromium_path() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("Debian's chromium is not installed (apt-get install chromium); .ci/run installs it")
    return path


@contextmanager
def browser_page() -> Iterator[tuple[Any, list[tuple[str, str]]]]:
    """A fresh page and the list its console errors and page errors are appended to."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=ARGS)
        try:
            page = b.new_page(viewport={"width": 1280, "height": 800})
            problems: list[tuple[str, str]] = []
            page.on("console", lambda m: problems.append((m.type, m.text)) if m.type == "error" else None)
            page.on("pageerror", lambda e: problems.append(("pageerror", str(e))))
            yield page, problems
        finally:
            b.close()
