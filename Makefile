# The two entry points of the README: `make run` and `make test`. Each installs what is missing
# (scripts/install-deps.sh), configures and builds, then runs.
BUILD    ?= build
JOBS     ?= $(shell nproc)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DRRB_WERROR=ON
endif

.PHONY: deps build run test results clean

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

clean:
	rm -rf $(BUILD)
