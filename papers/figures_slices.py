#!/usr/bin/python3
"""Figures of the slicing stage: a slice with its contours and points coloured by boundary
(the published method's Figures 1-2) and the stacked labelled point cloud in 3D (its Figure 3), for
the built-in phantom molar and for the real tooth 19 of Open-Full-Jaw.

Everything is regenerated from the molar executable: `molar slices phantom|from-stl` writes the slice
files, `molar slices points` the labelled clouds; this script only draws them.

    /usr/bin/python3 papers/figures_slices.py --molar build/<dir>/apps/molar [--out build/papers/figures]
        [--data ../shared/data/open-full-jaw]

Needs Debian's python3-matplotlib and python3-numpy. Writes slices_<name>.png and cloud_<name>.png.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {1: "#1f77b4", 2: "#e6a100", 3: "#d62728"}  # enamel, dentine, pulp
NAMES = {1: "enamel", 2: "dentine", 3: "pulp"}
BOUNDARY_CODE = {"enamel": 1, "dentine": 2, "pulp": 3}


def run(cmd):
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"failed ({result.returncode}): {' '.join(cmd)}\n{result.stderr}")
    return result.stdout


def load_cloud(path):
    data = np.loadtxt(path, comments="#", ndmin=2)
    return {"xyz": data[:, :3], "slice": data[:, 3].astype(int), "boundary": data[:, 4].astype(int),
            "contour": data[:, 5].astype(int)}


def area(points):
    p = np.asarray(points)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def pick_slices(slices):
    """A crown slice (most boundaries, then largest area) and a root slice (no enamel, most contours,
    then the highest: closest to the furcation)."""
    def crown_score(s):
        return (len({c["boundary"] for c in s["contours"]}), sum(area(c["points"]) for c in s["contours"]))
    crown = max(range(len(slices)), key=lambda i: crown_score(slices[i]))
    roots = [i for i, s in enumerate(slices) if s["contours"] and all(c["boundary"] != "enamel" for c in s["contours"])]
    picks = [crown]
    if roots:
        picks.append(max(roots, key=lambda i: (len(slices[i]["contours"]), i)))
    return picks


def stl_top(stl, axes_file, tooth):
    """Highest point of a binary STL along the tooth's long axis (teeth axes JSON: z - c)."""
    with open(stl, "rb") as f:
        data = f.read()
    n = int.from_bytes(data[80:84], "little")
    tri = np.frombuffer(data[84:84 + 50 * n], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    with open(axes_file) as f:
        ax = json.load(f)[tooth]
    c = np.asarray(ax["c"])
    axis = np.asarray(ax["z"]) - c
    axis /= np.linalg.norm(axis)
    return float(((tri["v"].reshape(-1, 3).astype(float) - c) @ axis).max())


def draw_slices(slices_file, cloud_file, title, out_png):
    with open(slices_file) as f:
        doc = json.load(f)
    slices = doc["slices"]
    cloud = load_cloud(cloud_file)
    picks = pick_slices(slices)
    fig, axes = plt.subplots(1, len(picks), figsize=(6 * len(picks), 6), squeeze=False)
    for ax, i in zip(axes[0], picks):
        s = slices[i]
        for c in s["contours"]:
            p = np.asarray(c["points"])
            ax.plot(p[:, 0], p[:, 1], "-", lw=0.8, color="0.55", zorder=1)
        sel = cloud["slice"] == i
        for code in (1, 2, 3):
            m = sel & (cloud["boundary"] == code)
            if m.any():
                ax.scatter(cloud["xyz"][m, 0], cloud["xyz"][m, 1], s=6, color=COLOURS[code],
                           label=f"{NAMES[code]} ({m.sum()} points)", zorder=2)
        ax.set_aspect("equal")
        ax.set_xlabel("u (mm)")
        ax.set_ylabel("v (mm)")
        n = len(s["contours"])
        ax.set_title(f"slice {i}, height {s['height']:.2f} mm: {n} contour{'s' if n != 1 else ''}")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}\ndigitised contours (grey) and resampled B-spline points")
    fig.tight_layout(rect=(0, 0.03, 1, 0.93))
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def draw_cloud(cloud_file, title, out_png):
    cloud = load_cloud(cloud_file)
    fig = plt.figure(figsize=(8, 8))
    ax = fig.add_subplot(projection="3d")
    for code in (1, 2, 3):
        m = cloud["boundary"] == code
        if m.any():
            x, y, z = cloud["xyz"][m].T
            ax.scatter(x, y, z, s=2, color=COLOURS[code], label=f"{NAMES[code]} ({m.sum()})", depthshade=False)
    xyz = cloud["xyz"]
    span = (xyz.max(axis=0) - xyz.min(axis=0)).max() / 2
    mid = (xyz.max(axis=0) + xyz.min(axis=0)) / 2
    ax.set_xlim(mid[0] - span, mid[0] + span)
    ax.set_ylim(mid[1] - span, mid[1] + span)
    ax.set_zlim(mid[2] - span, mid[2] + span)
    ax.set_xlabel("u (mm)")
    ax.set_ylabel("v (mm)")
    ax.set_zlabel("height (mm)")
    ax.view_init(elev=18, azim=-60)
    ax.legend(loc="upper left", fontsize=8)
    n_slices = len(np.unique(cloud["slice"]))
    ax.set_title(f"{title}\n{len(xyz)} labelled points on {n_slices} slices", fontsize=10)
    ax.set_box_aspect((1, 1, 1), zoom=0.9)
    fig.subplots_adjust(left=0.0, right=0.95, bottom=0.02, top=0.95)
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--molar", required=True, help="path of the molar executable")
    parser.add_argument("--out", default=os.path.join(here, "..", "build", "papers", "figures"),
                        help="output directory for the PNGs (default build/papers/figures)")
    parser.add_argument("--data", default=os.path.normpath(os.path.join(here, "..", "..", "shared", "data", "open-full-jaw")),
                        help="directory holding tooth_19.stl and teeth_axes_mandible.json")
    parser.add_argument("--spacing", default="1.0", help="cut spacing for tooth 19 (mm)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [("phantom", "phantom molar, 12 cuts of 1 mm", [args.molar, "slices", "phantom"])]
        stl = os.path.join(args.data, "tooth_19.stl")
        if os.path.exists(stl):
            # The surface is the whole tooth: enamel and root are not separated. For the picture the
            # cemento-enamel junction is put 7.5 mm (the literature's crown height) below the top, and
            # contours below it are tagged dentine (--cej).
            axes_file = os.path.join(args.data, "teeth_axes_mandible.json")
            cej = stl_top(stl, axes_file, "19") - 7.5
            jobs.append(("tooth19", f"Open-Full-Jaw tooth 19, cuts every {args.spacing} mm "
                         f"(CEJ assumed 7.5 mm below the top, at {cej:.2f} mm)",
                         [args.molar, "slices", "from-stl", stl, "--axes", axes_file, "--tooth", "19",
                          "--spacing", args.spacing, "--cej", f"{cej:.3f}"]))
        else:
            print(f"skipping tooth 19: {stl} not found", file=sys.stderr)
        for name, title, cmd in jobs:
            slices = os.path.join(tmp, f"{name}.json")
            cloud = os.path.join(tmp, f"{name}.xyz")
            print(run(cmd + ["-o", slices]), end="")
            print(run([args.molar, "slices", "points", slices, "-o", cloud]), end="")
            draw_slices(slices, cloud, title, os.path.join(args.out, f"slices_{name}.png"))
            draw_cloud(cloud, title, os.path.join(args.out, f"cloud_{name}.png"))
            print(f"wrote {os.path.join(args.out, f'slices_{name}.png')} and cloud_{name}.png")


if __name__ == "__main__":
    main()
