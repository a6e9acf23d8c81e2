# Thin wrapper over CMake: the two README commands and a few conveniences.
BUILD_DIR ?= build
JOBS      ?= $(shell nproc)
SCENE     ?= paper_figures/scenes/zohdi2016.toml
DEMO_OUT  ?= results/demo

.PHONY: deps configure build demo test test-sanitize fuzz study bench figures figure-coated clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release >/dev/null || cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	@grep -q . $(BUILD_DIR)/CMakeCache.txt

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The paper's deposition scene (docs/MODEL.md section 10) with its defaults.
demo: build
	@$(BUILD_DIR)/core/depostress run $(SCENE) -o $(DEMO_OUT) --overwrite

# Default labels: unit, integration, fem. Long studies and benchmarks run on demand.
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -LE 'study|bench'

# Figs 5-8 of the paper from the demo's run.h5 (runs the demo first if needed).
figures: build
	@[ -f $(DEMO_OUT)/run.h5 ] || $(BUILD_DIR)/core/depostress run $(SCENE) -o $(DEMO_OUT)
	@mkdir -p results/figures
	@[ -f results/figures/ensemble/run.h5 ] || $(BUILD_DIR)/core/depostress run $(SCENE) \
	    -o results/figures/ensemble --set realizations.count=8 --set output.particles=false --quiet
	@[ results/figures/surface.h5 -nt $(DEMO_OUT)/run.h5 ] || $(BUILD_DIR)/core/depostress stress \
	    --from $(DEMO_OUT)/run.h5 --kernel patch --set 'output.planes[0].depth=0.0' \
	    --set output.volume.enabled=false --sets top -o results/figures/surface.h5 --overwrite
	@/usr/bin/python3 paper_figures/plot_figures.py $(DEMO_OUT)/run.h5 --scene $(SCENE) \
	    --surface results/figures/surface.h5 --ensemble results/figures/ensemble/run.h5 -o results/figures
	@mkdir -p docs/figures && cp results/figures/fig8_deposit.png results/figures/volume_metric_band.png docs/figures/
	@echo "figures: results/figures/ (README's copies in docs/figures/)"

# The coated paper scene (three layers over a half-space) and the stress at its top coat's base
# under the half-space, one layer on a rigid base and the layered model (docs/layer_model.md).
COATED_OUT ?= results/figures/coated
figure-coated: build
	@[ -f $(COATED_OUT)/run.h5 ] || $(BUILD_DIR)/core/depostress run paper_figures/scenes/zohdi2016_coated.toml \
	    -o $(COATED_OUT) --set output.particles=false --quiet
	@/usr/bin/python3 paper_figures/plot_coated.py $(COATED_OUT)/run.h5 -o $(COATED_OUT) --exe $(BUILD_DIR)/core/depostress

# The unit and integration tests under AddressSanitizer + UndefinedBehaviorSanitizer (GCC, Debug
# at -O1, no FEM: cmake/sanitize.cmake) in their own folder; prints the time of build + tests.
# Left out: study_runtime_vs_error_quick, a timing study that runs the 2000-particle paper scene
# against tight-tolerance references (600 of the 925 s the labels take under ASan on 1 core) and
# whose wall times mean nothing instrumented; the paths it drives (run, stress --from) are run
# under the sanitizers by test_cli and the bad-input catalogue, and it stays in make test. And
# consumer_package, which checks that the installed executables name no source path: a Debug
# build with UBSan's checks embeds them by design. And three fault tests whose premise
# instrumentation breaks (they stay in make test): the memory estimate against the measured peak
# (ASan's shadow memory and redzones are not the scene's), the folder removed under a run and the
# sweep's file-size fault (their moments are timed for the uninstrumented speed; under ASan the
# folder went before run.h5 was created, a different, correctly reported error).
SANITIZE_DIR ?= build-sanitize
test-sanitize: deps
	@start=$$(date +%s); \
	  { cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Debug -DDEPOSTRESS_SANITIZE=ON -DDEPOSTRESS_FEM=OFF \
	      -DDEPOSTRESS_BUILD_BENCH=OFF >/dev/null && cmake --build $(SANITIZE_DIR) -j $(JOBS) && \
	    cd $(SANITIZE_DIR) && UBSAN_OPTIONS=print_stacktrace=1 \
	      ctest --output-on-failure -j $(JOBS) -L 'unit|integration' -E '^(study_runtime_vs_error_quick|consumer_package|Memory\.EstimateIsWithinThirtyPercentOfTheMeasuredPeak|FolderRemoved\..*|FileSizeLimit\.SweepReportsTheFailedTaskAndTheOthersGoOn)$$'; }; rc=$$?; \
	  echo "make test-sanitize: $$(( $$(date +%s) - start )) s (build + tests)"; exit $$rc

