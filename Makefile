# homeskills — two commands do everything: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test bench setup clean docs wheel-check cluster-check

$(STAMP): pyproject.toml .ci/system-deps
	bash .ci/system-deps
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test,viz]'
	touch $(STAMP)

setup: $(STAMP)

demo: $(STAMP)
	$(PY) -m executive.demo

test: $(STAMP)
	$(PY) -m pytest -q -n 2 --dist loadfile

bench: $(STAMP)
	$(PY) -m benchmarks.run

# the same small sweep on loky, a Dask LocalCluster and a local Ray runtime; reports must match
cluster-check: $(STAMP)
	$(PY) -m pip install -q -e '.[cluster]'
	$(PY) -m benchmarks.cluster_check

docs: $(STAMP)
	$(PY) -m executive.docs

# build the wheel, install it in a fresh venv outside the repo, run the installed commands there
wheel-check:
	PYTHON=$(PYTHON) bash .ci/wheel-check

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
