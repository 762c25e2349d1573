"""What a screenshot shows, from the PNG itself (zlib and the five row filters, no imaging
library): the share of pixels away from the page's white and how many colours there are."""
import struct
import zlib


def decode_rgb(png):
    """(width, height, rows of bytes, bytes per pixel) of an 8-bit RGB or RGBA PNG."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        data = png[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", data)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError("only 8-bit RGB(A), non-interlaced PNGs")
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += data
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, rows, bpp


def stats(png, near=(), tolerance=40):
    """{'width', 'height', 'non_white' (share of pixels), 'colours' (distinct RGB), 'near'
    (per colour of `near`, pixels within `tolerance` of it)}, over every third pixel of every third row."""
    width, height, rows, bpp = decode_rgb(png)
    non_white, colours, seen = 0, set(), 0
    close = [0] * len(near)
    for line in rows[::3]:
        for x in range(0, width * bpp, 3 * bpp):
            r, g, b = line[x], line[x + 1], line[x + 2]
            seen += 1
            if r < 245 or g < 245 or b < 245:
                non_white += 1
            colours.add((r, g, b))
            for k, (cr, cg, cb) in enumerate(near):
                if abs(r - cr) <= tolerance and abs(g - cg) <= tolerance and abs(b - cb) <= tolerance:
                    close[k] += 1
    return {"width": width, "height": height, "non_white": non_white / seen, "colours": len(colours),
            "near": close}