# libFuzzer targets (tests/fuzz) built with Debian's clang-14 + ASan + UBSan in their own folder,
# each run for FUZZ_SECONDS over its seed corpus (tests/fuzz/corpus/<target>, read only; what the
# fuzzer adds goes to $(FUZZ_DIR)/corpus). Any crash, hang (-timeout s per input), memory blow-up
# (-rss_limit_mb) or sanitizer report fails; the input is left in $(FUZZ_DIR)/artifacts/. Leaks inside
# libhdf5 itself are suppressed (tests/fuzz/lsan.supp says why), and so is its own overread of a
# damaged header seen by ASan's memcpy interceptor (tests/fuzz/asan.supp: reports whose caller is
# libhdf5 only; our instrumented code stays checked). allocator_may_return_null=1: libhdf5
# asks malloc for sizes read from a damaged header (fuzz_run_reader: 0x26000000000000b0 bytes, seed
# corpus/run_reader/hdf5_absurd_header_size) and treats NULL as an error, as it gets from glibc; ASan
# would abort instead. It changes malloc only: a C++ new that fails is still reported by ASan.
# DEPOSTRESS_WERROR=OFF here only: clang-14 warns where GCC 12 does not, in code the GCC builds
# keep warning-free (`#pragma GCC ivdep` unknown to clang, `omp simd` loops it leaves scalar at -O1,
# unused private fields); the fuzz targets themselves keep -Werror (tests/fuzz/CMakeLists.txt).
FUZZ_DIR     ?= build-fuzz
FUZZ_SECONDS ?= 60
# FUZZ_SEED = 0: a new random seed each run (exploration); CI (.ci/run) fixes the seed and the number
# of inputs, so that its run replays exactly the inputs that were checked before a commit lands,
# whatever the machine's speed: a time-bounded random run over a C library with known defects
# (libhdf5, see tests/fuzz/*.supp) would make CI fail at random on its bugs, not ours.
FUZZ_SEED    ?= 0
FUZZ_RUNS    ?= -1
FUZZ_TARGETS ?= scene csv run_reader
fuzz: deps
	@start=$$(date +%s); \
	  CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=Debug -DDEPOSTRESS_FUZZ=ON -DDEPOSTRESS_WERROR=OFF \
	    -DDEPOSTRESS_FEM=OFF -DDEPOSTRESS_BUILD_TESTS=OFF -DDEPOSTRESS_BUILD_BENCH=OFF >/dev/null && \
	  cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzzers || exit 1; \
	  mkdir -p $(FUZZ_DIR)/artifacts; \
	  for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	    echo "fuzz_$$t: $(FUZZ_SECONDS) s (log $(FUZZ_DIR)/fuzz_$$t.log)"; \
	    LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	    ASAN_OPTIONS=allocator_may_return_null=1:suppressions=$(CURDIR)/tests/fuzz/asan.supp \
	    $(FUZZ_DIR)/tests/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -seed=$(FUZZ_SEED) -runs=$(FUZZ_RUNS) \
	      -timeout=10 -rss_limit_mb=2048 \
	      -artifact_prefix=$(FUZZ_DIR)/artifacts/$$t- -print_final_stats=1 \
	      $(FUZZ_DIR)/corpus/$$t tests/fuzz/corpus/$$t > $(FUZZ_DIR)/fuzz_$$t.log 2>&1 \
	      || { tail -n 80 $(FUZZ_DIR)/fuzz_$$t.log; echo "make fuzz: fuzz_$$t failed"; exit 1; }; \
	    grep -E '^stat::number_of_executed_units|^Done' $(FUZZ_DIR)/fuzz_$$t.log; \
	  done; \
	  echo "make fuzz: $$(( $$(date +%s) - start )) s (build + $(words $(FUZZ_TARGETS)) x $(FUZZ_SECONDS) s)"

# Every study (label study, ~50 min on 2 cores); prints the total time.
study: build
	@start=$$(date +%s); cd $(BUILD_DIR) && ctest --output-on-failure -L study; rc=$$?; \
	  echo "make study: $$(( $$(date +%s) - start )) s in all"; exit $$rc

bench: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -L bench -V

clean:
	@rm -rf $(BUILD_DIR)
