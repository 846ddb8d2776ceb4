# Thin wrapper: `make demo` runs the main job, `make test` builds and runs every test.
# Both install the dependencies first (scripts/setup.sh, apt only, idempotent).
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: setup build demo test bench clean

setup:
	bash scripts/setup.sh

build: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/apps/mop/mop demo --quick --out $(BUILD)/demo

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/apps/mop/mop bench features --json

clean:
	rm -rf $(BUILD)
