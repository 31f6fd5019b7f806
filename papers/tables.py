"""Tables for papers/: one Table type written as Markdown and as LaTeX (booktabs), and the number
formats every table shares. Used by tooth_table.py and papers.py."""
import os
import re


class Table:
    def __init__(self, caption, header, rows, align=None, notes=()):
        self.caption, self.header, self.rows, self.notes = caption, header, rows, list(notes)
        self.align = align or ("l" + "r" * (len(header) - 1))

    def markdown(self):
        sep = ["---:" if a == "r" else "---" for a in self.align]
        lines = [f"**{self.caption}**", "", "| " + " | ".join(self.header) + " |", "|" + "|".join(sep) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in self.rows]
        for n in self.notes:
            lines += ["", n]
        return "\n".join(lines) + "\n"

    def latex(self):
        # Wide tables are scaled to the text width (graphicx's \resizebox).
        out = ["\\begin{table}[htbp]", "\\centering", f"\\caption{{{tex(self.caption)}}}", "\\small",
               "\\resizebox{\\textwidth}{!}{%" if len(self.header) > 6 else "{%",
               f"\\begin{{tabular}}{{{self.align}}}", "\\toprule",
               " & ".join(tex(h) for h in self.header) + " \\\\", "\\midrule"]
        out += [" & ".join(tex(c) for c in r) + " \\\\" for r in self.rows]
        out += ["\\bottomrule", "\\end{tabular}}"]
        if self.notes:
            out += ["", "\\par\\smallskip\\footnotesize"] + [tex(n) + "\\par" for n in self.notes]
        out += ["\\end{table}"]
        return "\n".join(out) + "\n"


def tex(s):
    s = str(s)
    for a, b in (("\\", "\\textbackslash{}"), ("&", "\\&"), ("%", "\\%"), ("_", "\\_"), ("#", "\\#"),
                 ("**", ""), ("`", ""), ("°", "$^\\circ$"), ("<", "$<$"), (">", "$>$"), ("×", "$\\times$"),
                 ("≈", "$\\approx$"), ("–", "--"), ("—", "---"), ("Δ", "$\\Delta$"), ("³", "$^3$"),
                 ("−", "$-$")):
        s = s.replace(a, b)
    return re.sub(r"(?<=\d) (?=\d{3}\b)", r"\\,", s)  # 12 345 -> 12\,345


def num(x, digits=0):
    if x is None:
        return "–"
    if isinstance(x, str):
        return x
    if digits == 0:
        return f"{int(round(x)):,}".replace(",", " ")
    return f"{x:.{digits}f}"


def pct(a, b):
    return "–" if not b else f"{100.0 * (a - b) / b:+.1f} %"



def write_atomically(path, text):
    """Writes through a temporary name and renames: a failed run leaves no partial file."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
