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

.PHONY: all deps configure build test demo clean fuzz sanitize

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

# The demo builds only what it runs, not every test and benchmark: the CLI first, whose results
# come while the window is still to build (docs/scale.md, "First result from a fresh clone").
demo: configure
	@cmake --build $(BUILD) -j$(JOBS) --target plumbline
	@bash scripts/demo.sh $(BUILD) $(SAMPLE) $(DEMO_OUT) results
	@cmake --build $(BUILD) -j$(JOBS) --target plumbline-app
	@bash scripts/demo.sh $(BUILD) $(SAMPLE) $(DEMO_OUT) window

# Fuzzing (issue 15, docs/reliability.md): clang + libFuzzer + ASan/UBSan in a build folder of its
# own; each harness runs FUZZ_SECONDS, the table of executions and findings goes to
# $(FUZZ_BUILD)/fuzz-report.md. Findings are fixed and their inputs added to tests/fuzz/corpus.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
# FUZZ_RUNS=1000000: each harness stops after that many executions (FUZZ_SECONDS the limit).
export FUZZ_RUNS
fuzz:
	@bash scripts/install-deps.sh --fuzz
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
	  -DCMAKE_CXX_COMPILER=clang++ -DPLUMBLINE_FUZZ=ON $(LAUNCHER) > $(FUZZ_BUILD).configure.log 2>&1 || \
	  (cat $(FUZZ_BUILD).configure.log; exit 1)
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_all
	@bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# The whole test suite, GUI tests included, built with ASan + UBSan (docs/reliability.md). Not run
# by CI: it takes longer than CI's limit together with make test. -O1 -g1 (line tables): reports
# keep file:line, and the build is far quicker than RelWithDebInfo's -O2 -g on PCL's and Eigen's
# templates.
SANITIZE_BUILD ?= build-sanitize
sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLUMBLINE_SANITIZE=ON \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
	  $(LAUNCHER) > $(SANITIZE_BUILD).configure.log 2>&1 || (cat $(SANITIZE_BUILD).configure.log; exit 1)
	@cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	@bash scripts/sanitize-test.sh $(SANITIZE_BUILD) $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
