"""Progressive tiles (the TileSet of api/openapi.yaml, api/tile_set.h) painted into one
float RGBA picture in Blender's pixel order (bottom row first), with numpy, which
Blender bundles. Runs on the submission's worker thread: it touches no bpy."""

import struct

import numpy as np

HEADER = struct.Struct("<4s7I")  # magic, width, height, tileSize, pass, count, version, flags
RECORD = struct.Struct("<4I")  # tx, ty, w, h


class TileSetError(ValueError):
    pass


def new_canvas(width, height):
    canvas = np.zeros((height, width, 4), dtype=np.float32)
    canvas[..., 3] = 1.0
    return canvas


def paint(canvas, body):
    """Paints every tile of a TileSet body into canvas (height x width x 4, row 0 at the
    bottom); returns (pass, version, tiles painted). A body of another size is refused."""
    if len(body) < HEADER.size:
        raise TileSetError("a TileSet shorter than its header")
    magic, width, height, tile_size, pass_, count, version, _ = HEADER.unpack_from(body)
    if magic != b"PFT1":
        raise TileSetError(f"not a TileSet (magic {magic!r})")
    if count == 0:
        return pass_, version, 0
    if (height, width) != canvas.shape[:2]:
        raise TileSetError(f"tiles of a {width}x{height} image for a {canvas.shape[1]}x{canvas.shape[0]} one")
    offset = HEADER.size
    for _ in range(count):
        tx, ty, w, h = RECORD.unpack_from(body, offset)
        offset += RECORD.size
        values = w * h * 3
        x0, y0 = tx * tile_size, ty * tile_size
        if x0 + w > width or y0 + h > height or offset + values * 2 > len(body):
            raise TileSetError(f"tile ({tx}, {ty}) lies outside the image or the body")
        rgb = np.frombuffer(body, dtype="<f2", count=values, offset=offset).reshape(h, w, 3)
        # The TileSet's rows go top first, Blender's bottom first.
        top = height - y0
        canvas[top - h:top, x0:x0 + w, :3] = rgb[::-1]
        offset += (values * 2 + 3) & ~3
    return pass_, version, count
