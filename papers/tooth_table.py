#!/usr/bin/python3
"""The published method's Table 2 (tetrahedra of the tooth mesh) reproduced from molar mesh --stats
records, with the quality per material, the Steiner points and the repair, and a side-by-side
comparison with CGAL Mesh_3 of the phantom.

    /usr/bin/python3 papers/tooth_table.py STATS.json... [--mesh3 MESH3.json] -o DIR

Each STATS.json is what `molar mesh ... --stats` wrote (three-material and enamel-only meshes of the
phantom at several --point-spacing values, a real tooth's enamel-only mesh); MESH3.json what
`molar-mesh3-phantom --json` wrote. Writes DIR/table2.md and DIR/table2.tex (booktabs). Every number
comes from those files except the paper's two counts below.
"""
import argparse
import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tables import Table, num, pct, tex, write_atomically  # noqa: E402

# The seed paper's Table 2: tetrahedra of its lower molar meshed as enamel only and as enamel, dentine
# and pulp. The only numbers in this script that do not come from a record.
PAPER_TETS = {"enamel": 3251, "enamel,dentine,pulp": 7094}
PAPER_CITE = "the seed paper's Table 2"
MATERIALS = ["enamel", "dentine", "pulp"]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"tooth_table.py: {path}: {e}")


class Record:
    """One molar mesh --stats file."""

    KEYS = ("materials", "quality", "options", "points", "repair")

    def __init__(self, path, d=None):
        """`d`: the record already read (papers.py reads JSON Lines); else it is read from `path`."""
        self.path = path
        self.name = os.path.basename(path)
        d = load(path) if d is None else d
        for key in self.KEYS:
            if key not in d:
                sys.exit(f"tooth_table.py: {path}: no \"{key}\" (not a molar mesh --stats file)")
        self.d = d
        self.source = os.path.basename(str(d.get("source", "?")))
        self.kind = d["options"]["materials"]
        self.spacing = float(d["options"]["point_spacing"])
        self.tets = {m: d["materials"][m]["tetrahedra"] for m in MATERIALS}
        self.total = d["quality"]["total"]["tets"]
        self.paper = PAPER_TETS.get(self.kind)
        p = d["points"]
        self.steiner = p.get("slab", 0) + p.get("segment", 0) + p.get("repair", 0)
        self.quality = {q["name"]: q for q in d["quality"]["materials"]}
        # Points between the cuts (molar mesh --layers); records before the option have none.
        self.layers = str(d["options"].get("layers", "none"))

    def label(self):
        what = "enamel only" if self.kind == "enamel" else "three materials"
        return f"{self.source}, {what}" + ("" if self.layers == "none" else f", --layers {self.layers}")


def table_counts(records):
    rows = []
    for r in records:
        solid = r.kind == "enamel"
        cells = [r.label(), num(r.spacing, 2)]
        # An enamel-only mesh labels the whole tooth 1: its "enamel" is the tooth.
        cells += [num(r.tets["enamel"]) + (" (tooth)" if solid else "")]
        cells += ["–" if solid else num(r.tets[m]) for m in ("dentine", "pulp")]
        cells += [num(r.total), num(r.paper), f"{r.total / r.paper:.2f}" if r.paper else "–"]
        # The tooth's volume against the trapezoid rule over the slices (the three tissues' sum: an
        # enamel-only mesh is the whole tooth).
        vol = sum(r.d["materials"][m]["volume"] for m in MATERIALS)
        trap = sum(r.d["materials"][m]["trapezoid_volume"] for m in MATERIALS)
        cells += [f"{num(vol, 1)} / {num(trap, 1)}", pct(vol, trap), r.name]
        rows.append(cells)
    return Table(f"Tetrahedra per material beside {PAPER_CITE} (paper: its lower molar; here the phantom "
                 "and the real tooth)",
                 ["mesh", "point spacing (mm)", "enamel", "dentine", "pulp", "total", "paper", "total / paper",
                  "volume / trapezoid (mm³)", "Δ volume", "record"], rows, align="lrrrrrrrrrl",
                 notes=[f"Paper: {PAPER_TETS['enamel']} tetrahedra for the enamel-only mesh and "
                        f"{PAPER_TETS['enamel,dentine,pulp']} for enamel, dentine and pulp ({PAPER_CITE})."])


