# The two entry points of the README: `make run` and `make test`. Each installs what is missing
# (scripts/install-deps.sh), configures and builds, then runs.
BUILD    ?= build
JOBS     ?= $(shell nproc)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DRRB_WERROR=ON
endif

.PHONY: deps build run test results scaling sanitize fuzz clean

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

RRBENCH = $(BUILD)/bench/rrbench

# The default suite (bench/suites/paper.json): every registered method on the paper's problem, with
# the paper's sweeps. Prints the table; the results JSON goes to results/latest.json.
run: build
	$(RRBENCH) suite paper --rerun --out results/latest.json

# Regenerates what results/ holds from the code as it is: the paper, baselines (planar problems),
# spatial (the arms, with series) and damping suites, their report (results/report/index.md and
# plots), the paper note, and the README's headline table, gap table (the baselines' gaps to the
# optima) and arms table (panda-line and panda-circle). The
# damping suite runs its cells in parallel: its figures are statuses, loads and torques, not times.
results: build
	$(RRBENCH) suite paper --rerun --out results/paper.json > results/paper-table.md
	$(RRBENCH) suite baselines --rerun --out results/baselines.json > /dev/null
	$(RRBENCH) suite damping --rerun -j $(JOBS) --out results/damping.json > /dev/null
	$(RRBENCH) suite spatial --rerun --out results/spatial.json > /dev/null
	rm -rf results/report
	$(RRBENCH) report results/paper.json results/baselines.json results/spatial.json results/damping.json \
	  --out results/report
	$(RRBENCH) paper-note --out results/paper-3r.md
	bash scripts/readme-table.sh results/paper-table.md README.md
	bash scripts/readme-section.sh $(RRBENCH) results/baselines.json README.md "Gap to the optimum" gaps
	bash scripts/readme-section.sh $(RRBENCH) results/spatial.json README.md "The arms" arms "panda-line|panda-circle"

# Time per step against the number of joints: the scaling suite and its report (README, Performance).
scaling: build
	$(RRBENCH) suite scaling --rerun --out results/scaling.json > /dev/null
	rm -rf results/scaling-report
	$(RRBENCH) report results/scaling.json --out results/scaling-report

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer (without the
# micro-benchmarks, which the tests do not use). -g1: line tables only, enough for the sanitizers'
# stack traces; compiling a test file with -g1 took 33 % less CPU time than with -g (56 s against
# 84 s for tests/test_rollout.cpp, one run each), and it is the same optimised code.
# (Warnings are the main build's concern: the optimiser sees different code here and warns differently.)
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
	  -DRRB_SANITIZE=ON -DRRB_BUILD_BENCHMARKS=OFF
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-asan --output-on-failure -j $(JOBS) $(SANITIZE_EXCLUDE)
# Left out: the install test, which builds an uninstrumented project against the instrumented
# libraries (ASan must come first; the Release run of `make test` covers it), and the KDL
# comparison: Debian's KDL library is built without the sanitizer, and Eigen vectors it allocates are freed by instrumented code with a
# different aligned-allocation scheme (a false heap-buffer-overflow in Eigen's handmade_aligned_free).
SANITIZE_EXCLUDE ?= -E "install\.|SpatialVsKdl"

# Bounded libFuzzer runs from the seed corpora (FUZZ_SECONDS in all, default 60: half to the loaders,
# fuzz_problem, a quarter to the gnuplot strings, fuzz_gnuplot, a quarter to the URDF reader,
# fuzz_urdf); a crash leaves its input in build-fuzz/ and fails the target. fuzz_urdf runs without
# leak detection: Debian's urdfdom leaks the links of a document it rejects midway (cycles of
# shared pointers inside urdf::parseURDF, found by this fuzzer), which is not ours to free. Its
# -timeout makes an input that hangs a failure in seconds (the fuzzer found one: a joint loop).
FUZZ_SECONDS ?= 60
fuzz: deps
	CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRRB_FUZZ=ON -DRRB_BUILD_TESTS=OFF \
	  -DRRB_BUILD_BENCHMARKS=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_problem fuzz_gnuplot fuzz_urdf
	mkdir -p build-fuzz/corpus build-fuzz/corpus-gnuplot build-fuzz/corpus-urdf
	cp problems/catalogue/*.json tests/bad_inputs/*.json build-fuzz/corpus/
	for f in bench/suites/*.json tests/bad_suites/*.json; do cp $$f build-fuzz/corpus/suite-$$(basename $$f); done
	cp fuzz/gnuplot_seeds/* build-fuzz/corpus-gnuplot/
	cp problems/robots/*.urdf tests/bad_urdf/*.urdf build-fuzz/corpus-urdf/
	cd build-fuzz && ./fuzz/fuzz_problem -max_total_time=$$(( $(FUZZ_SECONDS) / 2 )) -print_final_stats=1 corpus
	cd build-fuzz && ./fuzz/fuzz_gnuplot -max_total_time=$$(( $(FUZZ_SECONDS) / 4 )) -print_final_stats=1 corpus-gnuplot
	cd build-fuzz && ASAN_OPTIONS=detect_leaks=0 ./fuzz/fuzz_urdf -detect_leaks=0 -timeout=10 \
	  -max_total_time=$$(( $(FUZZ_SECONDS) / 4 )) -print_final_stats=1 corpus-urdf

# Google Benchmark micro-benchmarks: the model's pieces, the floor and one step of every local method
# on generated chains, then each method's ratio to the floor and the fitted exponents in n, then
# lp-inf-local against GLPK and CLP on the same LPs (MICRO_ARGS=--benchmark_filter=^lp/ for that alone).
# Extra flags for the benchmark go in MICRO_ARGS (e.g. MICRO_ARGS=--benchmark_filter=step/).
.PHONY: bench-micro
bench-micro: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS) --target rrb_micro
	$(BUILD)/bench/micro/rrb_micro $(MICRO_ARGS)

clean:
	rm -rf $(BUILD) build-asan build-fuzz
