"""The scene guide's key tables: every key the scene parser accepts, described.

The keys come from the parser (:func:`luxkit.scene.parse.scene_keys` with the hooks of
:data:`HOOKS`: the sets it checks each table against, the emergency tables included); their unit, default, meaning and example come from
:data:`DESCRIPTIONS` below. :func:`tables_markdown` refuses a key the parser accepts that
has no description here (and a description of a key the parser does not accept), so the
guide cannot fall behind the parser.
"""

from __future__ import annotations

def parser_keys() -> dict:
    """Every key the scene parser accepts, by table, with the domain packages' hooks."""
    from luxkit.emergency import EMERGENCY_HOOK
    from luxkit.scene.parse import scene_keys

    return scene_keys((EMERGENCY_HOOK,))


#: Where each table is written in a file, and what it is.
TABLES = {
    "": ("top level", "the scene as a whole"),
    "maintenance": ("[maintenance]", "the maintenance factor as CIE 97:2005's product "
                                     "LLMF x LSF x LMF x RSMF (instead of "
                                     "`maintenance_factor`)"),
    "requirement": ("requirement = {...}", "what a surface, or at the top of the file the "
                                           "whole scene, must reach (EN 12464-1:2021)"),
    "mesh": ("[[mesh]]", "a mesh file: a room, furniture, an obstacle"),
    "mesh.reflectance": ("[[mesh]] reflectance = {...}", "a mesh's reflectance by the place "
                                                        "of its faces in the room"),
    "room": ("[[room]]", "a room built from its dimensions (normals face inwards)"),
    "room.reflectance": ("[[room]] reflectance = {...}", "a room's reflectance by part"),
    "room.opening": ("[[room.opening]]", "a window or door cut out of a room's wall (an "
                                         "open hole)"),
    "box": ("[[box]]", "furniture, racks, columns: a box from its dimensions"),
    "cylinder": ("[[cylinder]]", "a vertical cylinder: a round column, a tank"),
    "array": ("array = {...}", "copies of a `[[luminaire]]`, `[[box]]` or `[[cylinder]]` "
                               "on a grid along +x and +y"),
    "luminaire": ("[[luminaire]]", "a luminaire file placed and aimed, once or as an array"),
    "surface": ("[[surface]]", "a calculation surface: a grid, a mesh, a work plane over a "
                               "room, or a part of a room"),
    "surface.grid": ("[[surface]] grid = {...}", "a rectangular grid of calculation points"),
    "observer": ("[[observer]]", "an eye at which the report gives UGR (CIE 117)"),
    "emergency": ("[emergency]", "emergency lighting: the rule sets checked and the duration "
                                 "(`luxkit emergency`)"),
    "escape_route": ("[[escape_route]]", "an escape route: its centre line on the floor and "
                                         "its width (`luxkit emergency`)"),
    "open_area": ("[[open_area]]", "an open (anti-panic) area: a polygon on the floor "
                                   "(`luxkit emergency`)"),
    "high_risk_area": ("[[high_risk_area]]", "a high-risk task area and its normal "
                                             "illuminance (`luxkit emergency`)"),
    "safety_point": ("[[safety_point]]", "safety equipment or a first-aid point whose face "
                                         "needs vertical illuminance (`luxkit emergency`)"),
}

