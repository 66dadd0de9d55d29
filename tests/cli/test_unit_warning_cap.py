"""A large scene's unit warnings are counted past the first few, not printed one per item."""

from __future__ import annotations

from ipack.cli import checks
from ipack.model import Container, Item, Scene


def test_unit_warnings_print_the_first_few_then_a_count(capsys):
    items = [Item(id=f"s{k}", name="strawberry", dims=(0.03, 0.03, 0.03), mass=0.018) for k in range(30)]
    sc = Scene(items=items, containers=[Container(id="box", dims=(1, 1, 1))])
    found = checks.warn_units(sc)
    err = capsys.readouterr().err
    assert len(found) == 30  # every warning is returned
    assert err.count("far outside") == checks.MAX_PRINTED
    assert f"and {30 - checks.MAX_PRINTED} more unit warnings" in err
