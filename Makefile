# Two commands do everything on a fresh machine: `make train` and `make test`.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-$(shell cksum requirements.txt | cut -d' ' -f1)
RAY_STAMP := $(VENV)/.ray-$(shell cksum requirements-ray.txt | cut -d' ' -f1)
SB3_STAMP := $(VENV)/.sb3-$(shell cksum benchmarks/requirements-sb3.txt | cut -d' ' -f1)

.PHONY: install install-ray install-sb3 sweep sweep-ray environments published train test lab tensorboard notebooks solutions exercises benchmark benchmark-results learning-results lint clean

UV := $(VENV)/bin/uv

## uv installs what pip would, the same pinned releases, in about half the time (it fetches and unpacks
## in parallel), and like `pip --no-compile` leaves the ~21 000 files uncompiled: Python compiles a module when
## it is first imported and keeps it (make test makes sure it may).
$(STAMP): requirements.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet uv==0.13.15
	$(UV) pip install --quiet --python $(PY) -r requirements.txt
	$(UV) pip install --quiet --python $(PY) --no-deps -e .
	rm -f $(VENV)/.installed-* && touch $@

install: $(STAMP)

## The optional extra: Ray Tune for sweeps that scale out (make test needs it for tests/test_tune.py).
$(RAY_STAMP): $(STAMP) requirements-ray.txt
	$(UV) pip install --quiet --python $(PY) -r requirements-ray.txt
	rm -f $(VENV)/.ray-* && touch $@

install-ray: $(RAY_STAMP)

## Stable-Baselines3 (PyTorch, CPU): the peer of benchmarks/sb3_zoo.py and speed.py --sb3 (make test checks sb3_zoo.py).
## torch comes through pip, which reads the machine's own pip settings (here a CPU build kept on disk); uv reads no
## pip settings and would fetch PyPI's torch, a CUDA build of several GB. uv then adds the rest, torch's deps included.
$(SB3_STAMP): $(STAMP) benchmarks/requirements-sb3.txt
	$(PY) -m pip install --quiet --no-compile --no-deps $$(grep '^torch==' benchmarks/requirements-sb3.txt)
	$(UV) pip install --quiet --python $(PY) -r benchmarks/requirements-sb3.txt
	rm -f $(VENV)/.sb3-* && touch $@

install-sb3: $(SB3_STAMP)

## The main job: the tutorial's agent on Pendulum-v1, 200 episodes, then 5 test episodes.
train: install
	$(PY) -m ddpg_tf train --env Pendulum-v1 --episodes 200 --seed 0 --out runs/pendulum

## Everything CI runs, on two workers (conftest.py keeps each notebook's cells together; -n 0: one process).
## (env -u: where PYTHONDONTWRITEBYTECODE is set, as on this machine, no bytecode would be kept, and each of the
## suite's ~60 processes would compile TensorFlow's modules again.)
test: install install-ray install-sb3
	env -u PYTHONDONTWRITEBYTECODE $(PY) -m pytest -n 2 --dist loadgroup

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

## JupyterLab on the course; a double click opens a .py as a notebook (.jupyterlab/settings/overrides.json:
## defaults only, your own JupyterLab settings still win). More options: make lab ARGS="--port 8899 --no-browser"
lab: install
	$(UV) pip install --quiet --python $(PY) jupyterlab==4.6.6
	$(PY) -m jupyter lab --LabApp.app_settings_dir="$(CURDIR)/.jupyterlab/settings" \
		$(if $(filter 0,$(shell id -u)),--allow-root,) $(ARGS)

## Speed and memory against the tutorial's eager original (about 4 minutes; prints, stores nothing).
benchmark: install
	$(PY) benchmarks/speed.py

## The stored speed run of benchmarks/README.md: also SB3 (pip install -r benchmarks/requirements-sb3.txt), time to learn, scaling (about 12 minutes).
benchmark-results: install
	$(PY) benchmarks/speed.py --sb3 --time-to-learn --scaling --rounds 5 --json benchmarks/results/speed.json | tee benchmarks/results/speed.txt

## The learning tables of benchmarks/README.md: seeds 0-4, 200 episodes each, 10 test episodes, default and split_action_gradient (about 20 minutes).
learning-results: install
	$(PY) benchmarks/learning.py --seeds 0 1 2 3 4 --json benchmarks/results/learning.json
	$(PY) benchmarks/learning.py --seeds 0 1 2 3 4 --split-action-gradient --json benchmarks/results/learning_split.json

## The tutorial's first exercise as a sweep: learning rates, tau and noise, 3 seeds each (about 10 minutes).
sweep: install
	$(PY) -m ddpg_tf sweep --param actor_lr=0.0001,0.001,0.01 --param critic_lr=0.0002,0.002,0.02 \
		--param tau=0.001,0.005,0.05 --param noise_stddev=0.05,0.2,0.5 --seeds 0 1 2 --out runs/sweep

## The same sweep on Ray Tune: here by default, on a cluster with RAY_ADDRESS=auto (or ray://head:10001).
sweep-ray: install-ray
	$(PY) -m ddpg_tf sweep --engine ray $(if $(RAY_ADDRESS),--address $(RAY_ADDRESS),) \
		--param actor_lr=0.0001,0.001,0.01 --param critic_lr=0.0002,0.002,0.02 \
		--param tau=0.001,0.005,0.05 --param noise_stddev=0.05,0.2,0.5 --seeds 0 1 2 --out runs/sweep-ray

## Results across environments (benchmarks/README.md's table and plot; about 45 minutes; reruns skip finished runs).
environments: install
	$(PY) benchmarks/environments.py

## DDPG and TD3 with rl-baselines3-zoo's settings at its budgets (hours: LunarLander about 22 minutes a run on 2 cores,
## BipedalWalker more; each run checkpoints under runs/published/ and resumes; finished runs are skipped).
published: install
	$(PY) benchmarks/published_budgets.py

lint: install
	$(PY) -m ruff check ddpg_tf tests benchmarks

clean:
	rm -rf runs .pytest_cache .ruff_cache