def closest(records):
    """Per mesh kind (source and materials): the record whose total is closest to the paper's."""
    groups = {}
    for r in records:
        if r.paper:
            groups.setdefault(r.label(), []).append(r)
    lines = []
    for label, rs in groups.items():
        best = min(rs, key=lambda r: abs(r.total - r.paper))
        spacings = sorted(r.spacing for r in rs)
        edge = ""
        if len(rs) > 1 and best.spacing == spacings[-1]:
            edge = " — the coarsest spacing run, so the paper's count lies beyond the range tried"
        elif len(rs) > 1 and best.spacing == spacings[0]:
            edge = " — the finest spacing run, so the paper's count lies beyond the range tried"
        lines.append(f"- {label}: closest at point spacing {num(best.spacing, 2)} mm, {num(best.total)} "
                     f"tetrahedra against the paper's {num(best.paper)} ({best.total / best.paper:.2f}×, "
                     f"of {len(rs)} spacing{'s' if len(rs) > 1 else ''} {', '.join(num(s, 2) for s in spacings)} mm){edge}.")
    return lines


def table_quality(records):
    rows = []
    for r in records:
        for m in MATERIALS + ["total"]:
            q = r.quality.get(m) if m != "total" else r.d["quality"]["total"]
            if not q or not q["tets"]:
                continue
            if m == "total" and len(r.quality) < 2:
                continue
            name = "tooth" if (r.kind == "enamel" and m == "enamel") else m
            rows.append([f"{r.label()}, {num(r.spacing, 2)} mm", name, num(q["tets"]), num(q["min_dihedral"], 2),
                         num(q["max_dihedral"], 2), num(q["radius_ratio_p50"], 3), num(q["radius_ratio_p95"], 3),
                         num(q["below_5"]), num(q["above_175"])])
    return Table("Quality per material (dihedral angles in degrees; radius ratio R/(3r), 1 for the regular "
                 "tetrahedron; counts of tetrahedra with an angle below 5° / above 175°)",
                 ["mesh", "material", "tets", "min dihedral", "max dihedral", "RR p50", "RR p95", "< 5°", "> 175°"],
                 rows, align="llrrrrrrr")


def table_points(records):
    rows = []
    for r in records:
        p, rep = r.d["points"], r.d["repair"]
        rows.append([f"{r.label()}, {num(r.spacing, 2)} mm", num(p.get("contour")), num(p.get("interior")),
                     num(p.get("slab")), num(p.get("segment")), num(p.get("repair")), num(r.steiner),
                     f"{num(rep['ruptures_found'])} / {num(rep['ruptures_left'])}",
                     f"{num(rep['nonmanifold_found'])} / {num(rep['nonmanifold_left'])}",
                     num(r.d.get("seconds", {}).get("total"), 2)])
    return Table("Points and interface repair: Steiner points are the slab, segment and repair points",
                 ["mesh", "contour", "interior", "slab", "segment", "repair", "Steiner", "ruptures found / left",
                  "non-manifold found / left", "time (s)"], rows, align="lrrrrrrrrr")


