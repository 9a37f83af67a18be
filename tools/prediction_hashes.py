"""The regression gate of a rewrite for speed: every catalogue case's prediction and bounds, hashed.

Usage: python tools/prediction_hashes.py --out FILE [--profiles llvmpipe,softpipe] [--select PATTERN]
       python tools/prediction_hashes.py --compare FILE [--profiles ...]   (exit 1 on any difference)

For each case and rasterizer profile the model runs alone (``conformance.model.run_model``) and
each layer it predicts is hashed on its own: the errors and queries, the feedback buffer, the
feedback vertices' bounds, reasons and alternatives (``VertexRecord``), the polygons GL may
return besides (``optional_feedback``), the pixels, their bounds and reasons, and what the
model left unmodelled.  A rewrite that keeps every answer leaves every hash as it was; each
difference ``--compare`` prints is either a named bug fix or a regression.
"""

from __future__ import annotations

import argparse
import fnmatch
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from conformance.catalogue import all_cases  # noqa: E402
from conformance.model import ModelRun, run_model  # noqa: E402
from conformance.scene import decode  # noqa: E402


def _digest(*parts: Any) -> str:
    h = hashlib.sha256()
    for part in parts:
        if isinstance(part, np.ndarray):
            h.update(str(part.dtype).encode() + str(part.shape).encode() + np.ascontiguousarray(part).tobytes())
        else:
            h.update(repr(part).encode())
    return h.hexdigest()[:16]


def _record(record: Any) -> list[Any]:
    if record is None:
        return [None]
    fields = ("batch_vertex", "lo", "hi", "reasons", "unflat", "unflat_lo", "unflat_hi", "droppable",
              "opposite_lo", "opposite_hi", "opposite_unflat_lo", "opposite_unflat_hi")
    values = [getattr(record, name) for name in fields]
    return [v.tobytes() if isinstance(v, np.ndarray) else v for v in values]


def layers(run: ModelRun) -> dict[str, str]:
    """One hash per predicted layer of a model run."""
    obs = run.observation
    feedback = None if obs.feedback is None else [(item.kind, item.vertices.tobytes(), item.value)
                                                  for item in obs.feedback]
    return {
        "errors": _digest(obs.errors, obs.queries),
        "feedback": _digest(feedback, obs.feedback_overflow),
        "records": _digest([_record(r) for r in run.vertex_records]),
        "optional": _digest([(i.kind, i.vertices.tobytes()) for i in run.optional_items],
                            [_record(r) for r in run.optional_records]),
        "pixels": _digest(obs.pixels),
        "bounds": _digest(run.pixel_lo, run.pixel_hi),
        "reasons": _digest(run.pixel_reasons),
        "unmodelled": _digest(run.unmodelled),
    }


def hashes(profiles: list[str], pattern: str) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {}
    for case in all_cases():
        if not fnmatch.fnmatchcase(case.id, pattern):
            continue
        scene = decode(case.scene, case.id)
        for profile in profiles:
            try:
                out[f"{profile}:{case.id}"] = layers(run_model(scene, rasterizer=profile))
            except Exception as error:  # noqa: BLE001 - a raising case is an answer too
                out[f"{profile}:{case.id}"] = {"raised": f"{type(error).__name__}: {error}"}
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path)
    parser.add_argument("--compare", type=Path)
    parser.add_argument("--profiles", default="llvmpipe,softpipe")
    parser.add_argument("--select", default="*")
    args = parser.parse_args()
    now = hashes(args.profiles.split(","), args.select)
    if args.out:
        args.out.write_text(json.dumps(now, indent=1, sort_keys=True))
    if args.compare:
        before = json.loads(args.compare.read_text())
        differ = 0
        for key in sorted(now):
            if key not in before:
                print(f"{key}: new (not in {args.compare})")
            elif before[key] != now[key]:
                differ += 1
                changed = sorted(k for k in set(before[key]) | set(now[key]) if before[key].get(k) != now[key].get(k))
                print(f"{key}: {', '.join(changed)}")
        print(f"{len(now)} case runs compared, {differ} differ")
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
