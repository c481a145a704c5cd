# Two commands do everything on a fresh machine: `make train` and `make test`.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-$(shell cksum requirements.txt | cut -d' ' -f1)

.PHONY: install train test lab tensorboard notebooks solutions exercises benchmark learning-results lint clean

$(STAMP): requirements.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps -e .
	rm -f $(VENV)/.installed-* && touch $@

install: $(STAMP)

## The main job: the tutorial's agent on Pendulum-v1, 200 episodes, then 5 test episodes.
train: install
	$(PY) -m ddpg_tf train --env Pendulum-v1 --episodes 200 --seed 0 --out runs/pendulum

## Everything CI runs.
test: install
	$(PY) -m pytest

## Re-execute every course notebook in full (real runs) and write the outputs into the .ipynb files.
notebooks: install
	DDPG_QUICK=0 $(PY) tools/execute_notebooks.py notebooks/[0-9]*.py

## Re-execute every worked solution in full, then regenerate the exercises from them.
solutions: install
	DDPG_QUICK=0 $(PY) tools/execute_notebooks.py solutions/[0-9]*.py
	$(PY) tools/make_exercises.py

## Regenerate exercises/ from solutions/ (the exercises are never edited by hand).
exercises: install
	$(PY) tools/make_exercises.py

## TensorBoard on the logs of `python -m ddpg_tf train --logdir runs/logs ...` (or train(logdir=...)).
tensorboard: install
	$(PY) -m tensorboard.main --logdir runs --bind_all

lab: install
	$(PY) -m pip install --quiet jupyterlab==4.6.6
	$(PY) -m jupyter lab $(if $(filter 0,$(shell id -u)),--allow-root,)

## Speed and memory against the tutorial's eager original (about 4 minutes).
benchmark: install
	$(PY) benchmarks/speed.py --json benchmarks/results/speed.json

## The README's learning table: seeds 0, 1, 2, 200 episodes each, 10 test episodes (about 10 minutes).
learning-results: install
	$(PY) benchmarks/learning.py --seeds 0 1 2 --json benchmarks/results/learning.json

lint: install
	$(PY) -m ruff check ddpg_tf tests benchmarks

clean:
	rm -rf runs .pytest_cache .ruff_cache
