# The README's two commands. Each installs what is missing, builds, and runs.
BUILD ?= build
JOBS ?= 2
SAMPLE ?= $(BUILD)/sites/sample
DEMO_OUT ?= $(BUILD)/demo
# ccache (installed by install-deps.sh) makes a rebuild of an unchanged file free.
# CCACHE_BASEDIR makes its hits independent of where the clone lies (CI clones elsewhere).
export CCACHE_BASEDIR ?= $(CURDIR)
# The launcher is decided in the recipe, after deps has installed ccache on a fresh machine.
LAUNCHER = $$(command -v ccache >/dev/null 2>&1 && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: all deps configure build test demo clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) > $(BUILD).configure.log 2>&1 || \
	  (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 1200

demo: build
	@bash scripts/demo.sh $(BUILD) $(SAMPLE) $(DEMO_OUT)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
