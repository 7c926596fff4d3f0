# vsonar: the two commands of the README, and the rest.
#
#   make demo      install only what the command needs, build only the command (build-demo/),
#                  run the main job (vision on an example image, then a 50 s closed-loop
#                  simulation with its pictures)
#   make test      install what is missing, build, run the whole suite
#   make test-browser  only the live view's test in Chromium (tests/browser)
#   make build     build into build/ (the command lands at build/bin/vsonar)
#   make install   install library, headers, CMake package, command and Python module
#                  (PREFIX=/usr/local)
#   make bench     run the benchmarks, write build/bench/results.json, print the table
#   make asan      the suite under AddressSanitizer + UndefinedBehaviorSanitizer, float-to-int
#                  overflow included (build-asan/)
#   make soak      20,000 frames through vsonar run and 300 s of sim with walkers, under ASan;
#                  wall time and memory (bench/soak.sh)
#   make fuzz      the libFuzzer targets of fuzz/ (clang, build-fuzz/), FUZZ_SECONDS (60) each;
#                  fails on any finding (fuzz/README.md)
#   make deps      only install the Debian packages

SHELL := /bin/bash
PREFIX ?= /usr/local
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
BUILD_TYPE ?= Release
CMAKE_FLAGS ?=

# ROS 1 as Debian packages it (ros/vsonar_ros, its rostests, roscore, rostopic; python3-nose
# only so that catkin does not say at configure time that nosetests is missing).
ROS_PACKAGES := ros-base-dev libimage-transport-dev libtf2-ros-dev libtf2-eigen-dev \
  libtf2-geometry-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev \
  libnav-msgs-dev libnodeletlib-dev libnodeletlib-tools python3-rostest librostest-dev \
  python3-roslaunch python3-rostopic python3-rosnode python3-rospy python3-sensor-msgs \
  python3-geometry-msgs python3-nose librosbag-storage-dev libtf2-msgs-dev

# What the library and the vsonar command need (make demo installs only these).
DEMO_PACKAGES := build-essential cmake pkg-config \
  libeigen3-dev libopencv-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libpng-dev libjpeg-dev \
  libboost-dev

# The Python module (python/): pybind11, Debian's Python with numpy, pytest for its suite.
PYTHON_PACKAGES := python3-dev pybind11-dev python3-numpy python3-pytest

# The live web view (--serve) and its test in a real browser (Chromium driven by
# playwright-core from npm, tests/browser; Debian's nodejs and npm unless node and npm are
# there already, from elsewhere).
WEB_PACKAGES := libcpp-httplib-dev chromium $(shell command -v npm >/dev/null 2>&1 || echo nodejs npm)

# Every Debian package the build, tests and benchmarks need.
APT_PACKAGES := $(DEMO_PACKAGES) python3 libgtest-dev libbenchmark-dev clang libclang-rt-14-dev \
  $(PYTHON_PACKAGES) $(WEB_PACKAGES) $(ROS_PACKAGES)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps install-packages build test test-browser demo install bench asan fuzz soak format clean
FUZZ_SECONDS ?= 60

all: build

deps:
	@$(MAKE) --no-print-directory install-packages PACKAGES="$(APT_PACKAGES)"

# The PACKAGES not installed yet, with apt-get (make deps, make demo).
install-packages:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make: installing (apt-get)$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build/CMakeCache.txt: | deps
	cmake -S . -B build -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DCMAKE_INSTALL_PREFIX=$(PREFIX) $(CMAKE_FLAGS)

build: deps build/CMakeCache.txt
	cmake --build build -j $(JOBS)

test: build
	cd build && ctest --output-on-failure -j $(JOBS)

# Only the live view in a real browser (part of make test too).
test-browser: build
	cd build && ctest --output-on-failure -R '^browser_view$$'

