"""Markdown and HTML from the same sections: each section is built once (title, table,
note) and rendered to both."""
import html
import os


def md_table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = r["cells"] if isinstance(r, dict) else r
        flag = isinstance(r, dict) and r.get("flag")
        marked = set(r.get("flag_cells", ())) if flag else set()
        lines.append("| " + " | ".join(f"**{c}**" if i in marked else str(c) for i, c in enumerate(cells)) + " |")
    return "\n".join(lines)


def html_table(head, rows):
    out = ["<table><thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr></thead><tbody>"]
    for r in rows:
        cells = r["cells"] if isinstance(r, dict) else r
        flagged = set(r.get("flag_cells", ())) if isinstance(r, dict) and r.get("flag") else set()
        cls = ' class="flagged"' if flagged or (isinstance(r, dict) and r.get("flag")) else ""
        over = ' class="over"'
        out.append(f"<tr{cls}>" + "".join(
            f"<td{over if i in flagged else ''}>{html.escape(str(c))}</td>" for i, c in enumerate(cells)) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


CSS = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;font-size:13px;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}
th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}tr.flagged td{background:#fff4f4}
td.over{background:#f8c9c9!important;font-weight:bold;color:#900}p.over{color:#900;font-weight:bold}
figure{margin:1.5em 0}img{max-width:100%;border:1px solid #eee}figcaption{font-size:13px;color:#555}
@media print{img{max-width:16cm}}"""


class Document:
    """The report as it grows: each section added once, rendered to Markdown and HTML."""

    def __init__(self, title):
        self.title = title
        self.md = [f"# {title}", ""]
        self.body = [f"<h1>{html.escape(title)}</h1>"]

    def section(self, title, head, rows, note=None, note_class=None):
        """A heading, a table and an optional note (note_class "over" marks a failure)."""
        self.md += [f"## {title}", "", md_table(head, rows), ""]
        self.body += [f"<h2>{html.escape(title)}</h2>", html_table(head, rows)]
        if note:
            self.md += [note, ""]
            cls = f" class='{note_class}'" if note_class else ""
            self.body.append(f"<p{cls}>{html.escape(note)}</p>")

    def figures(self, items):
        """Every figure: embedded in the HTML, linked from the Markdown."""
        if not items:
            return
        self.md += ["## Figures", ""]
        self.body.append("<h2>Figures</h2>")
        for title, name, data in items:
            self.body.append(f'<figure><img alt="{html.escape(title)}" src="data:image/png;base64,{data}">'
                             f"<figcaption>{html.escape(title)}</figcaption></figure>")
            self.md.append(f"- [{title}]({name})")
        self.md.append("")

    def write(self, out):
        """summary.md and index.html into the OutputDir `out`; returns the page's path."""
        out.write("summary.md", "\n".join(self.md) + "\n")
        page = out.write("index.html",
                         f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(self.title)}</title>"
                         f"<style>{CSS}</style></head><body>\n" + "\n".join(self.body) + "\n</body></html>\n")
        return os.path.abspath(page)
