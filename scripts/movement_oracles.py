#!/usr/bin/env python3
"""Which part of `klt`'s estimate limits the exact class: oracle substitutions.

The truth of a movement splits into the camera's rotation (f·tan of the yaw
change over the lag, from truth/movement.csv) and the parallax of the centre's
scene point (the rest). `klt` reports the same split (`rotation_shift_x`). Each
row replaces one part by the truth's, fits the gains on the drive's *hand* dots
by plain least squares (as a calibration would), and scores every frame against
the truth: adjacent % / exact % / MAE px. A last block scales `klt`'s rotation
error down to see how much better the rotation must be.

Usage: scripts/movement_oracles.py DRIVE KLT.csv   (KLT.csv from
       `digihead-cli detect DRIVE --method klt --out KLT.csv`). No numpy needed.
"""
import csv
import json
import math
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def movement_class(shift):
    """MovementClassifier's defaults at 640 px: a 20 px centre band, 10 px sides, 6 a side."""
    a = abs(shift)
    if a < 10:
        return 0
    k = min(6, 1 + int(math.floor((a - 10) / 10)))
    return -k if shift < 0 else k


def solve(rows, targets):
    """Least squares by the normal equations (a handful of columns)."""
    n = len(rows[0])
    m = [[0.0] * (n + 1) for _ in range(n)]
    for x, y in zip(rows, targets):
        for i in range(n):
            m[i][n] += x[i] * y
            for j in range(n):
                m[i][j] += x[i] * x[j]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(m[r][i]))
        m[i], m[p] = m[p], m[i]
        for r in range(n):
            if r != i:
                f = m[r][i] / m[i][i]
                m[r] = [a - f * b for a, b in zip(m[r], m[i])]
    return [m[i][n] / m[i][i] for i in range(n)]


def main():
    drive, klt_csv = sys.argv[1], sys.argv[2]
    meta = json.load(open(drive + "/drive.json"))
    fx = meta["intrinsics"]["fx"]
    cx = (meta["intrinsics"]["width"] - 1) / 2
    lag = meta.get("movement_lag", 10)
    truth = {int(r["frame"]): r for r in read(drive + "/truth/movement.csv")}
    vehicle = {int(r["frame"]): r for r in read(drive + "/truth/vehicle.csv")}
    dots = {int(r["frame"]): float(r["dot_x"]) - cx for r in read(drive + "/annotations/movement.csv")}
    parts = {}
    for r in read(klt_csv):
        t = int(r["frame"])
        if t not in truth or not r["shift_x"]:
            continue
        shift = float(r["shift_x"])
        rot = float(r["rotation_shift_x"]) if r["rotation_shift_x"] else shift  # no pose: all rotation
        rot_true = fx * math.tan(math.radians(float(truth[t]["yaw_change_deg"])))
        gold = float(truth[t]["dot_x"]) - cx
        base = float(vehicle[t]["travelled_m"]) - float(vehicle[t - lag]["travelled_m"])
        on_ground = int(float(truth[t]["hit_kind"])) == 0
        rho = base / float(truth[t]["hit_distance_m"]) if on_ground else 0.0
        parts[t] = dict(rot=rot, par=shift - rot, rot_true=rot_true, par_true=gold - rot_true, rho=rho, gold=gold)

    def row(label, columns):
        fit = [t for t in parts if t in dots]
        gains = solve([columns(parts[t]) for t in fit], [dots[t] for t in fit])
        n = adjacent = exact = 0
        mae = 0.0
        for p in parts.values():
            est = sum(g * c for g, c in zip(gains, columns(p)))
            ce, cg = movement_class(est), movement_class(p["gold"])
            n += 1
            exact += ce != cg
            adjacent += abs(ce - cg) > 1
            mae += abs(est - p["gold"])
        print(f"{label:<52} {100 * adjacent / n:6.2f} % / {100 * exact / n:6.2f} % / {mae / n:5.2f} px   gains "
              + " ".join(f"{g:.3f}" for g in gains))

    print(f"{drive}: {len(parts)} frames scored against truth, gains fitted on {sum(t in dots for t in parts)} hand dots")
    row("klt rotation, klt parallax (two gains)", lambda p: (p["rot"], p["par"]))
    row("klt rotation, klt parallax, rotation x true rho", lambda p: (p["rot"], p["par"], p["rot"] * p["rho"]))
    row("klt rotation, TRUE parallax", lambda p: (p["rot"], p["par_true"]))
    row("TRUE rotation, klt parallax", lambda p: (p["rot_true"], p["par"]))
    row("TRUE rotation, rotation x true rho", lambda p: (p["rot_true"], p["rot_true"] * p["rho"]))
    for k in (0.75, 0.5, 0.25):
        row(f"klt rotation error x {k:.2f}, klt parallax",
            lambda p, k=k: (p["rot_true"] + k * (p["rot"] - p["rot_true"]), p["par"]))
    err = sorted(abs(p["rot"] - p["rot_true"]) for p in parts.values())
    print(f"klt rotation part against f·tan(yaw change): median {err[len(err) // 2]:.2f} px, "
          f"mean {sum(err) / len(err):.2f} px, 90th percentile {err[int(0.9 * len(err))]:.2f} px")


if __name__ == "__main__":
    main()
