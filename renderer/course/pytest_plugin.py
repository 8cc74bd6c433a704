"""The course checklist as a pytest plugin (entry point `renderer_checklist`).

Tests say what they verify with two markers:

    pytestmark = pytest.mark.chapter(5)

    @pytest.mark.item("ch05.cosine-sampling")
    def test_cosine_pdf_integrates_to_one(): ...

After the run the plugin prints, for every chapter that had tests selected, its checklist
(`chapters/*/checklist.toml` under pytest's rootdir) with ✓ / ✗ (reason, hint) / TODO and the
score; see `renderer.course.report` for the rules. A test failing with `ExerciseNotImplemented`
anywhere in its exception chain is TODO, not a failure: pytest reports it as skipped, with one
line naming the exercise (identical lines fold into one in pytest's summary).

Options:
  --chapter N          run only the tests of chapter N (repeatable). A chapter whose checklist
                       maps the lesson's skills to items (`[[seed_item]]`) selects those items.
  --item ID            run only the tests of checklist item ID (repeatable)
  --no-checklist       do not print the checklist
  --checklist-json P   write Gradescope's results.json to P (one entry per checklist item)
  --checklist-html P   write a self-contained HTML report to P, with the images tests attached
  --checklist-dump P   write every test's markers and outcome as JSON (for tools)
  --checklist-hint N   show each unfinished item's graded hints up to level N (default 1)
  --checklist-hint-levels P   JSON {item id: level}: levels earned by earlier failing runs

It stays silent when no selected test carries a chapter or item marker, and never fails a run
because a checklist is missing. Disable it entirely with `-p no:renderer_checklist`.
"""
from __future__ import annotations

import functools
import json
import sys
from pathlib import Path

import pytest

from . import html_report as _html_report
from . import report as _report
from .checklist import ChecklistError, load_checklists
from .exercise import find_exercise_not_implemented, todo_line
from .regions import ITEM_ID

_MARKERS = {
    "chapter": "chapter(n): the course chapter a test belongs to",
    "item": "item(id): the checklist item a test verifies (for example 'ch02.solid-angle-cap')",
    # grading and the mutant runner deselect these with -m "not slow"
    "slow": "slow: longer checks left out of the default run (run with -m slow)",
}


def pytest_addoption(parser):
    group = parser.getgroup("checklist", "course checklist (renderer.course)")
    group.addoption("--chapter", action="append", type=int, default=[], metavar="N",
                    help="run only the tests of chapter N (repeatable)")
    group.addoption("--item", action="append", default=[], metavar="ID",
                    help="run only the tests of checklist item ID (repeatable)")
    group.addoption("--no-checklist", action="store_true", default=False,
                    help="do not print the course checklist after the run")
    group.addoption("--checklist-json", metavar="PATH", default=None,
                    help="write the checklist as Gradescope results.json")
    group.addoption("--checklist-html", metavar="PATH", default=None,
                    help="write the checklist as a self-contained HTML report")
    group.addoption("--checklist-dump", metavar="PATH", default=None,
                    help="write every test's markers and outcome as JSON")
    group.addoption("--checklist-hint", metavar="N", type=int, default=1,
                    help="show the graded hints of unfinished items up to level N")
    group.addoption("--checklist-hint-levels", metavar="PATH", default=None,
                    help="JSON {item id: hint level} earned by earlier failing runs")


def pytest_configure(config):
    # register the markers here too, so --strict-markers works in any project using them
    declared = {line.split("(")[0].split(":")[0].strip() for line in config.getini("markers")}
    for name, line in _MARKERS.items():
        if name not in declared:
            config.addinivalue_line("markers", line)
    if not hasattr(config, "workerinput"):  # pytest-xdist workers leave reporting to the controller
        config.pluginmanager.register(ChecklistPlugin(config), "renderer-checklist-session")


@pytest.fixture
def checklist_images(request):
    """Attach image files to this test for the HTML report: call it with `ours=`, `reference=`,
    `diff=` (paths; more keywords allowed) and an optional `label=`."""
    return functools.partial(_report.attach_images, request)


