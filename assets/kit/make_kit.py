#!/usr/bin/env python3
"""Greeble's own kit of parts and a hull to greeble, written as plain geometry.

Run from the repository root:

    python3 assets/kit/make_kit.py            # writes assets/kit/*.obj and hull.glb
    python3 assets/kit/make_kit.py --example  # also rebuilds assets/examples/hull.json
                                              # with target/debug/greeble import

Every part is built from a few helpers (prisms, boxes, lathed profiles) and
written as OBJ polygons (quads and n-gons stay whole, so the `faces`
selection finds the faces a modeller would). Units are arbitrary: Greeble
fits every mesh to its unit frame (largest half-extent 1), so a part's size
is the detail's `size`. +Y is each part's up: it is the direction turned
onto the normal of the face the part stands on. The hull is also written as
GLB (triangles, so its faces are the coplanar regions) to exercise glTF.
"""

import json
import math
import os
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


class Mesh:
    """Vertices and polygons (lists of vertex indices, counter-clockwise seen from outside)."""

    def __init__(self):
        self.vertices = []
        self.faces = []

    def vertex(self, x, y, z):
        self.vertices.append((round(x, 5) + 0.0, round(y, 5) + 0.0, round(z, 5) + 0.0))
        return len(self.vertices) - 1

    def face(self, *corners):
        self.faces.append(list(corners))

    def extend(self, other):
        base = len(self.vertices)
        self.vertices.extend(other.vertices)
        self.faces.extend([[base + i for i in f] for f in other.faces])
        return self


def ring(n, radius, y, phase=0.0, scale_z=1.0):
    return [(radius * math.cos(phase + 2 * math.pi * k / n), y, scale_z * radius * math.sin(phase + 2 * math.pi * k / n)) for k in range(n)]


def lathe(profile, n, phase=0.0, cap_bottom=True, cap_top=True):
    """Turns a profile of (radius, y) points, bottom to top, about +Y."""
    m = Mesh()
    rings = [[m.vertex(*p) for p in ring(n, r, y, phase)] for r, y in profile]
    for lower, upper in zip(rings, rings[1:]):
        for k in range(n):
            a, b = lower[k], lower[(k + 1) % n]
            c, d = upper[(k + 1) % n], upper[k]
            m.face(a, d, c, b)
    if cap_bottom:
        m.face(*rings[0])
    if cap_top:
        m.face(*reversed(rings[-1]))
    return m


