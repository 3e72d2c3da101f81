# The two commands of the README: `make demo` and `make test`. Both install what is missing,
# build Release with ccache into build/, then run.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CDAS := $(BUILD_DIR)/bin/cdas
DEMO_CONFIGS := configs/eval/1x16_sigma0.0625.yaml configs/eval/8x8_sigma0.0625.yaml

.PHONY: deps configure build test test-all demo bench clean

deps:
	./scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: CMakeLists.txt
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Default suite: everything not labelled slow.
test: build
	cd $(BUILD_DIR) && ctest -LE slow --output-on-failure -j $(JOBS)

test-all: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	@for c in $(DEMO_CONFIGS); do \
	  name=$$(basename $$c .yaml); \
	  echo "== cdas evaluate --config $$c (runs/demo/$$name)"; \
	  $(CDAS) evaluate --config $$c --set eval.out_dir=runs/demo/$$name || exit $$?; \
	done

bench: build
	$(BUILD_DIR)/bin/bench_sim --benchmark_min_time=0.5

clean:
	rm -rf $(BUILD_DIR)
