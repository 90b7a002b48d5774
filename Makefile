# Two commands set everything up on a fresh Debian 12 machine:
#   make demo   builds and labels the embedded synthetic sample
#   make test   builds and runs every test (C++, Python, headless Blender)
BUILD ?= build
PYTHON ?= /usr/bin/python3
JOBS ?= 2
# Everything the build, the tests and the benchmarks use, from Debian's packages.
APT_PACKAGES := cmake g++ make libeigen3-dev pybind11-dev libopenexr-dev libgtest-dev \
                python3-dev python3-numpy python3-pytest blender clang libclang-rt-14-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export PYTHONPATH := $(CURDIR)/$(BUILD)/python

.PHONY: all deps build test test-cpp test-python test-blender demo bench bench-blender fixtures fuzz clean

all: build

deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing packages:" $$missing; \
	  $(SUDO) apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=$(PYTHON)
	cmake --build $(BUILD) -j $(JOBS)

# The installable add-on zip in dist/ (see build_addon.py).
.PHONY: addon
addon: build
	$(PYTHON) build_addon.py --no-build --build-dir $(BUILD)

test: build test-cpp test-python test-blender

test-cpp:
	cd $(BUILD) && ctest --output-on-failure --no-tests=error -j $(JOBS)

test-python:
	$(PYTHON) -m pytest -q tests/python

test-blender:
	$(PYTHON) tests/blender/run_blender_tests.py $(BUILD)

demo: build
	$(PYTHON) -m mocaplabel demo
	$(PYTHON) tools/addon_demo.py $(BUILD)

bench: build
	$(PYTHON) bench/speed.py

# Regenerates blend_fixtures/*.blend from blend_fixtures/make_fixtures.py (commit the result).
fixtures: build
	$(PYTHON) tests/blender/run_blender_script.py $(BUILD) blend_fixtures/make_fixtures.py

bench-blender: build
	$(PYTHON) tests/blender/run_blender_script.py $(BUILD) bench/blender_io.py

# libFuzzer runs of the file readers (clang, ASan, UBSan), FUZZ_SECONDS each,
# starting from the seed corpus the project's own writers made.
FUZZ_SECONDS ?= 60
FUZZ_BUILD ?= build-fuzz
fuzz: deps
	CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOCAPLABEL_FUZZ=ON \
	  -DMOCAPLABEL_BUILD_PYTHON=OFF -DMOCAPLABEL_BUILD_TESTS=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_c3d fuzz_trc
	for t in c3d trc; do \
	  mkdir -p $(FUZZ_BUILD)/corpus-$$t && \
	  $(FUZZ_BUILD)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -max_len=65536 \
	    -artifact_prefix=$(FUZZ_BUILD)/crash-$$t- $(FUZZ_BUILD)/corpus-$$t native/fuzz/corpus/$$t || exit 1; \
	done

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) dist
