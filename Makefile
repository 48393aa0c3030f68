# Two commands do all set-up on a fresh machine: `make run` and `make test` (`make test-all`: every tier).
PY_BASE ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test test-all bench reproduce install clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PY_BASE) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[dev]"
	touch $(STAMP)

# The optional faces for other stacks (pyproject's interop extra), for `make test-all`.
INTEROP := $(VENV)/.installed-interop
$(INTEROP): $(STAMP)
	$(PY) -m pip install -q -e ".[dev,interop]"
	touch $(INTEROP)

install: $(STAMP)

run: $(STAMP)
	$(PY) -m cppomdp_rl +experiment=cjcc_debris

# The tiers: pyproject.toml's markers, docs/testing.md.
QUICK := not slow and not e2e and not results

test: $(STAMP)  # unit and quick integration tests
	$(PY) -m pytest tests -m "$(QUICK)"

test-all: $(STAMP) $(INTEROP)  # every test, every tier (what CI runs), the interop faces' too
	$(PY) -m pytest tests

bench: $(STAMP) $(INTEROP)
	$(PY) -m cppomdp_rl.bench.env_throughput --out bench_results/env_throughput.json
	$(PY) -m cppomdp_rl.bench.vec_env --out bench_results/vec_env.json
	$(PY) -m cppomdp_rl.bench.training --out bench_results/training.json
	$(PY) -m cppomdp_rl.bench.training --budget paper --batches 12 --out bench_results/training_paper.json
	$(PY) -m cppomdp_rl.bench.sensor_learners --out bench_results/sensor_learners.json
	$(PY) -m cppomdp_rl.bench.malloc --out bench_results/malloc.json

reproduce: $(STAMP)  # conf/study/reproduce_hour2.yaml: CJCC and DJCC at 3 seeds, then the benchmarks at seed 0
	$(PY) -m cppomdp_rl -m +study=reproduce_hour2 hydra/launcher=local_parallel
	$(PY) -m cppomdp_rl -m +study=reproduce_hour2 hydra/launcher=local_parallel \
	  '+study/reproduce=oc_muling,oc_debris,cc_muling,cc_debris,rc_muling,rc_debris' seed=0

clean:
	rm -rf $(VENV) outputs multirun bench_results
