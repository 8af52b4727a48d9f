#!/usr/bin/env python3
"""Writes the example occupancy-grid maps (FORMATS.md section 3, workspace.map) and their problems:

  warehouse.yaml / warehouse.pgm (binary PGM) and warehouse.json: a 12 x 8 m warehouse at 5 cm per cell
  with walls, three shelves and a patch of unknown cells (pixel 205: an obstacle, as FORMATS.md says);
  warehouse-png.yaml / warehouse-png.png (8-bit grayscale PNG, negate 1) and warehouse-png.json: the same
  layout stored the other way round (black = free).

Run from anywhere: python3 examples/problems/make-maps.py (writes next to this script). Pure standard library."""

import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
RES = 0.05
W, H = 240, 160  # 12 x 8 m
FREE, OCC, UNKNOWN = 254, 0, 205


def layout():
    """Rows top to bottom of pixel values (FREE / OCC / UNKNOWN)."""
    img = [[FREE] * W for _ in range(H)]

    def fill(x0, y0, x1, y1, v):  # metres, y up
        for j in range(int(round(y0 / RES)), int(round(y1 / RES))):
            for c in range(int(round(x0 / RES)), int(round(x1 / RES))):
                img[H - 1 - j][c] = v

    fill(0, 0, 12, 0.1, OCC)      # walls
    fill(0, 7.9, 12, 8, OCC)
    fill(0, 0, 0.1, 8, OCC)
    fill(11.9, 0, 12, 8, OCC)
    fill(3.0, 1.0, 3.5, 5.0, OCC)  # shelves
    fill(6.5, 3.0, 7.0, 7.9, OCC)
    fill(9.0, 1.0, 9.5, 5.0, OCC)
    fill(4.5, 0.1, 5.5, 0.6, UNKNOWN)  # never mapped
    return img


def write_pgm(path, img):
    with open(path, "wb") as f:
        f.write(b"P5\n# lgsst example warehouse\n%d %d\n255\n" % (W, H))
        f.write(bytes(v for row in img for v in row))


def write_png(path, img):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\x00" + bytes(row) for row in img)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def write_yaml(path, image, negate):
    with open(path, "w") as f:
        f.write("# lgsst example map (ROS map_server format)\nimage: %s\nresolution: %r\n"
                "origin: [0.0, 0.0, 0.0]\nnegate: %d\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                "mode: trinary\n" % (image, RES, negate))


def problem(name, yaml):
    return {
        "name": name,
        "workspace": {"map": yaml,
                      "obstacles": [{"type": "circle", "center": [8.0, 1.5], "radius": 0.3}]},
        "robot": {"model": "ackermann", "wheelbase": 0.4, "speed": [0.0, 1.5], "steering": [-0.5, 0.5],
                  "radius": 0.15},
        "start": [1.0, 1.0, 1.5707963267948966],
        "spec": "F[0,30](dist((x,y),(4.75,6.5)) <= 0.4) & F[10,60](dist((x,y),(10.5,2.0)) <= 0.4)",
        "planner": {"time_limit": 10.0, "seed": 1},
    }


def main():
    img = layout()
    write_pgm(os.path.join(HERE, "warehouse.pgm"), img)
    write_yaml(os.path.join(HERE, "warehouse.yaml"), "warehouse.pgm", 0)
    write_png(os.path.join(HERE, "warehouse-png.png"), [[255 - v for v in row] for row in img])
    write_yaml(os.path.join(HERE, "warehouse-png.yaml"), "warehouse-png.png", 1)
    for name, yaml in (("warehouse", "warehouse.yaml"), ("warehouse-png", "warehouse-png.yaml")):
        with open(os.path.join(HERE, name + ".json"), "w") as f:
            json.dump(problem(name, yaml), f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
