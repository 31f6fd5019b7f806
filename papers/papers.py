#!/usr/bin/python3
"""Every table and figure of the paper, regenerated from records alone (this script never runs molar).

    scripts/papers RECORDS... [-o DIR] [--no-pdf] [--no-latex]

RECORDS are JSON Lines files (one object per line) or JSON files (one object, or an array of them),
and tooth meshes (.vtu). Each object is recognised by its keys:

- a run record (experiments/records.md: `schema`, `input`, `options`, `outcome`; what `molar delaunay
  --stats` writes and what `molar experiment run` appends), with the optional `tool` ("molar",
  "cgal", "tetgen", "qdelaunay"; absent: molar) and `cell` (`family`, `size`, `seed`, `predicates`,
  `strategy`, ...); without `cell` the family, size and seed come from `input` (FAMILY:N:seed=S) and
  the backend and strategy from `options`;
- a failure-map record (`kind` "failure-map": `molar predicates failure-map --record`);
- a `molar bench delaunay --json` row (`molar`, `cgal`, `time_ratio`): molar and CGAL on one family;
- a `molar mesh --stats` record (`materials`, `quality`, `options`, `points`, `repair`), a
  `molar-mesh3-phantom --json` document (`mesher`, `volumes`, `quality`) and a slice file
  (`format`, `slices`) for the tooth.

Writes into DIR (default build/papers): tables/*.md and *.tex (booktabs), figures/*.png and *.pdf,
papers.md (every table and figure), papers.tex and, when pdflatex is installed, papers.pdf. Every
caption names its records, their commit (and whether the tree was dirty) and machine. Exit codes:
0 done, 1 pdflatex failed, 2 bad input (the message names the file and line).
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
from collections import Counter, OrderedDict, defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree from the imports below
sys.path.insert(0, HERE)
from tables import Table, num, tex, write_atomically  # noqa: E402

OUTCOMES = ["valid-delaunay", "valid-not-delaunay", "invalid", "failed", "unchecked", "crashed", "timeout",
            "out-of-memory"]
BACKENDS = ["floating", "adaptive", "exact", "cgal"]
STRATEGIES = ["none", "symbolic", "reject", "perturb", "steiner"]
TOOLS = OrderedDict([("molar", "molar"), ("cgal", "CGAL"), ("tetgen", "TetGen"), ("qdelaunay", "Qhull")])
VARIED = ["hull", "locate", "order"]  # run options that split a cure-comparison row when they vary
Z95 = 1.959963984540054  # the 97.5 % quantile of the standard normal


def fail(msg):
    print(f"papers: {msg}", file=sys.stderr)
    sys.exit(2)


# ---- reading records ---------------------------------------------------------------------------

class Source:
    """Where an object was read: file and line (1-based; 0 for a whole JSON file)."""

    def __init__(self, path, line):
        self.path, self.line = path, line
        self.name = os.path.basename(path)

    def __str__(self):
        return f"{self.path}:{self.line}" if self.line else self.path


class Records:
    def __init__(self):
        self.runs, self.maps, self.tooth, self.mesh3, self.slices, self.meshes = [], [], [], [], [], []
        self.files = []


RECIPE = re.compile(r"^([a-z][a-z0-9-]*):(\d+):seed=(\d+)$")


def run_cell(d, src):
    """The cell of a run record: the contract's `cell`, or what `input` and `options` say."""
    opts = d.get("options", {}) or {}
    cell = dict(d.get("cell") or {})
    m = RECIPE.match(str(d.get("input", "")))
    if "family" not in cell:
        if m:
            cell["family"] = "uniform" if m.group(1) == "random" else m.group(1)
        else:
            cell["family"] = os.path.basename(str(d.get("input", "?"))) or "?"
    if "size" not in cell:
        cell["size"] = int(m.group(2)) if m else d.get("points")
    if "seed" not in cell:
        cell["seed"] = int(m.group(3)) if m else opts.get("seed")
    for k in ["predicates", "strategy"] + VARIED:
        cell.setdefault(k, opts.get(k))
    for k in ("size", "seed"):
        if cell[k] is not None:
            try:
                cell[k] = int(cell[k])
            except (TypeError, ValueError):
                fail(f"{src}: cell {k} {cell[k]!r} is not an integer")
    return cell


