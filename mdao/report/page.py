"""One static HTML page for a results folder (`mdao report DIR`; `mdao run` and `mdao compare` write it
too): what the folder holds, laid out for reading, with nothing to install and no script.

The page is built from the folder's own files, so it can be rebuilt at any time and never disagrees
with them:
- `report.json` (written by run and compare): the title and what produced the folder;
- `summary.json` and the case databases (`*.sql`): the study's table with units (mdao results), and an
  N2 page drawn from the recorded model when the folder has none;
- `*.md`: documents (the comparison report), rendered with Python-Markdown's tables;
- `*.png`: figures; `*.csv`: tables (the first MAX_ROWS rows, with a link to the whole file);
- `dsm*.txt`: the design structure matrix;
- every file, linked, with its size, and each subfolder (its own page where it has one).
All links are relative, so the folder can be moved or served as it is.
"""
from __future__ import annotations

import csv
import datetime
import html
import json
import re
from pathlib import Path

from ..io.jsonout import write_atomic

MAX_ROWS = 60
PAGE = "index.html"
STYLE = """
body { font-family: system-ui, sans-serif; margin: 0 auto; max-width: 1200px; padding: 0 1.5em 3em; color: #222; }
h1 { border-bottom: 2px solid #345; padding-bottom: .2em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
nav a { margin-right: 1em; }
table { border-collapse: collapse; margin: .8em 0; font-size: .85em; }
th, td { border: 1px solid #ccc; padding: .2em .5em; text-align: right; }
th { background: #eef2f6; }
td:first-child, th:first-child { text-align: left; }
pre { background: #f6f8fa; padding: .8em; overflow-x: auto; font-size: .8em; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .85em; color: #555; }
.meta { color: #555; font-size: .9em; }
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _link(path: Path, folder: Path, text: str | None = None) -> str:
    rel = path.relative_to(folder).as_posix()
    return f'<a href="{_e(rel)}">{_e(text or rel)}</a>'


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1024 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return str(n)


def _csv_table(path: Path, folder: Path) -> str:
    with path.open(newline="") as fh:
        rows = list(csv.reader(row for row in fh if not row.startswith("#")))
    if not rows:
        return f"<p>{_link(path, folder)}: empty</p>"
    head, body = rows[0], rows[1:]
    out = ["<table>", "<tr>" + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{_e(c)}</td>" for c in row) + "</tr>" for row in body[:MAX_ROWS]]
    out.append("</table>")
    more = f" (first {MAX_ROWS} of {len(body)} rows)" if len(body) > MAX_ROWS else ""
    return f"<p>{_link(path, folder)}{more}</p>" + "\n".join(out)


def _markdown(path: Path) -> tuple[str, str]:
    """(heading, HTML) of a Markdown document: its headings one level down, so that its own title is
    the page section's heading; the heading is that title's text (the file's name without one)."""
    import markdown

    body = markdown.markdown(path.read_text(), extensions=["tables"], output_format="html")
    body = re.sub(r"<(/?)h([1-5])\b", lambda m: f"<{m.group(1)}h{int(m.group(2)) + 1}", body)
    first = re.search(r"<h2[^>]*>(.*?)</h2>", body, re.S)
    heading = html.unescape(re.sub(r"<[^>]+>", "", first.group(1))) if first else path.stem.replace("_", " ")
    if first:
        body = body[:first.start()] + body[first.end():]
    return heading, body


def _study_section(folder: Path, databases: list[Path]) -> str:
    from ..studies.run import results_text, study_table, summarise

    try:
        summary = summarise(databases)
        return f"<pre>{_e(results_text(summary, study_table(databases)))}</pre>"
    except Exception as exc:  # a file named like a case database that is not one: say so, show the rest
        return f"<p>The case databases could not be read ({_e(', '.join(p.name for p in databases))}): {_e(exc)}</p>"


def _n2_from(database: Path, target: Path) -> Path | None:
    """The N2 page of the model a case database recorded (OpenMDAO reads the model's metadata from it)."""
    import openmdao.api as om

    try:
        om.n2(str(database), outfile=str(target), show_browser=False, title=f"N2: {database.name}")
    except Exception:  # a database without model metadata (a killed run): the page links what there is
        return None
    return target


def write_page(folder: Path, title: str | None = None) -> Path:
    """Write `folder/index.html` from the folder's files (module docstring); returns its path."""
    from ..studies.run import case_files

    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such results folder")
    manifest = {}
    if (folder / "report.json").is_file():
        manifest = json.loads((folder / "report.json").read_text())
    databases = case_files(folder, manifest.get("case_stem"))
    if databases and not any(folder.glob("n2*.html")):
        _n2_from(databases[0], folder / "n2.html")
    title = title or manifest.get("title") or f"Results: {folder.name}"
    files = sorted(p for p in folder.iterdir() if p.is_file() and p.name != PAGE)
    subfolders = sorted(p for p in folder.iterdir() if p.is_dir())
    sections: list[tuple[str, str, str]] = []  # (anchor, heading, body)
    if manifest.get("description") or manifest.get("command"):
        body = "".join(f"<p>{_e(v)}</p>" for v in (manifest.get("description"),) if v)
        if manifest.get("command"):
            body += f"<pre>{_e(manifest['command'])}</pre>"
        sections.append(("about", "What made this folder", body))
    if databases:
        sections.append(("study", "Study results", _study_section(folder, databases)))
    for path in (p for p in files if p.suffix == ".md"):
        sections.append((f"doc-{path.stem}", *_markdown(path)))
    figures = [p for p in files if p.suffix == ".png"]
    if figures:
        sections.append(("figures", "Figures", "\n".join(
            f'<figure><img src="{_e(p.relative_to(folder).as_posix())}" alt="{_e(p.stem)}" loading="eager">'
            f"<figcaption>{_link(p, folder)}</figcaption></figure>" for p in figures)))
    tables = [p for p in files if p.suffix == ".csv"]
    if tables:
        sections.append(("tables", "Tables", "\n".join(_csv_table(p, folder) for p in tables)))
    matrices = [p for p in files if p.name.startswith("dsm") and p.suffix == ".txt"]
    n2 = [p for p in files if p.name.startswith("n2") and p.suffix == ".html"]
    if matrices or n2:
        body = "\n".join(f"<pre>{_e(p.read_text())}</pre>" for p in matrices)
        if n2:
            body += "<p>N2 pages (the same model, interactive): " + ", ".join(_link(p, folder) for p in n2) + "</p>"
        sections.append(("dsm", "Design structure matrix", body))
    rows = "".join(f"<tr><td>{_link(p, folder)}</td><td>{_size(p.stat().st_size)}</td></tr>" for p in files)
    rows += "".join(f"<tr><td>{_link(p / PAGE if (p / PAGE).is_file() else p, folder, p.name + '/')}</td><td>folder</td></tr>"
                    for p in subfolders)
    sections.append(("files", "Files", f"<table><tr><th>file</th><th>size</th></tr>{rows}</table>"
                     + ("<p>Case databases open with <code>openmdao.api.CaseReader</code> or "
                        "<code>mdao results</code>.</p>" if databases else "")))
    stamp = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    nav = " ".join(f'<a href="#{a}">{_e(h)}</a>' for a, h, _ in sections)
    parts = [f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{_e(title)}</title>",
             f"<style>{STYLE}</style>\n</head>\n<body>", f"<h1>{_e(title)}</h1>",
             f'<p class="meta">{_e(folder.resolve())}, written {_e(stamp)} by mdao report</p>', f"<nav>{nav}</nav>"]
    parts += [f'<section id="{_e(a)}"><h2>{_e(h)}</h2>\n{b}\n</section>' for a, h, b in sections]
    parts.append("</body>\n</html>\n")
    page = folder / PAGE
    write_atomic(page, "\n".join(parts))
    return page


def write_manifest(folder: Path, title: str, description: str, command: str, case_stem: str | None = None) -> Path:
    """`report.json`: what produced a results folder, for its page (case_stem: its recorder's case
    databases, <case_stem>.sql and the like, when other files beside them could be taken for some)."""
    path = Path(folder) / "report.json"
    manifest = {"title": title, "description": description, "command": command}
    if case_stem:
        manifest["case_stem"] = case_stem
    write_atomic(path, json.dumps(manifest, indent=2) + "\n")
    return path
