"""vdc.planar equals vdc.spatial (non-zero components) to 1e-12."""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.params.rigid import ClosedChainBodies
from vdc.rigid import RigidBodyParams
from vdc import planar as pl
from vdc import spatial as sp

IDX = [0, 1, 5]


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(7094)


def _t(rng):
    ang, rx, ry = rng.uniform(-4, 4), rng.normal(), rng.normal()
    return ang, rx, ry, pl.planar_transform(ang, rx, ry), sp.u_matrix_z(ang, (rx, ry))


def _v3(rng, scale=1.0):
    return tuple(float(x) for x in rng.normal(scale=scale, size=3))


def test_transforms_match_spatial(rng):
    for _ in range(200):
        _, _, _, t, u = _t(rng)
        f_b, v_a = _v3(rng, 100.0), _v3(rng)
        np.testing.assert_allclose(pl.transform_force(t, f_b), (u @ sp.embed_planar(f_b))[IDX], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            pl.transform_velocity(t, v_a), (u.T @ sp.embed_planar(v_a))[IDX], rtol=1e-12, atol=1e-12
        )
        # and the out-of-plane components of the 6-D results are zero
        assert np.all((u @ sp.embed_planar(f_b))[2:5] == 0.0)
        assert np.all((u.T @ sp.embed_planar(v_a))[2:5] == 0.0)


def test_as_matrix_is_the_planar_block(rng):
    for _ in range(20):
        _, _, _, t, u = _t(rng)
        np.testing.assert_allclose(np.array(pl.as_matrix(t)), u[np.ix_(IDX, IDX)], atol=1e-15)


def test_compose_and_invert(rng):
    for _ in range(50):
        *_, t1, u1 = _t(rng)
        *_, t2, u2 = _t(rng)
        np.testing.assert_allclose(np.array(pl.as_matrix(pl.compose(t1, t2))), (u1 @ u2)[np.ix_(IDX, IDX)], atol=1e-12)
        np.testing.assert_allclose(
            np.array(pl.as_matrix(pl.invert(t1))), np.linalg.inv(u1)[np.ix_(IDX, IDX)], atol=1e-12
        )
        np.testing.assert_allclose(pl.compose(t1, pl.invert(t1)), pl.IDENTITY, atol=1e-14)


def test_regressor_product_matches_spatial(rng):
    bodies = ClosedChainBodies()
    for _ in range(300):
        if rng.uniform() < 0.2:
            body = [bodies.base, bodies.boom_link, bodies.cylinder, bodies.piston][int(rng.integers(4))]
        else:
            body = RigidBodyParams(rng.uniform(0.1, 100), rng.normal(), rng.normal(), rng.uniform(0.01, 10))
        phi = rng.uniform(-4, 4)
        dv_r, v, v_r = _v3(rng, 3.0), _v3(rng, 3.0), _v3(rng, 3.0)
        g_a = pl.gravity_in_frame(phi)
        np.testing.assert_allclose(g_a, sp.gravity_in_frame(sp.rot_z(phi).T)[:2], atol=1e-14)
        th = pl.theta_vector(body)
        np.testing.assert_allclose(th, sp.theta_2dof_from_params(body), rtol=1e-15)
        y6 = sp.regressor_2dof(sp.embed_planar(dv_r), sp.embed_planar(v), sp.embed_planar(v_r), (*g_a, 0.0))
        ref = (y6 @ np.array(th))[IDX]
        got = pl.regressor_product(dv_r, v[2], v_r, g_a, th)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))
        np.testing.assert_allclose(np.array(pl.regressor(dv_r, v[2], v_r, g_a)), y6[IDX], atol=1e-14)


def test_regressor_product_matches_eq_3_13_for_table_6_1_bodies(rng):
    """The planar product equals eq. 3.13 computed from the full 6-D matrices."""
    for body in (lambda b: (b.base, b.boom_link, b.cylinder, b.piston))(ClosedChainBodies()):
        for _ in range(20):
            phi = rng.uniform(-4, 4)
            dv_r, v, v_r = _v3(rng), _v3(rng), _v3(rng)
            inertia = np.diag([1.0, 1.0, body.izz_kg_m2])
            full = sp.regressor_feedforward(
                body.mass_kg, (body.com_x_m, body.com_y_m, 0.0), inertia, sp.rot_z(-phi),
                sp.embed_planar(dv_r), sp.embed_planar(v), sp.embed_planar(v_r),
            )  # fmt: skip
            got = pl.regressor_product(dv_r, v[2], v_r, pl.gravity_in_frame(phi), pl.theta_vector(body))
            np.testing.assert_allclose(got, full[IDX], rtol=1e-12, atol=1e-12 * np.max(np.abs(full)))


def test_vpf_matches_spatial_and_is_invariant(rng):
    for _ in range(100):
        *_, t, _u = _t(rng)
        v_ra, v_a = _v3(rng), _v3(rng)
        f_rb, f_b = _v3(rng, 50), _v3(rng, 50)
        f_ra, f_a = pl.transform_force(t, f_rb), pl.transform_force(t, f_b)
        p_a = pl.virtual_power_flow(v_ra, v_a, f_ra, f_a)
        ref = sp.virtual_power_flow(*(sp.embed_planar(x) for x in (v_ra, v_a, f_ra, f_a)))
        assert p_a == pytest.approx(ref, rel=1e-12, abs=1e-12)
        p_b = pl.virtual_power_flow(pl.transform_velocity(t, v_ra), pl.transform_velocity(t, v_a), f_rb, f_b)
        assert p_a == pytest.approx(p_b, rel=1e-12, abs=1e-10)  # eq. 3.19


def test_gravity_in_frame_values():
    assert pl.gravity_in_frame(0.0) == pytest.approx((0.0, 9.81))
    gx, gy = pl.gravity_in_frame(math.pi / 2)  # x axis pointing up: g along +x
    assert gx == pytest.approx(9.81) and gy == pytest.approx(0.0, abs=1e-15)
    assert pl.gravity_in_frame(0.3, g=1.0) == pytest.approx((math.sin(0.3), math.cos(0.3)))


def test_returns_plain_floats():
    t = pl.planar_transform(0.1, 0.2, 0.3)
    out = pl.transform_force(t, (1.0, 2.0, 3.0))
    assert type(out) is tuple and all(type(x) is float for x in out)
    assert all(type(x) is float for x in t)
