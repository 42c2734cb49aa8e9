# Entry points of pole_quad (see README.md). The catkin workspace lives in $(WS), with
# this repository linked as $(WS)/src/pole_quad; several workspaces can coexist
# (make test WS=../other_ws) so that parallel builds do not trample each other.
# Every workspace sits outside the checkout, by default beside it ($(ROOT)_ws, e.g.
# ~/pole_quad -> ~/pole_quad_ws): rosrun searches the package directory with `find -L`, so a
# workspace inside it, whose src/pole_quad links back to the checkout, makes every rosrun
# print "File system loop detected" and, with a second workspace, find each tool twice
# ("non-unique executable").
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
ROOT := $(abspath .)
WS ?= $(ROOT)_ws
SANITIZE_WS ?= $(ROOT)_ws_sanitize
JOBS ?= 2
BUILD_TYPE ?= Release
WS_ABS := $(abspath $(WS))
SAN_WS := $(abspath $(SANITIZE_WS))
# Refuse a workspace in the source tree (see above) before anything is built into it.
inside_root = $(filter $(ROOT)/%,$(1)/)
ifneq ($(call inside_root,$(WS_ABS)),)
$(error WS=$(WS) is inside the source tree $(ROOT): rosrun would loop through it; put the \
  workspace outside, e.g. the default $(ROOT)_ws)
endif
ifneq ($(call inside_root,$(SAN_WS)),)
$(error SANITIZE_WS=$(SANITIZE_WS) is inside the source tree $(ROOT); the default is \
  $(ROOT)_ws_sanitize)
endif
# The ROS tools use /usr/bin/python3; a pyenv python3 earlier on PATH breaks catkin's generators.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOME ?= $(WS_ABS)/ros_home
export ROS_LOG_DIR ?= $(WS_ABS)/ros_home/log
# Debian's ROS lives in /usr: there is no /opt/ros setup file to source before building.
CATKIN_MAKE := cd $(WS_ABS) && catkin_make -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPYTHON_EXECUTABLE=/usr/bin/python3
DEVEL := source $(WS_ABS)/devel/setup.bash
SIM := $(WS_ABS)/devel/lib/pole_quad/pole_quad_sim

.PHONY: all deps workspace build test bench demo lint format clean sanitize fault_campaign

all: build

deps:
	@bash $(ROOT)/scripts/install_deps

workspace:
	@mkdir -p $(WS_ABS)/src
	@[ -L $(WS_ABS)/src/pole_quad ] || ln -sfn $(ROOT) $(WS_ABS)/src/pole_quad

build: deps workspace
	$(CATKIN_MAKE) -j$(JOBS)

# Builds everything, runs every gtest and rostest, prints catkin_test_results' summary
# and a closing "N passed, M failed" line; exits non-zero on any failure.
test: build
	@rm -rf $(WS_ABS)/build/test_results
	$(CATKIN_MAKE) -j$(JOBS) tests
	$(CATKIN_MAKE) -j1 run_tests 2>&1 | tee $(WS_ABS)/run_tests.log | grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|FAILURE|Error|rostest' || true
	@mkdir -p $(WS_ABS)/build/test_results/pole_quad
	@/usr/bin/python3 $(ROOT)/scripts/catkin_lint_junit $(WS_ABS)/src $(WS_ABS)/build/test_results/pole_quad/lint-catkin_lint.xml
	@/usr/bin/python3 $(ROOT)/scripts/check_install $(WS_ABS)/build/pole_quad $(WS_ABS)/build/test_results/pole_quad/install-space.xml
	@/usr/bin/python3 $(ROOT)/scripts/check_rosrun $(WS_ABS) $(WS_ABS)/build/test_results/pole_quad/rosrun-tools.xml
	@/usr/bin/python3 $(ROOT)/scripts/test_summary $(WS_ABS)/build/test_results

bench: build
	$(CATKIN_MAKE) -j$(JOBS) bench
	@for b in $(WS_ABS)/devel/lib/pole_quad/bench_*; do \
	  echo "=== $$(basename $$b)"; $$b --benchmark_min_time=0.2 || exit 1; done

# Every fault of scripts/fault_campaign injected during each phase of the demo mission (and the
# short station flight; the kills while commanding in their lunge flight), SEEDS seeds each
# (about a minute per run: 14 faults x 5 phases x 30 seeds is more than a day); runs.csv and
# table.md in fault_campaign_output/. Resumes: runs already in runs.csv are not flown again.
# FAULTS=a,b and PHASES=servo_in,hold narrow it. Not part of make test.
SEEDS ?= 30
fault_campaign: build
	$(DEVEL) && /usr/bin/python3 $(ROOT)/scripts/fault_campaign $(WS_ABS) $(ROOT)/fault_campaign_output \
	  --seeds $(SEEDS) $(if $(FAULTS),--faults $(FAULTS)) $(if $(PHASES),--phases $(PHASES))

