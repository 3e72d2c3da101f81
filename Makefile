# The two commands of the README: `make demo` and `make test`. Both install what is missing,
# build Release with ccache into build/, then run.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CDAS := $(BUILD_DIR)/bin/cdas
# The 1x16 config runs every policy it lists on 50 of its 200 test trials; on 8x8 D-AS, CD-AS and the search
# baselines to T = 20 (the learned baselines are left out to keep the demo short; see README).
DEMO_1D := configs/eval/1x16_sigma0.0625.yaml
DEMO_2D := configs/eval/8x8_sigma0.0625.yaml
# One 8x8 team trial (J = 3, k = 4) of D-AS and EIG, traced and shown side by side in runs/demo/episode.html.
DEMO_EPISODE := configs/eval/8x8_J3k4_sigma0.0625.yaml

.PHONY: deps configure build test test-all test-sanitize test-tsan fuzz fuzz-build fuzz-ci fuzz-long fuzz-long-build demo bench install clean

deps:
	./scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: CMakeLists.txt
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# cdas and cdas-torch into $(PREFIX)/bin.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

# Default suite: everything not labelled slow.
test: build
	cd $(BUILD_DIR) && ctest -LE slow --output-on-failure -j $(JOBS)

# The default suite under ASan + UBSan (its own build folder; ccache shares the work), and the
# threaded parts (evaluate's trial pool, generate, the planner and its rollout ranker, the search targets) under TSan: only the executables
# that hold those tests are built (the others show as *_NOT_BUILT, outside the -R filter).
# -O1 with -g1 (line tables and function names: the sanitizers' stack traces keep file and line)
# compiles the LibTorch sources in half the time of -O2 -g (docs/building.md).
SAN_DIR ?= build-asan
TSAN_DIR ?= build-tsan
SAN_FLAGS := -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
test-sanitize: deps
	cmake -S . -B $(SAN_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo $(SAN_FLAGS) -DCDAS_SANITIZE=address -DCDAS_BUILD_BENCH=OFF
	cmake --build $(SAN_DIR) -j $(JOBS)
	cd $(SAN_DIR) && ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest -LE slow --output-on-failure -j $(JOBS)

test-tsan: deps
	cmake -S . -B $(TSAN_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo $(SAN_FLAGS) -DCDAS_SANITIZE=thread -DCDAS_BUILD_BENCH=OFF
	cmake --build $(TSAN_DIR) -j $(JOBS) --target cdas test_datasets test_eval test_planner test_policies
	cd $(TSAN_DIR) && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/tsan.supp" ctest --output-on-failure -j $(JOBS) \
	  -R "^(Evaluate|Protocol|Planner|Episodes\.SameFileForAnyThreadCount|Sampler\.Workers|Cli\.ThreeShards|Cli\.EvaluateWrites|RecoveryRollout\.ValuesOnTheCallersScratch|Windows\.Search|Windows\.Sampled)"

# libFuzzer targets (clang, ASan + UBSan) over the config reader, safetensors, bundles, checkpoints
# and episode files; `make fuzz` runs each for FUZZ_SECONDS, CI for FUZZ_CI_SECONDS. New inputs go
# to runs/fuzz/<name>/, crashes to runs/fuzz/crash-<name>-*; the seeds are tests/fuzz/corpus/<name>/.
# -O1 with line tables only: stack traces keep their lines, and the LibTorch sources build faster.
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_CI_SECONDS ?= 30
FUZZ_TARGETS := config safetensors bundle checkpoint episodes
fuzz-build: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCDAS_SANITIZE=fuzzer \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
	  -DCDAS_BUILD_TESTS=OFF -DCDAS_BUILD_BENCH=OFF -DCDAS_BUILD_APPS=OFF
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))

fuzz: fuzz-build
	for t in $(FUZZ_TARGETS); do scripts/run_fuzz.sh $(FUZZ_DIR) $$t $(FUZZ_SECONDS) || exit 1; done

# The long campaigns (FUZZ_RUNS execs a target, FUZZ_JOBS processes) run without ASan, several
# times faster; everything they found is then replayed once under ASan + UBSan (build-fuzz).
FUZZ_FAST_DIR ?= build-fuzz-ubsan
FUZZ_RUNS ?= 1000000
FUZZ_JOBS ?= $(JOBS)
fuzz-long-build: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_FAST_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCDAS_SANITIZE=fuzzer-ubsan \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
	  -DCDAS_BUILD_TESTS=OFF -DCDAS_BUILD_BENCH=OFF -DCDAS_BUILD_APPS=OFF
	cmake --build $(FUZZ_FAST_DIR) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))

fuzz-long: fuzz-long-build fuzz-build
	for t in $(FUZZ_TARGETS); do scripts/run_fuzz_long.sh $(FUZZ_FAST_DIR) $(FUZZ_DIR) $$t $(FUZZ_RUNS) $(FUZZ_JOBS) || exit 1; done

fuzz-ci: fuzz-build
	for t in $(FUZZ_TARGETS); do scripts/run_fuzz.sh $(FUZZ_DIR) $$t $(FUZZ_CI_SECONDS) || exit 1; done

test-all: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	$(CDAS) evaluate --config $(DEMO_1D) --set eval.out_dir=runs/demo/1x16_sigma0.0625 --set eval.trials=50
	$(CDAS) evaluate --config $(DEMO_2D) --set eval.out_dir=runs/demo/8x8_sigma0.0625 --set eval.policies=[das,cdas,eig,ts,cast,random] --set eval.max_measurements=20
	$(CDAS) evaluate -q --config $(DEMO_EPISODE) --set eval.out_dir=runs/demo/episode --set eval.trials=1 --set eval.policies=[das,eig] \
	  --set eval.plots=false --trace runs/demo/episode.jsonl
	$(CDAS) view runs/demo/episode.das.jsonl runs/demo/episode.eig.jsonl -o runs/demo/episode.html

# Per-decision table at the paper's settings (cdas bench), then the micro-benchmarks.
bench: build
	$(CDAS) bench --out runs/bench/paper.md
	$(BUILD_DIR)/bin/bench_sim --benchmark_min_time=0.5
	$(BUILD_DIR)/bin/bench_planner

clean:
	rm -rf $(BUILD_DIR)