# (type and unit, default, meaning, example): "required" as the default marks a key the
# table must have.
DESCRIPTIONS: dict[str, dict[str, tuple[str, str, str, str]]] = {
    "": {
        "title": ("text", '""', "the project's title, shown in the report", '"Office 2.14"'),
        "point_source": ("true / false", "false", "every luminaire a point at its photometric "
                         "centre, also near its luminous opening (by default a point nearer "
                         "than about 17 times the opening's size is lit by the opening, cut "
                         "into sub-sources)", "true"),
        "maintenance_factor": ("number in (0, 1]", "1", "the maintenance factor every "
                               "luminaire's light is multiplied by (a `[[luminaire]]`'s own "
                               "replaces it)", "0.8"),
        "maintenance": ("table", "none", "CIE 97 factors whose product is the maintenance "
                        "factor (give this or `maintenance_factor`)", "see below"),
        "requirement": ("table", "none", "a requirement for the whole scene: the task areas, "
                        "cylindrical surfaces, room parts, observers and luminaires are "
                        "checked against it", '{ task = "34.2" }'),
        "power_density_area": ("name or list of names", "the largest upward planar surface "
                               "and the upward grids in its plane", "the `[[surface]]`(s) "
                               "whose area the power density (W/m²) is of; grids must not "
                               "overlap", '"work plane"'),
        "power_density_luminaires": ("list of names", "all luminaires", "the luminaires whose "
                                     "power the power density counts: a `[[luminaire]]` name "
                                     "(all its copies) or `NAME[k]` (one copy of an array, k "
                                     "from 0)", '["pole[1]"]'),
        "mesh": ("array of tables", "none", "the mesh files", "`[[mesh]]`"),
        "room": ("array of tables", "none", "rooms from dimensions", "`[[room]]`"),
        "box": ("array of tables", "none", "boxes from dimensions", "`[[box]]`"),
        "cylinder": ("array of tables", "none", "vertical cylinders", "`[[cylinder]]`"),
        "luminaire": ("array of tables", "none", "the luminaires", "`[[luminaire]]`"),
        "surface": ("array of tables", "none", "the calculation surfaces", "`[[surface]]`"),
        "observer": ("array of tables", "none", "the eyes for UGR", "`[[observer]]`"),
        "emergency": ("table", "both EN 1838 editions", "emergency settings (read by "
                      "`luxkit emergency` only)", "`[emergency]`"),
        "escape_route": ("array of tables", "none", "escape routes (`luxkit emergency`)",
                         "`[[escape_route]]`"),
        "open_area": ("array of tables", "none", "open areas (`luxkit emergency`)",
                      "`[[open_area]]`"),
        "high_risk_area": ("array of tables", "none", "high-risk task areas "
                           "(`luxkit emergency`)", "`[[high_risk_area]]`"),
        "safety_point": ("array of tables", "none", "safety equipment points "
                         "(`luxkit emergency`)", "`[[safety_point]]`"),
    },
    "maintenance": {
        "llmf": ("number in (0, 1]", "required", "lamp lumen maintenance factor (the light "
                 "source's flux at the end of the interval)", "0.9"),
        "lsf": ("number in (0, 1]", "required", "lamp survival factor (the share still "
                "burning)", "1.0"),
        "lmf": ("number in (0, 1]", "required", "luminaire maintenance factor (dirt in the "
                "luminaire: its type, the room, the cleaning interval)", "0.89"),
        "rsmf": ("number in (0, 1]", "required", "room surface maintenance factor (dirt on "
                 "the room's surfaces)", "0.94"),
        "sources": ("table of texts by factor", "none", "where each factor comes from "
                    "(cited in the report)", '{ llmf = "LED datasheet L90 at 50 kh" }'),
    },
    "requirement": {
        "task": ("text", "none", "an EN 12464-1:2021 ref. no. luxkit ships "
                 "(`luxkit.scene.EN12464_2021`): its Em and U0, and Ra and UGR_L where two "
                 "sources agree; a number given beside it replaces the row's", '"34.2"'),
        "Em": ("lx", "none", "maintained illuminance, checked against the surface's Eavg",
               "500"),
        "U0": ("number in [0, 1]", "none", "uniformity Emin / Eavg", "0.6"),
        "UGR_L": ("UGR", "none", "the highest UGR at the `[[observer]]`s must not exceed it",
                  "19"),
        "Ra": ("number", "none", "the lowest colour rendering index of the luminaires must "
               "reach it", "80"),
        "Ez": ("lx", "none", "mean cylindrical illuminance (a surface with mode = "
               '"cylindrical")', "50"),
        "Em_wall": ("lx", "none", "mean illuminance on the walls (`part = \"walls\"` "
                    "surfaces)", "75"),
        "U0_wall": ("number in [0, 1]", "none", "uniformity on the walls", "0.1"),
        "Em_ceiling": ("lx", "none", "mean illuminance on the ceiling", "50"),
        "U0_ceiling": ("number in [0, 1]", "none", "uniformity on the ceiling", "0.1"),
    },
    "mesh": {
        "name": ("text", "required", "the mesh's name (surfaces name it with `mesh = ...`)",
                 '"room"'),
        "file": ("path", "required", "a `.ply`, `.stl`, `.obj`, `.off`, `.glb` or `.gltf` "
                 "file, or a `.gldf` / `.l3d` (the luminaire's L3D model), in metres, inside "
                 "the scene's folder", '"room.ply"'),
        "transform": ("4 x 4 matrix", "identity", "placed by this matrix (m)",
                      "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"),
        "casts_shadows": ("true / false", "true", "whether it blocks light (a reflecting mesh "
                          "must)", "true"),
        "reflectance": ("number in [0, 1] or table", "none (absorbs all light)", "diffuse "
                        "photopic reflectance, or one by face place (below)", "0.5"),
        "solid": ('true / false / "auto"', '"auto"', "a solid object: grid points inside it "
                  "are left out; auto: a closed, outward mesh around no luminaire", '"auto"'),
    },
    "mesh.reflectance": {
        "ceiling": ("number in [0, 1]", "required if the mesh has ceiling faces",
                    "horizontal faces with the scene's meshes below and none above", "0.7"),
        "walls": ("number in [0, 1]", "required if the mesh has wall faces", "faces more than "
                  "45° from horizontal", "0.5"),
        "floor": ("number in [0, 1]", "required if the mesh has floor faces", "horizontal "
                  "faces with meshes above and none below", "0.2"),
    },
    "room": {
        "name": ("text", "required", "the room's name (surfaces name it with `over` or "
                 "`room`)", '"office"'),
        "size": ("[L, W, H] m", "give size or corners", "a rectangular room: length along x, "
                 "width along y, height", "[6.0, 4.0, 2.8]"),
        "origin": ("[x, y, z] m", "[0, 0, 0]", "with size: the floor corner the room starts "
                   "from", "[0.0, 0.0, 0.0]"),
        "corners": ("[[x, y], ...] m", "give size or corners", "the floor outline; wall k "
                    "runs from corner k to corner k + 1", "[[0, 0], [8, 0], [8, 4], [0, 4]]"),
        "height": ("m", "required with corners", "the room's height", "3.0"),
        "floor_z": ("m", "0", "with corners: the floor's height", "0.0"),
        "reflectance": ("number in [0, 1] or table", "none (absorbs)", "one number, or by part",
                        "{ ceiling = 0.7, walls = 0.5, floor = 0.2 }"),
        "opening": ("array of tables", "none", "windows and doors", "`[[room.opening]]`"),
        "casts_shadows": ("true / false", "true", "whether it blocks light (a reflecting room "
                          "must)", "true"),
    },
    "room.reflectance": {
        "ceiling": ("number in [0, 1]", "required", "the ceiling's reflectance", "0.7"),
        "walls": ("number in [0, 1]", "required", "the walls' reflectance", "0.5"),
        "floor": ("number in [0, 1]", "required", "the floor's reflectance", "0.2"),
    },
    "room.opening": {
        "wall": ("integer", "required", "the wall it is cut from, from 1: wall k runs from "
                 "corner k to corner k + 1; in a `size` room wall 1 lies along y = y0 and "
                 "wall 2 along x = x0 + L",
                 "1"),
        "position": ("[along, sill] m", "required", "from the wall's first corner along it, "
                     "and the sill height", "[1.5, 0.9]"),
        "size": ("[width, height] m", "required", "the opening's width and height",
                 "[3.0, 1.3]"),
        "kind": ('"window" / "door"', '"window"', "a label", '"door"'),
    },
    "box": {
        "name": ("text", "required", "the object's name", '"desk"'),
        "position": ("[x, y, z] m", "required", "the centre of its base", "[3.0, 2.0, 0.0]"),
        "size": ("[x, y, z] m", "required", "along its own x, y and z", "[1.6, 0.8, 0.75]"),
        "rotation_deg": ("°", "0", "turned about the vertical, counterclockwise seen from "
                         "above", "30.0"),
        "reflectance": ("number in [0, 1]", "none (absorbs)", "diffuse reflectance", "0.4"),
        "casts_shadows": ("true / false", "true", "whether it blocks light", "true"),
        "solid": ("true / false", "true", "grid points inside it are left out of the "
                  "statistics", "true"),
        "array": ("table", "one copy", "copies on a grid", "{ count = [4, 2], "
                  "spacing = [2.8, 2.0] }"),
    },
    "cylinder": {
        "name": ("text", "required", "the object's name", '"column"'),
        "position": ("[x, y, z] m", "required", "the centre of its base", "[6.25, 2.75, 0.0]"),
        "radius": ("m", "required", "its radius", "0.2"),
        "height": ("m", "required", "its height", "3.0"),
        "sections": ("integer", "32", "sides of the prism that draws it", "48"),
        "reflectance": ("number in [0, 1]", "none (absorbs)", "diffuse reflectance", "0.5"),
        "casts_shadows": ("true / false", "true", "whether it blocks light", "true"),
        "solid": ("true / false", "true", "grid points inside it are left out", "true"),
        "array": ("table", "one copy", "copies on a grid", "{ count = [2, 1], "
                  "spacing = [5.0, 0.0] }"),
    },
    "array": {
        "count": ("[nx, ny] integers ≥ 1", "required", "copies along +x and +y (x fastest; "
                  "the copies of a luminaire are named NAME[k], k from 0)", "[3, 2]"),
        "spacing": ("[dx, dy] m", "required", "the distance between copies (a luminaire's "
                    "aim point moves with it)", "[2.0, 2.5]"),
    },
    "luminaire": {
        "name": ("text", "the file's stem", "the luminaire's name in the schedule",
                 '"downlights"'),
        "file": ("path", "required", "an IES, EULUMDAT, TM-33 or GLDF file inside the scene's "
                 "folder", '"luminaires/downlight.ies"'),
        "position": ("[x, y, z] m", "required", "the photometric centre", "[1.0, 1.0, 2.7]"),
        "aim": ("[x, y, z] m", "straight down", "a target point the photometric axis "
                "(γ = 0) points at (give aim or direction)", "[1.0, 1.0, 0.0]"),
        "direction": ("[x, y, z]", "[0, 0, -1]", "the photometric axis's direction (any "
                      "length)", "[0, 0, -1]"),
        "spin_deg": ("°", "0", "turn about the aim, right-handed about the aim vector: for a "
                     "downlight +90 turns C0 from +x to -y (clockwise seen from above)",
                     "-90"),
        "flux_lm": ("lm", "the file's", "a luminaire flux override (the intensities are "
                    "scaled to it)", "3000"),
        "flux": ("lm", "the file's", "the same as `flux_lm` (give one of them)", "3000"),
        "maintenance_factor": ("number in (0, 1]", "the scene's", "replaces the scene's factor "
                               "for these luminaires (applied once, never multiplied by the "
                               "scene's)", "0.9"),
        "array": ("table", "one copy", "copies on a grid", "{ count = [3, 2], "
                  "spacing = [2.0, 2.5] }"),
        "spectrum": ("text", "the file's own (TM-33, GLDF)", 'a blackbody ("3000K"), a CIE '
                     'illuminant ("D65", "LED-B3") or an SPD file ("led.csv"); with spectra '
                     "the report adds melanopic EDI", '"3000K"'),
        "ra": ("number 0..100", "the file's lamp data, when a number", "colour rendering "
               "index, checked against a requirement's Ra", "80"),
        "point_source": ("true / false", "the scene's `point_source`", "this luminaire a "
                         "point source everywhere (false: its luminous opening lights the "
                         "points near it)", "true"),
        "emergency": ("true / false", "false (true for a .gldf with emergency emitters)",
                      "`luxkit emergency`: the file itself is the emergency photometry",
                      "true"),
        "emergency_file": ("path", "none", "`luxkit emergency`: the emergency-mode "
                           "photometry, placed in the same pose (a .gldf gives its emergency "
                           "emitters)", '"em.ldt"'),
        "emergency_factor": ("number in (0, 1]", "none", "`luxkit emergency`: the emergency "
                             "ballast lumen factor on the normal file (give this or "
                             "emergency_file)", "0.1"),
        "rated_duration_h": ("h", "none", "`luxkit emergency`: the rated duration "
                             "(EN 60598-2-22 marking), checked against the duration asked",
                             "3"),
        "end_of_duration_factor": ("number in (0, 1]", "1 (with a warning under NFPA 101)",
                                   "`luxkit emergency`: light at the end of the rated "
                                   "duration over light at its start", "0.9"),
    },
    "surface": {
        "name": ("text", "required", "the surface's name in the report", '"work plane"'),
        "grid": ("table", "give exactly one of grid, mesh, over, room", "a rectangular grid "
                 "(below)", "{ origin = [0, 0, 0.8], u = [6, 0, 0], v = [0, 4, 0] }"),
        "mesh": ("name", "give exactly one of grid, mesh, over, room", "a `[[mesh]]`: one "
                 "point per face or vertex", '"desk"'),
        "over": ("name", "give exactly one of grid, mesh, over, room", "a work plane over a "
                 "`[[room]]`'s floor outline, less the border band", '"office"'),
        "room": ("name", "give exactly one of grid, mesh, over, room", "a `[[room]]`'s own "
                 "faces (with `part`)", '"office"'),
        "part": ('"walls" / "ceiling" / "floor"', "required with room", "which faces of the "
                 "room", '"walls"'),
        "wall": ("integer", "all walls", 'with part = "walls": one wall', "1"),
        "height": ("m", "0.8", "with over: the work plane's height above the room's floor",
                   "0.75"),
        "spacing": ('m or "auto"', '"auto"', "with over: the grid spacing; auto is "
                    "EN 12464-1's p = 0.2 x 5^log10(d)", "0.25"),
        "border": ("m", "0 (grid), 0.5 (over)", "leave out a band this wide along the sides "
                   "(EN 12464-1); the auto spacing and the area are of the rest", "0.5"),
        "normal": ("[x, y, z]", "u x v", "grids: the side the points face (semicylindrical: "
                   "the direction the half-cylinders face)", "[0, 0, 1]"),
        "at": ('"faces" / "vertices"', '"faces"', "mesh and room surfaces: a point at each "
               "face centre or each vertex", '"vertices"'),
        "max_edge": ('m, "auto" or "none"', '"auto"', "mesh and room surfaces: subdivide to "
                     "this edge length; auto: EN 12464-1's spacing of the mesh's two longest "
                     "sides; none: the mesh as given", "0.1"),
        "flip": ("true / false", "false", "mesh surfaces: reverse the normals", "true"),
        "mode": ('"planar" / "cylindrical" / "semicylindrical"', '"planar"', "the "
                 "illuminance kind at each point", '"cylindrical"'),
        "axis": ("[x, y, z]", "[0, 0, 1]", "cylindrical modes: the cylinders' axis",
                 "[0, 0, 1]"),
        "keep_inside": ("true / false", "false", "count points inside solid objects too (with "
                        "a warning)", "true"),
        "requirement": ("table", "none", "what this surface must reach (the keys below)",
                        '{ Em = 500, U0 = 0.6 }'),
    },
    "surface.grid": {
        "origin": ("[x, y, z] m", "required", "a corner of the grid", "[0.0, 0.0, 0.8]"),
        "u": ("[x, y, z] m", "required", "the first side, from the origin", "[6, 0, 0]"),
        "v": ("[x, y, z] m", "required", "the second side; the points face u x v unless "
              "`normal` says otherwise", "[0, 4, 0]"),
        "spacing": ('m or "auto"', '"auto"', "the distance between points; auto: "
                    "EN 12464-1's p = 0.2 x 5^log10(d), at most 10 m", "0.25"),
        "normal": ("[x, y, z]", "u x v", "the side the points face (also allowed on the "
                   "surface)", "[0, 0, 1]"),
        "border": ("m", "0", "a band left out along all four sides (also allowed on the "
                   "surface, not both)", "0.5"),
    },
    "observer": {
        "name": ("text", "observer k", "the eye's name in the report", '"desk 1"'),
        "position": ("[x, y] or [x, y, z] m", "required", "with x, y the eye is eye_height "
                     "above z = 0; with x, y, z the eye itself", "[2.0, 0.5]"),
        "eye_height": ("m", "1.2 (seated)", "with a 2-number position: the eye's height "
                       "(1.6 standing)", "1.6"),
        "view": ("[x, y, z]", "required", "the line of sight (its horizontal part is used)",
                 "[0, 1, 0]"),
        "background_luminance": ("cd/m²", "E_indirect / π at the eye", "the background "
                                 "luminance L_b of the UGR formula; without it the scene "
                                 "needs reflectances", "40.0"),
    },
    "emergency": {
        "rules": ("rule set or list", '["en1838-2013", "en1838-2024"]', "the rule sets "
                  "checked (`luxkit.emergency.RULE_SETS`: EN 1838:2013, EN 1838:2024, "
                  "NFPA 101)", '["en1838-2013", "nfpa101"]'),
        "duration_h": ("h", "the rule set's own (EN 1838: 1 h, NFPA 101: 1.5 h)", "the "
                       "duration the building's rules ask", "3"),
    },
    "escape_route": {
        "name": ("text", "route k", "the route's name in the report", '"corridor"'),
        "points": ("[[x, y], ...] m", "required", "the centre line on the floor through its "
                   "bends (at least 2 points)", "[[0.5, 1.0], [20.0, 1.0]]"),
        "width": ("m", "required", "the route's width", "2.0"),
        "z": ("m", "0", "the floor level", "0.0"),
        "level": ("true / false", "true", "false for stairs and ramps", "true"),
        "step": ("m", "0.1", "the spacing of the calculation points along the route", "0.1"),
    },
    "open_area": {
        "name": ("text", "open area k", "the area's name in the report", '"hall"'),
        "polygon": ("[[x, y], ...] m", "required", "the floor outline (at least 3 points)",
                    "[[0, 0], [12, 0], [12, 8], [0, 8]]"),
        "z": ("m", "0", "the floor level", "0.0"),
        "border": ("m", "0.5", "the band along the outline left out (EN 1838:2013 4.3.1)",
                   "0.5"),
        "spacing": ("m", "0.25", "the grid spacing", "0.25"),
    },
    "high_risk_area": {
        "name": ("text", "high-risk area k", "the area's name in the report", '"lathe"'),
        "polygon": ("[[x, y], ...] m", "required", "the task area's outline",
                    "[[2, 2], [4, 2], [4, 3], [2, 3]]"),
        "task_illuminance": ("lx", "required", "the task's normal maintained illuminance "
                             "(the emergency level must reach 10 % of it)", "500"),
        "z": ("m", "0", "the reference plane's height", "0.85"),
        "border": ("m", "0", "a band along the outline left out", "0.0"),
        "spacing": ("m", "0.25", "the grid spacing", "0.25"),
    },
    "safety_point": {
        "name": ("text", "safety point k", "the point's name in the report",
                 '"extinguisher 1"'),
        "position": ("[x, y, z] m", "required", "a point on the equipment's face",
                     "[6.0, 0.0, 1.2]"),
        "facing": ("[x, y, z]", "required", "the horizontal direction its face looks",
                   "[0, 1, 0]"),
        "kind": ("text", '"safety equipment"', "a label: \"fire-fighting\", \"first aid\", "
                 "\"call point\", ...", '"fire-fighting"'),
    },
}


