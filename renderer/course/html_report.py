"""The course checklist as one self-contained HTML page: scores, reasons, hints and images.

Built from the `Summary` that `renderer.course.report.summarize` makes; attached images (see
`report.attach_images`) are embedded as data URIs so the page can be mailed or uploaded alone.
"""
from __future__ import annotations

import html

from .report import _SYMBOLS, ItemResult, Summary, TestRecord, _number, _tests_note, hint_level, hint_lines

__all__ = ["html_report"]

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; padding: 0 1em; max-width: 90em;
       color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; }
table { border-collapse: collapse; width: 100%; table-layout: fixed; }
col.status { width: 4.5em; } col.item { width: 24%; } col.level { width: 8.5em; }
td, th { border-bottom: 1px solid #ddd; padding: 0.4em 0.6em; text-align: left;
         vertical-align: top; overflow-wrap: anywhere; }
.passed .status { color: #1a7f37; } .failed .status { color: #cf222e; }
.todo .status { color: #9a6700; } .notrun .status { color: #777; }
.status { font-weight: bold; white-space: nowrap; }
.hint { color: #555; font-style: italic; }
.tests { font-family: ui-monospace, monospace; font-size: 0.85em; color: #444; }
.tests div { margin: 0.15em 0; } summary { cursor: pointer; }
figure { display: inline-block; margin: 0.3em; text-align: center; }
figure img { max-width: 16em; image-rendering: pixelated; border: 1px solid #ccc; }
.images { margin: 0.5em 0 1em 0; }
"""


# fixed column widths: long node ids and measured reasons wrap inside the result column
# instead of widening the table past the window
_COLUMNS = ("<colgroup><col class='status'><col class='item'><col class='level'><col>"
            "</colgroup>")


def _image_html(entry: dict) -> str:
    figures = []
    first = ["ours", "reference", "diff"]  # side by side in this order, then any others
    for name in first + sorted(set(entry["images"]) - set(first)):
        image = entry["images"].get(name)
        if image is None:
            continue
        if "data" in image:
            source = f"data:{image['mime']};base64,{image['data']}"
            body = f'<img alt="{html.escape(name)}" src="{source}">'
        else:
            body = (f"<em>missing: {html.escape(image['path'])} "
                    f"({html.escape(image['error'])})</em>")
        figures.append(f"<figure>{body}<figcaption>{html.escape(name)}</figcaption></figure>")
    label = f"<div>{html.escape(entry['label'])}</div>" if entry["label"] else ""
    return f'<div class="images">{label}{"".join(figures)}</div>'


def _tests_html(result: ItemResult) -> str:
    """An item's tests: the failed ones with their measured reasons, then the others folded
    into a `<details>` line ("3 todo, 12 passed, 1 skipped") that opens to list them."""
    def line(t: TestRecord) -> str:
        reason = ""
        if t.outcome == "todo" and t.reason:
            reason = f" (needs {html.escape(t.reason)})"
        elif t.reason and t.outcome != "passed":
            reason = f": {html.escape(t.reason)}"
        return f"<div>{html.escape(t.outcome)} {html.escape(t.nodeid)}{reason}</div>"

    shown = [t for t in result.tests if t.outcome == "failed"]
    folded = [t for t in result.tests if t.outcome != "failed"]
    parts = [line(t) for t in shown]
    if folded:
        names = {"todo": "todo", "passed": "passed", "skipped": "skipped", "notrun": "not run"}
        counts = [(names[o], sum(t.outcome == o for t in folded)) for o in names]
        what = ", ".join(f"{n} {name}" for name, n in counts if n)
        parts.append(f"<details><summary>{what}</summary>{''.join(line(t) for t in folded)}"
                     f"</details>")
    return f"<div class='tests'>{''.join(parts)}</div>"


def html_report(summary: Summary, title: str = "Course checklist",
                renders: dict[int, dict] | None = None) -> str:
    """A self-contained HTML page: the checklist, reasons, hints, and attached images.

    `renders`: chapter number -> the chapter's render beside its reference (an image entry as
    `take_attachments` makes them), or {"note": why there is none}; shown under the title."""
    esc = html.escape
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{esc(title)}</title>"
             f"<style>{_CSS}</style></head><body><h1>{esc(title)}</h1>"]
    if summary.chapters:
        parts.append(f"<p>Score {_number(summary.score)} / {_number(summary.max_score)}</p>")
    else:
        parts.append("<p>No checklist items were tested in this run.</p>")
    for problem in summary.problems:
        parts.append(f"<p class='failed'>Checklist problem: {esc(problem)}</p>")
    for chapter in summary.chapters:
        parts.append(f"<h2>Chapter {chapter.chapter.number} — {esc(chapter.chapter.title)} "
                     f"({_number(chapter.score)} / {_number(chapter.max_score)})</h2>")
        shown = (renders or {}).get(chapter.chapter.number)
        if shown is not None:
            parts.append(_image_html(shown) if "images" in shown else
                         f"<p class='hint'>{esc(shown['note'])}</p>")
        parts.append(f"<table>{_COLUMNS}<tr><th></th><th>Item</th><th>Level</th>"
                     "<th>Result</th></tr>")
        for result in chapter.items:
            detail = []
            if result.status == "passed":
                detail.append(esc(_tests_note(result)))
            else:
                detail.append(esc(result.reason))
                detail.extend(f"<div class='hint'>{esc(h)}</div>"
                              for h in hint_lines(result, hint_level(summary, result.item)))
            tests = _tests_html(result)
            images = "".join(_image_html(e) for t in result.tests for e in t.images)
            parts.append(
                f"<tr class='{result.status}'><td class='status'>{esc(_SYMBOLS[result.status])}"
                f"</td><td>{esc(result.item.text)}<div class='tests'>{esc(result.item.id)}</div>"
                f"</td><td>{esc(result.item.level)}</td><td>{''.join(detail)}"
                f"{tests}{images}</td></tr>")
        parts.append("</table>")
    if summary.seeds is not None:
        parts.append(f"<h2>The lesson's closing checklist</h2><table>{_COLUMNS}")
        for seed in summary.seeds:
            status = "passed" if seed.passed else "failed"
            missing = ", ".join(f"{i} ({s})" for i, s in seed.not_passed)
            parts.append(f"<tr class='{status}'><td class='status'>{_SYMBOLS[status]}</td>"
                         f"<td>{esc(seed.seed.text)}</td><td>{esc(seed.seed.level)}</td>"
                         f"<td class='tests'>{esc(', '.join(seed.seed.items))}"
                         f"{'<br>not yet: ' + esc(missing) if missing else ''}</td></tr>")
        parts.append("</table>")
    parts.append("</body></html>")
    return "\n".join(parts)


