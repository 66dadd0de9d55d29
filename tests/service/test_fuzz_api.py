"""schemathesis: property-based requests generated from the OpenAPI schema; no 5xx.

Strategies come from schemathesis and run under hypothesis directly (its pytest plugin does
not load with this pytest), against the real server over loopback."""

from __future__ import annotations

import schemathesis
from hypothesis import HealthCheck, given, settings

from ipack.service import ServiceConfig
from ipack.service.testing import running_server


def test_no_server_errors_on_any_operation():
    cfg = ServiceConfig(max_time_limit=0.5, max_items=8, max_minbox_calls=4, workers=2, request_deadline=30.0)
    seen: dict[str, set[int]] = {}
    with running_server(cfg) as url:
        schema = schemathesis.openapi.from_url(f"{url}/openapi.json")
        ops = [r.ok() for r in schema.get_all_operations()]
        assert len(ops) == 6
        for op in ops:
            _fuzz(op, url, seen)
    print({k: sorted(v) for k, v in seen.items()})
    assert len(seen) == 6
    # the fuzzer got past validation somewhere: at least one planning call succeeded
    assert any(200 in v for k, v in seen.items() if k != "GET /v1/health")


def _fuzz(op, url: str, seen: dict[str, set[int]]) -> None:
    """Run one operation's strategy (a function per operation binds its label)."""
    label = f"{op.method.upper()} {op.path}"

    @given(case=op.as_strategy())
    @settings(max_examples=40, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    def check(case) -> None:
        response = case.call(base_url=url, timeout=60)
        seen.setdefault(label, set()).add(response.status_code)
        assert response.status_code < 500, (label, response.status_code, response.text[:500])

    check()
