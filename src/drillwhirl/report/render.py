"""Render the comparison report as Markdown and as one self-contained HTML file."""
from __future__ import annotations

import base64
import html
from pathlib import Path

from .criteria import STATUSES

STATUS_MARK = dict(zip(STATUSES, ("✅ reproduced", "⚠️ differing", "➖ not checkable")))


#: Style of the HTML page (layout only).
CSS = ("body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #ccc;padding:4px 8px;"
       "vertical-align:top}th{background:#f3f3f3}img{max-width:100%;border:1px solid #ddd}"
       ".reproduced{color:#176917}.differing{color:#a05a00}.notcheckable{color:#666}.holds{color:#176917}"
       ".fails{color:#a05a00}")


def _cell(text: str) -> str:
    """A Markdown table cell: pipes escaped (|peak − spin| would split the row)."""
    return str(text).replace("|", "\\|")


def markdown(title: str, intro: list[str], tables: list[tuple[str, list[str], list[list[str]]]], claims,
             figures: list[tuple[str, Path]], notes: list[str], root: Path) -> str:
    lines = [f"# {title}", ""]
    lines += intro + [""]
    lines += ["## Claims of the paper against our results", "",
              "| # | where | the paper | drillwhirl | status |", "|---|---|---|---|---|"]
    for k, c in enumerate(claims, 1):
        lines.append(f"| {k} | {_cell(c.section)} | {_cell(c.paper)} | {_cell(c.measured)} | "
                     f"{STATUS_MARK.get(c.status, c.status)} |")
    lines.append("")
    lines += ["## Criteria behind each status", "",
              "Each claim is reproduced when every criterion holds; each criterion states the measured value, "
              "what is allowed and where that comes from.", ""]
    for k, c in enumerate(claims, 1):
        lines.append(f"{k}. **{c.key}** — {STATUS_MARK.get(c.status, c.status)}")
        lines += [f"   * {cr.line()}" for cr in c.criteria] or [f"   * {c.reason or 'no criterion'}"]
    lines.append("")
    for name, head, rows in tables:
        lines += [f"## {name}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(_cell(x) for x in r) + " |" for r in rows]
        lines.append("")
    if notes:
        lines += ["## Notes and the paper's inconsistencies", ""] + [f"* {n}" for n in notes] + [""]
    lines += ["## Figures", ""]
    for cap, p in figures:
        lines += [f"### {cap}", "", f"![{cap}]({p.relative_to(root).as_posix()})", ""]
    return "\n".join(lines)


def _inline(md_text: str) -> str:
    return html.escape(md_text)


def html_page(title: str, intro: list[str], tables, claims, figures, notes) -> str:
    out = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
           f"<style>{CSS}</style></head><body><h1>{html.escape(title)}</h1>"]
    out += [f"<p>{_inline(p)}</p>" for p in intro]
    out.append("<h2>Claims of the paper against our results</h2><table><tr><th>#</th><th>where</th>"
               "<th>the paper</th><th>drillwhirl</th><th>status</th></tr>")
    for k, c in enumerate(claims, 1):
        cls = c.status.replace(" ", "")
        out.append(f"<tr><td>{k}</td><td>{_inline(c.section)}</td><td>{_inline(c.paper)}</td>"
                   f"<td>{_inline(c.measured)}</td><td class='{cls}'>{_inline(STATUS_MARK.get(c.status, c.status))}</td></tr>")
    out.append("</table>")
    out.append("<h2>Criteria behind each status</h2><ol>")
    for c in claims:
        items = "".join(f"<li class='{'holds' if cr.holds else 'fails'}'>{_inline(cr.line())}</li>"
                        for cr in c.criteria) or f"<li>{_inline(c.reason or 'no criterion')}</li>"
        out.append(f"<li><b>{_inline(c.key)}</b> — {_inline(STATUS_MARK.get(c.status, c.status))}<ul>{items}</ul></li>")
    out.append("</ol>")
    for name, head, rows in tables:
        out.append(f"<h2>{html.escape(name)}</h2><table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>")
        for r in rows:
            out.append("<tr>" + "".join(f"<td>{_inline(x)}</td>" for x in r) + "</tr>")
        out.append("</table>")
    if notes:
        out.append("<h2>Notes and the paper's inconsistencies</h2><ul>" + "".join(f"<li>{_inline(n)}</li>" for n in notes) + "</ul>")
    out.append("<h2>Figures</h2>")
    for cap, p in figures:
        b64 = base64.b64encode(Path(p).read_bytes()).decode()
        out.append(f"<h3>{html.escape(cap)}</h3><img alt='{html.escape(cap)}' src='data:image/png;base64,{b64}'>")
    out.append("</body></html>")
    return "\n".join(out)
