#!/usr/bin/env python3
"""compare_replay.py SOLUTION.csv REPLAY.csv IMU.csv MAX_MM: the firmware's solution against a host replay of its
own inputs (docs/firmware.md, "The whole-rig bench"). SOLUTION.csv is `irbnav listen --out` of the recording
image's UART2, REPLAY.csv `irbnav replay --out` of the inputs it recorded (IMU.csv, the samples, is read for its
gaps). Each corrected record (sent once a fix's replay has caught up) is compared with the replay's row at the
same time: their horizontal distance. A record made while the IMU was silent is left out: the board applies,
at once, a fix that arrives during a silence, while the replay's row at that time comes before the arrival.
Prints the count, the median and the largest distance in mm; exit 1 when the largest exceeds MAX_MM or
nothing was compared."""
import csv
import sys


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def micros(seconds_text):
    return round(float(seconds_text) * 1e6)


def main():
    solution, replay, imu, max_mm = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    times = [micros(r["t_s"]) for r in rows(imu)]
    # The last sample before each silence (over 0.5 s without one): records at that time are left out.
    silent = {a for a, b in zip(times, times[1:]) if b - a > 500_000}
    by_time = {micros(r["t_s"]): r for r in rows(replay)}
    distances, skipped = [], 0
    for s in rows(solution):
        if s["valid"] != "1" or s["corrected"] != "1":
            continue
        t = micros(s["t_mono_s"])
        r = by_time.get(t)
        if t in silent or r is None or r["e_m"] == "":
            skipped += 1
            continue
        de, dn = float(s["e_m"]) - float(r["e_m"]), float(s["n_m"]) - float(r["n_m"])
        distances.append((de * de + dn * dn) ** 0.5 * 1000.0)
    if not distances:
        print("compare_replay.py: no corrected record to compare")
        return 1
    distances.sort()
    worst = distances[-1]
    print(f"firmware against the host replay of its inputs: {len(distances)} corrected records ({skipped} left out), "
          f"median {distances[len(distances) // 2]:.4f} mm, largest {worst:.4f} mm (bound {max_mm} mm)")
    return 0 if worst <= max_mm else 1


if __name__ == "__main__":
    sys.exit(main())
