# FibreNet: the two set-up commands. Both install what is missing, build, and run.
#   make demo   - the default process chain, results and plots in results/demo
#   make test   - the whole test suite (ctest)
BUILD ?= build
JOBS  ?= $(shell nproc)
PACKAGES := build-essential cmake pkg-config libeigen3-dev libhdf5-dev hdf5-tools \
            libtomlplusplus-dev libcli11-dev libfmt-dev libgtest-dev libbenchmark-dev \
            liggghts libliggghts-dev libopenmpi-dev libtrilinos-zoltan-dev python3-numpy python3-scipy python3-h5py python3-matplotlib \
            paraview python3-paraview \
            openfoam libopenfoam openmpi-bin dpkg-dev clang-14 libclang-rt-14-dev llvm-14 \
            clang-format
PYTHON := /usr/bin/python3
# OpenFOAM's headers: Debian's packages ship none; its source package has them (docs/coupling.md).
OPENFOAM_SOURCE := .deps/openfoam-source.stamp
DEB_SRC := /etc/apt/sources.list.d/fibrenet-deb-src.sources

.PHONY: all deps packages build test demo benchmarks clean
all: build

deps: packages $(OPENFOAM_SOURCE)

packages:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  if [ "$$(id -u)" -ne 0 ]; then echo "error: run as root (or install: $$missing)"; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# `apt-get source` needs a deb-src entry: the machine's own sources with Types: deb-src.
$(OPENFOAM_SOURCE): | packages
	@if [ "$$(id -u)" -ne 0 ]; then echo "error: run as root to fetch OpenFOAM's source package"; exit 1; fi
	@if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then \
	  sed 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources > $(DEB_SRC) && apt-get update -qq; fi
	rm -rf .deps/openfoam-* && mkdir -p .deps
	cd .deps && apt-get source -qq openfoam && rm -f openfoam_*
	touch $@

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFIBRENET_WITH_OPENFOAM=ON

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

DEMO := results/demo
demo: build $(DEMO)/report/index.html

# Reruns only when the case, the program or the report code changed.
$(DEMO)/report/index.html: cases/demo/case.toml $(BUILD)/dem/fibrenet $(wildcard postprocess/*.py postprocess/fibrenet_post/*.py)
	$(BUILD)/dem/fibrenet run cases/demo/case.toml --output $(DEMO)
	$(PYTHON) postprocess/report.py $(DEMO)
	@echo "demo results: $(DEMO)/ (report: $(DEMO)/report/index.html)"

benchmarks: build
	tests/benchmarks/run_all.sh $(BUILD)

clean:
	rm -rf $(BUILD) .deps
