"""A batch's summary: OUTDIR/summary.csv (one row per take), OUTDIR/summary.html (the same as a
sortable table, with a plot per take of the share of markers labeled over time) and
OUTDIR/summary.json (rows and plots: what a rerun reads to skip what is done). Each is written
atomically, after every take, so an interrupted batch leaves a summary of what it finished."""

from __future__ import annotations

import csv
import html
import io
import json
import os

from .label_take import COLUMNS

STATE = "summary.json"


def _write_atomically(path: str, text: str) -> None:
    tmp = f"{path}.{os.getpid()}.part"
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    os.replace(tmp, path)


def read_rows(outdir: str) -> dict:
    """An earlier run's rows by take (relative path); empty when there was none or it is unreadable."""
    try:
        with open(os.path.join(outdir, STATE), encoding="utf-8") as f:
            rows = json.load(f)["takes"]
        return {row["path"]: row for row in rows if isinstance(row, dict) and "path" in row}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def write(outdir: str, rows: list[dict]) -> None:
    """summary.json, summary.csv and summary.html of these rows (in this order)."""
    os.makedirs(outdir, exist_ok=True)
    _write_atomically(os.path.join(outdir, STATE), json.dumps({"takes": rows}, indent=1))
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row.get(k, "") for k in COLUMNS})
    _write_atomically(os.path.join(outdir, "summary.csv"), text.getvalue())
    _write_atomically(os.path.join(outdir, "summary.html"), page(rows))


def sparkline(values, width: int = 160, height: int = 28) -> str:
    """An inline SVG plot of values in [0, 1] over the take (1 at the top)."""
    if not values:
        return ""
    n = max(len(values) - 1, 1)
    points = " ".join(f"{width * i / n:.1f},{height * (1 - min(max(v, 0.0), 1.0)):.1f}" for i, v in enumerate(values))
    return (f'<svg width="{width}" height="{height}" viewBox="0 0 {width} {height}" role="img">'
            f'<title>share of markers labeled over the take</title>'
            f'<rect width="{width}" height="{height}" fill="#f4f4f4"/>'
            f'<polyline fill="none" stroke="#2060c0" stroke-width="1.2" points="{points}"/></svg>')


SORT_SCRIPT = """
document.querySelectorAll('th').forEach((th, col) => th.addEventListener('click', () => {
  const body = th.closest('table').tBodies[0];
  const rows = Array.from(body.rows);
  const up = th.dataset.order !== 'up';
  th.dataset.order = up ? 'up' : 'down';
  const key = r => { const t = r.cells[col].dataset.value ?? r.cells[col].textContent;
                     const x = parseFloat(t); return isNaN(x) ? t : x; };
  rows.sort((a, b) => (key(a) > key(b) ? 1 : key(a) < key(b) ? -1 : 0) * (up ? 1 : -1));
  rows.forEach(r => body.appendChild(r));
}));
"""


def page(rows: list[dict]) -> str:
    """summary.html: every take as a row (click a heading to sort), failed takes marked."""
    failed = sum(1 for r in rows if r.get("status") != "ok")
    head = "".join(f"<th>{html.escape(c.replace('_', ' '))}</th>" for c in COLUMNS if c != "output")
    body = []
    for row in rows:
        cells = []
        for c in COLUMNS:
            if c == "output":
                continue
            value = row.get(c, "")
            shown = f"{100 * value:.1f} %" if c == "labeled_share" and isinstance(value, (int, float)) else value
            cells.append(f'<td data-value="{html.escape(str(value))}">{html.escape(str(shown))}</td>')
        cells.append(f"<td>{sparkline(row.get('plot') or [])}</td>")
        style = ' class="failed"' if row.get("status") != "ok" else ""
        body.append(f"<tr{style}>{''.join(cells)}</tr>")
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>mocaplabel batch: {len(rows)} takes</title>
<style>body{{font-family:sans-serif}} table{{border-collapse:collapse}}
td,th{{padding:2px 8px;border-bottom:1px solid #ddd}} th{{cursor:pointer;background:#eee}}
tr.failed td{{background:#fde0e0}}</style></head>
<body><h1>{len(rows)} takes, {len(rows) - failed} labeled, {failed} failed</h1>
<p>Click a heading to sort. The plot is the share of the markers labeled in each frame.</p>
<table><thead><tr>{head}<th>labeled over time</th></tr></thead><tbody>
{chr(10).join(body)}
</tbody></table><script>{SORT_SCRIPT}</script></body></html>
"""