class Run:
    """One run record (molar or a peer)."""

    def __init__(self, d, src):
        self.d, self.src = d, src
        self.tool = d.get("tool", "molar")
        if self.tool not in TOOLS:
            fail(f"{src}: unknown tool {self.tool!r} (one of {', '.join(TOOLS)})")
        if "outcome" not in d:
            fail(f"{src}: a run record without \"outcome\"")
        self.cell = run_cell(d, src)
        self.outcome = d["outcome"]
        self.provenance = d.get("provenance") or {}
        self.points = d.get("points") or self.cell.get("size")
        self.build = (d.get("seconds") or {}).get("build")
        self.rss = d.get("peak_rss_bytes")
        self.bytes_per_point = d.get("bytes_per_point")  # bench rows: the peak above the base

    def config(self):
        return self.cell.get("predicates"), self.cell.get("strategy")


def bench_runs(d, src):
    """A molar bench delaunay --json row: one molar and one CGAL run (medians of its repetitions)."""
    out = []
    for tool in ("molar", "cgal"):
        side = d[tool]
        r = {"tool": tool, "outcome": "unchecked", "points": d["points"], "tetrahedra": side.get("tetrahedra"),
             "seconds": {"build": side["median_seconds"]}, "peak_rss_bytes": side.get("peak_rss_bytes"),
             "provenance": d.get("provenance") or {},
             "cell": {"family": d["family"], "size": d["points"], "seed": None,
                      "predicates": "adaptive" if tool == "molar" else None,
                      "strategy": "symbolic" if tool == "molar" else None, "bench": True}}
        run = Run(r, src)
        run.bytes_per_point = side.get("bytes_per_point")
        base = side.get("base_rss_bytes")
        if base is not None and side.get("peak_rss_bytes") and d["points"]:
            run.bytes_per_point = (side["peak_rss_bytes"] - base) / d["points"]
        out.append(run)
    return out


def classify(d, src, recs):
    if not isinstance(d, dict):
        fail(f"{src}: not a JSON object")
    keys = d.keys()
    if d.get("kind") == "failure-map":
        for k in ("predicate", "backend", "size", "signs", "exact_signs"):
            if k not in d:
                fail(f"{src}: failure-map record without \"{k}\"")
        recs.maps.append((d, src))
    elif {"molar", "cgal", "time_ratio"} <= keys:
        recs.runs += bench_runs(d, src)
    elif {"materials", "quality", "options", "points", "repair"} <= keys:
        recs.tooth.append((d, src))
    elif {"mesher", "volumes", "quality"} <= keys:
        recs.mesh3.append((d, src))
    elif {"format", "slices"} <= keys:
        recs.slices.append((d, src))
    elif "outcome" in keys and ("options" in keys or "tool" in keys):
        recs.runs.append(Run(d, src))
    else:
        fail(f"{src}: not a record papers knows (keys: {', '.join(sorted(keys)[:8])}...)")


def read(paths):
    recs = Records()
    for path in paths:
        if not os.path.isfile(path):
            fail(f"{path}: no such file")
        recs.files.append(path)
        if path.endswith(".vtu"):
            recs.meshes.append(path)
            continue
        with open(path) as f:
            text = f.read()
        try:  # one JSON document (an object or an array of them) ...
            doc = json.loads(text)
            for d in doc if isinstance(doc, list) else [doc]:
                classify(d, Source(path, 0), recs)
            continue
        except json.JSONDecodeError:
            pass
        for n, line in enumerate(text.splitlines(), 1):  # ... or JSON Lines
            if not line.strip():
                continue
            try:
                d = json.loads(line)
            except json.JSONDecodeError as e:
                fail(f"{path}:{n}: {e.msg} (column {e.colno})")
            classify(d, Source(path, n), recs)
    return recs


# ---- statistics ----------------------------------------------------------------------------------

