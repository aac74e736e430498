# Set-up, scenario run and the full test suite; see README.md.
VENV := .venv
PY := $(VENV)/bin/python
FMU := target/fmu/VSHP.fmu

.PHONY: run test venv fmu model-description setup dist test-platforms wheel

# The venv is rebuilt when the pinned requirements or the package's metadata change.
# The package goes in editable (tests and commands run the checkout's code) and
# without its dependencies: the pinned set above is what the tests run with, the
# wheel's test (tests/platforms/test_wheel.py) resolves pyproject.toml's own.
$(VENV)/.installed: requirements-test.txt pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-test.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps -e .
	touch $@

# ANDES (the grid study's power system) generates its models' code on first use
# (~15-25 s); do it once here, again whenever the venv is reinstalled.
ANDES_CODE := $(HOME)/.andes/pycode/__init__.py
$(ANDES_CODE): $(VENV)/.installed
	$(VENV)/bin/andes prepare -q
	touch $@

venv: $(VENV)/.installed $(ANDES_CODE)

# build.rs packages the FMU as a side effect of the build.
fmu:
	cargo build --release

run: venv fmu
	$(PY) -m vshp run S1 --fmu $(FMU) --out results

# System packages and rustup targets (scripts/setup.sh: installs what is
# missing when run as root on Debian, else names it and stops).
setup:
	scripts/setup.sh

test: venv setup
	cargo fmt --check
	cargo clippy --all-targets -- -D warnings
	cargo build --release
	cargo test --release
	$(PY) -m pytest tests/python -q
	$(MAKE) test-platforms
	$(MAKE) robustness

# target/dist/VSHP.fmu and Generator.fmu with the binaries of every platform
# (README.md, Platforms); `cargo build --release` stays native-only.
dist: venv setup
	scripts/dist.sh

# The Python package as a wheel carrying both dist FMUs (python/vshp/fmus/, git-ignored,
# holds them only while the wheel is built): dist/vshp-<version>-py3-none-any.whl.
VERSION := $(shell sed -n 's/^__version__ = "\(.*\)"/\1/p' python/vshp/__init__.py)
wheel: venv dist
	rm -rf build python/vshp/fmus dist/vshp-*.whl
	mkdir -p python/vshp/fmus
	cp target/dist/VSHP.fmu target/dist/Generator.fmu python/vshp/fmus/
	$(PY) -m pip wheel --quiet --disable-pip-version-check --no-deps -w dist .
	rm -rf build python/vshp/fmus
	@echo "wheel: dist/vshp-$(VERSION)-py3-none-any.whl"

# Each dist binary run by the C host natively, under Wine and under qemu; the wheel
# installed in a fresh venv and run from outside the checkout.
test-platforms: wheel
	$(PY) -m pytest tests/platforms -q

# Refresh the committed copy of the generated modelDescription.xml.
model-description: fmu
	python3 -c "import zipfile; open('modelDescription/modelDescription.xml', 'wb').write(zipfile.ZipFile('$(FMU)').read('modelDescription.xml'))"
	python3 -c "import zipfile; open('modelDescription/Generator.xml', 'wb').write(zipfile.ZipFile('target/fmu/Generator.fmu').read('modelDescription.xml'))"

# The reference results every FMU carries (FMI-LS-REF, README.md "Reference results
# and the cross-check set"): generated from the built FMUs into the committed
# modelDescription/reference/<FMU>/, then packaged into extra/ by the rebuild. Run it
# whenever a result changes (tests/python/test_reference_results.py fails until then).
.PHONY: reference-results xc
reference-results: venv fmu
	$(PY) -m vshp reference-results --fmu-dir target/fmu --out modelDescription/reference
	cargo build --release

# The FMI cross-check set of both FMUs, from the references they carry:
# target/xc/fmus/2.0/{cs,me}/<platform>/vshp/<version>/<FMU>/ (replayed by tests/python/test_xc.py).
xc: venv fmu
	$(PY) -m vshp xc --fmu-dir target/fmu --out target/xc

# Benchmarks (docs/performance.md; not part of `make test`): criterion micro-benchmarks,
# the Rust FMI host, scipy and FMPy side by side; report in target/bench/report.md.
.PHONY: bench
# BASELINE=path/to/VSHP.fmu (e.g. one built from an earlier commit) adds S2
# with that FMU, timed in the same run, to the report.
bench: venv fmu
	cargo bench --bench plant
	VSHP_BASELINE_FMU=$(BASELINE) cargo bench --bench fmu_host
	$(PY) -m vshp bench --fmu $(FMU) $(if $(BASELINE),--baseline $(BASELINE)) --out target/bench/report.md

