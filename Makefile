# topomatch: the two commands a newcomer needs are `make demo` and `make test`.
BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?= fuzz_read_mesh fuzz_multipart fuzz_query_string fuzz_blob fuzz_request
DEMO_DB    ?= demo.db
PORT       ?= 8080
WEB_NPM_ARGS ?=

SCALE_MODELS ?= 100000
SHARED_DATA ?= ../shared/data

IMAGE ?= topomatch:latest

.PHONY: setup configure build test bench bench-scale demo fuzz asan clean image image-test

setup:
	@./.ci/install-packages docker/packages-build.txt docker/packages-test.txt
	@./.ci/install-web web $(WEB_NPM_ARGS)

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

configure: $(BUILD)/build.ninja

build: setup configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 600

bench: build
	cmake --build $(BUILD) -j $(JOBS) --target benchmarks
	./tests/bench/run-all $(BUILD)

# A collection of SCALE_MODELS models (docs/scaling.md): recall, latency,
# memory, start-up and throughput. Builds the database once and reuses it.
bench-scale: build
	cmake --build $(BUILD) -j $(JOBS) --target bench_scale
	./$(BUILD)/tests/bench_scale --db $(BUILD)/scale-$(SCALE_MODELS).db --models $(SCALE_MODELS) \
	  $$([ -d $(SHARED_DATA) ] && echo --shared $(SHARED_DATA))
	python3 tests/bench/scale_serve.py $(BUILD)/server/topomatch $(BUILD)/scale-$(SCALE_MODELS).db

demo: build
	./docs/demo-serve.sh $(BUILD)/server/topomatch $(DEMO_DB) $(PORT)

# The container image (docker/Dockerfile) with podman and runc, or docker
# where that is what the machine has; the Debian base images are made from
# Debian's archive when no registry has them (docker/base-images.sh).
image:
	@command -v docker >/dev/null 2>&1 || ./.ci/install-packages docker/packages-image.txt
	./docker/build-image.sh $(IMAGE)

# The image run as a user would: volume, token file, health, ingest, search,
# the page, a restart on the same volume (docker/image-test.sh).
image-test: image
	./docker/image-test.sh $(IMAGE)

# AddressSanitizer + UBSan build and test run in its own build folder.
asan:
	@./.ci/install-packages docker/packages-build.txt docker/packages-test.txt
	@./.ci/install-web web
	cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOPOMATCH_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	ctest --test-dir build-asan --output-on-failure -j $(JOBS) --timeout 1200

# libFuzzer on each parser of untrusted bytes (FUZZ_TARGETS, tests/fuzz/*.cpp),
# one after the other, FUZZ_SECONDS seconds each. clang 16, not 14:
# libstdc++ 12 offers std::expected only when __cpp_concepts >= 202002L, which
# no clang before 19 announces; clang 16 implements what <expected> needs
# (conditionally trivial special members), so the macro is raised by hand.
fuzz:
	@./.ci/install-packages docker/packages-build.txt docker/packages-test.txt docker/packages-fuzz.txt
	cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_COMPILER=clang++-16 "-DCMAKE_CXX_FLAGS=-D__cpp_concepts=202002L -Wno-macro-redefined" \
	  -DTOPOMATCH_FUZZ=ON -DTOPOMATCH_BUILD_TESTS=OFF
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZ_TARGETS)
	./tests/fuzz/run build-fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD) build-asan build-fuzz
