"""``python -m conformance`` (also the ``conformance`` console script).

    conformance run [--backend NAME]... [--select GLOB]... [--scene FILE]... [--jobs N] [--out DIR] [--resume]
    conformance list [--select GLOB]...
    conformance show CASE
    conformance report DIR
    conformance compare OLD NEW --out DIR
    conformance bench [--out DIR]

Exit status: 0 when nothing unexpected happened, 1 when something did (fail, xpass, crash,
timeout), 2 for bad usage or input (an unknown backend, a malformed scene file).  A malformed
scene file is reported and left out; the command does the rest, then exits 2.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from pathlib import Path
from typing import Any, Sequence

from . import catalogue
from .backends import BACKENDS
from .compare import UNEXPECTED, breakdown, pixel_figures
from .model import run_model
from .runner import DEFAULT_BACKEND, DEFAULT_TIMEOUT_S, RunConfig, run, select
from .scene import Case, SceneError, decode, load_scene


class UsageError(Exception):
    """Bad usage or input: exit status 2 with this message."""


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="conformance", description="GL 1.x fixed-function lighting conformance")
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run cases on real GL backends and compare with the model")
    r.add_argument("--backend", action="append", default=[], metavar="NAME",
                   help=f"a backend ({', '.join(n for n in BACKENDS if not n.startswith('faulty-'))}); "
                        f"repeatable; default {DEFAULT_BACKEND}")
    r.add_argument("--select", action="append", default=[], metavar="GLOB", help="case id glob, e.g. 'hard/*'")
    r.add_argument("--scene", action="append", default=[], metavar="FILE",
                   help="a scene file, or a folder of them, to run too")
    r.add_argument("--jobs", type=int, default=2, help="worker processes per backend (default 2)")
    r.add_argument("--out", type=Path, default=Path("reports/latest"), help="output folder")
    r.add_argument("--resume", action="store_true", help="carry on from DIR/results.jsonl")
    r.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="seconds per case")
    r.add_argument("--all-images", action="store_true", help="images for every case, not only those that differ")
    r.add_argument("--no-report", action="store_true", help="write results only, no HTML")
    r.add_argument("--rerun-known", action="store_true",
                   help="also run passes that the expectations mark as known crashes or hangs")
    ls = sub.add_parser("list", help="list case ids")
    ls.add_argument("--select", action="append", default=[], metavar="GLOB")
    ls.add_argument("--scene", action="append", default=[], metavar="FILE")
    show = sub.add_parser("show", help="a case's scene and the model's breakdown of its vertices")
    show.add_argument("case")
    show.add_argument("--scene", action="append", default=[], metavar="FILE")
    rep = sub.add_parser("report", help="write the HTML report of existing results")
    rep.add_argument("dir", type=Path)
    rep.add_argument("--all-images", action="store_true")
    cmp_ = sub.add_parser("compare", help="regressions, fixes and changes between two result sets")
    cmp_.add_argument("old", type=Path)
    cmp_.add_argument("new", type=Path)
    cmp_.add_argument("--out", type=Path, required=True)
    bench = sub.add_parser("bench", help="speed against error of the model's tiers and the driver")
    bench.add_argument("--out", type=Path, default=Path("reports/bench"))
    bench.add_argument("--quick", action="store_true", help="small sizes only")
    return parser


def _cases(scene_files: Sequence[str]) -> tuple[list[Case], list[str]]:
    """The catalogue and the scenes of ``scene_files`` (files, or folders of ``*.json`` files),
    and the message of every file that did not load (printed here; the caller exits 2)."""
    cases, errors = catalogue.all_cases(), []
    for path in scene_files:
        files = sorted(Path(path).glob("*.json")) if Path(path).is_dir() else [Path(path)]
        for file in files:
            try:
                cases.append(load_scene(file))
            except SceneError as error:
                errors.append(str(error))
                print(f"conformance: {error}", file=sys.stderr)
    return cases, errors


def _find(case_id: str, scene_files: Sequence[str]) -> tuple[Case, list[str]]:
    cases, errors = _cases(scene_files)
    for case in cases:
        if case.id == case_id:
            return case, errors
    raise UsageError(f"conformance show: no case {case_id!r}; `conformance list` prints the ids")


def cmd_run(args: argparse.Namespace) -> int:
    backends = args.backend or [DEFAULT_BACKEND]
    for name in backends:
        if name not in BACKENDS:
            raise UsageError(f"conformance run: unknown backend {name!r}; choose from {', '.join(BACKENDS)}")
    if args.jobs < 1:
        raise UsageError("conformance run: --jobs must be at least 1")
    every, scene_errors = _cases(args.scene)
    cases = select(every, args.select)
    if not cases:
        if scene_errors:
            return 2
        raise UsageError(f"conformance run: no case matches {args.select}; `conformance list` prints the ids")
    config = RunConfig(backends=backends, out=args.out, jobs=args.jobs, resume=args.resume,
                       timeout_s=args.timeout, all_artifacts=args.all_images, rerun_known=args.rerun_known,
                       command="conformance " + " ".join(sys.argv[1:]), scene_errors=scene_errors)
    results = _run_with_progress(cases, config)
    if not args.no_report:
        _report(args.out, args.all_images)
    _print_summary(results, args.out)
    if scene_errors:
        print(f"{len(scene_errors)} scene file(s) not loaded (above; also in {args.out / 'results.json'})")
        return 2
    return 1 if results["summary"]["unexpected"] else 0


def _run_with_progress(cases: list[Case], config: RunConfig) -> dict[str, Any]:
    from tqdm import tqdm
    with tqdm(total=len(cases) * len(config.backends), unit="case", disable=not sys.stderr.isatty()) as bar:
        def tick(record: dict[str, Any]) -> None:
            bar.update(1)
            if record["verdict"] in UNEXPECTED:
                bar.write(f"{record['verdict']:8} {record['backend']} {record['id']}: {record['reason']}")
        return run(cases, config, tick)


def _report(out: Path, all_images: bool) -> None:
    try:
        from .report import build
    except ImportError:
        return
    build(out, all_images=all_images)


def _print_summary(results: dict[str, Any], out: Path) -> None:
    summary = results["summary"]
    for backend, data in summary["by_backend"].items():
        verdicts = ", ".join(f"{k} {v}" for k, v in sorted(data["verdicts"].items()))
        print(f"{backend}: {verdicts}")
        if data["pixels"]["total"]:
            print(f"  {pixel_figures(data['pixels'])} (not hard/, no known deviation, defined)")
    print(f"{summary['total']} results, {summary['unexpected']} unexpected; "
          f"{results['meta']['duration_s']} s; {out / 'results.json'}")


def cmd_list(args: argparse.Namespace) -> int:
    cases, errors = _cases(args.scene)
    for case in select(cases, args.select):
        print(case.id)
    return 2 if errors else 0


def cmd_show(args: argparse.Namespace) -> int:
    case, errors = _find(args.case, args.scene)
    print(json.dumps(case.scene, indent=1))
    if case.spec:
        print(f"\nspec: {case.spec}")
    model = run_model(decode(case.scene, case.id), passes=("feedback",))
    print("\nmodel feedback vertices (window x, y, z; RGBA) and their terms:")
    for record, row in zip((r for r in model.vertex_records if r is not None),
                           (v for item in model.observation.feedback or [] for v in item.vertices)):
        print("  " + " ".join(f"{x:.6g}" for x in row))
        terms = breakdown(record)
        if terms:
            print("    " + json.dumps(terms))
    return 2 if errors else 0


def cmd_report(args: argparse.Namespace) -> int:
    if not (args.dir / "results.json").exists():
        raise UsageError(f"conformance report: {args.dir / 'results.json'} does not exist; run `conformance run --out {args.dir}`")
    _report(args.dir, args.all_images)
    print(args.dir / "index.html")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from .report import compare_runs
    for d in (args.old, args.new):
        if not (d / "results.json").exists():
            raise UsageError(f"conformance compare: {d / 'results.json'} does not exist")
    compare_runs(args.old, args.new, args.out)
    print(args.out / "index.html")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from .bench import main as bench_main
    return bench_main(args.out, quick=args.quick)


COMMANDS = {"run": cmd_run, "list": cmd_list, "show": cmd_show, "report": cmd_report,
            "compare": cmd_compare, "bench": cmd_bench}


#: The modules of the ``conformance`` extra (pyproject.toml) and the distributions that give them.
EXTRA_MODULES = {"OpenGL": "PyOpenGL", "PIL": "Pillow", "jinja2": "Jinja2", "matplotlib": "matplotlib", "tqdm": "tqdm"}


def missing_extra() -> list[str]:
    """The distributions of the ``conformance`` extra that are not installed (found, not imported)."""
    return [name for module, name in EXTRA_MODULES.items() if importlib.util.find_spec(module) is None]


def main(argv: Sequence[str] | None = None) -> int:
    missing = missing_extra()
    if missing:
        print(f"conformance: needs {', '.join(missing)}, of the package's conformance extra: "
              "pip install 'glfixed[conformance]'", file=sys.stderr)
        return 2
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    try:
        return COMMANDS[args.command](args)
    except (UsageError, SceneError) as error:
        print(f"conformance: {error}", file=sys.stderr)
        return 2

