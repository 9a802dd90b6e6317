"""What the benchmark report scripts share (python/report_cartpole.py, python/report_biped.py):
one-line errors, reading and checking report.json, numbers from CSV and JSON, and the report as a
list of blocks rendered once as Markdown and once as HTML, so that the two cannot drift:

    ("h", level, text) ("p", text) ("code", text) ("list", [text]) ("table", header, rows)
    ("fig", file, caption)   a file of DIR/figures
    ("link", file, text)     a file of DIR (e.g. an HTML animation)

Standard library only (the scripts import numpy and matplotlib themselves).
"""
import html
import json
import math
import os
import re
import sys


def fail(prog, message):
    sys.stderr.write(f"{prog}: {message}\n")
    sys.exit(1)


def warn(prog, message):
    sys.stderr.write(f"{prog}: warning: {message}\n")


def load_report(prog, out, benchmark, check):
    """DIR/report.json, stopped with one line if it is missing, not JSON, or fails check_cases() or
    the benchmark's own check(report) (each returns the first problem, or None)."""
    path = os.path.join(out, "report.json")
    if not os.path.isfile(path):
        fail(prog, f"{path} is missing (run `dyadic report {benchmark} --out {out}` first)")
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        fail(prog, f"{path} is not valid JSON: {e}")
    problem = check_cases(report) or check(report)
    if problem:
        fail(prog, f"{path} is malformed: {problem}")
    return report


def check_cases(report):
    """The first violation of what both reports need — an object with a non-empty list "cases" of
    objects with a string "name" (usable in a file name, unique) and "dir" — or None."""
    if not isinstance(report, dict):
        return "top level is not an object"
    if not isinstance(report.get("cases"), list) or not report["cases"]:
        return '"cases" is missing or not a non-empty list'
    names = set()
    for i, case in enumerate(report["cases"]):
        if not isinstance(case, dict):
            return f"cases[{i}] is not an object"
        for key in ("name", "dir"):
            if not isinstance(case.get(key), str) or not case[key]:
                return f'cases[{i}] has no string "{key}"'
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", case["name"]):
            return f'cases[{i}] name "{case["name"]}" is not usable in a file name'
        if case["name"] in names:
            return f'case name "{case["name"]}" appears twice'
        names.add(case["name"])
    return None


def write_report(out, title, blocks):
    """DIR/report.md and DIR/report.html from the same blocks."""
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(to_markdown(title, blocks))
    with open(os.path.join(out, "report.html"), "w") as f:
        f.write(to_html(title, blocks))


def case_title(case):
    return case.get("title") or case["name"]


def yes_no(value):
    return {True: "yes", False: "no"}.get(value, "—")


def number(value):
    """value as float, NaN for blanks and words like 'nan' that float() also takes."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def fmt(value, digits=2):
    if isinstance(value, bool) or value is None:
        return "—"
    if isinstance(value, (int, float)):
        return f"{value:.{digits}f}" if isinstance(value, float) else str(value)
    return str(value)


def md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def to_markdown(title, blocks):
    out = [f"# {title}", ""]
    for block in blocks:
        kind = block[0]
        if kind == "h":
            out += ["#" * block[1] + " " + block[2], ""]
        elif kind == "p":
            out += [block[1], ""]
        elif kind == "code":
            out += ["```", block[1], "```", ""]
        elif kind == "list":
            out += [f"* {md_cell(item)}" for item in block[1]] + [""]
        elif kind == "table":
            out.append("| " + " | ".join(md_cell(h) for h in block[1]) + " |")
            out.append("|" + "---|" * len(block[1]))
            out += ["| " + " | ".join(md_cell(c) for c in row) + " |" for row in block[2]]
            out.append("")
        elif kind == "fig":
            out += [f"![{md_cell(block[2])}](figures/{block[1]})", "", f"*{block[2]}*", ""]
        elif kind == "link":
            out += [f"[{md_cell(block[2])}]({block[1]})", ""]
    return "\n".join(out)


CSS = """body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.6em; vertical-align: top; }
th { background: #eee; }
tr:nth-child(even) td { background: #f8f8f8; }
pre { background: #f4f4f4; padding: 0.6em; overflow-x: auto; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-style: italic; margin-top: 0.3em; }"""


def to_html(title, blocks):
    e = html.escape
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           f"<title>{e(title)}</title>", f"<style>\n{CSS}\n</style>", "</head>", "<body>", f"<h1>{e(title)}</h1>"]
    for block in blocks:
        kind = block[0]
        if kind == "h":
            out.append(f"<h{block[1]}>{e(block[2])}</h{block[1]}>")
        elif kind == "p":
            out.append(f"<p>{e(block[1])}</p>")
        elif kind == "code":
            out.append(f"<pre><code>{e(block[1])}</code></pre>")
        elif kind == "list":
            out.append("<ul>" + "".join(f"<li>{e(item)}</li>" for item in block[1]) + "</ul>")
        elif kind == "table":
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{e(h)}</th>" for h in block[1]) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in row) + "</tr>" for row in block[2]]
            out.append("</table>")
        elif kind == "fig":
            out.append(f'<figure><img src="figures/{e(block[1])}" alt="{e(block[2])}">'
                       f"<figcaption>{e(block[2])}</figcaption></figure>")
        elif kind == "link":
            out.append(f'<p><a href="{e(block[1])}">{e(block[2])}</a></p>')
    out += ["</body>", "</html>", ""]
    return "\n".join(out)
