#!/usr/bin/env python3
"""Writes the bad-blob corpus (tests/data/bad-blob/*.acb and expected.txt) from a good baked blob.

    animcurve bake samples/walk_cycle.json -o /tmp/walk.acb
    tests/data/bad-blob/make_corpus.py /tmp/walk.acb

Each file is the good blob damaged in one way; expected.txt pairs it with the words Sampler::load
must give as its reason. The payload's layout is read here from docs/baked-format.md, not from
the library, and the checksum is zlib's CRC-32. Run it again when the format version changes.
"""
import os
import struct
import sys
import zlib

HEADER = 32


def reseal(b):
    b = bytearray(b)
    struct.pack_into("<I", b, 24, zlib.crc32(bytes(b[HEADER:])) & 0xFFFFFFFF)
    return bytes(b)


def layout(b):
    at = HEADER + 32  # duration, fps, tolerance, fit error
    (n,) = struct.unpack_from("<I", b, at)
    at += 4
    named = b[at]
    at += 1
    if named:
        for _ in range(n):
            (length,) = struct.unpack_from("<I", b, at)
            at += 4 + length
    first = at
    coef_first = first + 4 * (n + 1)
    shapes = coef_first + 4 * (n + 1)
    slots = shapes + n
    aux = slots + n
    blocks = aux + 4 * n
    start_count = blocks + 16 * ((n + 63) // 64)
    (starts,) = struct.unpack_from("<I", b, start_count)
    coef_count = start_count + 4 + 8 * starts
    return dict(n=n, first=first, coef_first=coef_first, shapes=shapes, slots=slots,
                start_count=start_count, coef_count=coef_count)


def patch(b, fmt, at, *values, seal=True):
    b = bytearray(b)
    struct.pack_into(fmt, b, at, *values)
    return reseal(b) if seal else bytes(b)


def main():
    good = open(sys.argv[1], "rb").read()
    out = os.path.dirname(os.path.abspath(__file__))
    L = layout(good)
    cases = [
        ("truncated-header", good[:20], "truncated: the header needs 32 bytes"),
        ("truncated-payload", good[: len(good) // 2], "truncated: the header says"),
        ("truncated-last-byte", good[:-1], "truncated"),
        ("wrong-magic", b"\x89ACX" + good[4:], "wrong magic"),
        ("version-3", patch(good, "<I", 8, 3, seal=False), "version 3, this library reads 2"),
        ("bad-checksum", patch(good, "<B", HEADER + 40, good[HEADER + 40] ^ 0x01, seal=False),
         "checksum mismatch"),
        ("trailing-bytes", good + b"\0", "1 bytes after the payload"),
        ("unknown-flags", patch(good, "<I", 28, 1, seal=False), "unknown flags"),
        ("piece-index-out-of-range", patch(good, "<I", L["first"] + 8, 0xFFFFFF00),
         "piece index out of range in channel 1"),
        ("coefficient-offset-off-by-one",
         patch(good, "<I", L["coef_first"] + 4,
               struct.unpack_from("<I", good, L["coef_first"] + 4)[0] + 1),
         "coefficient offset out of range in channel 0"),
        ("bad-coefficient-shape", patch(good, "<B", L["shapes"], 9), "bad coefficient shape in channel 0"),
        ("slot-out-of-range", patch(good, "<B", L["slots"], 200), "slot out of range in channel 0"),
        ("huge-channel-count", patch(good, "<I", HEADER + 32, 0xFFFFFFFF),
         "truncated: the channel count says 4294967295 entries"),
        ("huge-start-count", patch(good, "<I", L["start_count"], 0x7FFFFFFF),
         "truncated: the start times says 2147483647 entries"),
        ("nan-start-time", patch(good, "<d", L["start_count"] + 4 + 8, float("nan")),
         "start times not increasing in channel 0"),
        ("infinite-coefficient", patch(good, "<f", L["coef_count"] + 4, float("inf")),
         "coefficient not finite in channel 0"),
        ("nan-tolerance", patch(good, "<d", HEADER + 16, float("nan")), "tolerance or fit error"),
        ("negative-fps", patch(good, "<d", HEADER + 8, -30.0), "duration or fps"),
        # The seek intervals are the payload's last array: the last one is the mapped group's.
        ("huge-seek-intervals", patch(good, "<I", len(good) - 4, 0xFFFFFFFF),
         "seek intervals 4294967295 out of range"),
    ]
    with open(os.path.join(out, "expected.txt"), "w") as listing:
        listing.write("# FILE<TAB>what Sampler::load's reason contains (make_corpus.py writes this)\n")
        for name, data, reason in cases:
            with open(os.path.join(out, name + ".acb"), "wb") as f:
                f.write(data)
            listing.write(f"{name}.acb\t{reason}\n")


if __name__ == "__main__":
    main()
