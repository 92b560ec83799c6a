#!/usr/bin/env python3
"""UV spheres as binary STL, for the end-to-end measurements of docs/PERFORMANCE.md:
  python3 bench/make_stl.py RINGS SEGMENTS OUT.stl zero|normals
2*segments*(rings-1) triangles (501 1000: 1,000,000; 224 224: 99,904), corners shared
bit-exactly between facets; facet normals all zero (readers compute smooth normals) or
the facets' unit normals (as most CAD exporters write them)."""
import math, struct, sys
if len(sys.argv) != 5 or sys.argv[4] not in ('zero', 'normals') or not (
        sys.argv[1].isdigit() and sys.argv[2].isdigit() and int(sys.argv[1]) >= 2 and int(sys.argv[2]) >= 3):
    sys.exit('usage: python3 bench/make_stl.py RINGS SEGMENTS OUT.stl zero|normals  '
             '(RINGS >= 2, SEGMENTS >= 3; 501 1000: 1,000,000 triangles)')
rings, segs, out, mode = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
pts = []
for i in range(rings + 1):
    th = math.pi * i / rings
    row = []
    for j in range(segs + 1):
        ph = 2 * math.pi * (j % segs) / segs
        p = (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
        # round through float32 so shared corners are identical
        row.append(struct.unpack('<3f', struct.pack('<3f', *p)))
    pts.append(row)
faces = []
for i in range(rings):
    for j in range(segs):
        a, b, c, d = pts[i][j], pts[i+1][j], pts[i+1][j+1], pts[i][j+1]
        if i != 0: faces.append((a, b, d))
        if i != rings - 1: faces.append((b, c, d))
buf = bytearray(b' ' * 80)
buf += struct.pack('<I', len(faces))
pk = struct.Struct('<12fH').pack
for a, b, c in faces:
    if mode == 'normals':
        e1 = [b[k]-a[k] for k in range(3)]; e2 = [c[k]-a[k] for k in range(3)]
        n = (e1[1]*e2[2]-e1[2]*e2[1], e1[2]*e2[0]-e1[0]*e2[2], e1[0]*e2[1]-e1[1]*e2[0])
        l = math.sqrt(sum(x*x for x in n)) or 1.0
        n = (n[0]/l, n[1]/l, n[2]/l)
    else:
        n = (0.0, 0.0, 0.0)
    buf += pk(*n, *a, *b, *c, 0)
open(out, 'wb').write(buf)
print(out, len(faces), 'triangles')
