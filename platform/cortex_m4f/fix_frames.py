#!/usr/bin/env python3
"""fix_frames.py KEY_HEX OUT: writes a fix-link line for the UART bench (docs/firmware.md, "The fix link on
UART1"): signed fix datagrams (docs/formats.md, "Fix datagrams") as COBS frames ("Fix frames on a serial line"),
with forged, replayed, cut, wrongly versioned, bit-flipped and implausible ones and line noise among them, and
prints the verdicts the firmware must count. An implementation of its own (Python's hmac and hashlib, not the
firmware's SHA-256 nor nettle): the image accepting these frames shows the three agree. Standard library only.
"""
import hashlib
import hmac
import struct
import sys

GOOD, FORGED, REPLAYED, CUT, BAD_VERSION, FLIPPED, IMPLAUSIBLE = 40, 4, 4, 3, 3, 3, 2


def datagram(key, seq, east_m, version=1):
    t_us = 1000 * seq  # capture and send times in the sender's clock (the bench admits any: firmware.md)
    body = b"IRBF" + bytes([version, 1, 0, 0]) + struct.pack("<Qqq", seq, t_us, t_us)
    body += struct.pack("<3d", east_m, 2.0, 0.0) + struct.pack("<4f", 1.0, 0.0, 0.0, 0.0)
    body += struct.pack("<2f", 0.3, 0.02)
    return body + hmac.new(key, body, hashlib.sha256).digest()[:16]


def cobs_frame(payload):
    out, block = bytearray(), bytearray()
    for b in payload:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
            continue
        block.append(b)
        if len(block) == 254:
            out += bytes([255]) + block
            block = bytearray()
    return bytes(out + bytes([len(block) + 1]) + block + b"\x00")


def main():
    key = bytes.fromhex(sys.argv[1])
    forger = bytes([key[0] ^ 0x5A]) + key[1:]
    line = bytearray(b"\x00")
    seq = 0
    previous = None
    for n in range(1, GOOD + 1):
        seq += 1
        d = datagram(key, seq, 1.0 + 0.01 * n)
        if n % 10 == 0:  # FORGED: another key, 10 m off, before the real one
            line += cobs_frame(datagram(forger, seq, 11.0 + 0.01 * n))
        line += cobs_frame(d)
        if n % 10 == 5 and previous is not None:  # REPLAYED
            line += cobs_frame(previous)
        if n in (7, 17, 27):  # CUT, BAD_VERSION, FLIPPED
            line += cobs_frame(d[:40]) + cobs_frame(d[:4] + b"\x09" + d[5:])
            line += cobs_frame(d[:40] + bytes([d[40] ^ 1]) + d[41:])
        if n in (13, 33):  # IMPLAUSIBLE: authentic and fresh, 1e300 m east
            seq += 1
            line += cobs_frame(datagram(key, seq, 1e300))
        if n == 20:  # line noise: a code byte promising more than comes (malformed), an overlong frame
            line += b"\x55\x01\x02\x03\x00" + cobs_frame(bytes([0x77]) * 120)
        previous = d
    open(sys.argv[2], "wb").write(line)
    print(f"fix link: {len(line)} bytes, {GOOD} accepted, {FORGED + FLIPPED} bad tag, {REPLAYED} replayed, "
          f"{CUT} bad length, {BAD_VERSION} bad version, {IMPLAUSIBLE} implausible, 1 malformed, 1 oversize")


if __name__ == "__main__":
    main()