def _markers(item) -> tuple[int | None, tuple[str, ...], list[str]]:
    """(chapter, item ids, problems) from a test's markers; chapter inferred from the item id."""
    problems = []
    chapter = None
    marker = item.get_closest_marker("chapter")
    if marker is not None:
        value = marker.args[0] if marker.args else marker.kwargs.get("n")
        if isinstance(value, int) and not isinstance(value, bool):
            chapter = value
        else:
            problems.append(f"{item.nodeid}: chapter marker needs an integer, found {value!r}")
    ids = []
    for mark in item.iter_markers("item"):
        for value in mark.args:
            if isinstance(value, str) and ITEM_ID.fullmatch(value):
                ids.append(value)
            else:
                problems.append(f"{item.nodeid}: item marker needs an id like "
                                f"'ch05.cosine-sampling', found {value!r}")
    ids = tuple(dict.fromkeys(ids))
    if chapter is None and ids:
        chapter = int(ITEM_ID.fullmatch(ids[0]).group("chapter"))
    for value in ids:
        if chapter is not None and int(ITEM_ID.fullmatch(value).group("chapter")) != chapter:
            problems.append(f"{item.nodeid}: item {value} is not of chapter {chapter}")
    return chapter, ids, problems


def _first_line(text: str) -> str:
    for line in str(text).splitlines():
        if line.strip():
            return line.strip()
    return ""


def _failure_reason(excinfo, when: str) -> str:
    """The measured reason: the first line of the assertion message (or of the exception)."""
    exc = excinfo.value
    if isinstance(exc, AssertionError):
        reason = _first_line(str(exc)) or "assertion failed"
    else:
        message = _first_line(str(exc))
        reason = f"{type(exc).__name__}: {message}" if message else type(exc).__name__
    return reason if when == "call" else f"error in {when}: {reason}"


class ChecklistPlugin:
    """Collects markers and outcomes during one session and reports at the end."""

    def __init__(self, config):
        self.config = config
        self.records: dict[str, _report.TestRecord] = {}
        self.problems: list[str] = []
        self.wanted_items = set(config.getoption("item") or ()) or None  # --item, if given
        self._summary = None
        rootpath = Path(getattr(config, "rootpath", None) or config.rootdir)
        try:
            self.chapters = load_checklists(rootpath)
        except ChecklistError as exc:
            self.chapters = []
            self.problems.append(str(exc))

    # -- selection -----------------------------------------------------------------------------

    def pytest_collection_modifyitems(self, session, config, items):
        chapters = set(config.getoption("chapter") or ())
        wanted_items = self.wanted_items or set()
        if not chapters and not wanted_items:
            return
        # a chapter of the lesson's closing skills selects the items its skills map to
        seed_items = {i for c in self.chapters if c.number in chapters
                      for s in c.seed_items for i in s.items}
        keep, drop = [], []
        for item in items:
            chapter, ids, _ = _markers(item)
            in_chapter = not chapters or chapter in chapters or bool(seed_items & set(ids))
            has_item = not wanted_items or bool(wanted_items & set(ids))
            (keep if in_chapter and has_item else drop).append(item)
        if drop:
            config.hook.pytest_deselected(items=drop)
            items[:] = keep

    def pytest_collection_finish(self, session):
        # after every plugin's selection (-m, -k, ours): these are the tests of the session
        for item in session.items:
            chapter, ids, problems = _markers(item)
            self.problems.extend(problems)
            if chapter is not None or ids:
                self.records[item.nodeid] = _report.TestRecord(item.nodeid, chapter, ids)

    # -- outcomes ------------------------------------------------------------------------------

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_makereport(self, item, call):
        outcome = yield
        report = outcome.get_result()
        if call.excinfo is None or not report.failed:
            return
        # what the report alone cannot tell: was it a stub, and the message's first line
        stub = find_exercise_not_implemented(call.excinfo.value)
        if stub is not None:
            stub_item, hint = getattr(stub, "item", ""), getattr(stub, "hint", "")
            # a stub is not a failure but work not started: the test is reported as skipped
            # with one line (pytest folds identical skips into one summary line), never a
            # traceback; the hints come once per item, with the checklist. This holds for every
            # test, also those without course markers (the machinery's own tests reach the
            # stubs of a student copy too)
            entry = call.excinfo.traceback[-1]
            location = getattr(stub, "file", "") or str(entry.path)
            report.outcome = "skipped"
            report.longrepr = (location, entry.lineno + 1, todo_line(stub))
            if item.nodeid in self.records:
                report.checklist_outcome = ("todo", stub_item, hint)
        elif item.nodeid in self.records:
            report.checklist_outcome = ("failed", _failure_reason(call.excinfo, call.when), "")

    def pytest_runtest_logreport(self, report):
        record = self.records.get(report.nodeid)
        if record is None:
            return
        if hasattr(report, "checklist_outcome"):
            record.update(*report.checklist_outcome)
        elif report.failed:
            record.update("failed", _first_line(getattr(report, "longreprtext", "")) or "failed")
        elif report.skipped:
            reason = ""
            if hasattr(report, "wasxfail"):
                reason = f"expected to fail: {report.wasxfail}".rstrip(": ")
            elif isinstance(report.longrepr, tuple) and len(report.longrepr) == 3:
                reason = str(report.longrepr[2]).removeprefix("Skipped: ")
            record.update("skipped", reason)
        elif report.when == "call":
            record.update("passed")
        if report.when == "teardown":
            record.images.extend(_report.take_attachments(report.nodeid,
                                                          report.user_properties))

    # -- reporting -----------------------------------------------------------------------------

    def _hints(self) -> dict:
        levels = {}
        path = self.config.getoption("checklist_hint_levels")
        if path:
            try:
                levels = {str(k): int(v) for k, v in
                          json.loads(Path(path).read_text(encoding="utf-8")).items()}
            except (OSError, ValueError, AttributeError) as exc:
                self.problems.append(f"{path}: cannot read the hint levels: {exc}")
        return {"hint_level": self.config.getoption("checklist_hint"), "hint_levels": levels}

    def summary(self) -> _report.Summary:
        if self._summary is None:
            self._summary = _report.summarize(self.chapters, list(self.records.values()),
                                              items=self.wanted_items, problems=self.problems,
                                              **self._hints())
        return self._summary

    def _relevant(self) -> bool:
        return bool(self.records) and (bool(self.chapters) or bool(self.problems))

    @pytest.hookimpl(trylast=True)
    def pytest_sessionfinish(self, session, exitstatus):
        summary = self.summary()
        json_path = self.config.getoption("checklist_json")
        html_path = self.config.getoption("checklist_html")
        dump_path = self.config.getoption("checklist_dump")
        if json_path:
            _report.write_json(json_path, _report.gradescope_json(summary))
        if html_path:
            renders = {c.chapter.number: _chapter_render(c.chapter.render)
                       for c in summary.chapters if c.chapter.render}
            _report.write_text(html_path, _html_report.html_report(summary, renders=renders))
        if dump_path:
            full = _report.summarize(self.chapters, list(self.records.values()),
                                     items=self.wanted_items, every_chapter=True,
                                     problems=self.problems)
            _report.write_json(dump_path, _report.dump(full, list(self.records.values())))

    @pytest.hookimpl(hookwrapper=True, tryfirst=True)
    def pytest_terminal_summary(self, terminalreporter, exitstatus, config):
        yield  # print after the rest of the summary (failures, short test summary)
        if config.getoption("no_checklist") or config.option.collectonly or not self._relevant():
            return
        summary = self.summary()
        lines = _report.format_text(summary, ascii_only=not _can_encode(terminalreporter))
        if not lines:
            return
        terminalreporter.write_sep("=", "course checklist")
        for line in lines:
            terminalreporter.write_line(line)


