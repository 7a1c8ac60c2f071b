# Every target installs what it needs: Debian packages (libclang-dev for the fmi
# crate's bindgen, valgrind for the memory checks, mingw-w64 and Wine for the win64
# binaries and their tests, the aarch64 cross gcc, its libc and qemu-user for the
# aarch64-linux test), the Rust windows-gnu and aarch64 targets, the Python virtual
# environment with pinned versions (it holds zig and cargo-zigbuild, which link the
# Linux binaries), and the Rust crates (through cargo).

SHELL   := /bin/bash
VENV    := .venv
PY      := $(VENV)/bin/python
CARGO   ?= cargo
APT_PKGS := libclang-dev valgrind libtbb12 gcc-mingw-w64-x86-64 wine64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
FMUS    := target/fmu/BpvPlant.fmu target/fmu/BpvController.fmu
WIN_TARGET := x86_64-pc-windows-gnu
ARM_TARGET := aarch64-unknown-linux-gnu
# The cargo package of the Rust year master (as YEAR_PACKAGE in experiments/studies/year/tasks.py).
YEAR_PACKAGE := cosim
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all run paper year year-thermal sites design test bench fuzz windows fmus deps venv lint rust-test py-test clean

all: fmus

## The main job: build the FMUs, co-simulate the design day for the three
## strategies, print the energy budget, write results/design_day/.
run: deps venv fmus
	$(PY) -m experiments run

## The paper's studies (section 10 of MODEL.md): results/paper/.
paper: deps venv fmus
	$(PY) -m experiments paper

## The year-round study at Greensboro (pvlib's TMY3 file): A, B and dual-mode for 365
## days through the Rust year master, results/year/.
year: deps venv fmus
	$(CARGO) build --release -q -p $(YEAR_PACKAGE) --bin year
	$(PY) -m experiments year

## The year with BpvThermal coupled (f_T -> bio_scale), without and with cooling:
## results/year/thermal/ and results/year/thermal_cooling/.
year-thermal: deps venv fmus
	$(CARGO) build --release -q -p $(YEAR_PACKAGE) --bin year
	$(PY) -m experiments year --thermal --no-diffuse-runs --out results/year/thermal
	$(PY) -m experiments year --thermal --cooling --no-diffuse-runs --out results/year/thermal_cooling

## The year at each of pvlib's TMY3 sites: results/sites/.
sites: deps venv fmus
	$(CARGO) build --release -q -p $(YEAR_PACKAGE) --bin year
	$(PY) -m experiments sites

## Should the array track? The ceiling, the best fixed tilt and every strategy per site
## and tube spacing (MODEL.md section 13): results/design/.
design: deps venv fmus
	$(CARGO) build --release -q -p $(YEAR_PACKAGE) --bin year
	$(PY) -m experiments design

## Every test: formatting and lints (Rust and Python), Rust unit and black-box tests, FMPy tests.
test: deps venv lint fmus rust-test py-test

## Performance figures: Rust benchmarks through the fmi crate (plant, controller,
## coupled design day, year-long run), then the Python side (reference vs FMUs, FMPy split,
## speed-up measured side by side, make paper's wall time, the executor's scaling on 1 and 2
## workers, local and Dask). Prints figures, asserts nothing.
bench: deps venv fmus
	$(CARGO) run --release -q -p cosim --bin bench -- --json target/bench/rust.json
	$(CARGO) build --release -q -p $(YEAR_PACKAGE) --bin year
	$(PY) -m experiments bench --rust-json target/bench/rust.json --paper --scaling --year --design

## Longer property-based fuzzing than the bounded run in `make test`.
fuzz: deps fmus
	PROPTEST_CASES=20000 $(CARGO) test --release -p fmu-export --test fuzz_sequences
	PROPTEST_CASES=10000 $(CARGO) test --release -p importer-tests --test fuzz_models

## The win64 binaries only: package the FMUs and run the Windows tests (PE tables, the
## C master under Wine). They are part of `make test` too.
windows: deps venv fmus
	$(PY) -m pytest tests/test_windows.py -q -rs

# venv: it holds cargo-zigbuild and zig, with which build-fmu links the Linux binaries.
fmus: deps venv
	$(CARGO) run --release -p build-fmu

deps:
	@missing=""; for p in $(APT_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@# The win64 binaries need Rust's windows-gnu std; where it cannot be downloaded,
	@# build-fmu packages linux64 only and says why, so this never fails the build.
	@if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed | grep -qx $(WIN_TARGET); then \
	  echo "adding the Rust target $(WIN_TARGET)"; \
	  timeout 600 rustup target add $(WIN_TARGET) || echo "rustup could not add $(WIN_TARGET): the FMUs get linux64 binaries only"; \
	fi
	@if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed | grep -qx $(ARM_TARGET); then \
	  echo "adding the Rust target $(ARM_TARGET)"; \
	  timeout 600 rustup target add $(ARM_TARGET) || echo "rustup could not add $(ARM_TARGET): the FMUs get no aarch64-linux binaries"; \
	fi

venv: $(VENV)/.installed

# The project itself editable on top of the pinned list, so that `import experiments` and the
# `bpv-experiments` command work from any directory.
$(VENV)/.installed: requirements.txt pyproject.toml
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q --disable-pip-version-check -r requirements.txt
	$(VENV)/bin/pip install -q --disable-pip-version-check --no-deps -e .
	touch $@

PY_SOURCES := experiments tests/*.py

lint: venv
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	$(VENV)/bin/ruff format --check $(PY_SOURCES)
	$(VENV)/bin/ruff check $(PY_SOURCES)

rust-test: fmus
	$(CARGO) test --workspace

py-test: venv fmus
	$(PY) -m pytest tests -q -rs

clean:
	$(CARGO) clean
	rm -rf $(VENV) results/design_day
