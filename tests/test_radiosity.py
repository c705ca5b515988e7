"""Diffuse interreflections (luxkit.radiosity): closed forms, energy, visibility, Radiance.

Closed forms: inside a closed sphere every point sees every surface element
with the same form factor dA / A, so the interreflected illuminance is uniform
and equals Phi rho / (A (1 - rho)) whatever the luminaire does. The Radiance
comparisons (rtrace -ab with -aa 0, tests/_radiance_rooms.py) skip without
pyradiance.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

import luxkit
from luxkit import Distribution, InputError, Luminaire, LuxkitWarning
from luxkit.illuminance import Occluder, illuminance
from luxkit.radiosity import Reflector, solve
from _radiance_rooms import (L_ROOM_PENDANTS, box_room, corridor, l_room, pendant, pyradiance,
                             radiance_lux)

SAMPLES = Path(__file__).resolve().parents[1] / "data" / "ies_samples"
SCENES = Path(__file__).resolve().parents[1] / "data" / "scenes"


@pytest.fixture(scope="module")
def downlight():
    return luxkit.read(SAMPLES / "downlight.ies")


def _inward(mesh):
    return trimesh.Trimesh(mesh.vertices, mesh.faces[:, ::-1], process=False)


@pytest.fixture(scope="module")
def sphere():
    """A closed icosphere (5120 faces, radius 2 m) with inward normals."""
    return _inward(trimesh.creation.icosphere(subdivisions=4, radius=2.0))


def _isotropic(cd=100.0):
    return Distribution.from_arrays([0.0], [0.0, 180.0], [[cd, cd]])


# ---------------------------------------------------------------------------
# closed forms and energy
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("rho", [0.2, 0.5, 0.8])
def test_closed_sphere_indirect_is_the_closed_form_and_uniform(sphere, downlight, rho):
    # an off-centre downlight: the direct light is far from uniform (none of it on the
    # lower part), the interreflected light must still be uniform
    lum = Luminaire(downlight, position=(0.3, -0.2, 1.0))
    sol = solve([(sphere, rho)], [lum])
    pick = np.arange(0, len(sphere.faces), 23)
    e = sol.indirect_illuminance(sphere.triangles_center[pick], sphere.face_normals[pick])
    expected = sol.emitted_lm * rho / (sphere.area * (1.0 - rho))
    avg = np.average(e, weights=sphere.area_faces[pick])
    assert avg == pytest.approx(expected, rel=0.01)
    assert np.max(np.abs(e / avg - 1.0)) < 0.02
    # the direct light really is non-uniform, so uniformity is not for free
    direct = illuminance(sphere.triangles_center[pick], sphere.face_normals[pick], [lum])
    assert direct.min() == 0.0 and direct.max() > 3 * direct.mean()


@pytest.mark.parametrize("rho", [0.5, 0.8])
def test_energy_balance_in_a_closed_sphere(sphere, downlight, rho):
    sol = solve([(sphere, rho)], [Luminaire(downlight, position=(0.0, 0.0, 0.5))])
    assert sol.escaped_lm == 0.0
    assert sol.residual < 1e-3
    assert sol.iterations > 1
    # the luminaires' flux all lands on the patches (degree-2 quadrature) ...
    assert sol.direct_lm == pytest.approx(sol.emitted_lm, rel=1e-4)
    # ... and all of it is absorbed, less the unshot rest (exact bookkeeping)
    unshot = sol.residual * sol.emitted_lm
    assert sol.absorbed_lm + unshot == pytest.approx(sol.direct_lm, rel=1e-9)
    assert sol.absorbed_lm == pytest.approx(sol.emitted_lm, rel=1e-3)


def test_energy_balance_with_an_opening(downlight):
    # the box without its floor: light leaves through the opening
    room = box_room((4.0, 4.0, 3.0))
    floor = np.nonzero(room.face_normals[:, 2] > 0.99)[0]
    keep = np.setdiff1d(np.arange(len(room.faces)), floor)
    open_box = trimesh.Trimesh(room.vertices, room.faces[keep], process=False)
    lum = Luminaire(downlight, position=(2.0, 2.0, 2.9), direction=(1, 0, 0))
    sol = solve([(open_box, 0.6)], [lum], tolerance=1e-4)
    assert sol.escaped_lm > 0.05 * sol.emitted_lm
    unshot = sol.residual * sol.emitted_lm
    assert sol.absorbed_lm + sol.escaped_lm + unshot == pytest.approx(sol.direct_lm, rel=1e-9)


def test_zero_reflectance_gives_exactly_zero_indirect(downlight):
    room = box_room((5.0, 5.0, 3.0))
    lum = Luminaire(downlight, position=(2.5, 2.5, 2.9))
    sol = solve([(room, 0.0)], [lum])
    assert sol.iterations == 0
    assert np.all(sol.indirect_lx == 0.0)
    assert np.all(sol.exitance_lm_m2 == 0.0)
    pts = np.c_[np.random.default_rng(1).uniform(0.5, 4.5, (20, 2)), np.full(20, 0.8)]
    e = sol.indirect_illuminance(pts, [0, 0, 1])
    assert np.all(e == 0.0)
    assert np.all(sol.indirect_illuminance(pts, [0, 0, 1], rays=64) == 0.0)
    # the patches still receive the direct light, all of the luminaire's flux (closed room)
    assert sol.direct_lm == pytest.approx(sol.emitted_lm, rel=1e-9)


def test_cube_mean_is_the_closed_form_with_rays_per_patch(downlight):
    # the patch estimates (not only the gather) conserve flux: their area mean is exact
    room = box_room((3.0, 3.0, 3.0))
    sol = solve([(room, 0.5)], [Luminaire(downlight, position=(1.0, 2.0, 2.5))],
                patch_size_m=0.5, rays_per_patch=100)
    assert sol.rays_per_patch == 100
    mean = np.average(sol.indirect_lx, weights=sol.areas_m2)
    unshot = sol.residual * sol.emitted_lm
    assert mean == pytest.approx(sol.emitted_lm / room.area, rel=2e-3)
    # closed, rho = 0.5: indirect flux = (rho D - U) / (1 - rho) = D - 2 U exactly
    assert mean * room.area == pytest.approx(sol.direct_lm - 2 * unshot, rel=1e-9)


def _solid_angle_lhuilier(tri, at):
    """Solid angle of a triangle seen from ``at`` by L'Huilier's theorem (spherical excess)."""
    u = [(v - at) / np.linalg.norm(v - at) for v in tri]
    a = math.acos(np.clip(u[1] @ u[2], -1, 1))
    b = math.acos(np.clip(u[0] @ u[2], -1, 1))
    c = math.acos(np.clip(u[0] @ u[1], -1, 1))
    s = (a + b + c) / 2
    t = math.tan(s / 2) * math.tan((s - a) / 2) * math.tan((s - b) / 2) * math.tan((s - c) / 2)
    return 4.0 * math.atan(math.sqrt(max(t, 0.0)))


def test_direct_flux_on_each_patch_is_intensity_times_solid_angle():
    # issue 22 item 14: an isotropic I cd puts I x Omega lm on a patch of solid angle Omega;
    # area x mean E at the quadrature points is far off for the patches next to a source
    # 0.05 m from the wall (the old patch fluxes: +-30 % there)
    room = box_room((3.0, 2.0, 2.5))
    at = np.array([1.0, 0.05, 1.2])
    sol = solve([(room, 0.5)], [Luminaire(_isotropic(100.0), position=at)], patch_size_m=0.5)
    flux = sol.direct_lx * sol.areas_m2
    omega = np.array([_solid_angle_lhuilier(t, at) for t in sol.triangles])
    np.testing.assert_allclose(flux, 100.0 * omega, rtol=1e-6, atol=1e-9)   # float32 rows
    near = omega > 0.1
    assert near.sum() >= 4


def test_closed_l_room_receives_and_absorbs_each_luminaires_flux():
    # issue 22 item 14: pendants 0.1 m below the ceiling of a closed room; every lumen of
    # each lands on the patches and is absorbed there (less the unshot rest); the old
    # quadrature gave +0.9 % (the issue: 21,618.8 lm absorbed of 21,579.4 lm emitted)
    room = l_room()
    dist = pendant()
    for lights in ([L_ROOM_PENDANTS[0]], L_ROOM_PENDANTS):
        lums = [Luminaire(dist, position=p) for p in lights]
        sol = solve([(room, np.where(room.face_normals[:, 2] < -0.5, 0.8, 0.5))], lums)
        assert sol.emitted_lm == pytest.approx(4368.0173 * len(lights), rel=1e-6)
        assert sol.direct_lm == pytest.approx(sol.emitted_lm, rel=1e-9)
        unshot = sol.residual * sol.emitted_lm
        assert sol.absorbed_lm + unshot == pytest.approx(sol.emitted_lm, rel=1e-9)


def test_direct_flux_through_an_opening_is_the_solid_angle_share():
    # a box open at the top around an isotropic source: the patches receive I (4 pi -
    # Omega_opening), Omega of a rectangle a x b centred d above the source being
    # 4 asin(ab / sqrt((a^2 + 4 d^2)(b^2 + 4 d^2)))
    room = box_room((4.0, 4.0, 3.0))
    keep = room.face_normals[:, 2] > -0.99
    open_box = trimesh.Trimesh(room.vertices, room.faces[keep], process=False)
    sol = solve([(open_box, 0.0)], [Luminaire(_isotropic(100.0), position=(2.0, 2.0, 1.0))])
    omega = 4 * math.asin(16.0 / math.sqrt((16.0 + 16.0) * (16.0 + 16.0)))
    assert sol.direct_lm == pytest.approx(100.0 * (4 * math.pi - omega), rel=1e-3)


def test_reflectance_one_in_a_closed_room_is_refused():
    # issue 22 item 7: rho = 1 with no light leaving: E_ind = Phi rho / (A (1 - rho)) is
    # infinite, and the old solve reported 142,824 lx after 500 sweeps without a word
    lum = Luminaire(_isotropic(), position=(2.0, 1.5, 1.2))
    with pytest.raises(InputError, match=r"reflectance 1 on every face the light reaches "
                                         r"\('surface 0'\) .* never absorbed"):
        solve([(box_room((4.0, 3.0, 2.5)), 1.0)], [lum], patch_size_m=1.0)
    # light that can leave (an open box) converges even at rho = 1
    room = box_room((4.0, 3.0, 2.5))
    keep = room.face_normals[:, 2] > -0.99
    open_box = trimesh.Trimesh(room.vertices, room.faces[keep], process=False)
    sol = solve([(open_box, 1.0)], [lum], patch_size_m=1.0)
    assert sol.residual < 1e-3 and sol.warnings == []


def test_an_unconverged_exchange_warns_with_its_residual():
    # issue 22 item 7: rho = 0.999999 needs ~7e6 sweeps; stopped at the limit the result
    # is a tiny part of the closed form Phi rho / (A (1 - rho)) and must say so
    room = box_room((4.0, 3.0, 2.5))
    lum = Luminaire(_isotropic(), position=(2.0, 1.5, 1.2))
    rho = 0.999999
    with pytest.warns(LuxkitWarning, match=r"interreflections not converged: the exchange "
                                           r"stopped at max_iterations = 20 sweeps with "
                                           r"99\.99\d* % of the emitted flux still unshot"):
        sol = solve([(room, rho)], [lum], patch_size_m=1.0, max_iterations=20)
    assert len(sol.warnings) == 1 and "more sweeps would reach the tolerance" in sol.warnings[0]
    closed_form = sol.emitted_lm * rho / (room.area * (1 - rho))
    assert np.average(sol.indirect_lx, weights=sol.areas_m2) < 1e-4 * closed_form
    # a solve that converges is warning-free (pytest turns LuxkitWarnings into errors) and
    # meets the closed form
    sol = solve([(room, 0.9)], [lum], patch_size_m=0.5)
    assert sol.warnings == [] and sol.residual < 1e-3
    mean = np.average(sol.indirect_lx, weights=sol.areas_m2)
    assert mean == pytest.approx(sol.emitted_lm * 0.9 / (room.area * 0.1), rel=0.01)


def test_a_room_wound_inside_out_is_refused():
    # issue 22 item 11: a closed room whose normals point out receives its light on the
    # backs of its faces; the old solve gave an indirect part of exactly 0 and no warning
    room = l_room()
    lum = Luminaire(pendant(), position=L_ROOM_PENDANTS[1])
    inside_out = room.copy()
    inside_out.invert()
    with pytest.raises(InputError, match=r"mesh 'room' is wound inside out around "
                                         r"'luminaire 1' at \(4, 2, 2\.9\): .*\(winding number "
                                         r"\+1\.00;"):
        solve([Reflector(inside_out, 0.5, name="room")], [lum], patch_size_m=1.0)
    sol = solve([Reflector(room, 0.5, name="room")], [lum], patch_size_m=1.0)
    assert sol.indirect_lx.min() > 0
    # a closed object (normals out) with the luminaire outside it is fine, and so is one
    # that absorbs (reflectance 0: its winding does not matter)
    block = trimesh.creation.box(bounds=[(5.0, 1.0, 0.0), (6.0, 2.0, 1.0)])
    solve([(room, 0.5), (block, 0.5), (inside_out, 0.0)], [lum], patch_size_m=1.0)


# ---------------------------------------------------------------------------
# gather, visibility, patches, materials
# ---------------------------------------------------------------------------

def test_gather_uses_visibility(downlight):
    # a point inside a closed black box within a bright room sees nothing that shines;
    # the same point without the box receives the room's interreflected light
    room = box_room((5.0, 5.0, 3.0))
    lum = Luminaire(downlight, position=(2.5, 2.5, 2.9))
    cage = trimesh.creation.box(bounds=[(1.0, 1.0, 0.5), (1.6, 1.6, 1.1)])
    point = [[1.3, 1.3, 0.8]]
    caged = solve([(room, 0.7), (cage, 0.0)], [lum])
    free = solve([(room, 0.7)], [lum])
    assert caged.indirect_illuminance(point, [0, 0, 1])[0] == 0.0
    assert caged.indirect_illuminance(point, [0, 0, 1], rays=256)[0] == 0.0
    assert free.indirect_illuminance(point, [0, 0, 1])[0] > 20.0


def test_ray_gather_agrees_with_form_factor_gather(downlight):
    room = box_room((5.0, 5.0, 3.0))
    sol = solve([(room, 0.5)], [Luminaire(downlight, position=(2.5, 2.5, 2.9))])
    x, y = np.meshgrid(np.linspace(0.3, 4.7, 6), np.linspace(0.3, 4.7, 6))
    pts = np.c_[x.ravel(), y.ravel(), np.full(x.size, 0.8)]
    exact = sol.indirect_illuminance(pts, [0, 0, 1])
    rays = sol.indirect_illuminance(pts, [0, 0, 1], rays=1024)
    np.testing.assert_allclose(rays, exact, rtol=0.03)


def test_ray_gather_under_bright_ceiling_spots_is_the_exact_gather():
    # issue 22 item 13: in the L room the up-light of pendants 0.1 m below the ceiling makes
    # bright spots a few of the 1024 rays hit; the old ray gather differed from the exact
    # one by p95 21.7 %, max 58 % of the total here (the room: 5.8 %, 11.4 %). The
    # spots (and the patches up close) are now gathered by form factors
    room = l_room()
    rho = np.where(room.face_normals[:, 2] < -0.5, 0.8,
                   np.where(room.face_normals[:, 2] > 0.5, 0.2, 0.5))
    lums = [Luminaire(pendant(), position=p) for p in L_ROOM_PENDANTS]
    sol = solve([(room, rho)], lums)
    x, y = np.meshgrid(np.arange(0.2, 8, 0.4), np.arange(0.2, 8, 0.4))
    keep = (x < 4) | (y < 4)
    pts = np.c_[x[keep], y[keep], np.full(int(keep.sum()), 0.8)]
    direct = illuminance(pts, [0, 0, 1], lums, Occluder(room))
    exact = sol.indirect_illuminance(pts, [0, 0, 1])
    rays = sol.indirect_illuminance(pts, [0, 0, 1], rays=1024)
    total = np.abs((direct + rays) / (direct + exact) - 1)
    indirect = np.abs(rays / exact - 1)
    assert np.percentile(total, 95) < 0.01 and total.max() < 0.02
    assert np.percentile(indirect, 95) < 0.015 and indirect.max() < 0.03
    assert exact.mean() > direct.mean()          # the interreflected part is what matters here


#: Converged rtrace on the corridor's floor (benchmarks/radiance_corridor.py: -ab 12, -ad
#: 4096 next to the box and 2048 on the 0.5 m grid, -as 0 -aa 0 -lw 1e-9 -lr 100, the
#: mean of two random streams)
CORRIDOR_RADIANCE = Path(__file__).resolve().parent / "data" / "radiance" / "corridor_floor.csv"


def test_corridor_floor_next_to_the_box_is_converged_radiance(downlight):
    # issue 22 item 12: the default patches missed the corner between the box, the wall
    # and the floor: the old floor Emin next to the box was 11.4 % below Radiance (the
    # issue's room: 6.4 %), U0 10.9 % low, and the mirror-image points of the symmetric
    # room differed by up to 3.3 %; now pairs up close are gathered over pieces, the
    # wall behind the box is refined and the patch estimates are two-way
    rows = np.genfromtxt(CORRIDOR_RADIANCE, delimiter=",", names=True, dtype=None,
                         encoding="ascii")
    pts = np.c_[rows["x"], rows["y"], np.zeros(len(rows))]
    ref = rows["lux"]
    grid = rows["set"] == "grid"
    room, floor, box, lights = corridor()
    # the reference's luminaires are points (ies2rad -i 0.02): so are these
    lums = [Luminaire(downlight, position=p, point_source=True) for p in lights]
    sol = solve([(room, np.where(room.face_normals[:, 2] < -0.5, 0.7, 0.5)), (floor, 0.2),
                 (box, 0.5)], lums)
    direct = illuminance(pts, [0, 0, 1], lums, Occluder([room, floor, box]))
    for rays in (None, 1024):                            # the exact and the ray gather
        total = direct + sol.indirect_illuminance(pts, [0, 0, 1], rays=rays)
        assert total.min() == pytest.approx(ref.min(), rel=0.02)
        assert total[grid].mean() == pytest.approx(ref[grid].mean(), rel=0.01)
        u0, u0_ref = total.min() / total[grid].mean(), ref.min() / ref[grid].mean()
        assert u0 == pytest.approx(u0_ref, rel=0.02)
        np.testing.assert_allclose(total, ref, rtol=0.04)
        # the room is symmetric about x = 10, and so is the light next to the box
        mirror = np.array([np.argmin(np.hypot(pts[:, 0] - (20 - x), pts[:, 1] - y))
                           for x, y, _ in pts])
        assert np.max(np.abs(total / total[mirror] - 1)) < 0.025


def test_patches_split_to_size_and_refine_only_where_steep(downlight):
    room = box_room((4.0, 4.0, 3.0))
    # uniform direct light (an isotropic source at the centre of a sphere): no refinement
    sph = _inward(trimesh.creation.icosphere(subdivisions=2, radius=1.5))
    even = solve([(sph, 0.5)], [Luminaire(_isotropic(), position=(0, 0, 0))],
                 patch_size_m=0.5)
    assert even.n_patches == len(sph.faces)
    # a downlight makes a bright pool with a steep edge: patches there are refined
    lum = Luminaire(downlight, position=(2.0, 2.0, 2.9))
    sol = solve([(room, 0.5)], [lum], patch_size_m=0.5)
    edge = np.max(np.linalg.norm(sol.triangles - np.roll(sol.triangles, 1, axis=1), axis=2),
                  axis=1)
    assert edge.max() <= 0.5 + 1e-9
    assert edge.min() >= 0.5 / 4 / math.sqrt(2) - 1e-9
    small = edge < 0.3
    assert small.any() and not small.all()
    # every patch is a piece of one input face: areas add up per face
    per_face = np.bincount(sol.face_index, sol.areas_m2, minlength=len(room.faces))
    np.testing.assert_allclose(per_face, room.area_faces, rtol=1e-12)


def test_per_face_reflectance_equals_one_mesh_per_material(downlight):
    room = box_room((5.0, 4.0, 3.0))
    ceiling = room.face_normals[:, 2] < -0.99
    rho = np.where(ceiling, 0.8, 0.3)
    lum = Luminaire(downlight, position=(2.5, 2.0, 2.5), direction=(0.2, 0, 1))
    one = solve([Reflector(room, rho, name="room")], [lum])
    top = trimesh.Trimesh(room.vertices, room.faces[ceiling], process=False)
    rest = trimesh.Trimesh(room.vertices, room.faces[~ceiling], process=False)
    two = solve([(top, 0.8), (rest, 0.3)], [lum])
    pts = [[1.0, 1.0, 0.8], [4.0, 3.0, 0.8]]
    a = one.indirect_illuminance(pts, [0, 0, 1])
    b = two.indirect_illuminance(pts, [0, 0, 1])
    np.testing.assert_allclose(a, b, rtol=0.02)
    # and the materials matter: all-0.3 walls and ceiling give less
    dull = solve([(room, 0.3)], [lum]).indirect_illuminance(pts, [0, 0, 1])
    assert np.all(dull < 0.8 * a)


def test_luminance_is_rho_e_over_pi_and_averaged_per_surface(downlight):
    room = box_room((4.0, 4.0, 3.0))
    black = trimesh.creation.box(bounds=[(1.0, 1.0, 0.0), (2.0, 2.0, 0.7)])
    sol = solve([Reflector(room, 0.6, name="room"), Reflector(black, 0.0, name="block")],
                [Luminaire(downlight, position=(2.0, 2.0, 2.9))])
    np.testing.assert_allclose(sol.luminance_cd_m2,
                               0.6 * (sol.direct_lx + sol.indirect_lx) * (sol.surface_index == 0)
                               / math.pi)
    mean = sol.surface_luminance_cd_m2()
    assert sol.surface_names == ("room", "block")
    room_patches = sol.surface_index == 0
    assert mean[0] == pytest.approx(np.average(sol.luminance_cd_m2[room_patches],
                                               weights=sol.areas_m2[room_patches]))
    assert mean[1] == 0.0 and mean[0] > 0


def test_results_are_deterministic(downlight):
    room = box_room((3.0, 3.0, 2.5))
    lum = Luminaire(downlight, position=(1.5, 1.5, 2.4))
    a = solve([(room, 0.5)], [lum], patch_size_m=0.5)
    b = solve([(room, 0.5)], [lum], patch_size_m=0.5)
    np.testing.assert_array_equal(a.indirect_lx, b.indirect_lx)


def test_progress_reports_every_stage(downlight):
    calls = []
    solve([(box_room((3.0, 3.0, 2.5)), 0.5)], [Luminaire(downlight, position=(1.5, 1.5, 2.4))],
          patch_size_m=0.5, progress=lambda stage, done, total: calls.append((stage, done,
                                                                                  total)))
    stages = [c[0] for c in calls]
    assert {"direct", "links", "exchange"} <= set(stages)
    assert all(0 < done <= total for _, done, total in calls)
    exchange = [c for c in calls if c[0] == "exchange"]
    assert exchange[-1][1] == exchange[-1][2]


@pytest.mark.parametrize("kwargs, message", [
    ({"surfaces": [(box_room(), 1.5)]}, "reflectance must be in 0..1, found 1.5"),
    ({"surfaces": [(box_room(), [0.5, 0.5])]}, "one per face (12), found shape (2,)"),
    ({"surfaces": [(box_room(), float("nan"))]}, "reflectance must be in 0..1, found nan"),
    ({"surfaces": ["room.ply"]}, "item 0 is str"),
    ({"surfaces": []}, "at least one surface"),
    ({"tolerance": 0}, "tolerance must be a number > 0, found 0"),
    ({"patch_size_m": -1.0}, "patch_size_m must be a number > 0"),
    ({"max_iterations": 2.5}, "max_iterations must be an integer > 0"),
])
def test_bad_input_is_an_input_error(downlight, kwargs, message):
    args = {"surfaces": [(box_room(), 0.5)], "luminaires": [Luminaire(downlight,
                                                                        position=(1, 1, 1))]}
    args.update(kwargs)
    with pytest.raises(InputError) as exc:
        solve(args.pop("surfaces"), args.pop("luminaires"), **args)
    assert message in str(exc.value)


# ---------------------------------------------------------------------------
# against Radiance
# ---------------------------------------------------------------------------

needs_radiance = pytest.mark.skipif(pyradiance is None, reason="pyradiance not installed")


@needs_radiance
def test_box_room_against_rtrace(downlight, tmp_path):
    room = box_room((5.0, 5.0, 3.0))
    lum = Luminaire(downlight, position=(2.5, 2.5, 2.9))
    x, y = np.meshgrid(np.arange(0.25, 5, 0.75), np.arange(0.25, 5, 0.75))
    pts = np.c_[x.ravel(), y.ravel(), np.full(x.size, 0.8)]
    nrm = np.tile([0, 0, 1.0], (len(pts), 1))
    ref, _ = radiance_lux([(room, 0.5)], [lum], pts, nrm, tmp_path, ab=8, ad=512)
    sol = solve([(room, 0.5)], [lum])
    direct = illuminance(pts, nrm, [lum])
    total = direct + sol.indirect_illuminance(pts, nrm)
    assert total.mean() == pytest.approx(ref.mean(), rel=0.02)
    big = ref > 0.1 * ref.max()
    np.testing.assert_allclose(total[big], ref[big], rtol=0.05)
    assert total.mean() > 1.1 * direct.mean()   # the indirect part is really there
    # averaged over the room's surfaces the indirect light is rho / (1 - rho) = 1.0 times
    # the direct (Radiance: 1.003)
    ratio = np.sum(sol.areas_m2 * sol.indirect_lx) / np.sum(sol.areas_m2 * sol.direct_lx)
    assert ratio == pytest.approx(1.0, rel=0.005)


def _office():
    scene = luxkit.load_scene(SCENES / "office.toml")
    # the references emit from points (ies2rad -i 0.02): so do these luminaires (the
    # office with area sources: tests/test_area_sources.py)
    scene.luminaires[:] = [dataclasses.replace(lum, point_source=True)
                           for lum in scene.luminaires]
    # the scene file's reflectances: ceiling 0.7, walls 0.5, floor 0.2, desk 0.4
    surfaces = [(r.mesh, r.reflectance) for r in scene.reflectors()]
    grids = {s.name: s.surface for s in scene.surfaces}
    return scene, surfaces, grids["work plane"], grids["desk top"]


@needs_radiance
def test_office_against_rtrace(tmp_path):
    scene, surfaces, plane, desk = _office()
    occ = Occluder(list(scene.meshes.values()))
    sol = solve(surfaces, scene.luminaires)
    for k, grid in enumerate((plane, desk)):
        pts, nrm = grid.points[::3], grid.normals[::3]
        ref, _ = radiance_lux(surfaces, scene.luminaires, pts, nrm, tmp_path / str(k), ab=10,
                              ad=256)
        total = illuminance(pts, nrm, scene.luminaires, occ) + sol.indirect_illuminance(pts, nrm)
        assert total.mean() == pytest.approx(ref.mean(), rel=0.02)
        big = ref > 0.1 * ref.max()
        np.testing.assert_allclose(total[big], ref[big], rtol=0.05)
    # the reference: the work plane's Eavg is 471 lx total, 400 lx direct
    direct = illuminance(plane.points, plane.normals, scene.luminaires, occ)
    total = direct + sol.indirect_illuminance(plane.points, plane.normals)
    assert np.average(direct, weights=plane.weights) == pytest.approx(400.0, abs=1.0)
    assert np.average(total, weights=plane.weights) == pytest.approx(471.0, rel=0.01)
