"""bench system: the per-size summary and the markdown read the typed episode rows."""

from ipack.bench.system import (
    SystemBenchReport,
    SystemConfig,
    SystemItem,
    SystemRow,
    _summary,
    system_markdown,
)


def _rows() -> list[SystemRow]:
    ok = SystemRow(
        n=2,
        trial=0,
        status="ok",
        items=[SystemItem(item_id="a", success=True), SystemItem(item_id="b", cause="dropped", damaged=True)],
        C_plan=1,
        C_settled=2,
        density_plan=0.4,
        density_settled=0.3,
        episode_wall_s=3.0,
    )
    failed = SystemRow(n=2, trial=1, status="error", error="no plan", episode_wall_s=1.0)
    return [ok, failed]


def test_summary_counts_only_executed_episodes_but_times_all():
    s = _summary(_rows())
    assert (s.episodes, s.ok, s.damaged) == (2, 1, 1)
    assert s.success_rate == 0.5 and s.C_plan == 1 and s.density_settled == 0.3
    assert s.wall_s_per_episode == 2.0 and s.failure_causes == {"dropped": 1}


def test_markdown_counts_unplanned_items_as_failed():
    rows = _rows()
    rep = SystemBenchReport(
        config=SystemConfig(
            sizes=[2], trials=2, seed=0, containers=2, constraints="knowledge", debug_attach=False
        ),
        rows=rows,
        summary={2: _summary(rows)},
        overall_success_rate=0.5,
        items_total=4,
        items_unplanned=2,
        success_rate_all_items=0.25,
    )
    md = system_markdown(rep)
    assert "| 2 | 1/2 | 50.0% | 1.00 | 2.00 | 0.400 | 0.300 | 1 | 2.0 | dropped x1 |" in md
    assert "over all 4 items drawn, the 2 of episodes without a plan counted as failed: 25.0%" in md
