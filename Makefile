# cloudsig: the two Quick-start commands (`make reproduce`, `make test`) and the rest.
VENV ?= .venv
STAMP := $(VENV)/.cloudsig-installed
export PATH := $(abspath $(VENV))/bin:$(PATH)
JOBS ?= 2
# pytest-xdist workers of `make test`: whole test modules go to the workers (--dist loadscope),
# so a module's fixtures run once. TEST_JOBS=0 runs the suite in one process.
TEST_JOBS ?= $(JOBS)

.PHONY: setup reproduce test test-all test-cluster figures report bench bench-features bench-workflow fuzz weka-parity check-determinism lint clean dry-run

setup: $(STAMP)

$(STAMP): requirements.txt pyproject.toml tools/setup-env.sh
	VENV=$(VENV) tools/setup-env.sh
	touch $(STAMP)

reproduce: $(STAMP)  ## set up and run the whole study on the embedded dataset
	snakemake -j$(JOBS)

test: $(STAMP)  ## set up and run the test suite (includes the small end-to-end workflow)
	python -m pytest -m "not cluster" -q -n $(TEST_JOBS) --dist loadscope

test-fast: $(STAMP)
	python -m pytest -m "not slow and not cluster" -q

test-cluster: $(STAMP)  ## the small workflow on a one-node SLURM cluster on localhost (root, Debian; ~5-10 min)
	python -m pytest tests/cluster -m cluster -q

figures: $(STAMP)
	snakemake -j$(JOBS) figures

report: $(STAMP)
	snakemake -j$(JOBS)
	snakemake --report results/report.html

bench: $(STAMP)  ## per object, against points and population, and the last run's stages -> results/benchmarks/
	python -m cloudsig.cli bench all --config config.yaml

bench-features: $(STAMP)  ## per-object feature timings only
	python -m cloudsig.cli bench features --config config.yaml

fuzz: $(STAMP)  ## 10 000 mutated files of every format through the readers -> results/benchmarks/fuzz.json
	python -m cloudsig.cli fuzz --cases 10000 --workers $(JOBS)

weka-parity: $(STAMP)  ## real Weka 3.6 beside cloudsig on the matrices, repeated CV -> results/reports/weka_parity.md
	snakemake -j$(JOBS) matrices
	python -m cloudsig.cli weka-parity

check-determinism: $(STAMP)  ## every 15th embedded object under other CPUs' kernels: does any stored value differ?
	cloudsig check-determinism --config config.yaml --every 15 -j $(JOBS)

bench-workflow: $(STAMP)  ## per-stage table of the last `snakemake` run here (results/benchmarks/rules)
	python tools/bench-workflow.py --cores $(JOBS)

dry-run: $(STAMP)
	snakemake -n -j$(JOBS)

lint: $(STAMP)
	snakemake --lint

clean:
	rm -rf results/* .snakemake
	git checkout -- results/README.md