# Robustness (docs/robustness.md), part of `make test`: bounded
# libFuzzer runs (FUZZ_SECONDS per target, default 60), a 6 h soak alone in
# its process (VmRSS is its own), valgrind memcheck over an FMPy run.
# `make soak VSHP_SOAK_HOURS=24` is the full 24 h soak (about 1-3 minutes).
.PHONY: robustness fuzz soak valgrind
robustness: fuzz valgrind
	VSHP_SOAK_HOURS=6 $(MAKE) soak

fuzz:
	scripts/fuzz.sh

soak:
	VSHP_SOAK_HOURS=$${VSHP_SOAK_HOURS:-24} cargo test --release --test robustness soak_full -- --ignored --exact --nocapture

valgrind: venv fmu
	scripts/valgrind_fmpy.sh

# Paper reproduction (docs/model.md §11; not part of `make test`, whose pytest run
# already covers the pipeline in tests/python/test_analysis_*.py): S1-S3,
# F1, claim 8 and, once the FMU has Model Exchange, E1-E3. Figures in
# docs/figures/, CSV/JSON in results/paper/, report docs/paper-reproduction.md.
.PHONY: paper
paper: venv fmu
	$(PY) -m vshp paper --fmu $(FMU) paper --out results/paper --figures docs/figures --doc docs/paper-reproduction.md

# Grid study, both systems. IEEE 14-bus (docs/grid-study.md): the variable speed unit
# (Generator.fmu as the converter + VSHP.fmu), the conventional unit (GENROU + HYGOV)
# and the plant at fixed speed at bus 8; the core set, the sweeps, the overloads, the
# effective inertia, the unit's capability, the checks and the HELICS variant. Nordic
# 44 at 50 Hz (docs/grid-study-50hz.md): the same units in the trip, the frequency
# reserves (FFR, FCR-D) with their capacity searches, best efficiency, the K_f x H_v
# and T_f sweeps, the system's checks. Summary in results/grid/, figures in
# docs/figures/grid/. About 35 + 40 minutes on a 2-core machine (the docs say what was
# measured); GRID_JOBS runs at a time (default: cores).
.PHONY: grid grid-subset grid-ieee14 grid-nordic44 grid-pump
grid: grid-ieee14 grid-nordic44
	$(MAKE) grid-pump

grid-ieee14: venv fmu
	$(PY) -m vshp grid study --out results/grid --figures docs/figures/grid --doc docs/grid-study.md

grid-nordic44: venv fmu
	$(PY) -m vshp grid study50 --out results/grid --figures docs/figures/grid/nordic44 --doc docs/grid-study-50hz.md

# The unit pumping (docs/model.md §16) on both systems; `make grid` runs it after
# the two studies whose pages it adds its sections to (about 30 minutes).
grid-pump: venv fmu
	$(PY) -m vshp grid pump --out results/grid --doc docs/grid-study.md --doc50 docs/grid-study-50hz.md

# The representative subset CI runs (every unit and event once, shortened; the same
# checks and report), into target/grid-subset/ so the committed study is untouched.
grid-subset: venv fmu
	$(PY) -m vshp grid study --subset --out target/grid-subset/results --figures target/grid-subset/figures --doc target/grid-subset/grid-study.md
	$(PY) -m vshp grid study50 --subset --out target/grid-subset/results --figures target/grid-subset/figures/nordic44 --doc target/grid-subset/grid-study-50hz.md
	$(PY) -m vshp grid pump --subset --out target/grid-subset/results --doc target/grid-subset/grid-study.md --doc50 target/grid-subset/grid-study-50hz.md

# The unit in a grid (docs/model.md §12, §12a, §13; not part of `make test`,
# whose pytest run covers the same FMU functions): the best-efficiency figure
# and table over heads and powers, and the converter's frequency event.
.PHONY: grid-unit-figures
grid-unit-figures: venv fmu
	$(PY) -m vshp grid-unit-figures --fmu $(FMU) --figures docs/figures --out results/grid_unit
	$(PY) -m vshp pump-map --fmu $(FMU) --figures docs/figures
