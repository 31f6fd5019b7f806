#!/usr/bin/python3
"""Figures of the tooth mesh, drawn from mesh files alone: a meshed cut (the published method's
Figure 6), the enamel-only mesh (Figure 7), each material's sub-mesh (Figures 8-10), a vertical cut
through the 3D mesh (Figure 11) and the dihedral angles per material.

The script never runs molar: it reads the .vtu files `molar mesh -o` wrote (cell data "material":
1 enamel, 2 dentine, 3 pulp) and, when given, the slice file they were meshed from.

    /usr/bin/python3 papers/tooth_figures.py MESH.vtu [--enamel-only MESH2.vtu] [--slices SLICES.json]
        -o DIR [--no-pdf]

--slices gives the cut heights, the contours drawn over the meshed cut and the slice frame every mesh
is turned into (a real tooth's mesh is in the scanner's coordinates; in the frame its axis is z).
Without it the frame is the mesh's own and the cut heights are the planes z = h holding at least
MIN_CUT_FACES mesh faces. Needs Debian's python3-matplotlib, python3-numpy and python3-meshio.
Writes mesh_cut.png, enamel_only.png (from --enamel-only, or from MESH when it is an enamel-only mesh:
material 1 alone), material_{enamel,dentine,pulp}.png (MESH of several materials), vertical_cut.png
and dihedral_angles.png, each with a PDF beside it unless --no-pdf.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

COLOURS = {1: "#1f77b4", 2: "#e6a100", 3: "#d62728"}  # enamel, dentine, pulp (as figures_slices.py)
NAMES = {1: "enamel", 2: "dentine", 3: "pulp"}
# Face k of a tetrahedron is the one opposite its vertex k.
FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])
EDGES = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
MIN_CUT_FACES = 20  # a plane z = h with fewer coplanar faces is not taken for a cut
PLANE_TOLERANCE = 1e-6  # mm: points within this of a cut height lie on it (frame rounding)


class Mesh:
    """Points, tetrahedra (vertex indices) and material codes of one .vtu."""

    def __init__(self, path, frame=None):
        m = meshio.read(path)
        if "tetra" not in m.cells_dict:
            sys.exit(f"{path}: no tetrahedra")
        self.path = path
        self.name = os.path.basename(path)
        self.tets = np.asarray(m.cells_dict["tetra"], dtype=np.int64)
        try:
            self.material = np.asarray(m.cell_data_dict["material"]["tetra"], dtype=int)
        except KeyError:
            sys.exit(f"{path}: no cell data \"material\" (write it with molar mesh -o)")
        p = np.asarray(m.points, dtype=float)
        if frame is not None:
            # Slice frame: a point origin + x u + y v + h axis has coordinates (x, y, h).
            q = p - frame["origin"]
            p = np.stack([q @ frame["u"], q @ frame["v"], q @ frame["axis"]], axis=1)
        self.points = p
        self.materials = [c for c in NAMES if (self.material == c).any()]
        # molar mesh --materials enamel labels the whole tooth 1: a mesh of material 1 alone is taken
        # for an enamel-only mesh.
        self.solid = self.materials == [1]
        self.names = {1: "tooth (material 1)"} if self.solid else NAMES

    def subset(self, mask):
        return self.tets[mask], self.material[mask]


def read_slices(path):
    with open(path) as f:
        doc = json.load(f)
    doc["path"] = path
    fr = doc.get("frame", {})
    frame = {k: np.asarray(fr.get(k, d), dtype=float)
             for k, d in (("origin", [0, 0, 0]), ("u", [1, 0, 0]), ("v", [0, 1, 0]), ("axis", [0, 0, 1]))}
    return doc, frame


def outward_faces(points, tets):
    """The four faces of every tetrahedron, (4n, 3), turned so that their normals point away from the
    opposite vertex; with the index of the tetrahedron each came from."""
    faces = tets[:, FACES].reshape(-1, 3)
    owner = np.repeat(np.arange(len(tets)), 4)
    apex = tets[:, [0, 1, 2, 3]].reshape(-1)
    a, b, c = (points[faces[:, i]] for i in range(3))
    n = np.cross(b - a, c - a)
    flip = np.einsum("ij,ij->i", n, points[apex] - a) > 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return faces, owner


def boundary_faces(points, tets):
    """Faces of the set of tetrahedra that belong to one of them only, outward; with their owners."""
    faces, owner = outward_faces(points, tets)
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    once = counts[inverse.reshape(-1)] == 1
    return faces[once], owner[once]


def dihedral_angles(points, tets):
    """The six dihedral angles of each tetrahedron in degrees, (n, 6): at edge (i, j) the angle between
    the other two vertices seen along the edge (their offsets projected off the edge direction)."""
    p = points[tets]
    out = np.empty((len(tets), 6))
    for e, (i, j) in enumerate(EDGES):
        k, l = [x for x in range(4) if x not in (i, j)]
        d = p[:, j] - p[:, i]
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        u = p[:, k] - p[:, i]
        w = p[:, l] - p[:, i]
        u -= np.einsum("ij,ij->i", u, d)[:, None] * d
        w -= np.einsum("ij,ij->i", w, d)[:, None] * d
        out[:, e] = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum("ij,ij->i", u, w)))
    return out


def shade(base, normals, light):
    """Lambert shading of a base colour per face, with an ambient part so faces turned away stay
    readable."""
    n = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    lam = np.clip(n @ light, 0.0, 1.0)
    rgb = np.asarray(matplotlib.colors.to_rgb(base))
    return np.clip((0.5 + 0.55 * lam)[:, None] * rgb, 0, 1)


def view_vector(elev, azim):
    e, a = np.radians(elev), np.radians(azim)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def set_equal_3d(ax, xyz):
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)), zoom=0.95)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z, tooth axis (mm)", labelpad=10)


def draw_surface(ax, points, faces, colours, elev, azim, edges=True):
    """Faces shaded by a light from above the viewer, mesh edges drawn thin and darker."""
    tri = points[faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    light = view_vector(elev + 20, azim - 20)
    fc = np.empty((len(faces), 3))
    for code in np.unique(colours):
        sel = colours == code
        fc[sel] = shade(COLOURS[code], normals[sel], light)
    coll = Poly3DCollection(tri, facecolors=fc, edgecolors=(fc * 0.7) if edges else fc,
                            linewidths=0.12 if edges else 0.0)
    ax.add_collection3d(coll)
    ax.view_init(elev=elev, azim=azim)


def save(fig, out_dir, stem, pdf, written):
    png = os.path.join(out_dir, stem + ".png")
    fig.savefig(png, dpi=130)
    written.append(png)
    if pdf:
        fig.savefig(os.path.join(out_dir, stem + ".pdf"))
        written.append(os.path.join(out_dir, stem + ".pdf"))
    plt.close(fig)


def legend_handles(codes, counts=None, suffix="tetrahedra", names=NAMES):
    return [Patch(facecolor=COLOURS[c], edgecolor="0.3",
                  label=names[c] + (f" ({counts[c]} {suffix})" if counts is not None else "")) for c in codes]


# (a) Figure 6: a meshed cut.

def cut_faces(mesh, heights):
    """Per cut height: the mesh faces whose three vertices lie on it, their material (the adjacent
    tetrahedra's; -1 where the two sides disagree) and how many disagree."""
    faces, owner = outward_faces(mesh.points, mesh.tets)
    z = mesh.points[:, 2]
    result = {}
    for h in heights:
        on = np.abs(z - h) <= PLANE_TOLERANCE
        sel = on[faces].all(axis=1)
        if not sel.any():
            continue
        f, o = faces[sel], owner[sel]
        key = np.sort(f, axis=1)
        uniq, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.reshape(-1)
        mat_min = np.full(len(uniq), 99)
        mat_max = np.full(len(uniq), -1)
        np.minimum.at(mat_min, inverse, mesh.material[o])
        np.maximum.at(mat_max, inverse, mesh.material[o])
        mat = np.where(mat_min == mat_max, mat_min, -1)
        result[h] = {"faces": f[first], "material": mat}
    return result


def detect_heights(mesh):
    faces, _ = outward_faces(mesh.points, mesh.tets)
    z = mesh.points[faces, 2]
    flat = (z[:, 0] == z[:, 1]) & (z[:, 1] == z[:, 2])
    hs, counts = np.unique(z[flat, 0], return_counts=True)
    return hs[counts >= 2 * MIN_CUT_FACES]  # each face is seen from both sides


def tri_area(p):
    return 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                        (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def pick_cuts(mesh, cuts):
    """A crown cut (most materials, then largest area) and a root cut (the lowest), as
    figures_slices.py picks them."""
    def score(h):
        c = cuts[h]
        return (len(set(c["material"][c["material"] > 0])), tri_area(mesh.points[c["faces"]][:, :, :2]).sum())
    hs = sorted(cuts)
    crown = max(hs, key=score)
    return [hs[0], crown] if hs[0] != crown else [crown]


def figure_cut(mesh, slices_doc, out_dir, pdf, written):
    if slices_doc is not None:
        heights = [s["height"] for s in slices_doc["slices"]]
    else:
        heights = detect_heights(mesh)
    cuts = cut_faces(mesh, heights)
    if not cuts:
        print(f"{mesh.name}: no mesh faces lie in a cutting plane; meshed cut not drawn", file=sys.stderr)
        return
    picks = pick_cuts(mesh, cuts)
    fig, axes = plt.subplots(1, len(picks), figsize=(6.5 * len(picks), 7.0), squeeze=False)
    seen, any_mixed = set(), False
    for ax, h in zip(axes[0], picks):
        c = cuts[h]
        tri = mesh.points[c["faces"]][:, :, :2]
        fc = [COLOURS.get(m, "#ffffff") for m in c["material"]]
        ax.add_collection(PolyCollection(tri, facecolors=fc, edgecolors="0.15", linewidths=0.3))
        mixed = c["material"] < 0
        if mixed.any():
            any_mixed = True
            ax.add_collection(PolyCollection(tri[mixed], facecolors="none", edgecolors="k", linewidths=0.3,
                                             hatch="////"))
        if slices_doc is not None:
            s = next(s for s in slices_doc["slices"] if abs(s["height"] - h) <= PLANE_TOLERANCE)
            for contour in s["contours"]:
                p = np.asarray(contour["points"])
                ax.plot(p[:, 0], p[:, 1], "-", color="k", lw=0.9)
        codes = [m for m in NAMES if (c["material"] == m).any()]
        seen.update(codes)
        parts = [f"{mesh.names[m]} {int((c['material'] == m).sum())}" for m in codes]
        if mixed.any():
            parts.append(f"sides disagree {int(mixed.sum())}")
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_title(f"cut at z = {h:g} mm: {len(tri)} triangles\n({', '.join(parts)})", fontsize=10)
        ax.grid(alpha=0.3)
    handles = legend_handles([m for m in NAMES if m in seen], names=mesh.names)
    if any_mixed:
        handles.append(Patch(facecolor="white", edgecolor="k", hatch="////", label="the two sides disagree"))
    if slices_doc is not None:
        handles.append(plt.Line2D([], [], color="k", lw=0.9, label=f"contours of {os.path.basename(slices_doc['path'])}"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=9)
    fig.suptitle(f"{mesh.name}: the mesh's triangles lying in a cutting plane, coloured by the material "
                 "of the tetrahedra on both sides")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    save(fig, out_dir, "mesh_cut", pdf, written)


# (b, c) Figures 7-10: surfaces.

def figure_surface(mesh, codes, stem, title, out_dir, pdf, written, elev=20, azim=-60, names=NAMES):
    sel = np.isin(mesh.material, codes)
    tets, mats = mesh.subset(sel)
    faces, owner = boundary_faces(mesh.points, tets)
    fig = plt.figure(figsize=(8, 8))
    ax = fig.add_subplot(projection="3d")
    draw_surface(ax, mesh.points, faces, mats[owner], elev, azim)
    set_equal_3d(ax, mesh.points[np.unique(faces)])
    counts = {c: int((mats == c).sum()) for c in codes}
    ax.legend(handles=legend_handles(codes, counts, names=names), loc="upper left", fontsize=9)
    ax.set_title(f"{title}\n{mesh.name}: {len(tets)} tetrahedra, {len(faces)} boundary triangles", fontsize=10)
    fig.subplots_adjust(left=0.0, right=0.95, bottom=0.03, top=0.93)
    save(fig, out_dir, stem, pdf, written)


# (d) Figure 11: a vertical cut.

def cut_plane_y(points):
    """y = 0, or, when mesh vertices lie on it (the phantom's interior grid does), a plane a hair off
    it: a plane through a face cuts neither tetrahedron beside it and would leave that face a hole."""
    if not (points[:, 1] == 0).any():
        return 0.0
    extent = np.ptp(points, axis=0).max()
    return 1e-7 * extent


def section_polygons(points, tets, y0):
    """The polygons in which the plane y = y0 cuts the tetrahedra crossing it (triangles or
    quadrilaterals in (x, z)), with the indices of those tetrahedra."""
    d = points[:, 1] - y0
    dt = d[tets]
    crossing = np.nonzero((dt.min(axis=1) < 0) & (dt.max(axis=1) > 0))[0]
    polys = []
    for t in crossing:
        v = tets[t]
        pts = [points[v[i]][[0, 2]] for i in range(4) if dt[t, i] == 0]
        for i, j in EDGES:
            a, b = dt[t, i], dt[t, j]
            if a * b < 0:
                s = a / (a - b)
                p = points[v[i]] + s * (points[v[j]] - points[v[i]])
                pts.append(p[[0, 2]])
        pts = np.asarray(pts)
        centre = pts.mean(axis=0)
        order = np.argsort(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
        polys.append(pts[order])
    return polys, crossing


def figure_vertical_cut(mesh, out_dir, pdf, written):
    y0 = cut_plane_y(mesh.points)
    polys, crossing = section_polygons(mesh.points, mesh.tets, y0)
    mats = mesh.material[crossing]
    fig = plt.figure(figsize=(14, 7.2))
    ax = fig.add_subplot(1, 2, 1)
    ax.add_collection(PolyCollection(polys, facecolors=[COLOURS[m] for m in mats], edgecolors="0.15",
                                     linewidths=0.25))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z, tooth axis (mm)")
    ax.grid(alpha=0.3)
    codes = [c for c in NAMES if (mats == c).any()]
    fig.legend(handles=legend_handles(codes, {c: int((mats == c).sum()) for c in codes}, "tetrahedra in the section",
                                      mesh.names),
               loc="lower center", ncol=3, fontsize=9)
    moved = f" (moved {y0:.1e} mm off the vertices on it)" if y0 else ""
    ax.set_title(f"section of the {len(crossing)} tetrahedra the plane y = 0{moved} crosses", fontsize=10)
    # The half y >= 0 (by centroid) in 3D, seen from the cut (the -y side, so x runs to the right as in
    # the section): its faces in the cut show the materials inside.
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    keep = mesh.points[mesh.tets].mean(axis=1)[:, 1] >= y0
    tets, mt = mesh.subset(keep)
    faces, owner = boundary_faces(mesh.points, tets)
    draw_surface(ax3, mesh.points, faces, mt[owner], elev=18, azim=-70)
    set_equal_3d(ax3, mesh.points[np.unique(faces)])
    ax3.set_title(f"the {len(tets)} tetrahedra with centroid at y >= 0, seen from the cut", fontsize=10)
    fig.suptitle(f"{mesh.name}: vertical cut through the mesh, coloured by material")
    fig.subplots_adjust(left=0.05, right=0.97, bottom=0.13, top=0.9, wspace=0.1)  # tight_layout skips 3D axes
    save(fig, out_dir, "vertical_cut", pdf, written)


# (e) dihedral angles.

def figure_dihedral(meshes, out_dir, pdf, written):
    """One panel per material of each mesh: the share of its angles per 5° bin (the bins of molar's
    quality report), with the counts of tetrahedra having an angle below 5° and above 175° as the
    report counts them."""
    panels = [(mesh, c) for mesh in meshes for c in mesh.materials]
    fig, axes = plt.subplots(1, len(panels), figsize=(max(4.2 * len(panels), 6.5), 4.6), squeeze=False,
                             sharey=True)
    bins = np.arange(0, 180.001, 5.0)
    for ax, (mesh, c) in zip(axes[0], panels):
        tets, _ = mesh.subset(mesh.material == c)
        angles = dihedral_angles(mesh.points, tets)
        a = angles.reshape(-1)
        hist, _ = np.histogram(a, bins=bins)
        ax.bar(bins[:-1], 100.0 * hist / max(len(a), 1), width=5.0, align="edge", color=COLOURS[c],
               edgecolor="0.2", linewidth=0.4)
        ax.axvline(np.degrees(np.arccos(1 / 3)), color="0.3", ls="--", lw=0.8)
        below, above = int((angles.min(axis=1) < 5).sum()), int((angles.max(axis=1) > 175).sum())
        what = "the tooth as one solid" if mesh.solid else NAMES[c]
        ax.set_title(f"{mesh.name}\n{what}, {len(tets)} tetrahedra\n"
                     f"min {a.min():.2f}°, max {a.max():.2f}°; tets <5°: {below}, >175°: {above}", fontsize=9)
        ax.set_xlim(0, 180)
        ax.set_xticks(range(0, 181, 30))
        ax.set_xlabel("dihedral angle (degrees, bins of 5°)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("share of the material's angles (%)")
    fig.suptitle("dihedral angles per material (dashed: the regular tetrahedron's 70.53°)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save(fig, out_dir, "dihedral_angles", pdf, written)


def draw(mesh_path, enamel_only_path, slices_path, out, pdf=True):
    """Every figure of the mesh at `mesh_path` (and the enamel-only mesh, the slice file, when given)
    into `out`; returns the files written (papers.py calls this, as main does)."""
    os.makedirs(out, exist_ok=True)
    slices_doc, frame = read_slices(slices_path) if slices_path else (None, None)
    mesh = Mesh(mesh_path, frame)
    enamel_only = Mesh(enamel_only_path, frame) if enamel_only_path else None
    written = []
    figure_cut(mesh, slices_doc, out, pdf, written)
    for m in [enamel_only, mesh]:
        if m is not None and m.solid:
            figure_surface(m, [1], "enamel_only", "enamel-only mesh: the tooth as one solid, its boundary",
                           out, pdf, written, names=m.names)
            break
    if not mesh.solid:
        for c in mesh.materials:
            figure_surface(mesh, [c], f"material_{NAMES[c]}", f"{NAMES[c]} sub-mesh: boundary of its tetrahedra",
                           out, pdf, written)
    figure_vertical_cut(mesh, out, pdf, written)
    figure_dihedral([mesh] + ([enamel_only] if enamel_only is not None else []), out, pdf, written)
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", help="molar mesh .vtu (three materials, or any)")
    parser.add_argument("--enamel-only", help="molar mesh --materials enamel .vtu (Figure 7)")
    parser.add_argument("--slices", help="the slice file the meshes were made from (heights, contours, frame)")
    parser.add_argument("-o", "--out", required=True, help="output directory")
    parser.add_argument("--no-pdf", action="store_true", help="PNG only")
    args = parser.parse_args()
    for path in [args.mesh, args.enamel_only, args.slices]:
        if path and not os.path.isfile(path):
            parser.error(f"{path}: no such file")
    for w in draw(args.mesh, args.enamel_only, args.slices, args.out, not args.no_pdf):
        if w.endswith(".png"):
            print(f"wrote {w}")


if __name__ == "__main__":
    main()
