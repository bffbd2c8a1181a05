#!/usr/bin/env python3
"""send_fix_serial.py SHIM IRBNAV [EMULATOR]: `irbnav send-fix --to serial:PATH` on a pseudo-terminal, read back at its master
(SHIM: test/hil/pty_modem_shim.c, docs/decisions/0005-bench-tests-on-pseudo-terminals.md) and judged by an implementation of its own (COBS, Python's hmac; docs/formats.md, "Fix frames on a serial line"):
every frame decodes, the signed fixes verify under the key and carry the CSV's positions in order, and the
attacks send-fix reports (forged, replayed, implausible, cut, bad version, flipped) are on the line as such.
Exit 0 on success, 1 with the reason. Standard library only."""
import hashlib
import hmac
import os
import pty
import re
import struct
import subprocess
import sys
import tempfile
import threading
import time


def fail(why):
    print(f"send_fix_serial: FAILED: {why}")
    sys.exit(1)


def cobs_decode(frame):
    out, i = bytearray(), 0
    while i < len(frame):
        code = frame[i]
        if code == 0 or i + code > len(frame):
            fail(f"a malformed COBS frame: {frame.hex()}")
        out += frame[i + 1:i + code]
        i += code
        if code < 255 and i < len(frame):
            out.append(0)
    return bytes(out)


def main():
    shim, irbnav = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    # Under qemu-user (the aarch64 build) the shim goes into the guest only.
    cmd = [sys.argv[3], "-E", f"LD_PRELOAD={shim}", irbnav] if len(sys.argv) > 3 else ["env", f"LD_PRELOAD={shim}", irbnav]
    key = bytes(range(1, 33))
    tmp = tempfile.mkdtemp()
    key_path = os.path.join(tmp, "fix.key")
    with open(key_path, "w") as f:
        f.write(key.hex() + "\n")
    os.chmod(key_path, 0o600)
    fixes = os.path.join(tmp, "fixes.csv")
    with open(fixes, "w") as f:
        f.write("t_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad\n")
        for k in range(12):  # 10 a second: the test takes about a second
            f.write(f"{0.1 * k:.1f},{0.1 * k + 0.05:.2f},{1.0 + k},{-2.0 - k},0.5,1,0,0,0,0.3,0.02\n")
    master, slave = pty.openpty()
    # A link to the slave, named through /dev as libserialport wants a port's name (as the bench's emulated
    # ports are: docs/decisions/0005-bench-tests-on-pseudo-terminals.md).
    link = os.path.join(tmp, "uart1")
    os.symlink(os.ttyname(slave), link)
    path = "/dev/../../.." + link
    line = bytearray()

    def read():
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                return
            if not chunk:
                return
            line.extend(chunk)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    # libserialport takes a pseudo-terminal for a port only with the shim.
    r = subprocess.run(cmd + ["send-fix", "--fixes", fixes, "--key", key_path, "--to", f"serial:{path}",
                                 "--start-at-s", "0", "--forge-every", "5", "--replay-every", "4", "--malform-every",
                                 "3", "--implausible-every", "6", "--quiet"], capture_output=True, text=True)
    time.sleep(0.3)
    os.close(slave)
    reader.join(2)
    print(r.stdout.strip())
    if r.returncode != 0:
        fail(f"send-fix exited {r.returncode}: {r.stderr.strip()}")
    m = re.search(r"(\d+) signed, (\d+) forged, (\d+) replayed, (\d+) implausible, (\d+) cut, (\d+) bad-version, "
                  r"(\d+) flipped", r.stdout)
    if not m:
        fail("send-fix printed no summary")
    said = dict(zip(["signed", "forged", "replayed", "implausible", "cut", "bad-version", "flipped"],
                    map(int, m.groups())))
    frames = bytes(line).split(b"\x00")
    if frames[-1] != b"":
        fail("the line does not end with a frame's 0x00")
    seen = {k: 0 for k in said}
    sequences, easts, bad_tags, authentic = set(), [], [], {}
    for fr in frames[:-1]:
        d = cobs_decode(fr)
        if len(d) != 96:
            seen["cut"] += len(d) == 40
            continue
        if d[4] != 1:
            seen["bad-version"] += 1
            continue
        if hmac.new(key, d[:80], hashlib.sha256).digest()[:16] != d[80:]:
            bad_tags.append(d)
            continue
        seq = struct.unpack_from("<Q", d, 8)[0]
        east = struct.unpack_from("<d", d, 32)[0]
        if seq in sequences:
            seen["replayed"] += 1
        elif east > 1e6:
            seen["implausible"] += 1
            sequences.add(seq)
        else:
            seen["signed"] += 1
            sequences.add(seq)
            easts.append(east)
            authentic[seq] = d
    # A frame whose tag fails is a forgery (the same fix 10 m east under another key) or the authentic frame
    # with one bit flipped in transit.
    for d in bad_tags:
        real = authentic.get(struct.unpack_from("<Q", d, 8)[0])
        if real is None:
            fail(f"a frame with a bad tag and no authentic twin: {d.hex()}")
        bits = sum(bin(a ^ b).count("1") for a, b in zip(d[:80], real[:80]))
        if struct.unpack_from("<d", d, 32)[0] == struct.unpack_from("<d", real, 32)[0] + 10.0:
            seen["forged"] += 1
        elif bits == 1:
            seen["flipped"] += 1
        else:
            fail(f"a frame with a bad tag that is neither a forgery nor a flip: {d.hex()}")
    print(f"send_fix_serial: {len(frames) - 1} frames, {len(line)} bytes on the line: {seen}")
    if seen != said:
        fail(f"on the line {seen}, send-fix said {said}")
    if easts != [1.0 + k for k in range(12)]:
        fail(f"the signed fixes' positions {easts}")
    if min(said.values()) == 0:
        fail("an attack was not exercised")
    print("send_fix_serial: ok")


if __name__ == "__main__":
    main()