# The main job: the demo mission in the software-in-the-loop simulator through the real
# nodelets (launch/demo.launch: servo in from 2 m to 1.2 m, side-step, climb, hand back),
# recorded and evaluated against the simulator's exact truth (scripts/run_demo); then the paper's
# Fig. 6 and the offline closed-loop hover of Fig. 12 (pole_quad_sim, no ROS master).
# AUTOPILOT=mavlink flies the simulated PX4 through the MAVLink bridge instead of the MikroKopter.
AUTOPILOT ?= mikrokopter
DEMO_OUT ?= $(ROOT)/demo_output
demo: build
	@mkdir -p $(DEMO_OUT)
	bash $(ROOT)/scripts/run_demo $(WS_ABS) $(DEMO_OUT) $(AUTOPILOT)
	$(DEVEL) && $(SIM) --scenario fig6 --seed 1 --runs 50 --out $(DEMO_OUT)/fig6 > $(DEMO_OUT)/fig6.log
	$(DEVEL) && $(SIM) --scenario hover --seed 1 --duration 70 --out $(DEMO_OUT)/hover > $(DEMO_OUT)/hover.log
	@echo "demo outputs: $(DEMO_OUT)/report.md (the mission: Tables I and II, latency, CPU),"
	@echo "  evaluation_mission/ and evaluation_hold/ (tables, Fig. 12-style plots), the bag demo_*.bag,"
	@echo "  fig6/ and hover/ (offline simulator: metrics.json, PNG figures)"

# The whole suite built with AddressSanitizer and UndefinedBehaviorSanitizer in its own
# workspace ($(SANITIZE_WS), default $(ROOT)_ws_sanitize). Every process writes its reports to
# $(SANITIZE_WS)/sanitizer_logs/
# (log_path), also the nodelet managers and simulators that rostest does not judge;
# scripts/sanitizer_reports turns them into two test cases: no report in pole_quad's code, and
# none from upstream code other than the reviewed ones it lists. Any other report fails the run.
# The SIL flights' timeouts are doubled (POLE_QUAD_TEST_TIME_SCALE=2): the instrumented stack
# runs 2-3x slower; their accuracy bounds stay.
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_LOGS := $(SAN_WS)/sanitizer_logs
sanitize: deps
	@mkdir -p $(SAN_WS)/src
	@[ -L $(SAN_WS)/src/pole_quad ] || ln -sfn $(ROOT) $(SAN_WS)/src/pole_quad
	@rm -rf $(SAN_WS)/build/test_results
	cd $(SAN_WS) && catkin_make -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SANITIZE_FLAGS)" -j$(JOBS) all tests
	# The nodelet manager (/usr/lib/nodelet/nodelet) is not instrumented: preload the
	# sanitizer runtimes so that it can load the instrumented plugin library.
	@rm -rf $(SANITIZE_LOGS) $(SAN_WS)/ros_home/log && mkdir -p $(SANITIZE_LOGS)
	cd $(SAN_WS) && ROS_HOME=$(SAN_WS)/ros_home \
	  ROS_LOG_DIR=$(SAN_WS)/ros_home/log POLE_QUAD_TEST_TIME_SCALE=2 \
	  ASAN_OPTIONS=detect_leaks=0:log_path=$(SANITIZE_LOGS)/asan \
	  UBSAN_OPTIONS=print_stacktrace=1:log_path=$(SANITIZE_LOGS)/ubsan \
	  LD_PRELOAD="$$(gcc -print-file-name=libasan.so) $$(gcc -print-file-name=libubsan.so)" \
	  catkin_make -DCMAKE_BUILD_TYPE=RelWithDebInfo -j1 run_tests > $(SAN_WS)/run_tests.log 2>&1 || true
	@mkdir -p $(SAN_WS)/build/test_results/pole_quad
	@/usr/bin/python3 $(ROOT)/scripts/sanitizer_reports \
	  $(SAN_WS)/build/test_results/pole_quad/sanitizer-reports.xml $(SANITIZE_LOGS) \
	  $(SAN_WS)/run_tests.log $(SAN_WS)/ros_home/log
	@/usr/bin/python3 $(ROOT)/scripts/test_summary $(SAN_WS)/build/test_results

# The approach campaign (scripts/approach_campaign): N SIL approaches from 2 m to the 1.2 m
# stand-off through launch/sim.launch, seeds SEED0.. (arrival, stalls, true speed peak, 1 s
# range-velocity error); table in $(WS)/campaign_approach/campaign.md. Not part of `make test`.
# CAMPAIGN_JOBS > 1 flies in parallel (each flight takes about a core; default sequential).
N ?= 20
SEED0 ?= 1
CAMPAIGN_JOBS ?= 1
.PHONY: campaign-approach
campaign-approach: build
	$(DEVEL) && /usr/bin/python3 $(ROOT)/scripts/approach_campaign $(WS_ABS) \
	  $(WS_ABS)/campaign_approach --runs $(N) --seed0 $(SEED0) --jobs $(CAMPAIGN_JOBS)

