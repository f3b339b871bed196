# gripsim: `make demo` runs the main job, `make test` builds and runs every test.
# Both install the Debian packages they need first (tools/install-deps.sh, idempotent).
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps build test demo reference fidelity engines bench clean check-hardening reliability loop

deps:
	tools/install-deps.sh

# The benchmark programs are built by `make bench` only (they are half a minute of CI's build).
build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DGRIPSIM_BUILD_BENCH=OFF
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

demo: build
	tools/demo.sh $(BUILD_DIR)

# The reference campaign and report from scratch (tools/reference.sh), and the physics
# oracle's convergence study and friction-law ramp for each engine (results/fidelity/, and
# results/fidelity/mujoco/).
reference: build
	tools/reference.sh $(BUILD_DIR)

# The probability and wrench studies' grips include the MPEG-7 silhouettes of tests/data/mpeg7 (110 mm).
FIDELITY_SHAPES = $(addprefix --shape ,$(sort $(wildcard tests/data/mpeg7/*.png)))
fidelity: build
	$(BUILD_DIR)/gripsim fidelity --out results/fidelity $(FIDELITY_SHAPES)
	$(BUILD_DIR)/gripsim fidelity --engine mujoco --out results/fidelity/mujoco $(FIDELITY_SHAPES)
	$(BUILD_DIR)/gripsim fidelity --studies wrench --out results/fidelity $(FIDELITY_SHAPES)
	$(BUILD_DIR)/gripsim fidelity --studies wrench --engine mujoco --out results/fidelity/mujoco $(FIDELITY_SHAPES)

# The two-engine campaign (tools/engines.sh): every trial in Bullet and in MuJoCo,
# results/engines/ with the report's Two engines section and snapshots of the disagreements.
engines: build
	tools/engines.sh $(BUILD_DIR)

# Closing the loop (tools/loop.sh): weights learned on seven shapes, the other seven
# ranked by the sum and by them; results/loop/summary.md.
loop: build
	tools/loop.sh $(BUILD_DIR)

bench: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DGRIPSIM_BUILD_BENCH=ON
	cmake --build $(BUILD_DIR) -j$(JOBS)
	tools/bench.sh $(BUILD_DIR)

# Hardening: the whole test suite built with AddressSanitizer (leaks included) and
# UBSan, then each libFuzzer harness for FUZZ_SECONDS (tools/fuzz.sh; clang). .ci/run calls it
# after `make test`.
ASAN_DIR ?= build-asan
FUZZ_SECONDS ?= 20
# LeakSanitizer is on: leaks inside system libraries we do not own are listed, with the
# reason, in tests/lsan.supp (OSMesa's per-buffer state, measured).
SANITIZER_ENV = ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Left out of the sanitizer run: tests of physics figures over dozens of whole trials (the
# convergence checks, the golden export over job counts, the Coulomb ramps in four directions),
# whose code paths the sanitized physics and campaign tests run too; they cost two minutes
# under ASan. The README's printed examples too: they compare a trial's digits with the
# Release build's, which the plain run checks; their commands run sanitized in the
# command-line tests. And two checks of text and arithmetic over every built-in shape (the
# README's options, S3, S4 and G1 recomputed from configurations.csv), whose code the
# sanitized ranking and command-line tests run.
ASAN_SKIP = ^(Fidelity\.(DefaultSettings|MujocoDefaults).*|DeterminismGolden\..*|Engines/EnginePhysics\.CoulombRampThroughTheHandInFourDirections/.*|Readme\.(EveryCommandExample|EveryOptionOfEveryCommand).*|RankingTables\.S3S4G1Recomputed.*)$$

check-hardening: deps
	cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Release -DGRIPSIM_SANITIZE=ON -DGRIPSIM_BUILD_BENCH=OFF
	cmake --build $(ASAN_DIR) -j$(JOBS)
	cd $(ASAN_DIR) && $(SANITIZER_ENV) ctest --output-on-failure -j$(JOBS) -E '$(ASAN_SKIP)'
	$(SANITIZER_ENV) tools/fuzz.sh $(FUZZ_SECONDS)

# results/reliability.md from the sanitizer build's hardening tests and the fuzzers.
reliability: deps
	$(SANITIZER_ENV) tools/reliability.sh $(ASAN_DIR)

clean:
	rm -rf $(BUILD_DIR)
