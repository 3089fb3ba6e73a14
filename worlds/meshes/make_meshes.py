#!/usr/bin/env python3
"""Writes table.stl, shelf.obj and bin.dae: the obstacle meshes of the bundled scenes, each a few
axis-aligned boxes in metres, z up, origin on the floor below the object's centre.

Run from anywhere: python3 worlds/meshes/make_meshes.py (standard library only). The output is
deterministic: running it again rewrites the same bytes.
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))

# (name, centre, half-extents) [m]
TABLE = [("top", (0.0, 0.0, 0.74), (0.6, 0.4, 0.02))] + [
    ("leg_%d" % k, (sx * 0.55, sy * 0.35, 0.36), (0.025, 0.025, 0.36))
    for k, (sx, sy) in enumerate([(-1, -1), (1, -1), (1, 1), (-1, 1)])
]
SHELF = [
    ("side_left", (-0.39, 0.0, 0.8), (0.01, 0.175, 0.8)),
    ("side_right", (0.39, 0.0, 0.8), (0.01, 0.175, 0.8)),
    ("back", (0.0, 0.17, 0.8), (0.38, 0.005, 0.8)),
] + [
    ("board_%d" % k, (0.0, -0.005, z), (0.38, 0.17, 0.01))
    for k, z in enumerate([0.01, 0.55, 1.1, 1.59])
]
BIN = [
    ("bottom", (0.0, 0.0, 0.005), (0.2, 0.15, 0.005)),
    ("wall_left", (-0.195, 0.0, 0.105), (0.005, 0.15, 0.095)),
    ("wall_right", (0.195, 0.0, 0.105), (0.005, 0.15, 0.095)),
    ("wall_front", (0.0, -0.145, 0.105), (0.19, 0.005, 0.095)),
    ("wall_back", (0.0, 0.145, 0.105), (0.19, 0.005, 0.095)),
]

# Corner k of a box has signs (x: bit 0, y: bit 1, z: bit 2); the faces are quads
# counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
QUADS = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]
NORMALS = [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1)]


def corners(centre, half):
    return [
        tuple(c + (h if (k >> axis) & 1 else -h) for axis, (c, h) in enumerate(zip(centre, half)))
        for k in range(8)
    ]


def num(x):
    text = "%.6f" % x
    text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def vec(v):
    return " ".join(num(x) for x in v)


def write_stl(path, boxes):
    lines = ["solid table"]
    for _, centre, half in boxes:
        v = corners(centre, half)
        for quad, normal in zip(QUADS, NORMALS):
            for tri in ((quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])):
                lines.append("facet normal " + vec(normal))
                lines.append("  outer loop")
                lines += ["    vertex " + vec(v[i]) for i in tri]
                lines.append("  endloop")
                lines.append("endfacet")
    lines.append("endsolid table")
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def write_obj(path, boxes):
    lines = ["# shelf: boxes in metres, z up (worlds/meshes/make_meshes.py)"]
    first = 1
    for name, centre, half in boxes:
        lines.append("o " + name)
        lines += ["v " + vec(c) for c in corners(centre, half)]
        lines += ["f " + " ".join(str(first + i) for i in quad) for quad in QUADS]
        first += 8
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def write_dae(path, boxes):
    # One geometry per box centred on its node, placed by the node's <translate>.
    geometries, nodes = [], []
    for name, centre, half in boxes:
        v = corners((0.0, 0.0, 0.0), half)
        positions = " ".join(vec(c) for c in v)
        triangles = " ".join(
            "%d %d %d %d %d %d" % (q[0], q[1], q[2], q[0], q[2], q[3]) for q in QUADS
        )
        geometries.append(
            '    <geometry id="{n}" name="{n}"><mesh>\n'
            '      <source id="{n}-positions"><float_array id="{n}-positions-array" count="24">'
            "{p}</float_array>\n"
            '        <technique_common><accessor source="#{n}-positions-array" count="8" stride="3">'
            '<param name="X" type="float"/><param name="Y" type="float"/>'
            '<param name="Z" type="float"/></accessor></technique_common></source>\n'
            '      <vertices id="{n}-vertices"><input semantic="POSITION" source="#{n}-positions"/>'
            "</vertices>\n"
            '      <triangles count="12"><input semantic="VERTEX" source="#{n}-vertices" offset="0"/>'
            "<p>{t}</p></triangles>\n"
            "    </mesh></geometry>".format(n=name, p=positions, t=triangles)
        )
        nodes.append(
            '      <node id="{n}-node" name="{n}"><translate>{c}</translate>'
            '<instance_geometry url="#{n}"/></node>'.format(n=name, c=vec(centre))
        )
    text = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">\n'
        '  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>\n'
        "  <library_geometries>\n" + "\n".join(geometries) + "\n  </library_geometries>\n"
        '  <library_visual_scenes>\n    <visual_scene id="bin" name="bin">\n'
        + "\n".join(nodes)
        + "\n    </visual_scene>\n  </library_visual_scenes>\n"
        '  <scene><instance_visual_scene url="#bin"/></scene>\n'
        "</COLLADA>\n"
    )
    with open(path, "w", newline="\n") as f:
        f.write(text)


if __name__ == "__main__":
    write_stl(os.path.join(HERE, "table.stl"), TABLE)
    write_obj(os.path.join(HERE, "shelf.obj"), SHELF)
    write_dae(os.path.join(HERE, "bin.dae"), BIN)
