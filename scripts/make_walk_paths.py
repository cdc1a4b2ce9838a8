#!/usr/bin/env python3
"""Writes the walking-speed evaluation paths of docs/guidance.md into configs/trajectories/walk/:
150 frames (5 s at 30 fps), constant speed along each curve, in the canonical frame (start at the
origin heading +Z). Each path also comes shifted 1.2 m to +X (person 1's left), for leader 2,
who starts beside person 1. `--long` writes only the 60 s take's path instead: loop_60s.csv, 1800
frames at 1.0 m/s around a 4 m radius circle (2.4 laps; docs/guidance.md "Long takes"). `--slow`
writes only slow/<name>_<v>.csv: the four evaluation paths as written (read back from their CSVs)
scaled to 0.6 and 1.0 m/s (docs/notes/guidance-studies.md "Is it the pace?"). `--gentle` writes only
gentle/<name>.csv (and <name>_left.csv): four 5 m paths at 1.0 m/s whose turns a walker takes at that
pace (lateral acceleration at most 1.0 m/s^2, against 2.4-4.1 for the tight curves scaled to 1.0 m/s;
docs/notes/guidance-studies.md "Paths a walker can follow").
`--heldout` writes heldout/<name>.csv (and _left): two walking paths at about 1 m/s that no setting was
tuned on, for checking the guidance's bounds away from the paths it was tuned on.
Needs only numpy:  python3 scripts/make_walk_paths.py [--long | --slow | --gentle | --heldout]"""
import sys
import os
import numpy as np

FRAMES, FPS, LEFT = 150, 30, 1.2
OUT = os.path.join(os.path.dirname(__file__), "..", "configs", "trajectories", "walk")


def curve(name):
    t = np.linspace(0.0, 1.0, 4001)
    if name == "s_curve":     # 6 m forward, 1 m to each side
        z, x = 6.0 * t, 1.0 * np.sin(2 * np.pi * t)
    elif name == "figure_eight":  # a lemniscate of Gerono, 3 m long, 1.2 m wide
        th = 2 * np.pi * t
        z, x = 1.5 * np.sin(th), 0.6 * np.sin(2 * th)
    elif name == "spiral":    # 1.25 turns, radius 0.5 -> 1.5 m, around (r0, 0) so it starts at the origin
        th = 2.5 * np.pi * t
        r = 0.5 + (1.0 / (2.5 * np.pi)) * th
        x, z = 0.5 - r * np.cos(th), r * np.sin(th)
    elif name == "zigzag":    # 5 m forward, 4 legs of +-0.6 m, corners rounded
        z = 5.0 * t
        x = 0.6 * (2 / np.pi) * np.arcsin(np.sin(4 * np.pi * t))
        x = np.convolve(np.pad(x, 100, mode="edge"), np.ones(201) / 201, mode="valid")
    elif name == "arc":       # 5 m of a circle of radius 2.5 m (115 degrees), turning to +X
        th = (5.0 / 2.5) * t
        x, z = 2.5 - 2.5 * np.cos(th), 2.5 * np.sin(th)
    elif name == "wide_s":    # 5 m forward, 0.5 m to each side (smallest radius 1.27 m)
        z, x = 5.0 * t, 0.5 * np.sin(2 * np.pi * t)
    elif name == "corner":    # 2 m ahead, a quarter turn of radius 1 m to +X, 1.43 m on
        s = 5.0 * t
        a, b = 2.0, 2.0 + np.pi / 2  # the turn's start and end (arc length)
        th = np.clip(s - a, 0, b - a)  # radius 1: the angle turned is the arc length
        z = np.minimum(s, a) + np.sin(th)
        x = 1.0 - np.cos(th) + np.maximum(s - b, 0)
    elif name == "lane_change":  # 5 m forward, 1 m to +X over the middle 3 m (a smooth step)
        z = 5.0 * t
        u = np.clip((z - 1.0) / 3.0, 0, 1)
        x = 1.0 * (u - np.sin(2 * np.pi * u) / (2 * np.pi))
    elif name == "bend_left":  # held out: 1.5 m ahead, 70 degrees of a 2 m circle to -X, then straight
        s = 5.2 * t
        a, r, turn = 1.5, 2.0, np.radians(70)
        th = np.clip(s - a, 0, r * turn) / r
        rest = np.maximum(s - a - r * turn, 0)
        z = np.minimum(s, a) + r * np.sin(th) + rest * np.cos(turn)
        x = -(r - r * np.cos(th)) - rest * np.sin(turn)
    elif name == "diagonal_weave":  # held out: 4.5 m along the diagonal, weaving +-0.3 m once and a half
        d = 4.5 * t
        w = 0.3 * np.sin(3 * np.pi * t)
        x, z = (d - w) / np.sqrt(2), (d + w) / np.sqrt(2)
    elif name == "line":      # straight, 5 m
        z, x = 5.0 * t, 0.0 * t
    else:
        raise ValueError(name)
    return np.stack([x - x[0], z - z[0]], 1)


