# granfem: the two commands a new user types are `make run` and `make test`.
# Each installs what is missing (scripts/install_deps.sh), configures a
# Release build in build/, builds, then runs. `make install PREFIX=DIR` and
# `make package` (a Debian package in build/) ship it (cmake/install.cmake).
BUILD ?= build
PREFIX ?= /usr/local
JOBS  ?= $(shell nproc)
OUT   ?= out/default

.PHONY: all deps configure build run test bench figures install package clean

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

bench: build
	$(BUILD)/granfem-bench all --out bench/results

figures: build
	@for c in configs/paper/*.json; do \
	  echo "granfem: $$c"; $(BUILD)/granfem run $$c --out out/figures/$$(basename $$c .json) || exit $$?; \
	done

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

package: build
	cd $(BUILD) && cpack -G DEB
	@echo "granfem: the package is $$(ls $(BUILD)/granfem_*.deb) (apt-get install ./PATH installs it)"

clean:
	rm -rf $(BUILD)
