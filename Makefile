# PepperTrace: every target sets itself up on first use (see scripts/setup.sh).
VENV     := .venv
PY       := $(VENV)/bin/python
STAMP    := $(VENV)/.peppertrace-setup
SETUP_IN := requirements.txt constraints.txt scripts/setup.sh setup.py pyproject.toml
export PYTHONDONTWRITEBYTECODE := 1

.PHONY: all setup test demo bench soak docs clean

all: test

$(STAMP): $(SETUP_IN)
	bash scripts/setup.sh

setup:
	bash scripts/setup.sh

test: $(STAMP)
	bash scripts/run_tests.sh

demo: $(STAMP)
	bash scripts/demo.sh

bench: $(STAMP)
	$(PY) -m peppertrace.bench

soak: $(STAMP)
	$(PY) -m pytest -m soak --run-soak test

docs: $(STAMP)
	$(VENV)/bin/peppertrace statecharts export --out docs/statecharts
	$(PY) -m peppertrace.apps.docs config docs/configuration.md
	$(PY) -m peppertrace.apps.docs architecture docs/ARCHITECTURE.md
	QT_QPA_PLATFORM=offscreen $(PY) -m peppertrace.apps.screenshot docs/gui.png

clean:
	rm -rf $(VENV) .cache build .pytest_cache
