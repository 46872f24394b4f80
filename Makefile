# The two commands a new user needs: `make demo` and `make test`.
# Each installs what is missing (Debian packages), configures, builds and runs.
.PHONY: all deps build build-asan test test-release test-asan test-slow demo format clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release

build-asan: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan

test-release: build
	ctest --preset release

test-asan: build-asan
	ctest --preset asan

# Every fast test, in the optimised build and in the sanitizer build.
test: test-release test-asan

# Slow validation (label `slow`), not part of `make test`.
test-slow: build
	ctest --preset slow

# The main job on the built-in default: shock compaction of a 300-disk cohesive ballistic
# deposit (examples/shock.toml) into out/demo, replaced on every `make demo`.
demo: build
	rm -rf out/demo
	./build/release/apps/compacta run examples/shock.toml --out out/demo
	@echo 'results: out/demo/summary.json, out/demo/final.png, out/demo/series.csv'

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
