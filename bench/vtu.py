"""Reads the (zlib-compressed, base64) .vtu pieces deal.II writes, without VTK: points, cells
and point data as numpy arrays. For plots of parts and fields in bench scripts."""
import base64
import glob
import re
import struct
import zlib

import numpy as np

TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8}


def _decode(text, dtype):
    """A compressed binary DataArray: a base64 header of UInt32 (blocks, block size, last
    block size, compressed sizes), then the base64 compressed blocks."""
    text = text.strip()
    first = base64.b64decode(text[:24])
    blocks = struct.unpack("<I", first[:4])[0]
    header_length = 4 * (3 + blocks)
    header_chars = 4 * ((header_length + 2) // 3)
    header = struct.unpack(f"<{3 + blocks}I", base64.b64decode(text[:header_chars])[:header_length])
    payload = base64.b64decode(text[header_chars:])
    raw, offset = b"", 0
    for size in header[3:]:
        raw += zlib.decompress(payload[offset:offset + size])
        offset += size
    return np.frombuffer(raw, dtype=dtype)


def outputs(folder, part):
    """(time, .pvtu file name) of each output of @p part in a run's folder, from its .pvd."""
    pvd = (folder / f"{part}.pvd").read_text()
    return [(float(t), name) for t, name in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)]


def read_piece(file_name):
    text = open(file_name).read()
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)"([^>]*)>(.*?)</DataArray>', text, re.S):
        dtype, attributes, data = m.groups()
        name = re.search(r'Name="([^"]+)"', attributes)
        components = re.search(r'NumberOfComponents="(\d+)"', attributes)
        values = _decode(data, TYPES[dtype])
        if components:
            values = values.reshape(-1, int(components.group(1)))
        arrays[name.group(1) if name else "points"] = values
    return arrays


def _pieces(pattern):
    pieces = [read_piece(f) for f in sorted(glob.glob(pattern))]
    if not pieces:
        raise FileNotFoundError(pattern)
    return pieces


def _merged(pieces):
    keys = [k for k in pieces[0] if k not in ("connectivity", "offsets", "types")]
    return {k: np.concatenate([p[k] for p in pieces]) for k in keys}


def read(pattern):
    """All pieces matching @p pattern (e.g. 'out/leaflet_0100.*.vtu'), merged: points and
    point data concatenated (cells are not merged)."""
    return _merged(_pieces(pattern))


def read_tetrahedra(pattern):
    """As read(), with the pieces' linear tetrahedra (VTK type 10) as one (cells, 4) array of
    indices into the merged points. deal.II writes each cell's points apart, so a point shared by
    cells appears once per cell."""
    pieces = _pieces(pattern)
    merged, cells, first_point = _merged(pieces), [], 0
    for piece in pieces:
        if not (piece["types"] == 10).all():
            raise ValueError(f"{pattern}: expected linear tetrahedra (VTK type 10), found types {sorted(set(piece['types']))}")
        cells.append(piece["connectivity"].reshape(-1, 4) + first_point)
        first_point += len(piece["points"])
    merged["tetrahedra"] = np.concatenate(cells)
    return merged
