#!/usr/bin/python3
"""Writes a profile's serialised appearance (field 18, docs/profile-format.md)
to a file, as mimic-recv --appearance-file reads it (appearance_e2e.sh).

usage: appearance_extract.py PROFILE OUT
The profile is one protobuf message followed by its CRC-32 (4 bytes); the
message's top-level fields are walked on the wire format, so no generated
code is needed. Exits 1 when the profile holds no appearance.
"""
import sys
import zlib


def varint(b, i):
    v, shift = 0, 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << shift
        shift += 7
        if c < 0x80:
            return v, i


def main():
    src, dst = sys.argv[1], sys.argv[2]
    data = open(src, "rb").read()
    msg, crc = data[:-4], int.from_bytes(data[-4:], "little")
    if zlib.crc32(msg) != crc:
        raise SystemExit(f"appearance_extract: {src}: checksum mismatch")
    i = 0
    while i < len(msg):
        key, i = varint(msg, i)
        field, kind = key >> 3, key & 7
        if kind == 0:
            _, i = varint(msg, i)
        elif kind == 1:
            i += 8
        elif kind == 5:
            i += 4
        elif kind == 2:
            n, i = varint(msg, i)
            if field == 18:
                with open(dst, "wb") as f:
                    f.write(msg[i:i + n])
                return
            i += n
        else:
            raise SystemExit(f"appearance_extract: {src}: wire type {kind} at byte {i}")
    raise SystemExit(f"appearance_extract: {src} holds no appearance")


main()
