import math

import numpy as np
import pytest
from pydantic import ValidationError

from ipack import Container, Item, NoContact, NoStackOn, Scene
from ipack.model import Constraints
from ipack.model.orientation import (
    PERMUTATIONS,
    matrix_from_quat_wxyz,
    placed_dims,
    quat_wxyz,
    rotation_matrix,
)


def _scene(**kw):
    base = dict(
        items=[Item(id="a", dims=(0.1, 0.2, 0.3)), Item(id="b", dims=(0.1, 0.1, 0.1))],
        containers=[Container(id="c", dims=(1, 1, 1))],
    )
    base.update(kw)
    return Scene(**base)


@pytest.mark.parametrize(
    "dims", [(0, 0.1, 0.1), (-0.1, 0.1, 0.1), (math.nan, 0.1, 0.1), (math.inf, 0.1, 0.1)]
)
def test_bad_dims_rejected(dims):
    with pytest.raises(ValidationError):
        Item(id="x", dims=dims)


def test_duplicate_ids_rejected():
    with pytest.raises(ValidationError, match="duplicate item id 'a'"):
        _scene(items=[Item(id="a", dims=(0.1, 0.1, 0.1))] * 2)


def test_unknown_constraint_id_rejected():
    with pytest.raises(ValidationError, match="unknown item id 'zzz'"):
        _scene(constraints=Constraints(no_stack_on=(NoStackOn(bottom="a", top="zzz"),)))


def test_unknown_preference_id_rejected():
    from ipack import PreferBelow

    with pytest.raises(ValidationError, match="unknown item id 'zzz'"):
        _scene(constraints=Constraints(prefer_below=(PreferBelow(lower="zzz", upper="a"),)))


def test_self_pair_rejected():
    with pytest.raises(ValidationError, match="with itself"):
        _scene(constraints=Constraints(no_contact=(NoContact(a="a", b="a"),)))


def test_orientation_indices_validated():
    with pytest.raises(ValidationError, match="0..5"):
        Item(id="x", dims=(0.1, 0.1, 0.1), allowed_orientations=(0, 7))


def test_orientation_policies():
    sc = _scene()
    a = sc.item("a")
    assert sc.allowed_orientations(a) == tuple(range(6))
    stable = sc.with_settings(orientation="stable")
    ks = stable.allowed_orientations(a)
    assert ks and all(placed_dims(a.dims, k)[2] == 0.1 for k in ks)
    up = Item(id="u", dims=(0.1, 0.2, 0.3), upright=True)
    assert all(placed_dims(up.dims, k)[2] == 0.3 for k in sc.allowed_orientations(up))
    own = Item(id="o", dims=(0.1, 0.2, 0.3), allowed_orientations=(4,), upright=True)
    assert sc.allowed_orientations(own) == (4,)


@pytest.mark.parametrize("k", range(6))
def test_rotations_are_proper_and_match_permutations(k):
    r = rotation_matrix(k)
    assert np.isclose(np.linalg.det(r), 1.0)
    dims = np.array([0.1, 0.2, 0.3])
    assert np.allclose(np.abs(r) @ dims, placed_dims(tuple(dims), k))
    q = quat_wxyz(k)
    assert np.isclose(np.linalg.norm(q), 1.0) and q[0] >= 0
    assert np.allclose(matrix_from_quat_wxyz(q), r)
    assert sorted(PERMUTATIONS[k]) == [0, 1, 2]


def test_yaw_quarter_turn_quaternion():
    w, x, y, z = quat_wxyz(1)  # 90 deg about +z
    assert np.allclose((w, x, y, z), (math.sqrt(0.5), 0, 0, math.sqrt(0.5)))


def test_container_cost_defaults_to_volume():
    c = Container(id="c", dims=(0.5, 0.4, 0.2))
    assert math.isclose(c.effective_cost, 0.04)
    assert Container(id="d", dims=(1, 1, 1), cost=3).effective_cost == 3


def test_schema_exports():
    schema = Scene.model_json_schema()
    assert "items" in schema["properties"] and "settings" in schema["properties"]
