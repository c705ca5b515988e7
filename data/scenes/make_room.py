"""Write the sample office room's meshes (PLY) for ``office.toml``.

A 6 m x 4 m x 2.8 m room (x along the length, y across, z up, origin at a floor
corner) with every surface facing inwards:

- ``room.ply``        ceiling and the three solid walls (x = 0, x = 6, y = 4);
- ``window_wall.ply`` the wall y = 0 with a 3 m x 1.3 m window opening
                      (x 1.5..4.5, z 0.9..2.2; an open hole, no glass);
- ``floor.ply``       the floor;
- ``desk.ply``        a 1.6 m x 0.8 m desk, top at 0.75 m, four legs, centred
                      at (3, 2).

Run from the repository root: ``python data/scenes/make_room.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
L, W, H = 6.0, 4.0, 2.8


def quad(p0, u, v) -> trimesh.Trimesh:
    """A rectangle p0, p0+u, p0+u+v, p0+v whose normal is u x v."""
    p0, u, v = (np.asarray(a, dtype=float) for a in (p0, u, v))
    verts = np.array([p0, p0 + u, p0 + u + v, p0 + v])
    return trimesh.Trimesh(verts, [[0, 1, 2], [0, 2, 3]], process=False)


def join(parts) -> trimesh.Trimesh:
    return trimesh.util.concatenate(parts)


def room() -> trimesh.Trimesh:
    return join([
        quad((0, 0, H), (0, W, 0), (L, 0, 0)),          # ceiling, normal -z
        quad((0, 0, 0), (0, W, 0), (0, 0, H)),          # wall x = 0, normal +x
        quad((L, 0, 0), (0, 0, H), (0, W, 0)),          # wall x = L, normal -x
        quad((0, W, 0), (L, 0, 0), (0, 0, H)),          # wall y = W, normal -y
    ])


def window_wall() -> trimesh.Trimesh:
    x0, x1, z0, z1 = 1.5, 4.5, 0.9, 2.2                 # the opening
    parts = [
        quad((0, 0, 0), (0, 0, z0), (L, 0, 0)),         # below the window
        quad((0, 0, z1), (0, 0, H - z1), (L, 0, 0)),    # above
        quad((0, 0, z0), (0, 0, z1 - z0), (x0, 0, 0)),  # left of it
        quad((x1, 0, z0), (0, 0, z1 - z0), (L - x1, 0, 0)),  # right of it
    ]
    return join(parts)                                   # normal +y (into the room)


def floor() -> trimesh.Trimesh:
    return quad((0, 0, 0), (L, 0, 0), (0, W, 0))        # normal +z


def desk() -> trimesh.Trimesh:
    cx, cy, top, thick = 3.0, 2.0, 0.75, 0.04
    slab = trimesh.creation.box(extents=(1.6, 0.8, thick))
    slab.apply_translation((cx, cy, top - thick / 2))
    legs = []
    for sx in (-0.75, 0.75):
        for sy in (-0.35, 0.35):
            leg = trimesh.creation.box(extents=(0.05, 0.05, top - thick))
            leg.apply_translation((cx + sx, cy + sy, (top - thick) / 2))
            legs.append(leg)
    return join([slab, *legs])


def main() -> None:
    for name, mesh in (("room", room()), ("window_wall", window_wall()), ("floor", floor()),
                       ("desk", desk())):
        out = HERE / f"{name}.ply"
        out.write_bytes(trimesh.exchange.ply.export_ply(mesh, encoding="ascii"))
        print(f"wrote {out} ({len(mesh.faces)} faces)")


if __name__ == "__main__":
    main()
