# granfem: the two commands a new user types are `make run` and `make test`.
# Each installs what is missing (scripts/install_deps.sh), configures a
# Release build in build/, builds, then runs. `make install PREFIX=DIR` and
# `make package` (a Debian package in build/) ship it (cmake/install.cmake).
BUILD ?= build
PREFIX ?= /usr/local
JOBS  ?= $(shell nproc)
OUT   ?= out/default

.PHONY: all deps configure build run test test-sanitize fuzz bench figures install package clean

all: build

deps:
	@scripts/install_deps.sh

$(BUILD)/CMakeCache.txt: | deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

run: build
	$(BUILD)/granfem run configs/default.json --out $(OUT)
	@echo "granfem: outputs are in $(OUT)/ (report.json lists every file)"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

# ASan + UBSan (cmake/sanitize.cmake) in build-sanitize/, the whole suite but
# the layering checks (they only compile forbidden includes: nothing runs) and
# the install checks (they install and package the Release tree): every test
# that executes granfem code, which fits CI (README, "Sanitizers and fuzzing").
SANITIZE_BUILD ?= build-sanitize
SANITIZE_TESTS ?= -E "^layers\.|install"
# LeakSanitizer's suppressions for third-party libraries (tests/sanitize/lsan.supp).
SANITIZE_ENV ?= LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp UBSAN_OPTIONS=print_stacktrace=1
test-sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANFEM_SANITIZE=ON >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j$(JOBS) --timeout 1800 $(SANITIZE_TESTS)

# libFuzzer targets (cmake/fuzz.cmake, tests/fuzz/) built with clang in
# build-fuzz/, each run FUZZ_SECONDS (scripts/fuzz.sh; FUZZ_TARGETS: a subset).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?= config frame checkpoint outline
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANFEM_FUZZ=ON >/dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target granfem $(addprefix fuzz_,$(FUZZ_TARGETS))
	scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: build
	$(BUILD)/granfem-bench all --out bench/results

# One run per shipped paper config, each its own target, so `make -j2 figures`
# runs two at once; FIGURE_THREADS caps each run's threads (with -jN, N runs
# share the cores: FIGURE_THREADS=1 keeps them from contending).
FIGURE_CONFIGS := $(wildcard configs/paper/*.json)
FIGURE_RUNS := $(patsubst configs/paper/%.json,figure-%,$(FIGURE_CONFIGS))
FIGURE_THREADS ?=
.PHONY: $(FIGURE_RUNS)
figures: $(FIGURE_RUNS)
$(FIGURE_RUNS): figure-%: build
	@echo "granfem: configs/paper/$*.json"
	@$(BUILD)/granfem run configs/paper/$*.json --out out/figures/$* \
	  $(if $(FIGURE_THREADS),--threads $(FIGURE_THREADS))

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

package: build
	cd $(BUILD) && cpack -G DEB
	@echo "granfem: the package is $$(ls $(BUILD)/granfem_*.deb) (apt-get install ./PATH installs it)"

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
