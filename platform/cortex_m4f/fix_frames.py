#!/usr/bin/env python3
"""fix_frames.py KEY_HEX OUT: writes a fix-link line for the UART bench (docs/firmware.md, "The fix link on
UART1"): signed fix datagrams (docs/formats.md, "Fix datagrams") as COBS frames ("Fix frames on a serial line"),
with forged, replayed, cut, wrongly versioned, bit-flipped and implausible ones and line noise among them, and
prints the verdicts the firmware must count. An implementation of its own (Python's hmac and hashlib, not the
firmware's SHA-256 nor nettle): the image accepting these frames shows the three agree. Standard library only.

fix_frames.py --check-solutions UART2_BYTES: reads what the bench image sent on UART2 (docs/firmware.md, "The
solution stream on UART2"): COBS frames of 100-byte solution records (docs/formats.md, "Solution stream",
binary), decoded here from the documented layout, one for each fix accepted, carrying that fix's position,
attitude and σ, and status records ("Status record"), one a second and a last one. Prints what it found and
the last status record's counts (the line the image prints from it); exits 1 unless every solution record is
there, in order, as sent, and a status record is.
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


def cobs_decode(frame):
    out, i = bytearray(), 0
    while i < len(frame):
        code = frame[i]
        if code == 0 or i + code > len(frame):  # a code promising more bytes than the frame holds
            return None
        out += frame[i + 1:i + code]
        i += code
        if code < 255 and i < len(frame):
            out.append(0)
    return bytes(out)


SOLUTION = struct.Struct("<4sBBBBQqq3d3f4ffIIf")  # docs/formats.md, "Solution stream", binary, version 2


STATUS = struct.Struct("<4sBBBBq26I")  # docs/formats.md, "Status record", version 2
STATUS_FIELDS = ["samples", "uart0 bytes", "lost", "fixes accepted", "refused", "applied", "ticks", "overruns",
                 "skipped", "imu silences", "ms the longest", "bad tag", "replayed", "bad length", "bad format",
                 "implausible", "out of bounds", "rate limited", "fix frames dropped"]


def status_line(rec):
    """The last status record's counts, in the line the bench image prints from the record it sent last."""
    v = STATUS.unpack(rec)
    if v[:5] != (b"IRBT", 2, 0, 0, 0):
        return None
    counts = v[6:]
    shown = [counts[i] for i in (0, 1, 2, 5, 6, 7, 8, 9, 10, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25)]
    return "status: " + ", ".join(f"{n} {name}" for n, name in zip(shown, STATUS_FIELDS))


def check_solutions(path):
    frames = [f for f in open(path, "rb").read().split(b"\x00") if f]
    problems = []
    decoded = [cobs_decode(f) for f in frames]
    statuses = [d for d in decoded if d is not None and len(d) == STATUS.size]
    records = [d for d in decoded if d is None or len(d) != STATUS.size]
    last = status_line(statuses[-1]) if statuses else None
    print(f"status records: {len(statuses)}; the last: {last}")
    if last is None:
        problems.append("no status record, or the last one malformed")
    for k, rec in enumerate(records):
        if rec is None or len(rec) != SOLUTION.size:
            problems.append(f"frame {k}: not a {SOLUTION.size}-byte record")
            continue
        (magic, version, status, flags, reserved, seq, _t_mono, _t_us, e, n, u, _ve, _vn, _vu, qw, qx, qy, qz,
         age, applied, _rejected, r95) = SOLUTION.unpack(rec)
        want_e = 1.0 + 0.01 * (k + 1)  # the k-th accepted fix (main: n = k + 1)
        if (magic, version, status, flags, reserved) != (b"IRBS", 2, 1, 0x0F, 0) or seq != k or applied != k + 1:
            problems.append(f"record {k}: header {magic!r} v{version} status {status} flags {flags:#x} seq {seq} "
                            f"applied {applied}")
        elif (e, n, u) != (want_e, 2.0, 0.0) or (qw, qx, qy, qz) != (1.0, 0.0, 0.0, 0.0) or age != 0.0 or \
                abs(r95 - 0.3) > 1e-7:
            problems.append(f"record {k}: position {e}, {n}, {u} (sent {want_e}, 2, 0), q {qw} {qx} {qy} {qz}, "
                            f"r95 {r95}")
    print(f"solution stream: {len(frames)} frames, {len(records) - len(problems)} solution records as sent "
          f"(expected {GOOD})")
    for p in problems[:5]:
        print(f"  {p}")
    return 0 if len(records) == GOOD and not problems else 1


def main():
    if sys.argv[1] == "--check-solutions":
        sys.exit(check_solutions(sys.argv[2]))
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
