"""Geometry for the test scenes (scenes/generate.py): vector helpers, rotations, and
indexed triangle meshes whose winding always agrees with their normals."""

import math

# ---- small vector helpers -------------------------------------------------------------

def add(a, b): return tuple(x + y for x, y in zip(a, b))
def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def mul(a, s): return tuple(x * s for x in a)
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def normalize(a):
    length = math.sqrt(dot(a, a))
    return tuple(x / length for x in a)


def tidy(x):
    """A float as it goes into JSON: 6 decimals, no negative zero."""
    return round(x, 6) + 0.0


def tidy_list(values):
    return [tidy(v) for v in values]


def look_at_quaternion(eye, target):
    """Rotation (x, y, z, w) turning a camera's -Z towards target, +Y kept up."""
    back = normalize(sub(eye, target))
    right = normalize(cross((0.0, 1.0, 0.0), back))
    up = cross(back, right)
    # Columns right, up, back; matrix to quaternion (Shepperd's method).
    m = [[right[0], up[0], back[0]], [right[1], up[1], back[1]], [right[2], up[2], back[2]]]
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        return (tidy((m[2][1] - m[1][2]) * s), tidy((m[0][2] - m[2][0]) * s),
                tidy((m[1][0] - m[0][1]) * s), tidy(0.25 / s))
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i][i] - m[j][j] - m[k][k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (m[j][i] + m[i][j]) / s
    q[k] = (m[k][i] + m[i][k]) / s
    q[3] = (m[k][j] - m[j][k]) / s
    return tuple(tidy(v) for v in q)


def axis_quaternion(axis, degrees):
    half = math.radians(degrees) / 2
    a = normalize(axis)
    return tuple(tidy(v) for v in (a[0] * math.sin(half), a[1] * math.sin(half),
                                   a[2] * math.sin(half), math.cos(half)))


# ---- geometry -------------------------------------------------------------------------

class Geometry:
    """Indexed triangles with per-vertex normals and uvs. add_triangle orients each
    triangle so that its winding (counter-clockwise) agrees with its vertex normals."""

    def __init__(self):
        self.positions, self.normals, self.uvs, self.indices = [], [], [], []

    def vertex(self, p, n, uv=(0.0, 0.0)):
        self.positions.append(tuple(p))
        self.normals.append(normalize(n))
        self.uvs.append(tuple(uv))
        return len(self.positions) - 1

    def triangle(self, a, b, c):
        p = self.positions
        face = cross(sub(p[b], p[a]), sub(p[c], p[a]))
        assert dot(face, face) > 1e-18, "degenerate triangle in a generated scene"
        shading = add(add(self.normals[a], self.normals[b]), self.normals[c])
        self.indices += [a, b, c] if dot(face, shading) > 0 else [a, c, b]

    def quad(self, corner, u, v, uv_scale=1.0):
        """The parallelogram corner, corner+u, corner+u+v, corner+v, facing u x v."""
        n = cross(u, v)
        s = uv_scale
        i0 = self.vertex(corner, n, (0.0, s))
        i1 = self.vertex(add(corner, u), n, (s, s))
        i2 = self.vertex(add(add(corner, u), v), n, (s, 0.0))
        i3 = self.vertex(add(corner, v), n, (0.0, 0.0))
        self.triangle(i0, i1, i2)
        self.triangle(i0, i2, i3)
        return self


def unit_cube():
    """Centred on the origin, edge 1, outward normals, 12 triangles."""
    g = Geometry()
    h = 0.5
    g.quad((h, -h, h), (0, 0, -1), (0, 1, 0))     # +x
    g.quad((-h, -h, -h), (0, 0, 1), (0, 1, 0))    # -x
    g.quad((-h, h, h), (1, 0, 0), (0, 0, -1))     # +y
    g.quad((-h, -h, -h), (1, 0, 0), (0, 0, 1))    # -y
    g.quad((-h, -h, h), (1, 0, 0), (0, 1, 0))     # +z
    g.quad((h, -h, -h), (-1, 0, 0), (0, 1, 0))    # -z
    return g


def uv_sphere(segments=32, rings=16, inward=False):
    """Unit sphere with smooth normals: segments * (2 * rings - 2) triangles
    (one triangle per segment at each pole, two elsewhere)."""
    g = Geometry()
    grid = []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        row = []
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            p = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            p = tuple(tidy(x) for x in p)
            n = mul(p, -1.0) if inward else p
            if r in (0, rings):  # the poles' normals point straight up or down
                n = (0.0, (1.0 if r == 0 else -1.0) * (-1.0 if inward else 1.0), 0.0)
            row.append(g.vertex(p, n, (s / segments, r / rings)))
        grid.append(row)
    for r in range(rings):
        for s in range(segments):
            a, b = grid[r][s], grid[r + 1][s]
            c, d = grid[r + 1][s + 1], grid[r][s + 1]
            if r != 0:
                g.triangle(a, b, d)
            if r != rings - 1:
                g.triangle(b, c, d)
    return g


def ring_band(inner=0.6, thickness=0.02, height=0.25, segments=128):
    """A closed thin cylindrical band standing on y = 0: outer and inner walls with
    smooth radial normals, flat top and bottom annuli; 4 * segments triangles."""
    g = Geometry()
    outer = inner + thickness
    for i in range(segments):
        a0 = 2 * math.pi * i / segments
        a1 = 2 * math.pi * (i + 1) / segments
        d0 = (math.cos(a0), 0.0, math.sin(a0))
        d1 = (math.cos(a1), 0.0, math.sin(a1))
        for radius, sign in ((outer, 1.0), (inner, -1.0)):
            n0, n1 = mul(d0, sign), mul(d1, sign)
            v = [g.vertex(tuple(tidy(x) for x in add(mul(d, radius), (0.0, y, 0.0))), n)
                 for d, n, y in ((d0, n0, 0.0), (d1, n1, 0.0), (d1, n1, height), (d0, n0, height))]
            g.triangle(v[0], v[1], v[2])
            g.triangle(v[0], v[2], v[3])
        for y, n in ((height, (0.0, 1.0, 0.0)), (0.0, (0.0, -1.0, 0.0))):
            v = [g.vertex(tuple(tidy(x) for x in add(mul(d, radius), (0.0, y, 0.0))), n)
                 for d, radius in ((d0, inner), (d1, inner), (d1, outer), (d0, outer))]
            g.triangle(v[0], v[1], v[2])
            g.triangle(v[0], v[2], v[3])
    return g