# The estimator campaign (scripts/estimator_campaign): EST_SEEDS SIL flights of each type (hover
# 30 Hz, hover 100 Hz, lost vision, 1 s blackout), the horizontal EKF against the exact truth
# (share inside 3 sigma, NEES, RMS; the blackout's coast separately) and the regression bags'
# replays; tables in $(WS)/campaign_estimator/live.md. Not part of `make test`.
EST_SEEDS ?= 10
.PHONY: campaign-estimator
campaign-estimator: build
	$(DEVEL) && /usr/bin/python3 $(ROOT)/scripts/estimator_campaign $(WS_ABS) \
	  $(WS_ABS)/campaign_estimator --seeds $(EST_SEEDS) --seed0 $(SEED0) --regression

lint: workspace
	cd $(WS_ABS)/src && catkin_lint -W2 pole_quad

format:
	@find include src test bench -name '*.h' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf $(WS_ABS) $(ROOT)/demo_output

# ---------------------------------------------------------------- fuzzing (libFuzzer)
# libFuzzer targets (test/fuzz/, docs/testing.md "Fuzzing") with ASan and UBSan: test/fuzz/CMakeLists.txt
# builds them with clang (libclang-rt-14-dev, in scripts/install_deps) in $(WS)/fuzz/build. The
# bag target needs the generated message headers, so `make fuzz` builds the workspace first.
# Each target runs FUZZ_SECONDS from its committed seeds (test/fuzz/corpus/<target>/, only
# read); new inputs and crash artifacts go to $(WS)/fuzz/<target>/; FUZZ_TARGETS picks some.
# `make fuzz-merge` adds to the committed corpora the new inputs that add coverage (-merge=1);
# `make fuzz-seeds` rewrites the seeds. `make fuzz-mk` (the decoder alone, FUZZ_TIME seconds)
# needs no workspace. `make test` runs each target for 15 s (the fuzz section of CMakeLists.txt).
FUZZ_SECONDS ?= 20
FUZZ_TIME ?= 60
FUZZ_ALL := mikrokopter_stream_decoder mavlink_stream_parser tracker_image config_yaml bag
FUZZ_TARGETS ?= $(FUZZ_ALL)
FUZZ_BUILD := $(WS_ABS)/fuzz/build
FUZZ_CMAKE := cmake -S $(ROOT)/test/fuzz -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++
# Longest input: 4 kB, 32 kB for the bag target (its seeds are about 17 kB).
.PHONY: fuzz fuzz-build fuzz-mk fuzz-merge fuzz-seeds
fuzz-build: build
	@mkdir -p $(WS_ABS)/fuzz
	$(FUZZ_CMAKE) -DPOLE_QUAD_MSG_INCLUDE=$(WS_ABS)/devel/include > $(WS_ABS)/fuzz/cmake.log
	nice -n 19 cmake --build $(FUZZ_BUILD) -j$(JOBS)

fuzz: fuzz-build
	@rc=0; for t in $(FUZZ_TARGETS); do \
	  $(ROOT)/test/fuzz/run_fuzz $(FUZZ_BUILD)/fuzz_$$t --seeds $(ROOT)/test/fuzz/corpus/$$t \
	    --work $(WS_ABS)/fuzz/$$t --seconds $(FUZZ_SECONDS) \
	    --max-len $$([ $$t = bag ] && echo 32768 || echo 4096) || rc=1; \
	done; exit $$rc

fuzz-merge: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(WS_ABS)/fuzz/$$t/corpus; \
	  $(FUZZ_BUILD)/fuzz_$$t -merge=1 -max_len=$$([ $$t = bag ] && echo 32768 || echo 4096) \
	    $(ROOT)/test/fuzz/corpus/$$t $(WS_ABS)/fuzz/$$t/corpus 2>&1 | tail -1; \
	  echo "$$t: $$(ls $(ROOT)/test/fuzz/corpus/$$t | wc -l) files, $$(du -sh $(ROOT)/test/fuzz/corpus/$$t | cut -f1)"; \
	done

fuzz-seeds: fuzz-build
	/usr/bin/python3 $(ROOT)/test/fuzz/make_corpus.py
	ASAN_OPTIONS=detect_leaks=0 $(FUZZ_BUILD)/make_bag_seeds $(ROOT)/test/fuzz/corpus/bag

fuzz-mk: deps
	@mkdir -p $(WS_ABS)/fuzz
	$(FUZZ_CMAKE) > $(WS_ABS)/fuzz/cmake.log
	nice -n 19 cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_mikrokopter_stream_decoder
	$(ROOT)/test/fuzz/run_fuzz $(FUZZ_BUILD)/fuzz_mikrokopter_stream_decoder \
	  --seeds $(ROOT)/test/fuzz/corpus/mikrokopter_stream_decoder \
	  --work $(WS_ABS)/fuzz/mikrokopter_stream_decoder --seconds $(FUZZ_TIME)
