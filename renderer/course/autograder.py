"""Autograder bundles: Gradescope's (`setup.sh`, `run_autograder`) and PrairieLearn's external
grader, both running the course's own grading on a student's submission.

    renderer course gradescope --chapter N DEST [--format gradescope|prairielearn]
                               [--leaderboard] [--visibility ITEM=WHEN ...]

`bundle(...)` writes DEST with a student export of chapter N (the stubbed library, the tests,
the references, the chapters), `autograder.json` (the settings) and the platform's scripts:

- gradescope:   DEST/setup.sh, DEST/run_autograder, DEST/course/, and DEST/autograder.zip (the
                same files, to upload). Gradescope unzips it to /autograder/source, puts the
                submission in /autograder/submission, and reads /autograder/results/results.json.
- prairielearn: DEST/tests/run.sh (the entrypoint), DEST/tests/course/, DEST/tests/setup.sh,
                DEST/Dockerfile (an image with the dependencies) and DEST/info.json.example.
                PrairieLearn mounts the question's tests at /grade/tests, the submission at
                /grade/student, and reads /grade/results/results.json.

Grading (`run`) never trusts the submission's tests or library: it copies the bundle's course
into a scratch folder and carries over only the bodies of the exercise regions from the
submitted files (`export.restore`), then runs `grade`. A submission may be the whole student
copy, its `renderer/` folder, or just the edited files (matched by their path's tail).

The leaderboard (optional) renders a reference scene with the student's code and reports the
estimator's efficiency 1/(MSE·time) against the committed Mitsuba reference, with MSE and time.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .checklist import VISIBILITIES, load_checklists
from .export import ExportError, export, read_manifest, restore

__all__ = ["FORMATS", "Settings", "bundle", "run", "prairielearn_json", "main"]

FORMATS = ("gradescope", "prairielearn")
SETTINGS = "autograder.json"


@dataclass
class Settings:
    """What the bundle grades and reports (stored as autograder.json beside the course)."""
    chapter: int
    through: int
    leaderboard: dict | None = None      # {"reference", "integrator", "spp"} or None
    visibility: dict[str, str] = field(default_factory=dict)   # item id -> Gradescope value

    def to_json(self) -> str:
        return json.dumps(self.__dict__, indent=2) + "\n"

    @classmethod
    def read(cls, path: Path) -> "Settings":
        return cls(**json.loads(path.read_text(encoding="utf-8")))


_SETUP = """#!/usr/bin/env bash
# Installs the course's dependencies (run once when the grader image is built).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
python3 -m pip install -q -e "$HERE/course[test]"
"""

_RUN_GRADESCOPE = """#!/usr/bin/env bash
# Gradescope runs this for every submission: /autograder/submission -> results/results.json.
# (AUTOGRADER_ROOT and PYTHON may point elsewhere, to try the bundle locally.)
set -uo pipefail
ROOT="${AUTOGRADER_ROOT:-/autograder}"
COURSE="$ROOT/source/course"
cd "$COURSE"
PYTHONPATH="$COURSE" exec "${PYTHON:-python3}" -m renderer.course.autograder \\
    --format gradescope --course "$COURSE" --submission "$ROOT/submission" \\
    --results "$ROOT/results/results.json"
"""

_RUN_PRAIRIELEARN = """#!/usr/bin/env bash
# PrairieLearn's external-grader entrypoint: /grade/student -> /grade/results/results.json.
# (GRADE_ROOT and PYTHON may point elsewhere, to try the bundle locally.)
set -uo pipefail
ROOT="${GRADE_ROOT:-/grade}"
COURSE="$ROOT/tests/course"
cd "$COURSE"
PYTHONPATH="$COURSE" exec "${PYTHON:-python3}" -m renderer.course.autograder \\
    --format prairielearn --course "$COURSE" --submission "$ROOT/student" \\
    --results "$ROOT/results/results.json"
