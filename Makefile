# gripsim: `make demo` runs the main job, `make test` builds and runs every test.
# Both install the Debian packages they need first (tools/install-deps.sh, idempotent).
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps build test demo bench clean

deps:
	tools/install-deps.sh

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

demo: build
	tools/demo.sh $(BUILD_DIR)

bench: build
	tools/bench.sh $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR)
