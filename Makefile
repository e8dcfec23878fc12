# LiveCanvas for Blender. The two commands a user needs:
#   make demo   set up, build, and render the demo animation into out/demo/
#   make test   set up, build, and run every test (native, pure Python, inside Blender)
# and for performance work:
#   make bench  run the benchmarks, writing out/bench/results.json
# and for the thesis's results (docs/examples.md):
#   make examples  build and render every example into out/examples/ (frames, .blend, .mp4)

BLENDER ?= blender
# Debian's Python: the one Blender runs, with python3-numpy and python3-pytest.
PYTHON  ?= /usr/bin/python3
BUILD   ?= build
JOBS    ?= $(shell nproc)

.PHONY: all setup setup-bpy build build-py313 test test-py313 compat-table test-native test-sanitize test-python test-blender test-examples test-fuzz test-farm sweep-table fuzz fuzz-build demo examples bench docs-images snapshot-fixtures clean

all: build

setup:
	bash scripts/setup.sh

# One virtual environment per bpy release in blender_tests/bpy-requirements.txt (reused while
# its pins are unchanged), for the Blender version matrix of test-blender and bench.
setup-bpy: setup
	$(PYTHON) scripts/setup_bpy.py --build $(BUILD)

# The module must match the Python inside Blender, so ask Blender which one it runs.
$(BUILD)/CMakeCache.txt:
	@ver=$$($(BLENDER) -b --factory-startup --python-expr "import sys; print('LCPY=%d.%d' % sys.version_info[:2])" 2>/dev/null | sed -n 's/^LCPY=//p'); \
	test -n "$$ver" || { echo "could not ask '$(BLENDER)' for its Python version"; exit 1; }; \
	echo "Blender runs Python $$ver"; \
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIVECANVAS_PYTHON_VERSION=$$ver \
	      -DPython3_EXECUTABLE=/usr/bin/python$$ver

build: setup $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build setup-bpy
	$(MAKE) --no-print-directory test-native test-sanitize test-fuzz test-python test-blender test-examples test-py313 compat-table sweep-table

test-native:
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The native tests again, built with AddressSanitizer and UndefinedBehaviorSanitizer.
# UBSan's vptr check is off: CGAL's arrangement iterators (used by the Boolean set operations)
# downcast face handles by design, which that check reports inside CGAL's own headers.
test-sanitize:
	cmake -S . -B $(BUILD)-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	      -DLIVECANVAS_BUILD_PYTHON=OFF -DLIVECANVAS_BUILD_BENCH=OFF \
	      -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize=vptr -fno-sanitize-recover=undefined"
	cmake --build $(BUILD)-sanitize -j $(JOBS)
	cd $(BUILD)-sanitize && ctest --output-on-failure -j $(JOBS)

# libFuzzer harnesses (native/fuzz/), built with clang and ASan + UBSan over the whole core
# library. `make fuzz` runs each for FUZZ_SECONDS (60 by default) from its committed seed corpus,
# writing out/fuzz/results.json and any crash under out/fuzz/<harness>/; `make test` runs 2000
# inputs of each from a fixed seed (nearly the same on every machine), so that none of them can
# rot and a red smoke run means the code changed, not the dice.
FUZZ_SECONDS ?= 60
FUZZ_BUILD ?= $(BUILD)-fuzz
fuzz-build: setup
	cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
	      -DLIVECANVAS_BUILD_PYTHON=OFF -DLIVECANVAS_BUILD_BENCH=OFF -DLIVECANVAS_BUILD_TESTS=OFF -DLIVECANVAS_BUILD_FUZZ=ON \
	      -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
	cmake --build $(FUZZ_BUILD) -j $(JOBS)

fuzz: fuzz-build
	$(PYTHON) scripts/run_fuzz.py --build $(FUZZ_BUILD) --seconds $(FUZZ_SECONDS) --out out/fuzz

test-fuzz: fuzz-build
	$(PYTHON) scripts/run_fuzz.py --build $(FUZZ_BUILD) --runs 2000 --seed 1 --out $(FUZZ_BUILD)/smoke

# Plain pytest, no Blender: core/ on its own, and tests/ (the architecture checks, and frames
# rendered by the pure pipeline from saved snapshots, with the built native module).
test-python:
	$(PYTHON) -m pytest -q addon/livecanvas/core/tests
	LIVECANVAS_BUILD=$(BUILD) $(PYTHON) -m pytest -q tests

# Every Blender of the matrix: Debian's blender and each bpy environment (writes
# $(BUILD)/test-matrix.json).
test-blender:
	BLENDER=$(BLENDER) $(PYTHON) blender_tests/run.py --build $(BUILD)

# Each example's scene built and three frames rendered small, so that none of them can rot
# (`make examples` renders them whole).
test-examples:
	BLENDER=$(BLENDER) $(PYTHON) scripts/run_examples.py --build $(BUILD) --out $(BUILD)/examples-smoke --smoke

# The module for Python 3.13 (Blender 5.1+), built and tested in a Debian 13 root (scripts/py313.sh).
build-py313: setup
	bash scripts/py313.sh build $(BUILD)

test-py313: setup
	bash scripts/py313.sh test $(BUILD)

# docs/compatibility.md from the matrices the last test-blender and test-py313 recorded.
compat-table:
	$(PYTHON) scripts/compat_table.py --build $(BUILD)

# docs/reliability.md's bad-input sweep tables, from the results test-blender left in BUILD/sweep.
sweep-table:
	$(PYTHON) scripts/sweep_table.py --build $(BUILD)

# Render-farm tests: several `blender -b -a` processes on one shot sharing a folder, one killed
# mid-frame (also in make test), then whether Flamenco can be fetched to run the same through a
# real Manager and Workers; it cannot on these machines, and this target says so and fails
# (docs/farm.md).
test-farm: build
	BLENDER=$(BLENDER) $(PYTHON) blender_tests/run.py --build $(BUILD) -k test_farm
	$(PYTHON) scripts/flamenco_probe.py

demo: build
	BLENDER=$(BLENDER) $(PYTHON) scripts/render_demo.py --build $(BUILD) --out out/demo

# The thesis's results (docs/examples.md): 1280 x 720 frames, the .blend and an MP4 per example,
# then the pictures of docs/examples.md from them.
examples: build
	BLENDER=$(BLENDER) $(PYTHON) scripts/run_examples.py --build $(BUILD) --out out/examples
	$(PYTHON) scripts/make_example_images.py --examples out/examples --out docs/images/examples

bench: build setup-bpy
	BLENDER=$(BLENDER) $(PYTHON) scripts/run_bench.py --build $(BUILD) --out out/bench

# The pictures in docs/, rendered by the project itself.
docs-images: build
	$(PYTHON) scripts/make_textures.py
	$(PYTHON) scripts/make_doc_images.py --build $(BUILD) --out docs/images
	BLENDER=$(BLENDER) bash scripts/make_ui_screenshots.sh $(BUILD) docs/images
	BLENDER_USER_SCRIPTS=$(abspath $(BUILD))/blender_scripts $(BLENDER) -b --factory-startup --python-exit-code 1 \
	    --python scripts/make_style_gallery.py -- docs/images docs/styles.md

# The saved snapshots tests/ renders, and the bytes Blender made of them (after a change meant
# to change rendered bits).
snapshot-fixtures: build
	BLENDER_USER_SCRIPTS=$(abspath $(BUILD))/blender_scripts $(BLENDER) -b --factory-startup --python-exit-code 1 \
	    --python scripts/make_snapshot_fixtures.py -- tests/snapshots

clean:
	rm -rf $(BUILD) $(BUILD)-sanitize out
