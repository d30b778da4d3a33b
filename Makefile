# Everything runs from here on a fresh machine: `make demo` and `make test` install what they
# need (a Python venv with pinned packages; libclang for the `fmi` crate's bindings).

VENV   := .venv
PYTHON := $(VENV)/bin/python
CARGO  ?= cargo
DIST   := dist
OUT    := out

.PHONY: all setup python libclang build fmus descriptions test test-rust test-python demo clean

all: fmus

setup: python libclang

python: $(VENV)/.installed
$(VENV)/.installed: requirements.txt
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

# bindgen (used by the `fmi` crate in tests/fmi-import) needs libclang; root installs it.
libclang:
	@if ! ldconfig -p | grep -q 'libclang\(-[0-9.]*\)\?\.so'; then \
		echo "installing libclang-dev for the fmi crate's bindings"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null; \
	fi

# The FMUs: release libraries packaged as dist/fmi2/<Model>.fmu and dist/fmi3/<Model>.fmu.
fmus:
	$(CARGO) build --release
	$(CARGO) run --release --quiet -p xtask -- package $(DIST)

# Regenerate the committed modeldescriptions/ from the built libraries.
descriptions: fmus
	$(CARGO) run --release --quiet -p xtask -- descriptions

# One release build of the whole workspace, reused by every test below.
test: setup
	$(CARGO) build --release --workspace
	$(CARGO) run --release --quiet -p xtask -- package $(DIST)
	$(MAKE) --no-print-directory test-rust test-python

test-rust:
	$(CARGO) test --release --workspace

test-python: python
	FMU_DIST=$(abspath $(DIST)) $(PYTHON) -m pytest -q tests/python

# The main job, for now: the report's Figure 7 experiment (bang-bang hub torque on the
# FlexibleBeam FMU) run by the harness with a scenario, as CSV and PNG.
demo: fmus
	mkdir -p $(OUT)
	./target/release/harness run $(DIST)/fmi2/FlexibleBeam.fmu --scenario systems/figure7.json \
		--observe FlexibleBeam.tau,FlexibleBeam.theta,FlexibleBeam.tip_deflection \
		--output $(OUT)/figure7.csv --plot $(OUT)/figure7.png

clean:
	rm -rf $(DIST) $(OUT)
	$(CARGO) clean