def box(x0, y0, z0, x1, y1, z1):
    m = Mesh()
    v = [m.vertex(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    # v index: x + 2y + 4z
    for quad in ([0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]):
        m.face(*[v[i] for i in quad])
    return m


def bolt():
    """A hexagonal head on a washer."""
    washer = lathe([(1.0, 0.0), (1.0, 0.15)], 16)
    head = lathe([(0.8, 0.15), (0.8, 0.75), (0.6, 0.9)], 6, phase=math.pi / 6)
    return washer.extend(head)


def vent():
    """A frame with five slats."""
    m = box(-1.0, 0.0, -0.7, 1.0, 0.12, 0.7)
    for k in range(5):
        z = -0.5 + 0.25 * k
        m.extend(box(-0.85, 0.12, z - 0.07, 0.85, 0.3, z + 0.07))
    return m


def panel():
    """A plate with a bevelled top: the top face is smaller than the bottom."""
    m = Mesh()
    bottom = [m.vertex(x, 0.0, z) for x, z in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    top = [m.vertex(0.9 * x, 0.12, 0.9 * z) for x, z in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    m.face(*bottom)
    m.face(*reversed(top))
    for k in range(4):
        a, b = bottom[k], bottom[(k + 1) % 4]
        m.face(a, top[k], top[(k + 1) % 4], b)
    return m


def pipe_segment():
    """A pipe along +Y with a flange at each end."""
    profile = [(0.5, -1.0), (0.5, -0.85), (0.35, -0.85), (0.35, 0.85), (0.5, 0.85), (0.5, 1.0)]
    return lathe(profile, 12)


def antenna_dish():
    """A shallow dish on a mast."""
    mast = lathe([(0.08, 0.0), (0.08, 0.6)], 8)
    dish = lathe([(0.1, 0.6), (0.5, 0.68), (0.8, 0.82), (1.0, 1.0)], 16, cap_bottom=True, cap_top=True)
    return mast.extend(dish)


def hatch():
    """A round hatch with a handle."""
    lid = lathe([(1.0, 0.0), (1.0, 0.1), (0.85, 0.16)], 16)
    return lid.extend(box(-0.5, 0.16, -0.06, 0.5, 0.28, 0.06))


def hull():
    """A ship hull lofted along Z: thirteen sections of ten sides, the deck split in four lanes."""
    def width(t):
        return 0.25 + 1.25 * math.sin(math.pi * min(1.0, 0.15 + 0.95 * t)) ** 0.7

    def height(t):
        return 0.35 + 0.75 * math.sin(math.pi * min(1.0, 0.1 + 0.9 * t)) ** 0.5

    count = 13
    sections = [(-4.0 + 8.5 * i / (count - 1), width(i / (count - 1)), height(i / (count - 1))) for i in range(count)]
    # Each section's outline, counter-clockwise seen from +Z: the deck is the top edge.
    shape = [(1.0, -0.4), (1.0, 0.5), (0.8, 1.0), (0.4, 1.0), (0.0, 1.0), (-0.4, 1.0), (-0.8, 1.0), (-1.0, 0.5),
             (-1.0, -0.4), (-0.7, -0.9), (0.7, -0.9)]
    m = Mesh()
    rings = []
    for z, w, h in sections:
        rings.append([m.vertex(w * x, h * y, z) for x, y in shape])
    n = len(shape)
    for back, front in zip(rings, rings[1:]):
        for k in range(n):
            a, b = back[k], back[(k + 1) % n]
            c, d = front[(k + 1) % n], front[k]
            m.face(a, b, c, d)
    m.face(*reversed(rings[0]))
    m.face(*rings[-1])
    return m


def write_obj(path, mesh, name):
    with open(path, 'w', encoding='utf-8') as f:
        f.write(f'# {name}: generated by assets/kit/make_kit.py; edit the script, not this file.\n')
        f.write(f'o {name}\n')
        for x, y, z in mesh.vertices:
            f.write(f'v {x:g} {y:g} {z:g}\n')
        for face in mesh.faces:
            f.write('f ' + ' '.join(str(i + 1) for i in face) + '\n')


def write_glb(path, mesh, name):
    """The mesh as a GLB of triangles (fans of its polygons)."""
    positions = b''.join(struct.pack('<3f', *v) for v in mesh.vertices)
    triangles = [i for face in mesh.faces for k in range(1, len(face) - 1) for i in (face[0], face[k], face[k + 1])]
    indices = b''.join(struct.pack('<H', i) for i in triangles)
    indices += b'\0' * (-len(indices) % 4)
    lo = [min(v[k] for v in mesh.vertices) for k in range(3)]
    hi = [max(v[k] for v in mesh.vertices) for k in range(3)]
    doc = {
        'asset': {'version': '2.0', 'generator': 'assets/kit/make_kit.py'},
        'scene': 0,
        'scenes': [{'nodes': [0]}],
        'nodes': [{'name': name, 'mesh': 0}],
        'meshes': [{'name': name, 'primitives': [{'attributes': {'POSITION': 0}, 'indices': 1, 'material': 0}]}],
        'materials': [{'name': 'hull', 'pbrMetallicRoughness': {'baseColorFactor': [0.5, 0.55, 0.6, 1.0], 'metallicFactor': 0.3}}],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': len(mesh.vertices), 'type': 'VEC3', 'min': lo, 'max': hi},
            {'bufferView': 1, 'componentType': 5123, 'count': len(triangles), 'type': 'SCALAR'},
        ],
        'bufferViews': [
            {'buffer': 0, 'byteOffset': 0, 'byteLength': len(positions), 'target': 34962},
            {'buffer': 0, 'byteOffset': len(positions), 'byteLength': 2 * len(triangles), 'target': 34963},
        ],
        'buffers': [{'byteLength': len(positions) + len(indices)}],
    }
    text = json.dumps(doc, separators=(',', ':')).encode()
    text += b' ' * (-len(text) % 4)
    binary = positions + indices
    total = 12 + 8 + len(text) + 8 + len(binary)
    with open(path, 'wb') as f:
        f.write(struct.pack('<4sII', b'glTF', 2, total))
        f.write(struct.pack('<I4s', len(text), b'JSON') + text)
        f.write(struct.pack('<I4s', len(binary), b'BIN\0') + binary)


PARTS = {
    'bolt': bolt,
    'vent': vent,
    'panel': panel,
    'pipe-segment': pipe_segment,
    'antenna-dish': antenna_dish,
    'hatch': hatch,
}


def example():
    """assets/examples/hull.json: the hull, greebled with the kit, built with `greeble import`."""
    greeble = os.path.join(ROOT, 'target', 'debug', 'greeble')
    doc_path = os.path.join(ROOT, 'assets', 'examples', 'hull.json')
    if os.path.exists(doc_path):
        os.remove(doc_path)
    # The OBJ keeps the hull's quads as faces: one deck panel per quad.
    subprocess.run([greeble, 'import', os.path.join(HERE, 'hull.obj'), '--into', doc_path, '--id', 'hull'], check=True)
    for part in PARTS:
        subprocess.run([greeble, 'import', os.path.join(HERE, f'{part}.obj'), '--into', doc_path, '--id', part], check=True)
    with open(doc_path, encoding='utf-8') as f:
        doc = json.load(f)
    up = lambda angle: {'direction': [0, 1, 0], 'max_angle': angle}
    detail = lambda node_id, name, shape, selection, x, y, **more: dict(
        {'id': node_id, 'kind': 'detail', 'name': name, 'position': [x, y], 'shape': shape, 'selection': selection}, **more)
    doc['name'] = 'Greebled hull'
    doc['settings'] = {'seed': 7, 'max_depth': 8, 'min_size': 0, 'budget': 2000000}
    doc['nodes'] = [
        {'id': 'root', 'kind': 'root', 'position': [0, 0]},
        detail('hull', 'Hull', {'mesh': 'hull'}, {'kind': 'centre'}, 220, 0, size=4),
        detail('panels', 'Deck panels', {'mesh': 'panel'}, {'kind': 'faces', 'facing': up(0.3)}, 440, -160,
               size=[0.28, 0.05, 0.28], up=[0, 1, 0]),
        detail('bolts', 'Bolts', {'mesh': 'bolt'}, {'kind': 'scatter', 'n': 400, 'spacing': 0.04, 'facing': up(0.5)}, 440, -60,
               size=0.03, up=[0, 1, 0]),
        detail('vents', 'Side vents', {'mesh': 'vent'}, {'kind': 'faces', 'facing': {'direction': [1, 0, 0], 'max_angle': 0.3}}, 440, 40,
               size=[0.3, 0.05, 0.2], up=[0, 1, 0]),
        detail('vents-port', 'Port vents', {'mesh': 'vent'}, {'kind': 'faces', 'facing': {'direction': [-1, 0, 0], 'max_angle': 0.3}}, 440, 140,
               size=[0.3, 0.05, 0.2], up=[0, 1, 0]),
        detail('pipes', 'Edge pipes', {'mesh': 'pipe-segment'}, {'kind': 'edges', 'min_angle': 0.6, 'along_edge': True}, 440, 240,
               size=[0.05, 0.3, 0.05], up=[0, 1, 0], variation={'keep': 0.5}),
        detail('dishes', 'Antenna dishes', {'mesh': 'antenna-dish'}, {'kind': 'faces', 'facing': up(0.2)}, 660, -160,
               size=0.12, up=[0, 1, 0], variation={'keep': 0.25}),
        detail('hatches', 'Hatches', {'mesh': 'hatch'}, {'kind': 'faces', 'facing': up(0.2)}, 660, -60,
               size=[0.12, 0.03, 0.12], up=[0, 1, 0], variation={'keep': 0.3}),
    ]
    doc['wires'] = [{'from': 'root', 'to': 'hull'}] + [{'from': 'hull', 'to': n} for n in
                                                       ('panels', 'bolts', 'vents', 'vents-port', 'pipes')] + [
        {'from': 'panels', 'to': 'dishes'}, {'from': 'panels', 'to': 'hatches'}]
    with open(doc_path, 'w', encoding='utf-8') as f:
        json.dump(doc, f, indent=2)
        f.write('\n')
    # Let Greeble write it in its own form (and check it).
    subprocess.run([greeble, 'import', os.path.join(HERE, 'hull.obj'), '--into', doc_path], check=True)
    subprocess.run([greeble, 'check', doc_path], check=True)


def main():
    for name, build in PARTS.items():
        write_obj(os.path.join(HERE, f'{name}.obj'), build(), name)
    hull_mesh = hull()
    write_obj(os.path.join(HERE, 'hull.obj'), hull_mesh, 'hull')
    write_glb(os.path.join(HERE, 'hull.glb'), hull_mesh, 'hull')
    if '--example' in sys.argv:
        example()


if __name__ == '__main__':
    main()
