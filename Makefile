# The README's two commands: `make report` (the suite on the default backend) and `make test`.
# Both do all set-up on a fresh Debian machine: libosmesa6 (apt-get, as root) and a .venv.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
JOBS   ?= 2

.PHONY: install system-deps report bench test test-slow mutants clean

system-deps:
	@./tools/system-deps.sh

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

install: system-deps $(VENV)/.installed

report: install
	$(PY) -m conformance run --jobs $(JOBS) --out reports/latest

bench: install
	$(PY) -m conformance bench --out reports/bench

test: install
	$(PY) -m pytest -q -n $(JOBS)

# The long property-based runs (10,000 random lighting states against a 50-digit reference).
test-slow: install
	$(PY) -m pytest -q -n $(JOBS) -m slow tests/test_bounds.py

# The mutation gate (tools/mutants.py): each planted bug, in a scratch copy of the tree, must make
# its catalogue slice on osmesa-llvmpipe exit 1 with fails (or its unit tests fail).  About 10
# min on 2 cores: not in test-slow, which with make test takes 15 of CI's 20.
mutants: install
	$(PY) tools/mutants.py

clean:
	rm -rf $(VENV) reports/latest reports/bench
