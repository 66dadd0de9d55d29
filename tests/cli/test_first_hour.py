"""A new user's first hour (issue 19): what the README promises works as written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

BROWSER_TEST = """
from tests.support.browser import browser_page

def test_needs_a_browser():
    with browser_page() as (page, problems):
        page.goto("about:blank")
"""


def _run_browser_test(tmp_path: Path, ci: str | None) -> subprocess.CompletedProcess:
    test = tmp_path / "test_browser_needed.py"
    test.write_text(BROWSER_TEST)
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    env["PATH"] = str(Path(sys.executable).parent)  # no chromium on this PATH
    env["PYTHONPATH"] = str(ROOT)
    if ci is not None:
        env["CI"] = ci
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", str(test)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=300,
    )


def test_browser_tests_skip_with_a_reason_without_chromium(tmp_path):
    r = _run_browser_test(tmp_path, ci=None)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "1 skipped" in r.stdout and "chromium is not installed" in r.stdout
    assert "apt-get install chromium" in r.stdout


@pytest.mark.parametrize("ci", ["true", "1"])
def test_browser_tests_fail_loudly_under_ci_without_chromium(tmp_path, ci):
    r = _run_browser_test(tmp_path, ci=ci)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "1 failed" in r.stdout and "CI=true but Debian's chromium is not installed" in r.stdout
