#!/usr/bin/env python3
"""gifinfo.py — read an animated GIF without any imaging library (the
test's own reader, independent of giflib): its screen size, global
palette, loop block, and every frame's delay, placement and pixels (LZW
decoded), printed as JSON: frames [{delay, x, y, w, h, colours: {index:
count}, digest}]."""
import hashlib
import json
import sys


def subblocks(data, i):
    out = bytearray()
    while True:
        n = data[i]
        i += 1
        if n == 0:
            return bytes(out), i
        out += data[i:i + n]
        i += n


def lzw(code_size, data, count):
    """The pixel indices of one image (GIF's variable-width LZW, LSB first)."""
    clear, end = 1 << code_size, (1 << code_size) + 1
    width, table, prev, out = code_size + 1, None, None, bytearray()
    bits = nbits = pos = 0

    def reset():
        return [bytes([k]) for k in range(clear)] + [b'', b'']

    table = reset()
    while len(out) < count:
        while nbits < width:
            if pos >= len(data):
                raise ValueError('LZW data ends early')
            bits |= data[pos] << nbits
            nbits += 8
            pos += 1
        code = bits & ((1 << width) - 1)
        bits >>= width
        nbits -= width
        if code == clear:
            table, width, prev = reset(), code_size + 1, None
            continue
        if code == end:
            break
        if prev is None:
            entry = table[code]
        elif code < len(table):
            entry = table[code]
            table.append(prev + entry[:1])
        elif code == len(table):
            entry = prev + prev[:1]
            table.append(entry)
        else:
            raise ValueError('bad LZW code %d' % code)
        out += entry
        prev = entry
        if len(table) == (1 << width) and width < 12:
            width += 1
    return bytes(out[:count])


def read(path):
    data = open(path, 'rb').read()
    if data[:6] not in (b'GIF87a', b'GIF89a'):
        raise ValueError('not a GIF')
    W, H, flags = data[6] | data[7] << 8, data[8] | data[9] << 8, data[10]
    i = 13
    palette = []
    if flags & 0x80:
        n = 2 << (flags & 7)
        palette = [list(data[i + 3 * k:i + 3 * k + 3]) for k in range(n)]
        i += 3 * n
    info = {'version': data[:6].decode(), 'width': W, 'height': H, 'palette': palette, 'loop': None, 'frames': []}
    delay = None
    while True:
        b = data[i]
        i += 1
        if b == 0x3B:
            break
        if b == 0x21:
            label = data[i]
            i += 1
            body, i = subblocks(data, i)
            if label == 0xF9:
                delay = body[1] | body[2] << 8
            elif label == 0xFF and body[:11] == b'NETSCAPE2.0':
                info['loop'] = body[12] | body[13] << 8
        elif b == 0x2C:
            x, y, w, h, f = (data[i] | data[i + 1] << 8, data[i + 2] | data[i + 3] << 8,
                             data[i + 4] | data[i + 5] << 8, data[i + 6] | data[i + 7] << 8, data[i + 8])
            i += 9
            if f & 0x80:
                i += 3 * (2 << (f & 7))
            code_size = data[i]
            i += 1
            body, i = subblocks(data, i)
            px = lzw(code_size, body, w * h)
            if len(px) != w * h:
                raise ValueError('frame %d: %d pixels of %d' % (len(info['frames']), len(px), w * h))
            colours = {}
            for p in set(px):
                colours[p] = px.count(p)
            info['frames'].append({'delay': delay, 'x': x, 'y': y, 'w': w, 'h': h, 'colours': colours,
                                   'digest': hashlib.sha1(px).hexdigest()})
            delay = None
        else:
            raise ValueError('unknown block 0x%02x at %d' % (b, i - 1))
    return info


if __name__ == '__main__':
    print(json.dumps(read(sys.argv[1])))
