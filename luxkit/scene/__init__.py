"""Scene files (TOML): meshes, placed luminaires and calculation surfaces.

Layout (every length in metres, angles in degrees; file paths relative to the
scene file, and inside its folder unless ``allow_paths`` / ``--allow-outside``
allows more, see :mod:`luxkit._input`)::

    maintenance_factor = 0.8            # optional, default 1
    point_source = false                # optional: true makes every luminaire a point
                                        # source (see [[luminaire]] point_source)
    power_density_area = "work plane"   # optional: the reference area of the power
    # power_density_area = ["work plane A", "work plane B"]   # density (W/m^2): a
                                        # [[surface]], or several whose grids only meet
                                        # at edges (their areas add up: an L-shaped
                                        # work plane). Default: the largest planar
                                        # surface facing up (floor or work plane) and,
                                        # when it is a grid, the other upward grids in
                                        # its plane that do not overlap it.
    power_density_luminaires = ["pole[1]"]   # optional: the luminaires whose power it
                                        # counts: [[luminaire]] names (all copies) or
                                        # copies NAME[k] (k from 0, array order); default
                                        # all. A road section counts one spacing's
                                        # worth (EN 13201-5), not the poles beyond it.

    [[mesh]]
    name = "room"
    file = "room.ply"                   # .ply, .stl, .obj, .off, .glb or .gltf
                                        # (MESH_FORMATS), or a .gldf / .l3d: the
                                        # luminaire's L3D model (metres); compressed files and
                                        # archives are refused); faces must name
                                        # vertices it has, vertices be finite
                                        # and within +-1e7 m (after the transform)
    transform = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]   # optional 4x4
    casts_shadows = true                # optional, default true
    solid = "auto"                      # optional: true / false; "auto" (default): a
                                        # closed, outward mesh around no luminaire is a
                                        # solid object (grid points inside it left out)
    reflectance = 0.5                   # optional: diffuse photopic reflectance 0..1, or
    # reflectance = { ceiling = 0.7, walls = 0.5, floor = 0.2 }   # by place in the room

    [[luminaire]]
    name = "downlights"                 # optional
    file = "luminaires/downlight.ies"  # inside the scene folder (or allow_paths)
    position = [1.0, 1.0, 2.7]
    aim = [1.0, 1.0, 0.0]               # a target point, or
    # direction = [0, 0, -1]            # the photometric axis direction
    spin_deg = 0.0                      # optional
    flux_lm = 3000                      # optional total-flux override (luminaire lm)
    maintenance_factor = 0.9            # optional: replaces the scene's factor for
                                        # these luminaires (it is applied once, never
                                        # multiplied by the scene's)
    array = { count = [3, 2], spacing = [2.0, 2.5] }   # optional: a grid of copies
                                        # along +x and +y (aim points move along)
    point_source = false                # optional (default: the scene's, false): a file
                                        # with a luminous opening emits from it near the
                                        # opening (luxkit.light: sub-sources wherever a
                                        # point is nearer than 16.7 times the opening's
                                        # size), a point source beyond; true: always the
                                        # point at its photometric centre
    spectrum = "3000K"                  # optional: a blackbody, a CIE illuminant ("D65",
                                        # "LED-B3") or an SPD file ("led.csv"); default
                                        # the file's own (TM-33, GLDF). With spectra the
                                        # report adds melanopic EDI (luxkit.colour.exposure)
    ra = 80                             # optional: colour rendering index (default:
                                        # the file's lamp data, when it is a number)

    [[room]]                            # a room from its dimensions, normals inwards
    name = "office"                     # (see luxkit.scene.layout for every key)
    size = [6.0, 4.0, 2.8]              # L, W, H; or corners = [[x, y], ...] + height
    reflectance = { ceiling = 0.7, walls = 0.5, floor = 0.2 }
    [[room.opening]]                    # a window or door cut out of wall 1 (from
    wall = 1                            # corner 1 to corner 2)
    position = [1.5, 0.9]               # along the wall, sill
    size = [3.0, 1.3]                   # width, height

    [[box]]                             # furniture, racks: position = base centre,
    name = "desk"                       # size, rotation_deg, reflectance, solid,
    position = [3.0, 2.0, 0.0]          # casts_shadows, array; [[cylinder]]: position,
    size = [1.6, 0.8, 0.75]             # radius, height, sections (luxkit.scene.layout)

    [[surface]]
    name = "work plane"
    grid = { origin = [0.0, 0.0, 0.8], u = [6, 0, 0], v = [0, 5, 0], spacing = 0.25 }
    # spacing = "auto" (or omitted): EN 12464-1's spacing; optional normal = [0, 0, 1]
    border = 0.5                        # optional (m, default 0; also allowed inside
                                        # grid = {...}): leave out a band this wide
                                        # along all four sides (EN 12464-1); the
                                        # auto spacing and area_m2 are of the rest
    mode = "planar"                     # or "cylindrical", "semicylindrical"
    # axis = [0, 0, 1]                  # the cylinders' axis (cylindrical modes)
    # semicylindrical: the grid's normal is the direction the half-cylinders face,
    # e.g. normal = [-1, 0, 0]; it must not be parallel to the axis

    [[surface]]
    name = "desk top"
    mesh = "desk"                       # a [[mesh]] name
    at = "faces"                        # or "vertices"
    max_edge = 0.1                      # optional: subdivide to this edge length (m);
                                        # "auto" (default): EN 12464-1's spacing of the
                                        # mesh's two longest sides, as grids have; "none":
                                        # one point per face of the mesh as given
    flip = false                        # optional: reverse the normals

    [[surface]]
    name = "task area"
    over = "office"                     # a grid over a [[room]]'s floor outline:
    height = 0.8                        # optional (m above its floor, default 0.8),
    border = 0.5                        # border (default 0.5 m), spacing ("auto")
    keep_inside = false                 # optional: count points inside objects too
    requirement = { task = "34.2" }     # optional: EN 12464-1:2021 ref. no., or numbers
                                        # { Em = 500, U0 = 0.6, UGR_L = 19, Ra = 80, Ez,
                                        # Em_wall, U0_wall, Em_ceiling, U0_ceiling }
                                        # (luxkit.scene.requirements)

    [[surface]]
    name = "walls"
    room = "office"                     # a [[room]]'s own faces: part = "walls"
    part = "walls"                      # (wall = k for one), "ceiling" or "floor";
                                        # at and max_edge as mesh surfaces

    [[observer]]                        # UGR at an eye (CIE 117), see Scene.observer_glare
    name = "desk 1"                     # optional
    position = [2.0, 0.5]               # x, y: the eye at eye_height (default 1.2 m,
                                        # seated, EN 12464-1 / CIE 117) above z = 0; or
    # position = [2.0, 0.5, 1.6]        # x, y, z: the eye itself (no eye_height then)
    # eye_height = 1.6                  # standing
    view = [0, 1, 0]                    # line of sight (its horizontal part is used)
    background_luminance = 40.0         # cd/m^2: used when given; without it the
                                        # interreflections give L_b = E_indirect / pi
                                        # (with spectra: melanopic EDI at the eye too)

Top-level ``requirement = {...}`` (the same keys) checks the task areas (the ``over``
surfaces, else the reference area), the cylindrical surfaces (Ez), the room parts
(walls, ceiling), the observers (UGR_L) and the luminaires (Ra):
:attr:`SceneResult.compliance` (:mod:`luxkit.scene.compliance`). A ``[maintenance]``
table ``llmf``, ``lsf``, ``lmf``, ``rsmf`` (and ``sources``, a text per factor) gives
the maintenance factor as CIE 97:2005's product instead of ``maintenance_factor``
(:mod:`luxkit.scene.maintenance`). Grid points inside a solid object (a ``[[box]]``, a
``[[cylinder]]``, a closed ``[[mesh]]``) are left out of their surface's statistics and
counted (:attr:`SceneSurface.inside`), unless the surface keeps them.

Tables of domain packages, read through a :class:`ParseHook` (``load_scene(path,
hooks=...)``; without the hook they are unknown keys). :mod:`luxkit.emergency`
(``luxkit emergency SCENE``, EN 1838 / NFPA 101; its docstring has the details)::

    [emergency]                         # optional: rules = ["en1838-2013", "nfpa101"],
                                        # duration_h = 3 (the duration required)
    [[escape_route]]                    # name, points = [[x, y], ...] (the centre line
                                        # on the floor, through its bends), width (m),
                                        # optional z (floor level, default 0), level =
                                        # false (stairs, ramps), step (sampling, m)
    [[open_area]]                       # name, polygon = [[x, y], ...], optional z,
                                        # border (default 0.5 m), spacing (grid, m)
    [[high_risk_area]]                  # name, polygon, task_illuminance (lx: the normal
                                        # maintained value of the task), optional z (the
                                        # reference plane), border (default 0), spacing
    [[safety_point]]                    # name, position = [x, y, z], facing = [x, y, 0]
                                        # (the vertical face lit), kind = "first aid" ...
    # and in [[luminaire]]: emergency = true (the file is emergency photometry),
    # emergency_file = "em.ldt" or emergency_factor = 0.1 (emergency ballast lumen
    # factor on the normal file), rated_duration_h = 3, end_of_duration_factor = 0.6;
    # a .gldf's emergency emitters are picked up when it has them

Reflectances and interreflections: a mesh without ``reflectance`` absorbs all
light that reaches it (the direct-light report of a scene without reflectances
is unchanged, bit for bit). When any mesh has one, :meth:`Scene.compute`
reports total light, direct + the diffuse interreflections between the meshes
(:mod:`luxkit.radiosity`; docs/radiosity.md), with both parts. A face reflects
on the side its normal faces. ``reflectance`` is one number for the mesh, or a
table by the faces' place in the room (:func:`room_orientation`, z up):
``walls`` = more than 45 degrees from horizontal, ``ceiling`` = a horizontal face
with the scene's meshes below it and none above, ``floor`` = meshes above and
none below, whichever way the normals point (other horizontal faces by their
normal, :func:`face_orientation`); every class the mesh has faces of must be
given. A reflecting mesh wound inside out around a luminaire (a closed room whose
normals point out) is an InputError, as is reflectance 1 where no light can
leave; an exchange stopped at its sweep limit is a warning. That is how a designer states a room's reflectances (EN 12464-1
and every lighting program ask for ceiling / walls / floor), and it works for
one exported room mesh in any format: PLY and STL carry no face groups, and
trimesh merges an OBJ's groups when it loads one mesh. Other materials go in
their own ``[[mesh]]`` (the sample office's desk, floor and window wall).
Calculation surfaces are virtual: they receive light, they neither reflect nor
block it. A reflecting mesh must cast shadows.

Every problem is an :class:`~luxkit.InputError` naming the file, the table and
the key, e.g. ``scene.toml: [[luminaire]] #2: expected 'position' as 3
numbers, found 'abc'``.

Numbers are range-checked where they enter: lengths and positions finite (and
within +-1e7 m), ``maintenance_factor`` in (0, 1], ``flux_lm`` > 0,
``reflectance`` in [0, 1]. The size of
a scene is estimated before memory is taken for it and bounded by
:class:`ResourceLimits` (points, mesh faces, luminaires, point-luminaire pairs,
output bytes; ``--limit NAME=N`` on the command line).

:meth:`Scene.schedule` gives the luminaire schedule an illuminance report lists
(EN 12464-1 and IES LM-72 practice: file, count, flux, watts, mounting height, aim per ``[[luminaire]]``
table) and :attr:`Scene.total_power_w` the installed power;
:func:`power_density` turns that into W/m^2 and W/m^2 per 100 lx;
:meth:`Scene.reference_power_density` gives the scene's one figure: the power of
:meth:`Scene.reference_luminaires` over the area of
:meth:`Scene.reference_surfaces` (EN 12464-1 and energy codes: the installed
power over the area lit; a room's is of its floor or work plane, not of each
surface: the desk top's own 1.3 m^2 would make a 152 W office read 119 W/m^2;
a road's is of one spacing's worth of luminaires over spacing x width,
EN 13201-5). The report always says which area and which luminaires it counted,
and warns (:func:`power_density_notes`) when it counts every luminaire while
some stand beyond the area (farther from it in plan than they are high).

The package holds one module per job: :mod:`~luxkit.scene.parse` (the TOML),
:mod:`~luxkit.scene.meshes` (mesh files and reflectances), :mod:`~luxkit.scene.model`
(:class:`Scene` and its computation), :mod:`~luxkit.scene.parts` (surfaces, luminaire
entries, the schedule), :mod:`~luxkit.scene.results`, :mod:`~luxkit.scene.limits`,
:mod:`~luxkit.scene.chunks` (dask tasks), :mod:`~luxkit.scene.diagnostics` (warnings),
:mod:`~luxkit.scene.gather` (the final gather), :mod:`~luxkit.scene.orientation`
(ceiling, walls, floor), :mod:`~luxkit.scene.observers` (UGR at an eye),
:mod:`~luxkit.scene.rooms` and :mod:`~luxkit.scene.objects` (rooms and solids from
dimensions), :mod:`~luxkit.scene.layout` (their tables, the surfaces that know the
room, the points inside objects), :mod:`~luxkit.scene.requirements` (EN 12464-1:2021),
:mod:`~luxkit.scene.compliance` and :mod:`~luxkit.scene.maintenance` (CIE 97).
"""

