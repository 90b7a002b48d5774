# Two commands set everything up on a fresh Debian 12 or 13 machine:
#   make demo   builds and labels the embedded synthetic sample
#   make test   builds and runs every test (C++, Python, headless Blender on every Blender here)
# The project itself is a pip-installable package (pyproject.toml); `make build` installs it
# into .venv (Python 3.11): .venv/bin/mocaplabel is the command line.
SYSTEM_PYTHON := /usr/bin/python3
PYTHON := .venv/bin/python
NATIVE_BUILD := build/native
JOBS ?= 2
export CMAKE_BUILD_PARALLEL_LEVEL := $(JOBS)
DEBIAN := $(shell cut -d. -f1 /etc/debian_version 2>/dev/null)
# libFuzzer's runtime is versioned with Debian's default clang: 14 on Debian 12, 19 on 13.
CLANG_RT := libclang-rt-$(if $(filter 12,$(DEBIAN)),14,19)-dev
# What the build, the tests and the benchmarks need from Debian: the C++ toolchain and
# libraries, the system Python Debian's Blender runs (with numpy and pytest), Blender,
# clang for the fuzzers, the X and GL client libraries bpy loads even headless, and a virtual
# screen for the README's picture (make readme-image).
APT_PACKAGES := cmake g++ make libeigen3-dev libopenexr-dev libgtest-dev \
                python3-dev python3-venv python3-numpy python3-pytest blender clang $(CLANG_RT) \
                libx11-6 libxi6 libxrender1 libxxf86vm1 libxfixes3 libxkbcommon0 libsm6 libgl1 \
                xvfb xauth libgl1-mesa-dri
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps build test lint readme-image test-cpp test-python test-blender demo bench bench-blender fixtures fuzz sanitize clean

all: build

deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing packages:" $$missing; \
	  $(SUDO) apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q --no-install-recommends $$missing; \
	fi

# .venv with the project and its test extras (tools/python_envs.py); the C++ tests in build/native.
build: deps
	$(SYSTEM_PYTHON) tools/python_envs.py build

# The installable add-on zips in dist/, one per Python a Blender runs (see build_addon.py).
.PHONY: addon
addon: build
	$(PYTHON) build_addon.py

test: build lint test-cpp test-python test-blender

# Style, by the pinned linters of the test extras: ruff (pyproject.toml) on the Python,
# clang-format (.clang-format) on the C++.
CPP_SOURCES = $(shell git ls-files 'native/*.cpp' 'native/*.hpp' 'tests/cpp/*.cpp' 'tests/cpp/*.hpp')
lint: build
	.venv/bin/ruff check .
	.venv/bin/clang-format --dry-run --Werror $(CPP_SOURCES)

test-cpp:
	cd $(NATIVE_BUILD) && ctest --output-on-failure --no-tests=error -j $(JOBS)

test-python:
	$(PYTHON) -m pytest -q tests/python

# Debian's blender and the bpy releases of tests/blender/blenders.py, one line each.
test-blender:
	$(PYTHON) tests/blender/run_blender_tests.py

demo: build
	$(PYTHON) -m mocaplabel demo
	$(PYTHON) tools/addon_demo.py

# docs/images/labeled_take.png: Debian's Blender in a real window under Xvfb, on the demo's scene.
readme-image: demo
	$(PYTHON) tools/readme_screenshot.py

bench: build
	$(PYTHON) bench/speed.py

# Regenerates blend_fixtures/*.blend from blend_fixtures/make_fixtures.py (commit the result).
fixtures: build
	$(PYTHON) tests/blender/run_blender_script.py blend_fixtures/make_fixtures.py

bench-blender: build
	$(PYTHON) tests/blender/run_blender_script.py bench/blender_io.py

# The core, the module and the C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer
# (no recovery, index checks on) in build-sanitize/; then ctest, the Python tests on the sanitized
# module and the CLI over raw takes made from ../shared/data (tools/sanitize.py), failing on any
# report. Leaves build-sanitize/bin/mocaplabel, the CLI under the sanitizers.
SANITIZE_BUILD := build-sanitize
sanitize: build
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
	  -DMOCAPLABEL_SANITIZE=ON \
	  -DPython_EXECUTABLE=$(CURDIR)/$(PYTHON) -Dpybind11_DIR=$$($(PYTHON) -m pybind11 --cmakedir)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	$(PYTHON) tools/sanitize.py $(SANITIZE_BUILD)

# libFuzzer runs (clang, ASan, UBSan, index checks) of the file readers, from the seed corpus the
# project's own writers made, and of both labelers on takes decoded from bytes; FUZZ_SECONDS each.
FUZZ_SECONDS ?= 60
FUZZ_BUILD ?= build-fuzz
fuzz: deps
	CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOCAPLABEL_FUZZ=ON \
	  -DMOCAPLABEL_BUILD_PYTHON=OFF -DMOCAPLABEL_BUILD_TESTS=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_c3d fuzz_trc fuzz_labeler
	for t in c3d trc labeler; do \
	  mkdir -p $(FUZZ_BUILD)/corpus-$$t native/fuzz/corpus/$$t && \
	  $(FUZZ_BUILD)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -max_len=65536 \
	    -artifact_prefix=$(FUZZ_BUILD)/crash-$$t- $(FUZZ_BUILD)/corpus-$$t native/fuzz/corpus/$$t || exit 1; \
	done

clean:
	rm -rf build $(FUZZ_BUILD) $(SANITIZE_BUILD) dist .venv