"""

_DOCKERFILE = """# The external grader's image: PrairieLearn's Python grader with the course's dependencies.
FROM prairielearn/grader-python
COPY tests/course /opt/course
RUN python3 -m pip install -q "/opt/course[test]"
"""


def _write_script(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    path.chmod(0o755)


def bundle(root: str | os.PathLike, dest: str | os.PathLike, chapter: int,
           through: int | None = None, fmt: str = "gradescope", leaderboard: dict | None = None,
           visibility: dict[str, str] | None = None, force: bool = False) -> list[Path]:
    """Write the autograder bundle for `chapter` (..`through`) into `dest`; returns the files a
    platform needs at the top of the bundle (the scripts, and the zip for Gradescope)."""
    if fmt not in FORMATS:
        raise ExportError(f"unknown format '{fmt}'; choose one of {', '.join(FORMATS)}")
    root, dest = Path(root).resolve(), Path(dest)
    items = {i.id for c in load_checklists(root) for i in c.items}
    for item, when in (visibility or {}).items():
        if item not in items:
            raise ExportError(f"--visibility {item}={when}: no checklist item {item}")
        if when not in VISIBILITIES:
            raise ExportError(f"--visibility {item}={when}: choose one of "
                              f"{', '.join(VISIBILITIES)}")
    top = dest if fmt == "gradescope" else dest / "tests"
    if dest.exists() and any(dest.iterdir()) and not force:
        raise ExportError(f"{dest.resolve()} exists and is not an empty folder (--force writes "
                          f"into it anyway)")
    export(root, top / "course", chapter, through, force=force)
    last = chapter if through is None else through
    settings = Settings(chapter, last, leaderboard, dict(visibility or {}))
    (top / SETTINGS).write_text(settings.to_json(), encoding="utf-8")
    _write_script(top / "setup.sh", _SETUP)
    if fmt == "gradescope":
        _write_script(top / "run_autograder", _RUN_GRADESCOPE)
        archive = dest / "autograder.zip"
        with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as zf:
            for path in sorted(p for p in dest.rglob("*") if p.is_file() and p != archive):
                info = zipfile.ZipInfo.from_file(path, path.relative_to(dest).as_posix())
                with open(path, "rb") as f:
                    zf.writestr(info, f.read(), zipfile.ZIP_DEFLATED)
        return [dest / "setup.sh", dest / "run_autograder", archive]
    _write_script(top / "run.sh", _RUN_PRAIRIELEARN)
    (dest / "Dockerfile").write_text(_DOCKERFILE, encoding="utf-8")
    (dest / "info.json.example").write_text(json.dumps({
        "gradingMethod": "External",
        "externalGradingOptions": {"enabled": True, "image": "YOUR-IMAGE (build ./Dockerfile)",
                                   "entrypoint": "/grade/tests/run.sh", "timeout": 600},
    }, indent=2) + "\n", encoding="utf-8")
    return [top / "run.sh", dest / "Dockerfile", dest / "info.json.example"]


# ----------------------------------------------------------------------------------------------
# grading a submission

def _submitted_files(submission: Path, wanted: list[str]) -> tuple[dict[str, Path], list[str]]:
    """The submitted file for each stubbed file (matched by the longest tail of its path), and
    the stubbed files that were not submitted."""
    files = [p for p in submission.rglob("*.py") if p.is_file()] if submission.is_dir() else []
    found, missing = {}, []
    for rel in wanted:
        parts = Path(rel).parts
        best = None
        for k in range(len(parts), 0, -1):
            tail = parts[-k:]
            matches = [p for p in files if p.parts[-k:] == tail]
            if len(matches) == 1:
                best = matches[0]
                break
            if matches:  # several with this tail: the shortest path is the copy's own file
                best = min(matches, key=lambda p: len(p.parts))
                break
        if best is None:
            missing.append(rel)
        else:
            found[rel] = best
    return found, missing


def _leaderboard(copy: Path, spec: dict) -> tuple[list[dict], str]:
    """Render `spec` with the student's code in a subprocess; Gradescope leaderboard entries."""
    code = ("import json, sys\n"
            "from renderer.course.renders import render_reference\n"
            "f = render_reference(sys.argv[1], sys.argv[2] or None, int(sys.argv[3]))\n"
            "print(json.dumps({'mse': f['mse'], 'time': f['seconds']}))\n")
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    done = subprocess.run([sys.executable, "-c", code, spec["reference"],
                           spec.get("integrator") or "", str(spec.get("spp", 16))],
                          cwd=copy, env=env, capture_output=True, text=True, timeout=900)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        return [], f"leaderboard: the render with your code failed ({last})"
    figures = json.loads(done.stdout.strip().splitlines()[-1])
    mse, seconds = figures["mse"], figures["time"]
    efficiency = 1.0 / (mse * seconds) if mse > 0 and seconds > 0 else 0.0
    entries = [{"name": "efficiency 1/(MSE·s)", "value": round(efficiency, 3), "order": "desc"},
               {"name": "MSE", "value": float(f"{mse:.4g}"), "order": "asc"},
               {"name": "time (s)", "value": round(seconds, 3), "order": "asc"}]
    note = (f"leaderboard: {spec['reference']} at {spec.get('spp', 16)} spp with "
            f"{spec.get('integrator') or 'the scene integrator'}: MSE {mse:.4g}, {seconds:.2f} s, "
            f"efficiency {efficiency:.4g}")
    return entries, note