from __future__ import annotations

from ..photometry import input_watts
from .chunks import CHUNK_POINTS
from .compliance import ComplianceCheck
from .diagnostics import CHECK_POINTS, dark_warnings, lit_from_behind, power_density_notes
from .gather import AROUND_DIRECTIONS, EXACT_GATHER_PAIRS, gather
from .limits import ResourceEstimate, ResourceLimits
from .maintenance import MaintenanceFactors
from .meshes import MESH_FORMATS
from .model import Scene
from .observers import SEATED_EYE_HEIGHT_M, Observer, ObserverUGR, observer_glare
from .orientation import FACING_DEG, ORIENTATIONS, face_orientation, room_orientation
from .parse import load_scene, parse_scene
from ._tables import ParseHook, TableReader
from .parts import LuminaireEntry, ScheduleRow, SceneSurface, power_density, tilt_files
from .requirements import EN12464_2021, Requirement, TaskRow, requirement_of
from .results import SceneResult

__all__ = ["Scene", "SceneSurface", "SceneResult", "LuminaireEntry", "ScheduleRow",
           "ResourceLimits", "ResourceEstimate", "load_scene", "parse_scene", "input_watts",
           "power_density", "face_orientation", "room_orientation", "gather", "ORIENTATIONS",
           "Observer", "ObserverUGR", "observer_glare", "SEATED_EYE_HEIGHT_M", "dark_warnings",
           "lit_from_behind", "power_density_notes", "MESH_FORMATS", "Requirement",
           "requirement_of", "EN12464_2021", "TaskRow", "ComplianceCheck",
           "MaintenanceFactors", "ParseHook", "TableReader"]