def _chapter_render(spec: dict) -> dict:
    """The chapter's render with the code under test, beside its reference, for the HTML
    report: an image entry, or {"note": why there is none}."""
    import tempfile

    try:
        from .renders import render_reference

        with tempfile.TemporaryDirectory(prefix="checklist-render-") as folder:
            figures = render_reference(spec["reference"], spec.get("integrator"),
                                       spec.get("spp", 16), out_dir=folder)
            label = (f"your render: {spec['reference']}, {figures['integrator']}, "
                     f"{figures['spp']} spp, {figures['seconds']:.1f} s, MSE against the "
                     f"reference {figures['mse']:.3g}")
            entry = {"label": label, "images": {k: figures[k]
                                                for k in ("ours", "reference", "diff")}}
            return _report.take_attachments("", [(_report.USER_PROPERTY, entry)])[0]
    except Exception as exc:  # the report must be written whatever the student's code does
        stub = find_exercise_not_implemented(exc)
        return {"note": todo_line(stub) if stub is not None else
                f"your render of {spec['reference']} failed: {type(exc).__name__}: {exc}"}


def _can_encode(terminalreporter) -> bool:
    stream = getattr(getattr(terminalreporter, "_tw", None), "_file", None) or sys.stdout
    encoding = getattr(stream, "encoding", None) or "ascii"
    try:
        "✓✗–—".encode(encoding)
    except (UnicodeEncodeError, LookupError):
        return False
    return True