def check_complete() -> None:
    """Raise when the parser accepts a key :data:`DESCRIPTIONS` lacks, or the other way."""
    problems = []
    SCENE_KEYS = parser_keys()
    for table, keys in SCENE_KEYS.items():
        described = set(DESCRIPTIONS.get(table, {}))
        for key in sorted(keys - described):
            problems.append(f"{TABLES.get(table, (table,))[0]}: key {key!r} has no "
                            "description in docs/_ext/scene_keys.py")
        for key in sorted(described - keys):
            problems.append(f"{TABLES.get(table, (table,))[0]}: {key!r} is described but "
                            "the parser does not accept it")
    for table in sorted(set(DESCRIPTIONS) - set(SCENE_KEYS)):
        problems.append(f"table {table!r} is described but the parser has no such table")
    if problems:
        raise ValueError("the scene guide's key tables are out of date:\n  "
                         + "\n  ".join(problems))


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def table_markdown(table: str) -> str:
    """One table's keys as a Markdown table (required keys first, then by name)."""
    SCENE_KEYS = parser_keys()
    rows = DESCRIPTIONS[table]
    order = sorted(SCENE_KEYS[table], key=lambda k: (rows[k][1] != "required", k))
    lines = ["| key | unit / type | default | meaning | example |",
             "|---|---|---|---|---|"]
    for key in order:
        unit, default, meaning, example = rows[key]
        ex = example if example.startswith("`") or example == "see below" else f"`{example}`"
        lines.append(f"| `{key}` | {_cell(unit)} | {_cell(default)} | {_cell(meaning)} | "
                     f"{_cell(ex)} |")
    return "\n".join(lines)


def tables_markdown() -> str:
    """Every table's keys, each under a heading, in :data:`TABLES` order."""
    check_complete()
    out = []
    for table, (written, what) in TABLES.items():
        out += [f"### `{written}`", "", f"{what[0].upper()}{what[1:]}.", "",
                table_markdown(table), ""]
    return "\n".join(out)
