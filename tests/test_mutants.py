"""The mutation gate's list cannot drift silently: each mutant's old text occurs exactly once
in its file (tools/mutants.py; ``make mutants`` runs the gate)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("mutants", ROOT / "tools" / "mutants.py")
assert _spec is not None and _spec.loader is not None
mutants = importlib.util.module_from_spec(_spec)
sys.modules["mutants"] = mutants      # dataclasses look their module up there
_spec.loader.exec_module(mutants)


@pytest.mark.parametrize("mutant", mutants.MUTANTS, ids=lambda m: m.name)
def test_each_mutants_old_text_occurs_once(mutant: object) -> None:
    text = (ROOT / mutant.file).read_text()   # type: ignore[attr-defined]
    assert text.count(mutant.old) == 1, mutant.name   # type: ignore[attr-defined]
    assert mutant.old != mutant.new and (mutant.select or mutant.tests)   # type: ignore[attr-defined]
