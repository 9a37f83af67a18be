"""The mutation gate (docs/SUITE.md, "The mutation gate"): bugs an implementer could plant in the model, each of which the
suite must catch.

    python tools/mutants.py [--only NAME]... [--jobs N]

Each mutant is (file, exact old text, new text, what must catch it): a catalogue slice, run on
osmesa-llvmpipe through the CLI (``python -m conformance run --select ... --backend
osmesa-llvmpipe --no-report``), which must exit 1 with fails; or, for a bug whose scene the spec
leaves open (the bound is rightly wide there, so no driver's pixels can tell), the unit tests
that put a vertex where the arithmetic is exact, which must fail.  Each runs in a scratch copy
of the tree (the working tree is never changed).  Exit status 0 when every mutant is caught,
1 otherwise.  ``tests/test_mutants.py`` checks that each old text occurs exactly once.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: What a scratch copy needs: the packages (the tests for unit-test mutants).
COPIED = ("glfixed_ref", "conformance", "tests", "pyproject.toml")


@dataclass(frozen=True)
class Mutant:
    """One planted bug.  select: catalogue globs whose run must fail; tests: pytest node ids
    that must fail instead (where no scene can show the bug)."""

    name: str
    file: str
    old: str
    new: str
    select: tuple[str, ...] = ()
    tests: tuple[str, ...] = ()


MUTANTS = (
    Mutant("quadratic attenuation with d for d^2 (§2.14.1)", "glfixed_ref/evaluate.py",
           "return 1 / (k0 + k1 * distance + k2 * distance * distance)", "return 1 / (k0 + k1 * distance + k2 * distance)",
           select=("attenuation/*",)),
    Mutant("RGBA8 conversion truncating, not rounding (§2.14.9)", "glfixed_ref/raster/rounding.py",
           "return np.rint(scaled).astype(np.uint8)", "return scaled.astype(np.uint8)",
           select=("lambert/*", "fragment/*")),
    Mutant("screen-linear interpolation, not perspective-correct (§3.5.1, eq. 3.4)", "glfixed_ref/raster/interpolation.py",
           "over_w = lam / tw", "over_w = lam", select=("primitive/*", "projection/*")),
    Mutant("spot cutoff test strict (§2.14.1: inside where the dot >= cos c_rli)", "glfixed_ref/evaluate.py",
           "inside = x >= dtype(uni.cos_cutoff)", "inside = x > dtype(uni.cos_cutoff)",
           tests=("tests/test_model_lighting.py",)),
    Mutant("no f_i switch: specular on the unlit side (§2.14.1)", "glfixed_ref/evaluate.py",
           "lit_side = n_dot_vp > 0", "lit_side = n_dot_vp > -np.inf", tests=("tests/test_model_lighting.py",)),
    Mutant("back faces lit with n, not -n (§2.14.1)", "glfixed_ref/pipeline.py",
           "back = light(-normals, vertices.back,", "back = light(normals, vertices.back,",
           select=("two-side/*",)),
    Mutant("the first vertex of a triangle as provoking (§2.14.7: the last)", "glfixed_ref/assembly.py",
           'return _primitives("polygon", i + [0, 1, 2], i[:, 0] + 2)',
           'return _primitives("polygon", i + [0, 1, 2], i[:, 0])',
           select=("primitive/*",)),
    Mutant("GL_AMBIENT_AND_DIFFUSE dropping the ambient (§2.14.2)", "glfixed_ref/state.py",
           'enums.GL_AMBIENT_AND_DIFFUSE: ("ambient", "diffuse"),', 'enums.GL_AMBIENT_AND_DIFFUSE: ("diffuse",),',
           select=("material/*",)),
    Mutant("GL_NORMALIZE ignored (§2.11.3)", "glfixed_ref/matrix.py",
           "        if normalize:\n            out /=", "        if False:\n            out /=",
           select=("rescale/*",)),
)


def apply(tree: Path, mutant: Mutant) -> None:
    """Plant ``mutant`` in the copy at ``tree`` (its old text must occur there exactly once)."""
    path = tree / mutant.file
    text = path.read_text()
    if text.count(mutant.old) != 1:
        raise ValueError(f"{mutant.file}: the old text of {mutant.name!r} occurs {text.count(mutant.old)} times")
    path.write_text(text.replace(mutant.old, mutant.new))


def caught(mutant: Mutant, jobs: int) -> tuple[bool, str]:
    """Whether the suite catches ``mutant`` in a scratch copy of the tree, and what it said."""
    with tempfile.TemporaryDirectory(prefix="mutant-") as scratch:
        tree = Path(scratch)
        for name in COPIED:
            source = ROOT / name
            if source.is_dir():
                shutil.copytree(source, tree / name, ignore=shutil.ignore_patterns("__pycache__"))
            else:
                shutil.copy2(source, tree / name)
        apply(tree, mutant)
        env = {**os.environ, "PYTHONPATH": str(tree)}
        if mutant.tests:
            done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *mutant.tests],
                                  cwd=tree, env=env, capture_output=True, text=True)
            last = (done.stdout.strip().splitlines() or [""])[-1]
            return done.returncode == 1, last
        selects = [arg for glob in mutant.select for arg in ("--select", glob)]
        done = subprocess.run([sys.executable, "-m", "conformance", "run", *selects, "--backend", "osmesa-llvmpipe",
                               "--no-report", "--jobs", str(jobs), "--out", str(tree / "out")],
                              cwd=tree, env=env, capture_output=True, text=True)
        results = tree / "out" / "results.json"
        verdicts = json.loads(results.read_text())["summary"]["by_backend"] if results.exists() else {}
        fails = sum(v["verdicts"].get("fail", 0) for v in verdicts.values())
        return done.returncode == 1 and fails > 0, f"exit {done.returncode}, {fails} fails"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", action="append", default=[], help="a mutant's name (substring); repeatable")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes of each run (default 1)")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or any(o in m.name for o in args.only)]
    killed = 0
    for mutant in chosen:
        ok, said = caught(mutant, args.jobs)
        killed += ok
        print(f"{'killed ' if ok else 'SURVIVED'} {mutant.name}: {said}", flush=True)
    print(f"{killed} of {len(chosen)} mutants killed")
    return 0 if killed == len(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