def table_mesh3(records, m3, m3_name):
    phantom = [r for r in records if r.kind == "enamel,dentine,pulp" and r.source == "phantom"]
    if not phantom:
        return None, []
    m3_total = m3["quality"]["total"]["tets"]
    # One molar column per point set-up (points on the cuts only; with layers between them): of each,
    # the record whose tetrahedra come closest to Mesh_3's.
    cols = []
    for layered in (False, True):
        rs = [r for r in phantom if (r.layers != "none") == layered]
        if rs:
            cols.append(min(rs, key=lambda r: abs(r.total - m3_total)))
    q3 = {q["name"]: q for q in m3["quality"]["materials"]}
    rows = []

    def add(measure, values, b, digits=0):
        rows.append([measure] + [num(a, digits) for a in values] + [num(b, digits)])

    for m in MATERIALS:
        add(f"tets, {m}", [r.tets[m] for r in cols], q3.get(m, {}).get("tets"))
    add("tets, total", [r.total for r in cols], m3_total)
    for m in MATERIALS:
        qs, b = [r.quality.get(m, {}) for r in cols], q3.get(m, {})
        add(f"min dihedral, {m} (°)", [a.get("min_dihedral") for a in qs], b.get("min_dihedral"), 2)
        add(f"max dihedral, {m} (°)", [a.get("max_dihedral") for a in qs], b.get("max_dihedral"), 2)
        for p in ("p5", "p50", "p95"):
            add(f"radius ratio {p}, {m}", [a.get(f"radius_ratio_{p}") for a in qs], b.get(f"radius_ratio_{p}"), 3)
        rows.append([f"tets < 5° / > 175°, {m}"] + [f"{num(a.get('below_5'))} / {num(a.get('above_175'))}" for a in qs] +
                    [f"{num(b.get('below_5'))} / {num(b.get('above_175'))}"])
    for m in MATERIALS:
        v3 = m3["volumes"].get(m)
        vs = [r.d["materials"][m]["volume"] for r in cols]
        t = cols[0].d["materials"][m]["trapezoid_volume"]
        rows.append([f"volume, {m} (mm³)"] + [num(v, 2) for v in vs] + [num(v3, 2)])
        rows.append([f"  Δ against the slices' trapezoid volume {num(t, 2)} mm³"] + [pct(v, t) for v in vs] + [pct(v3, t)])
        rows.append(["  Δ molar against Mesh_3"] + [pct(v, v3) for v in vs] + [""])
    add("time (s)", [r.d["seconds"]["total"] for r in cols], m3["seconds"], 2)
    crit = m3.get("criteria", {})
    names = "; ".join(f"{r.name} ({r.label()}, point spacing {num(r.spacing, 2)} mm)" for r in cols)
    notes = [f"molar: {names}; of the three-material phantom records of each point set-up, the one whose "
             f"tetrahedra come closest to Mesh_3's. Mesh_3: {m3_name} "
             f"({m3.get('mesher', 'CGAL Mesh_3')}, facet size {crit.get('facet_size')} mm, cell size "
             f"{crit.get('cell_size')} mm, facet distance {crit.get('facet_distance')} mm).",
             "molar meshes the tooth between its first and last cut and the trapezoid rule integrates the "
             "slices over the same range; Mesh_3 meshes the phantom's whole solids (the roots below the lowest "
             "cut, the cusp tips above the highest), so its dentine and pulp exceed the sliced volume by "
             "construction. Time: molar's total run time, Mesh_3's make_mesh_3 wall time."]
    heads = ["molar" if r.layers == "none" else f"molar --layers {r.layers}" for r in cols]
    return Table("molar against CGAL Mesh_3 on the phantom", ["measure"] + heads + ["CGAL Mesh_3"], rows,
                 align="l" + "r" * (len(cols) + 1), notes=notes), []


def is_mesh3(d):
    """A molar-mesh3-phantom --json document."""
    return isinstance(d, dict) and {"mesher", "volumes", "quality"} <= d.keys()


def tooth_tables(records, mesh3=None, mesh3_name=None):
    """Table 2 and its companions for `records` (Record), with `mesh3` (a molar-mesh3-phantom --json
    document) beside the phantom when given: (tables, the closest-to-the-paper lines)."""
    # Phantom first, then the real teeth; three materials before enamel only; coarse to fine.
    records = sorted(records, key=lambda r: (r.source != "phantom", r.source, r.kind == "enamel", -r.spacing))
    tables = [table_counts(records)]
    summary = closest(records)
    tables += [table_quality(records), table_points(records)]
    if mesh3 is not None:
        t, _ = table_mesh3(records, mesh3, mesh3_name)
        if t is not None:
            tables.append(t)
        else:
            print("tooth_table.py: no three-material phantom record to set beside Mesh_3", file=sys.stderr)
    return tables, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("stats", nargs="+", help="molar mesh --stats JSON files")
    parser.add_argument("--mesh3", help="molar-mesh3-phantom --json file")
    parser.add_argument("-o", "--out", required=True, help="output directory")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    records = [Record(p) for p in args.stats]
    tables, summary = tooth_tables(records, load(args.mesh3) if args.mesh3 else None,
                                   os.path.basename(args.mesh3) if args.mesh3 else None)
    inputs = ", ".join(os.path.basename(p) for p in args.stats + ([args.mesh3] if args.mesh3 else []))
    md = [f"# Table 2: the tooth mesh\n", f"Generated by papers/tooth_table.py from {inputs}.\n"]
    md.append(tables[0].markdown())
    md.append("Closest to the paper's counts:\n\n" + "\n".join(summary) + "\n")
    md += [t.markdown() for t in tables[1:]]
    tx = [f"% Generated by papers/tooth_table.py from {tex(inputs)}; needs \\usepackage{{booktabs,graphicx}}.\n",
          tables[0].latex()]
    tx.append("\\begin{itemize}\n" + "\n".join("\\item " + tex(s[2:]) for s in summary) + "\n\\end{itemize}\n")
    tx += [t.latex() for t in tables[1:]]
    for name, parts in (("table2.md", md), ("table2.tex", tx)):
        path = os.path.join(args.out, name)
        write_atomically(path, "\n".join(parts))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
