# Two commands do all set-up on a fresh machine: `make run` and `make test`.
PY_BASE ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test bench reproduce install clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PY_BASE) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[dev]"
	touch $(STAMP)

install: $(STAMP)

run: $(STAMP)
	$(PY) -m cppomdp_rl +experiment=cjcc_debris

test: $(STAMP)
	$(PY) -m pytest tests

bench: $(STAMP)
	$(PY) -m cppomdp_rl.bench.env_throughput --out bench_results/env_throughput.json
	$(PY) -m cppomdp_rl.bench.training --out bench_results/training.json
	$(PY) -m cppomdp_rl.bench.training --budget paper --batches 12 --out bench_results/training_paper.json
	$(PY) -m cppomdp_rl.bench.sensor_learners --out bench_results/sensor_learners.json

reproduce: $(STAMP)
	$(PY) -m cppomdp_rl -m +study=reproduce hydra/launcher=local_parallel

clean:
	rm -rf $(VENV) outputs multirun bench_results
