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

# Every fast test, in the optimised build and in the sanitizer build. The sanitizer run leaves
# out the Python study driver's tests (AnalysisPackage.*, StudyExecutors.*: Python code driving a
# fake or the tiny study, already run in the optimised build) and the Python module (not built
# there); the engine and the runs are covered by the C++ tests in both builds.
test: test-release test-asan

# Slow validation (label `slow`), not part of `make test`.
test-slow: build
	ctest --preset slow

# The main job on the built-in default: the shock study of the paper (Fig. 6) at the paper's
# smallest system (N = 242, L_y/L_x = 1, M_p = 0.1 M), 3 seeds x 15 stresses 10^-4...10^3,
# plus the V_min and infinite-stress runs (51 runs, two at a time) into out/demo: report.md
# (the paper's value, the measured one with its uncertainty and the verdict for beta, the
# plateau and the high-stress floor), summary.json, the E~-sigma~ figure and every run;
# replaced on every `make demo`. Full size: compacta study shock --out DIR (docs/studies.md),
# which resumes an interrupted study.
demo: build
	rm -rf out/demo
	./build/release/apps/compacta study shock --demo --out out/demo
	@echo 'results: out/demo/report.md, out/demo/summary.json, out/demo/shock_fig6.png'

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