def wilson(k, n, z=Z95):
    """Wilson's score interval for k successes in n trials (Wilson 1927): (low, high)."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z / den * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def fmt_count(x):
    """A median count: whole numbers as such, halves with one decimal."""
    if x is None:
        return "–"
    return num(x) if float(x).is_integer() else f"{x:.1f}"


def fmt_seconds(x):
    return "–" if x is None else f"{x:#.3g}"


def fmt_share(k, n):
    lo, hi = wilson(k, n)
    return f"{100 * k / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def order_key(value, vocabulary):
    return (vocabulary.index(value) if value in vocabulary else len(vocabulary), str(value))


# ---- captions ------------------------------------------------------------------------------------

def provenance_text(provs, files):
    """Records, commit(s) and machine(s) of a table or figure, for its caption."""
    commits = Counter()
    machines = Counter()
    dirty = False
    for p in provs:
        c = (p.get("commit") or "not recorded")[:12]
        if p.get("dirty"):
            c += " (dirty tree: uncommitted changes)"
            dirty = True
        commits[c] += 1
        m = ", ".join(x for x in (p.get("cpu"), p.get("host")) if x) or "not recorded"
        machines[m] += 1
    dates = sorted(p.get("date") for p in provs if p.get("date"))
    names = sorted({os.path.basename(f) for f in files})
    text = f"Records: {', '.join(names)} ({len(provs)} records"
    if dates:
        text += f", {dates[0]}" + (f" to {dates[-1]}" if dates[-1] != dates[0] else "")
    text += "). Commit " + "; ".join(c if len(commits) == 1 else f"{c} ({n})" for c, n in commits.items())
    text += ". Machine " + "; ".join(m if len(machines) == 1 else f"{m} ({n})" for m, n in machines.items()) + "."
    if dirty:
        text += " DIRTY: some records were built from a tree with uncommitted changes."
    return text


def caption(title, items):
    """items: (provenance, file) pairs."""
    return f"{title}. {provenance_text([p for p, _ in items], [f for _, f in items])}"


def run_items(runs):
    return [(r.provenance, r.src.path) for r in runs]


# ---- the cure comparison -------------------------------------------------------------------------

def cure_tables(runs):
    molar = [r for r in runs if r.tool == "molar" and not r.cell.get("bench")]
    by_family = defaultdict(list)
    for r in molar:
        by_family[r.cell["family"]].append(r)
    tables = []
    for family in sorted(by_family):
        rs = by_family[family]
        varied = [k for k in VARIED if len({r.cell.get(k) for r in rs}) > 1]
        outcomes = [o for o in OUTCOMES if any(r.outcome == o for r in rs)]
        outcomes += sorted({r.outcome for r in rs} - set(outcomes))
        groups = defaultdict(list)
        for r in rs:
            groups[(r.cell["predicates"], r.cell["strategy"]) + tuple(r.cell.get(k) for k in varied)].append(r)
        rows = []
        for key in sorted(groups, key=lambda k: (order_key(k[0], BACKENDS), order_key(k[1], STRATEGIES))
                          + tuple(str(x) for x in k[2:])):
            g = groups[key]
            n = len(g)
            checks = [r.d.get("check") for r in g if r.d.get("check")]
            row = [str(key[0]), str(key[1])] + [str(x) for x in key[2:]] + [str(n)]
            row += [fmt_share(sum(r.outcome == o for r in g), n) for o in outcomes]
            row += [fmt_count(median([c.get(k) for c in checks])) for k in ("flat", "inverted",
                                                                            "non_delaunay_faces")]
            row += [fmt_count(median([r.d.get("steiner_points") for r in g])), fmt_seconds(median([r.build for r in g]))]
            rows.append(row)
        sizes = sorted({r.cell["size"] for r in rs if r.cell["size"] is not None})
        seeds = sorted({r.cell["seed"] for r in rs if r.cell["seed"] is not None})
        size_text = ", ".join(num(s) for s in sizes)
        title = (f"Cure comparison on the family {family}: outcome shares with 95 % Wilson intervals over "
                 f"{len(seeds)} seed{'s' if len(seeds) != 1 else ''} and sizes {size_text} points; medians of "
                 "the exact checker's flat, inverted and non-Delaunay counts (over the runs it checked), "
                 "Steiner points, build time (ordering + insertion, all runs)")
        header = ["backend", "strategy"] + varied + ["runs"] + outcomes + ["flat", "inverted", "non-Delaunay",
                                                                          "Steiner", "build (s)"]
        t = Table(caption(title, run_items(rs)), header, rows, align="ll" + "l" * len(varied) + "r" * (
            len(header) - 2 - len(varied)))
        t.name = f"cure_{slug(family)}"
        t.family = family
        tables.append(t)
    return tables


def slug(s):
    return re.sub(r"[^A-Za-z0-9]+", "_", str(s)).strip("_") or "x"


def cure_figure(runs, out, pdf, plt):
    """Share of valid Delaunay runs per backend × strategy, one panel per family."""
    molar = [r for r in runs if r.tool == "molar" and not r.cell.get("bench")]
    families = sorted({r.cell["family"] for r in molar})
    if not families:
        return None
    backends = sorted({r.cell["predicates"] for r in molar}, key=lambda b: order_key(b, BACKENDS))
    strategies = sorted({r.cell["strategy"] for r in molar}, key=lambda s: order_key(s, STRATEGIES))
    cols = min(3, len(families))
    rows = math.ceil(len(families) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(max(7.0, 4.2 * cols), 3.2 * rows + 0.8), squeeze=False)
    width = 0.8 / max(1, len(strategies))
    for ax, family in zip(axes.flat, families):
        for si, s in enumerate(strategies):
            xs, ys, lo, hi = [], [], [], []
            for bi, b in enumerate(backends):
                g = [r for r in molar if r.cell["family"] == family and r.cell["predicates"] == b
                     and r.cell["strategy"] == s]
                if not g:
                    continue
                k = sum(r.outcome == "valid-delaunay" for r in g)
                w = wilson(k, len(g))
                xs.append(bi + (si - (len(strategies) - 1) / 2) * width)
                ys.append(k / len(g))
                lo.append(k / len(g) - w[0])
                hi.append(w[1] - k / len(g))
            ax.bar(xs, ys, width, yerr=[lo, hi], capsize=2, label=s)
        ax.set_xticks(range(len(backends)), backends)
        ax.set_ylim(0, 1.05)
        ax.set_title(family)
        ax.set_ylabel("share valid Delaunay")
    for ax in list(axes.flat)[len(families):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7, title="strategy", title_fontsize=7)
    fig.suptitle("Valid Delaunay runs per backend and strategy\n(95 % Wilson intervals)", fontsize=10)
    fig.tight_layout()
    return save(fig, out, "cure_valid_share", pdf, plt,
                caption("Share of runs whose mesh the exact checker found valid and Delaunay, per family, "
                        "backend and strategy, with 95 % Wilson intervals", run_items(molar)))


# ---- predicate stages ----------------------------------------------------------------------------

PREDICATES = ["orient2d", "orient3d", "incircle", "lifted_incircle", "insphere"]


def stage_tables(runs):
    molar = [r for r in runs if r.tool == "molar" and isinstance(r.d.get("predicates"), dict)
             and r.d["predicates"].get("enabled", True)]
    tables = []
    for backend in sorted({r.cell["predicates"] for r in molar}, key=lambda b: order_key(b, BACKENDS)):
        rs = [r for r in molar if r.cell["predicates"] == backend]
        sums = defaultdict(Counter)  # (family, predicate) -> stage -> calls
        calls = Counter()
        stage_order = []
        for r in rs:
            for p in PREDICATES:
                st = r.d["predicates"].get(p)
                if not isinstance(st, dict):
                    continue
                calls[(r.cell["family"], p)] += st.get("calls", 0)
                for s, c in (st.get("stages") or {}).items():
                    if s not in stage_order:
                        stage_order.append(s)
                    sums[(r.cell["family"], p)][s] += c
        used = [s for s in stage_order if any(sums[k][s] for k in sums)]
        rows = []
        for (family, p) in sorted(calls, key=lambda k: (k[0], PREDICATES.index(k[1]))):
            n = calls[(family, p)]
            if not n:
                continue
            rows.append([family, p, num(n)] + [pct_share(sums[(family, p)][s], n) for s in used])
        if not rows:
            continue
        t = Table(caption(f"Predicate stages of the backend {backend}: share of calls answered at each stage, "
                          "summed over every run of a family (all strategies and sizes)", run_items(rs)),
                  ["family", "predicate", "calls"] + used, rows, align="llr" + "r" * len(used))
        t.name = f"stages_{slug(backend)}"
        tables.append(t)
    return tables


def pct_share(k, n):
    if not k:
        return "0"
    x = 100 * k / n
    return f"{x:.3g} %" if x >= 0.01 else f"{x:.1e} %"


# ---- molar against CGAL, TetGen and Qhull ----------------------------------------------------------

def scaling_runs(runs):
    """Per tool, the runs that enter the scaling comparison: molar's reference configuration
    (adaptive/symbolic, else its most frequent one) and every peer run with a time."""
    molar = [r for r in runs if r.tool == "molar" and r.build is not None]
    configs = Counter(r.config() for r in molar)
    ref = ("adaptive", "symbolic") if ("adaptive", "symbolic") in configs else (
        configs.most_common(1)[0][0] if configs else None)
    chosen = [r for r in molar if r.config() == ref and r.outcome not in ("crashed", "timeout", "out-of-memory")]
    chosen += [r for r in runs if r.tool != "molar" and r.build is not None
               and r.outcome not in ("crashed", "timeout", "out-of-memory", "failed")]
    return chosen, ref


def bpp(r):
    if r.bytes_per_point is not None:
        return r.bytes_per_point
    return r.rss / r.points if r.rss and r.points else None


def scaling_groups(chosen):
    g = defaultdict(list)  # (family, tool, points) -> runs
    for r in chosen:
        g[(r.cell["family"], r.tool, r.points)].append(r)
    return g


def missing_tools(chosen):
    present = {r.tool for r in chosen}
    return [TOOLS[t] for t in TOOLS if t not in present]


def scaling_table(runs):
    chosen, ref = scaling_runs(runs)
    if not chosen:
        return None
    g = scaling_groups(chosen)
    tools = [t for t in TOOLS if any(k[1] == t for k in g)]
    rows = []
    for family, points in sorted({(k[0], k[2]) for k in g}, key=lambda k: (k[0], k[1])):
        row = [family, num(points)]
        t_cgal = median([r.build for r in g.get((family, "cgal", points), [])])
        for t in tools:
            rs = g.get((family, t, points), [])
            tm = median([r.build for r in rs])
            row += [fmt_seconds(tm), fmt_count(round(median([bpp(r) for r in rs]))) if rs and median(
                [bpp(r) for r in rs]) is not None else "–"]
        row.append(f"{median([r.build for r in g[(family, 'molar', points)]]) / t_cgal:.2f}"
                   if t_cgal and (family, "molar", points) in g else "–")
        rows.append(row)
    header = ["family", "points"]
    for t in tools:
        header += [f"{TOOLS[t]} (s)", f"{TOOLS[t]} B/pt"]
    header.append("molar / CGAL")
    miss = missing_tools(chosen)
    title = (f"molar ({ref[0]}/{ref[1]}) against {', '.join(TOOLS[t] for t in tools if t != 'molar') or 'no peer'}: "
             "median build time and peak memory per point (the peak above the process's base for molar bench "
             "rows, the whole process's peak for run records)"
             + (f"; no records of {', '.join(miss)}" if miss else ""))
    t = Table(caption(title, run_items(chosen)), header, rows)
    t.name = "scaling"
    return t


COLOURS = {"molar": "#1f77b4", "cgal": "#d62728", "tetgen": "#2ca02c", "qdelaunay": "#9467bd"}
FAMILY_STYLE = [("o", "-"), ("s", "--"), ("^", ":"), ("D", "-."), ("v", (0, (5, 1))), ("P", (0, (1, 3)))]


def scaling_figure(runs, out, pdf, plt):
    chosen, ref = scaling_runs(runs)
    if not chosen:
        return None
    g = scaling_groups(chosen)
    families = sorted({k[0] for k in g})
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(10, 4.2))
    for fi, family in enumerate(families):
        marker, line = FAMILY_STYLE[fi % len(FAMILY_STYLE)]
        for t in TOOLS:
            pts = sorted(k[2] for k in g if k[0] == family and k[1] == t)
            if not pts:
                continue
            label = f"{TOOLS[t]}, {family}"
            ts = [median([r.build for r in g[(family, t, p)]]) for p in pts]
            style = dict(marker=marker, linestyle=line, color=COLOURS[t], label=label)
            ax_t.plot(pts, ts, **style)
            bs = [median([bpp(r) for r in g[(family, t, p)]]) for p in pts]
            ax_m.plot([p for p, b in zip(pts, bs) if b], [b for b in bs if b], **style)
    ax_t.set_xscale("log")
    ax_t.set_yscale("log")
    ax_t.set_xlabel("points")
    ax_t.set_ylabel("median build time (s)")
    ax_t.grid(True, which="both", alpha=0.3)
    ax_m.set_xscale("log")
    ax_m.set_yscale("log")
    ax_m.set_xlabel("points")
    ax_m.set_ylabel("peak memory per point (bytes)")
    ax_m.grid(True, which="both", alpha=0.3)
    # Two small legends, outside the axes: colour = tool, marker and line = family (one entry
    # per tool × family overflowed the axes with seven families).
    from matplotlib.lines import Line2D
    present = [t for t in TOOLS if any(k[1] == t for k in g)]
    tool_handles = [Line2D([], [], color=COLOURS[t], marker="o", linestyle="-", label=TOOLS[t]) for t in present]
    family_handles = [Line2D([], [], color="grey", marker=FAMILY_STYLE[fi % len(FAMILY_STYLE)][0],
                             linestyle=FAMILY_STYLE[fi % len(FAMILY_STYLE)][1], label=f)
                      for fi, f in enumerate(families)]
    fig.legend(handles=tool_handles, title="tool", fontsize=7, title_fontsize=7, loc="upper left",
               bbox_to_anchor=(1.0, 0.9))
    fig.legend(handles=family_handles, title="family", fontsize=7, title_fontsize=7, loc="upper left",
               bbox_to_anchor=(1.0, 0.55))
    miss = missing_tools(chosen)
    fig.suptitle("Time and memory against points" + (f" (no records of {', '.join(miss)})" if miss else ""))
    fig.tight_layout()
    return save(fig, out, "scaling", pdf, plt,
                caption(f"Build time (log-log) and peak resident memory per point against points (colour: "
                        f"tool, marker: family; molar {ref[0]}/{ref[1]}; memory: the peak above the process's "
                        "base for molar bench rows, the whole process's peak for run records)" + (f"; missing: {', '.join(miss)} (no records)" if miss else ""),
                        run_items(chosen)))


# ---- failure maps --------------------------------------------------------------------------------

def map_array(rows, np):
    return np.array([[{"-": -1, "0": 0, "+": 1}[c] for c in row] for row in rows], dtype=np.int8)


def failure_map_table(maps):
    if not maps:
        return None
    rows = []
    for d, _ in sorted(maps, key=lambda m: (m[0]["predicate"], order_key(m[0]["backend"], BACKENDS), m[0]["size"])):
        cells = d["size"] ** 2
        wrong = sum(a != b for r, e in zip(d["signs"], d["exact_signs"]) for a, b in zip(r, e))
        rows.append([d["predicate"], d["backend"], f"{d['size']} × {d['size']}", num(wrong),
                     f"{100 * wrong / cells:.2f} %"])
    t = Table(caption("Failure maps (Kettner et al. 2008): cells whose sign differs from the exact sign",
                      [(d.get("provenance") or {}, s.path) for d, s in maps]),
              ["predicate", "backend", "grid", "wrong signs", "share"], rows, align="llrrr")
    t.name = "failure_maps"
    return t


def failure_map_figures(maps, out, pdf, plt, np):
    from matplotlib.colors import ListedColormap
    written = []
    for predicate in sorted({d["predicate"] for d, _ in maps}):
        ms = sorted([m for m in maps if m[0]["predicate"] == predicate],
                    key=lambda m: (order_key(m[0]["backend"], BACKENDS), m[0]["size"]))
        fig, axes = plt.subplots(1, len(ms), figsize=(max(7.0, 3.3 * len(ms)), 3.9), squeeze=False)
        for ax, (d, _) in zip(axes.flat, ms):
            s, e = map_array(d["signs"], np), map_array(d["exact_signs"], np)
            # Signs in grey levels (negative black, zero grey, positive white); a wrong sign in the red
            # of the same lightness (dark red -, red 0, pink +), so the computed pattern stays visible.
            img = (s + 1).astype(int)
            img[s != e] += 3
            ax.imshow(img, origin="lower", interpolation="nearest", vmin=0, vmax=5,
                      cmap=ListedColormap(["black", "0.55", "white", "#7f0000", "#d62728", "#f7a8a8"]))
            wrong = int((s != e).sum())
            ax.set_title(f"{d['backend']}: {wrong} wrong", fontsize=9)
            ax.set_xlabel("i")
            ax.set_ylabel("j")
        fig.suptitle(f"{predicate} on adjacent doubles (u = {ms[0][0].get('u', '2^-53')}): black -, grey 0, "
                     "white +\nwrong signs in red (dark -, mid 0, light +)", fontsize=9)
        fig.tight_layout()
        written.append(save(fig, out, f"failure_map_{predicate}", pdf, plt,
                            caption(f"Failure maps of {predicate} per backend: the sign at p = (0.5 + i u, 0.5 + "
                                    "j u, ...), cells where it differs from the exact sign in red",
                                    [(d.get("provenance") or {}, s.path) for d, s in ms])))
    return written


# ---- the tooth -----------------------------------------------------------------------------------

def tooth_part(recs, out, pdf):
    """Table 2 and its companions (tooth_table.py) and the mesh pictures (tooth_figures.py)."""
    tables, figures, summary = [], [], []
    items = [(d.get("provenance") or {}, s.path) for d, s in recs.tooth]
    if recs.tooth:
        import tooth_table
        records = [tooth_table.Record(s.path if not s.line else f"{s.name}:{s.line}", d) for d, s in recs.tooth]
        m3 = recs.mesh3[0] if recs.mesh3 else None
        ts, summary = tooth_table.tooth_tables(records, m3[0] if m3 else None, m3[1].name if m3 else None)
        names = ["tooth_table2", "tooth_quality", "tooth_points", "tooth_mesh3"]
        for t, name in zip(ts, names):
            t.caption = caption(t.caption, items + ([(m3[0].get("provenance") or {}, m3[1].path)]
                                                    if m3 and name == "tooth_mesh3" else []))
            t.name = name
            tables.append(t)
    if recs.meshes:
        import tooth_figures
        three = enamel = None
        for path in recs.meshes:
            if tooth_figures.Mesh(path).solid:
                enamel = enamel or path
            else:
                three = three or path
        main_mesh = three or enamel
        slices = None
        if recs.slices:
            slices_path = recs.slices[0][1].path
            slices = slices_path
        written = tooth_figures.draw(main_mesh, enamel if three else None, slices,
                                     os.path.join(out, "figures", "tooth"), pdf)
        meshes = ", ".join(os.path.basename(p) for p in (main_mesh, enamel if three else None) if p)
        for w in written:
            if w.endswith(".png"):
                what = os.path.splitext(os.path.basename(w))[0].replace("_", " ")
                figures.append((w, caption(f"The tooth mesh: {what}, drawn from {meshes}"
                                           + (f" and {os.path.basename(slices)}" if slices else ""),
                                           items or [({}, p) for p in recs.meshes])))
    return tables, figures, summary


# ---- output --------------------------------------------------------------------------------------

def save(fig, out, stem, pdf, plt, cap):
    path = os.path.join(out, "figures", stem + ".png")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    if pdf:
        fig.savefig(os.path.join(out, "figures", stem + ".pdf"), bbox_inches="tight")
    plt.close(fig)
    return path, cap


LATEX_HEAD = r"""\documentclass[10pt]{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage[utf8]{inputenc}
\usepackage{graphicx}
\IfFileExists{booktabs.sty}{\usepackage{booktabs}}{%
  \newcommand{\toprule}{\hline}\newcommand{\midrule}{\hline}\newcommand{\bottomrule}{\hline}}
\IfFileExists{float.sty}{\usepackage{float}}{}
\begin{document}
\section*{molar: tables and figures from records}
"""


def figure_latex(png, cap, out):
    rel = os.path.relpath(os.path.splitext(png)[0] + (".pdf" if os.path.exists(os.path.splitext(png)[0] + ".pdf")
                                                      else ".png"), out)
    return ("\\begin{figure}[htbp]\n\\centering\n"
            f"\\includegraphics[width=\\textwidth,height=0.42\\textheight,keepaspectratio]{{{rel}}}\n"
            f"\\caption{{{tex(cap)}}}\n\\end{{figure}}\n")


def main():
    parser = argparse.ArgumentParser(prog="scripts/papers", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n\n", 2)[2])
    parser.add_argument("records", nargs="+", help="JSON Lines / JSON record files, tooth meshes (.vtu)")
    parser.add_argument("-o", "--out", default="build/papers", help="output directory (default build/papers)")
    parser.add_argument("--no-pdf", action="store_true", help="figures as PNG only, no papers.pdf")
    parser.add_argument("--no-latex", action="store_true", help="do not run pdflatex")
    args = parser.parse_args()
    recs = read(args.records)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    out = args.out
    for d in (out, os.path.join(out, "tables"), os.path.join(out, "figures")):
        os.makedirs(d, exist_ok=True)
    pdf = not args.no_pdf
    tables, figures, notes = [], [], []

    tables += cure_tables(recs.runs)
    f = cure_figure(recs.runs, out, pdf, plt)
    if f:
        figures.append(f)
    tables += stage_tables(recs.runs)
    t = scaling_table(recs.runs)
    if t:
        tables.append(t)
        figures.append(scaling_figure(recs.runs, out, pdf, plt))
        miss = missing_tools(scaling_runs(recs.runs)[0])
        if miss:
            notes.append(f"Scaling: no records of {', '.join(miss)}.")
    else:
        notes.append("Scaling: no run records with build times.")
    if recs.maps:
        tables.append(failure_map_table(recs.maps))
        figures += failure_map_figures(recs.maps, out, pdf, plt, np)
    else:
        notes.append("Failure maps: no failure-map records (molar predicates failure-map --record).")
    tooth_tables, tooth_figures, summary = tooth_part(recs, out, pdf)
    tables += tooth_tables
    figures += tooth_figures
    if not recs.tooth and not recs.meshes:
        notes.append("Tooth: no molar mesh --stats records or meshes.")

    written = []
    for t in tables:
        for ext, text in (("md", t.markdown()), ("tex", t.latex())):
            path = os.path.join(out, "tables", f"{t.name}.{ext}")
            write_atomically(path, text)
            written.append(path)

    md = ["# molar: tables and figures from records", "",
          f"Generated by scripts/papers from {', '.join(os.path.basename(p) for p in recs.files)}.", ""]
    md += [f"- {n}" for n in notes] + ([""] if notes else [])
    for t in tables:
        md += [t.markdown()]
        if t.name == "tooth_table2" and summary:
            md += ["Closest to the paper's counts:", ""] + summary + [""]
    for png, cap in figures:
        md += [f"![{os.path.basename(png)}]({os.path.relpath(png, out)})", "", f"*{cap}*", ""]
    write_atomically(os.path.join(out, "papers.md"), "\n".join(md) + "\n")

    tx = [LATEX_HEAD, f"Generated by scripts/papers from {tex(', '.join(os.path.basename(p) for p in recs.files))}."
          "\n"]
    tx += ["\\begin{itemize}\n" + "\n".join(f"\\item {tex(n)}" for n in notes) + "\n\\end{itemize}\n"] if notes else []
    for t in tables:
        tx.append(t.latex())
    for png, cap in figures:
        tx.append(figure_latex(png, cap, out))
    tx.append("\\end{document}\n")
    write_atomically(os.path.join(out, "papers.tex"), "\n".join(tx))
    print(f"papers: {len(tables)} tables in {out}/tables, {len(figures)} figures in {out}/figures, "
          f"{out}/papers.md, {out}/papers.tex")
    for n in notes:
        print(f"papers: {n}")

    if args.no_latex or not pdf:
        return 0
    pdflatex = shutil.which("pdflatex")
    if not pdflatex:
        print("papers: pdflatex not found (Debian's texlive-latex-base): papers.pdf skipped")
        return 0
    r = subprocess.run([pdflatex, "-interaction=nonstopmode", "-halt-on-error", "papers.tex"], cwd=out,
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(f"papers: pdflatex failed on {out}/papers.tex (see {out}/papers.log):\n" + r.stdout[-2000:],
              file=sys.stderr)
        return 1
    print(f"papers: {out}/papers.pdf")
    return 0


if __name__ == "__main__":
    sys.exit(main())
