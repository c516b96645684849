# The two entry points of the README: `make run` and `make test`. Each installs what is missing
# (scripts/install-deps.sh), configures and builds, then runs.
BUILD    ?= build
JOBS     ?= $(shell nproc)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DRRB_WERROR=ON
endif

.PHONY: deps build run test results sanitize fuzz clean

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

# The default suite: the paper's problem with every registered method.
run: build
	$(BUILD)/bench/rrbench run -p paper-3r --out results/latest.json

# Regenerates what results/ holds from the code as it is.
results: build
	$(BUILD)/bench/rrbench run -p paper-3r --out results/latest.json
	$(BUILD)/bench/rrbench paper-note --out results/paper-3r.md

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer.
# (Warnings are the main build's concern: the optimiser sees different code here and warns differently.)
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRRB_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-asan --output-on-failure -j $(JOBS) $(SANITIZE_EXCLUDE)
# Ipopt's per-stage LP over the 10 s problem takes over ten minutes instrumented, and the install
# test builds an uninstrumented project against the instrumented libraries (ASan must come first);
# the Release run of `make test` covers both.
SANITIZE_EXCLUDE ?= -E "ipopt_inf_local_on_long_3r_circles|install\."

# A bounded libFuzzer run of the loaders (FUZZ_SECONDS, default 60) from the seed corpus; a crash
# leaves its input in build-fuzz/ and fails the target.
FUZZ_SECONDS ?= 60
fuzz: deps
	CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRRB_FUZZ=ON -DRRB_BUILD_TESTS=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_problem
	mkdir -p build-fuzz/corpus
	cp problems/catalogue/*.json tests/bad_inputs/*.json build-fuzz/corpus/
	cd build-fuzz && ./fuzz/fuzz_problem -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 corpus

clean:
	rm -rf $(BUILD) build-asan build-fuzz
