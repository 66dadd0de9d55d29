"""The validator must catch every kind of broken plan (each test breaks one rule)."""

import pytest

from ipack import Container, Item, NoContact, NoStackOn, Plan, Scene, Status
from ipack.model import Constraints, Placement
from ipack.model.orientation import placed_dims, quat_wxyz
from ipack.verify import validate

BOX = Container(id="box", dims=(0.3, 0.2, 0.2), max_mass=2.0)


def make_plan(scene: Scene, rows, box=BOX, **kw) -> Plan:
    """rows: (item_id, (x, y, z), orientation); order follows ascending z."""
    ps = []
    for step, (iid, pos, k) in enumerate(sorted(rows, key=lambda r: r[1][2])):
        d = placed_dims(scene.item(iid).dims, k)
        ps.append(
            Placement(
                item_id=iid,
                container_id=box.id,
                position=pos,
                dims=d,
                orientation=k,
                center=tuple(pos[a] + d[a] / 2 for a in range(3)),
                quat_wxyz=quat_wxyz(k),
                order=step,
            )
        )
    return Plan(
        status=Status.FEASIBLE,
        solver="test",
        container_id=box.id,
        container_dims=box.dims,
        placements=tuple(ps),
        constraints=scene.constraints,
        **kw,
    )


def scene(constraints=Constraints(), **settings):
    items = [Item(id="a", dims=(0.1, 0.1, 0.1), mass=0.5), Item(id="b", dims=(0.1, 0.1, 0.05), mass=0.5)]
    s = Scene(items=items, containers=[BOX], constraints=constraints)
    return s.with_settings(**settings) if settings else s


def kinds(sc, plan):
    return {v.kind for v in validate(sc, plan).violations}


def test_valid_plan_passes():
    sc = scene()
    assert validate(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)])).ok


def test_overlap_detected():
    sc = scene()
    assert "overlap" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.05, 0, 0), 0)]))


def test_containment_detected():
    sc = scene()
    assert "containment" in kinds(sc, make_plan(sc, [("a", (0.25, 0, 0), 0), ("b", (0, 0, 0), 0)]))


def test_padding_enforced_against_walls_and_neighbours():
    sc = scene(padding=0.005)
    assert "containment" in kinds(sc, make_plan(sc, [("a", (0, 0.01, 0), 0), ("b", (0.15, 0.01, 0), 0)]))
    assert "overlap" in kinds(sc, make_plan(sc, [("a", (0.01, 0.01, 0), 0), ("b", (0.115, 0.01, 0), 0)]))
    assert validate(sc, make_plan(sc, [("a", (0.01, 0.01, 0), 0), ("b", (0.12, 0.01, 0), 0)])).ok


def test_floating_item_detected():
    sc = scene()
    assert "support" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0.05), 0)]))
    # centre of b outside a's footprint: not supported
    assert "support" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.06, 0, 0.1), 0)]))
    assert validate(
        scene(support=False), make_plan(scene(), [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0.05), 0)])
    ).ok


def test_no_stack_on_detected():
    sc = scene(Constraints(no_stack_on=(NoStackOn(bottom="a", top="b"),)))
    assert "no_stack_on" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)]))
    # reversed stacking is fine
    assert validate(sc, make_plan(sc, [("b", (0, 0, 0), 0), ("a", (0, 0, 0.05), 0)])).ok


def test_no_contact_detected():
    sc = scene(Constraints(no_contact=(NoContact(a="a", b="b", gap=0.01),)))
    assert "no_contact" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.105, 0, 0), 0)]))
    assert "no_contact" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)]))
    assert validate(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.11, 0, 0), 0)])).ok


def test_orientation_policy_enforced():
    sc = scene(orientation="stable")
    items = (Item(id="a", dims=(0.1, 0.1, 0.1)), Item(id="b", dims=(0.1, 0.1, 0.05), upright=True))
    sc = sc.model_copy(update={"items": items})
    assert "orientation" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 2)]))


def test_pose_mismatch_detected():
    sc = scene()
    good = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)])
    bad_q = good.placements[1].model_copy(update={"quat_wxyz": quat_wxyz(2)})
    bad_c = good.placements[1].model_copy(update={"center": (0, 0, 0)})
    for bad in (bad_q, bad_c):
        p = good.model_copy(update={"placements": (good.placements[0], bad)})
        assert "pose" in kinds(sc, p)


def test_missing_duplicate_unknown_items():
    sc = scene()
    plan = make_plan(sc, [("a", (0, 0, 0), 0)])
    assert "missing" in kinds(sc, plan)
    dup = plan.model_copy(update={"placements": plan.placements * 2})
    assert "duplicate" in kinds(sc, dup)


def test_mass_limit():
    items = (Item(id="a", dims=(0.1, 0.1, 0.1), mass=1.5), Item(id="b", dims=(0.1, 0.1, 0.05), mass=1.0))
    sc = scene().model_copy(update={"items": items})
    assert "mass" in kinds(sc, make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)]))


def test_dropped_constraint_detected():
    sc = scene(Constraints(no_stack_on=(NoStackOn(bottom="a", top="b"),)))
    plan = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)])
    plan = plan.model_copy(update={"constraints": Constraints()})
    assert "constraint_dropped" in kinds(sc, plan)


def test_order_must_place_lower_items_first():
    sc = scene()
    plan = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)])
    swapped = tuple(p.model_copy(update={"order": 1 - p.order}) for p in plan.placements)
    assert "order" in kinds(sc, plan.model_copy(update={"placements": swapped}))


@pytest.mark.parametrize("status", [Status.INFEASIBLE, Status.UNKNOWN])
def test_no_solution_plans_have_no_placements(status):
    sc = scene()
    plan = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)])
    assert "status" in kinds(sc, plan.model_copy(update={"status": status}))