def constant_speed(p):
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.linspace(0.0, s[-1], FRAMES)
    return np.stack([np.interp(u, s, p[:, 0]), np.interp(u, s, p[:, 1])], 1), s[-1]


def long_loop(frames=1800, speed=1.0, radius=4.0):
    th = speed * np.arange(frames) / FPS / radius  # starts at the origin heading +Z, turning to +X
    return np.stack([radius - radius * np.cos(th), radius * np.sin(th)], 1)


def write_paths(names, sub="", flag=""):
    """Each curve at constant speed into OUT/sub/<name>.csv, and shifted 1.2 m to +X for leader 2."""
    os.makedirs(os.path.join(OUT, sub), exist_ok=True)
    for name in names:
        pts, length = constant_speed(curve(name))
        for suffix, dx in [("", 0.0), ("_left", LEFT)]:
            path = os.path.join(OUT, sub, f"{name}{suffix}.csv")
            with open(path, "w") as f:
                f.write(f"# {name}: {length:.2f} m in {FRAMES} frames ({length / FRAMES * FPS:.2f} m/s); "
                        f"made by scripts/make_walk_paths.py{flag}{', shifted %.1f m to +X (leader 2)' % dx if dx else ''}\n")
                f.write("x,z\n")
                for x, z in pts:
                    f.write(f"{x + dx:.4f},{z:.4f}\n")
            print(path, f"{length:.2f} m, {length / FRAMES * FPS:.2f} m/s")


if __name__ == "__main__" and "--long" in sys.argv:
    pts = long_loop()
    path = os.path.join(OUT, "loop_60s.csv")
    with open(path, "w") as f:
        f.write(f"# loop_60s: {len(pts)} frames (60 s) at 1.0 m/s around a 4 m radius circle; made by "
                "scripts/make_walk_paths.py --long\n")
        f.write("x,z\n")
        for x, z in pts:
            f.write(f"{x:.4f},{z:.4f}\n")
    print(path)
elif __name__ == "__main__" and "--gentle" in sys.argv:
    write_paths(["arc", "wide_s", "corner", "lane_change"], "gentle", " --gentle")
elif __name__ == "__main__" and "--heldout" in sys.argv:
    write_paths(["bend_left", "diagonal_weave"], "heldout", " --heldout")
elif __name__ == "__main__" and "--slow" in sys.argv:
    os.makedirs(os.path.join(OUT, "slow"), exist_ok=True)
    for name in ["s_curve", "figure_eight", "spiral", "zigzag"]:
        src = os.path.join(OUT, f"{name}.csv")
        pts = np.loadtxt(src, delimiter=",", skiprows=2)
        length = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
        with open(src) as f:  # the speed its header states, e.g. "(1.48 m/s)"
            stated = float(f.readline().split("(")[1].split(" m/s")[0])
        for speed in (0.6, 1.0):
            k = speed / stated  # the geometry scaled by k: the same curve, slower
            tag = f"{name}_{speed:.1f}"
            path = os.path.join(OUT, "slow", f"{tag}.csv")
            with open(path, "w") as f:
                f.write(f"# {tag}: configs/trajectories/walk/{name}.csv scaled by {k:.4f}: {length * k:.2f} m in "
                        f"{FRAMES} frames ({length * k / FRAMES * FPS:.2f} m/s)\n")
                f.write("x,z\n")
                for x, z in pts * k:
                    f.write(f"{x:.4f},{z:.4f}\n")
            print(path)
elif __name__ == "__main__":
    write_paths(["s_curve", "figure_eight", "spiral", "zigzag", "line"])
