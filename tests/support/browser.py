"""Headless Chromium (Debian's package) driven by Playwright's Python package.

Without Chromium (or Playwright) a browser test is skipped with the reason shown in pytest's
summary, so the README's test command passes on a fresh machine. Under CI (``CI`` set to
``true``/``1``/``yes``; ``.ci/run`` installs Chromium) a missing browser fails the test loudly.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, NoReturn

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


#: a guard against a hung page, not a speed claim: software WebGL on a loaded 2-core machine
#: takes most of a minute to open the viewer's 4 MB page
PAGE_TIMEOUT_MS = 240_000
INSTALL_HINT = "apt-get install chromium; .ci/run installs it"


def under_ci() -> bool:
    """True when the environment says this is a CI run (``CI=true``, ``1`` or ``yes``)."""
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def _missing(what: str) -> NoReturn:
    """Fail under CI, skip (with the reason in pytest's summary) everywhere else."""
    if under_ci():
        pytest.fail(f"CI=true but {what}: browser tests must run under CI ({INSTALL_HINT})")
    pytest.skip(f"browser test skipped: {what} ({INSTALL_HINT}; with CI=true this fails)")


def chromium_path() -> str:
    """Path of Debian's Chromium; skips the test (fails it under CI) when it is absent."""
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        _missing("Debian's chromium is not installed")
    return path


@contextmanager
def browser_page() -> Iterator[tuple[Any, list[tuple[str, str]]]]:
    """A fresh page and the list its console errors and page errors are appended to."""
    if importlib.util.find_spec("playwright") is None:
        _missing("the playwright package is not installed (pip install -e '.[test]')")
    path = chromium_path()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=path, args=ARGS)
        try:
            page = b.new_page(viewport={"width": 1280, "height": 800})
            page.set_default_timeout(PAGE_TIMEOUT_MS)
            page.set_default_navigation_timeout(PAGE_TIMEOUT_MS)
            problems: list[tuple[str, str]] = []
            page.on("console", lambda m: problems.append((m.type, m.text)) if m.type == "error" else None)
            page.on("pageerror", lambda e: problems.append(("pageerror", str(e))))
            yield page, problems
        finally:
            b.close()