DEMO_OUT := out/demo
DEMO_BIN := build-demo/bin/vsonar
# Only the command (library, I/O, simulator, CLI): no tests, benchmarks, ROS node or fuzzers,
# in its own folder so that make test's build/ keeps every part.
demo:
	@echo "== make demo: the Debian packages the command needs (if any is missing)"
	@$(MAKE) --no-print-directory install-packages PACKAGES="$(DEMO_PACKAGES)"
	@echo "== building the vsonar command only (build-demo/; make test builds everything in build/)"
	@[ -f build-demo/Makefile ] || cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release \
	  -DVSONAR_BUILD_TESTS=OFF -DVSONAR_BUILD_BENCH=OFF -DVSONAR_BUILD_ROS=OFF \
	  -DVSONAR_BUILD_PYTHON=OFF >/dev/null
	cmake --build build-demo -j $(JOBS) --target vsonar_cli
	@mkdir -p $(DEMO_OUT)
	@echo "== vsonar demo: train a colour table on a labelled example, segment and scan another image"
	$(DEMO_BIN) train --config config/robocup_aibo.yaml \
	  --image examples/data/field_train.png --labels examples/data/field_train_labels.png \
	  -o $(DEMO_OUT)/field.tm --col $(DEMO_OUT)/field.col
	$(DEMO_BIN) classify --config config/robocup_aibo.yaml --set colors.table=$(CURDIR)/$(DEMO_OUT)/field.tm \
	  --image examples/data/field_test.png -o $(DEMO_OUT)/field_test_segmented.png \
	  --picture $(DEMO_OUT)/field_test_classes.png
	$(DEMO_BIN) detect --config config/robocup_aibo.yaml --set colors.table=$(CURDIR)/$(DEMO_OUT)/field.tm \
	  --image examples/data/field_test.png --json $(DEMO_OUT)/detect.json --overlay $(DEMO_OUT)/detect.png
	@echo "== look at $(DEMO_OUT)/field_test_classes.png (the image beside its classes) and"
	@echo "   $(DEMO_OUT)/detect.png (scan lines and detections with their ranges, like the paper's"
	@echo "   Figure 1); ranges per ray are in $(DEMO_OUT)/detect.json"
	@echo "== the closed loop: 50 s in the paper's arena with 8 random obstacles, on vision alone"
	$(DEMO_BIN) sim --seconds 50 --seed 1 --video 0 -o $(DEMO_OUT)/sim
	@echo "== with the video (camera | world | model, 5x real time): $(DEMO_BIN) sim --seconds 50 -o $(DEMO_OUT)/sim"

# The module goes where the Python it was built for (Debian's) looks under PREFIX; when the
# python3 on PATH is another interpreter of the same ABI (pyenv, a venv), into its site too,
# so that `python3 -c "import vsonar"` works as the README says.
install: build
	cmake --install build --prefix $(PREFIX)
	@built=$$(cat build/python/python_executable.txt 2>/dev/null); \
	on_path=$$(command -v python3 || true); \
	case "$(PREFIX)" in /usr|/usr/local) ;; *) on_path="";; esac; \
	if [ -n "$$built" ] && [ -n "$$on_path" ]; then \
	  info='import sys, sysconfig; print(sys.executable); print(sysconfig.get_config_var("EXT_SUFFIX")); print(sysconfig.get_paths()["purelib"])'; \
	  mapfile -t b < <("$$built" -c "$$info"); mapfile -t p < <("$$on_path" -c "$$info"); \
	  module="build/python/vsonar$${b[1]}"; \
	  if [ -f "$$module" ] && [ "$${b[0]}" != "$${p[0]}" ] && [ "$${b[1]}" = "$${p[1]}" ]; then \
	    install -m 644 "$$module" "$${p[2]}/" && \
	    echo "make install: the module also for $${p[0]} ($${p[2]}; numpy comes from that Python)"; \
	  fi; \
	fi

bench: build
	@mkdir -p build/bench
	build/bin/vsonar_bench --benchmark_repetitions=12 --benchmark_enable_random_interleaving=true --benchmark_min_time=0.2 \
	  --benchmark_report_aggregates_only=true \
	  --benchmark_out=build/bench/results.json --benchmark_out_format=json
	python3 bench/make_table.py build/bench/results.json

asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVSONAR_BUILD_BENCH=OFF -DVSONAR_BUILD_ROS=OFF \
	  -DVSONAR_BUILD_PYTHON=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined,float-cast-overflow"
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DVSONAR_BUILD_TESTS=OFF -DVSONAR_BUILD_BENCH=OFF -DVSONAR_BUILD_ROS=OFF -DVSONAR_BUILD_PYTHON=OFF \
	  -DVSONAR_BUILD_FUZZ=ON \
	  -DVSONAR_WERROR=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
	cmake --build build-fuzz -j $(JOBS) --target fuzzers
	FUZZ_SECONDS=$(FUZZ_SECONDS) fuzz/run.sh build-fuzz

soak: build
	@[ -x build-asan/bin/vsonar ] || $(MAKE) asan
	bench/soak.sh

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-asan build-fuzz build-consumer build-demo out