def prairielearn_json(results: dict) -> dict:
    """Gradescope results.json -> PrairieLearn's external-grader results (score in [0, 1])."""
    tests = results.get("tests", [])
    total = sum(t["max_score"] for t in tests)
    return {
        "gradable": True,
        "score": (results.get("score", 0.0) / total) if total else 0.0,
        "message": results.get("output", "").splitlines()[0] if results.get("output") else "",
        "output": results.get("output", ""),
        "tests": [{"name": t["name"], "points": t["score"], "max_points": t["max_score"],
                   "output": t.get("output", ""),
                   "message": "passed" if t.get("status") == "passed" else "not passed"}
                  for t in tests],
    }


def _failure(fmt: str, message: str) -> dict:
    if fmt == "prairielearn":
        return {"gradable": False, "score": 0.0, "message": message, "output": message,
                "tests": []}
    return {"score": 0.0, "output": message, "visibility": "visible",
            "stdout_visibility": "visible", "tests": []}


def run(course: str | os.PathLike, submission: str | os.PathLike, results: str | os.PathLike,
        fmt: str = "gradescope") -> dict:
    """Grade `submission` with the bundle's `course`; write and return the results JSON."""
    from .grade import grade

    course, submission, results = Path(course), Path(submission), Path(results)
    results.parent.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    settings = Settings.read(course.parent / SETTINGS)
    manifest = read_manifest(course)
    stubbed = sorted({s["file"] for s in manifest["stubbed"]})
    found, missing = _submitted_files(submission, stubbed)
    notes = [f"graded from your {rel}" if rel in found else f"not submitted: {rel} (its "
             f"exercises count as not done)" for rel in stubbed]
    with tempfile.TemporaryDirectory(prefix="autograder-") as scratch:
        copy = Path(scratch) / "course"
        shutil.copytree(course, copy)
        mine = Path(scratch) / "submitted"
        for rel in stubbed:   # the stubs, replaced by the submitted files that were found
            target = mine / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(found.get(rel, course / rel), target)
        try:
            restore(copy, mine, chapters=range(settings.chapter, settings.through + 1))
        except (ExportError, ValueError, OSError) as exc:
            data = _failure(fmt, f"your submission cannot be graded: {exc}. Keep the "
                                 f"'# BEGIN EXERCISE' / '# END EXERCISE' lines of every exercise.")
            results.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
            return data
        raw = Path(scratch) / "results.json"
        chapters = list(range(settings.chapter, settings.through + 1))
        outcome = grade(chapters, json_path=raw, root=copy, capture=True,
                        count_failures=False)
        if not raw.is_file():
            data = _failure(fmt, "the tests did not run: " + "; ".join(outcome.problems))
            results.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
            return data
        data = json.loads(raw.read_text(encoding="utf-8"))
        for test in data["tests"]:
            item = test["name"].split(":", 1)[0]
            if item in settings.visibility:
                test["visibility"] = settings.visibility[item]
        if settings.leaderboard:
            entries, note = _leaderboard(copy, settings.leaderboard)
            if entries:
                data["leaderboard"] = entries
            notes.append(note)
    data["output"] = "\n".join(notes + [""] + [data.get("output", "")])
    data["execution_time"] = round(time.perf_counter() - started, 1)
    if fmt == "prairielearn":
        data = prairielearn_json(data)
    results.write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    return data


def main(argv=None) -> int:
    """`python -m renderer.course.autograder` — what the bundle's scripts run."""
    parser = argparse.ArgumentParser(prog="python -m renderer.course.autograder",
                                     description="Grade a submission with an autograder bundle.")
    parser.add_argument("--format", choices=FORMATS, default="gradescope")
    parser.add_argument("--course", required=True, help="the bundle's course folder")
    parser.add_argument("--submission", required=True, help="the submitted files")
    parser.add_argument("--results", required=True, help="where results.json goes")
    args = parser.parse_args(argv)
    data = run(args.course, args.submission, args.results, args.format)
    score = data.get("score", 0.0)
    print(f"score {score:g}; results in {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
