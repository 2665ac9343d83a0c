# hexa: make setup | test | test-fast | demo | bench | firmware | train-fk
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
PKGS   := hexa_description hexa_kinematics hexa_control hexa_sim hexa_hw_bridge hexa_hw_emulators hexa_ft_driver hexa_msgs_py \
          hexa_cli hexa_panel hexa_firmware
FW_SRC := $(wildcard hexa_firmware/src/*.c hexa_firmware/include/*.h hexa_firmware/ports/host/*)
STAMP  := $(VENV)/.hexa-installed
WEB    := hexa_panel/web
export ROS_LOG_DIR ?= $(CURDIR)/.ros_log

.PHONY: setup system test test-fast demo bench docs firmware train-fk clean

setup: system $(STAMP)

# What the tests need from the system: iproute2's `ip` (the two-host test's network namespaces), Debian's
# Chromium (the panel's browser tests, driven by playwright), npm (the panel's plotting library), and the firmware's
# compilers (gcc for its host library and the sanitizer build, the cross compiler with newlib for its images) and
# QEMU (its Cortex-M3 image's boot test). Installed only when missing (apt needs root, as CI runs).
system:
	@command -v ip >/dev/null || (apt-get update -qq && apt-get install -y -qq iproute2)
	@command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium)
	@command -v npm >/dev/null || (apt-get update -qq && apt-get install -y -qq npm)
	@command -v gcc >/dev/null && command -v nm >/dev/null || (apt-get update -qq && apt-get install -y -qq gcc binutils)
	@command -v arm-none-eabi-gcc >/dev/null && test -e /usr/lib/arm-none-eabi/newlib || (apt-get update -qq && \
	  apt-get install -y -qq --no-install-recommends gcc-arm-none-eabi libnewlib-arm-none-eabi)
	@command -v qemu-system-arm >/dev/null || (apt-get update -qq && \
	  apt-get install -y -qq --no-install-recommends qemu-system-arm)

# Idempotent: the venv is made once; requirements and the editable packages are (re)installed only when
# requirements.txt or a package's setup.py / package.xml changed since the last install, or the firmware's host
# library's C sources (pip compiles them into hexa_firmware/hexa_firmware/_hexa_fw*.so).
$(STAMP): requirements.txt $(foreach p,$(PKGS),$(p)/setup.py $(p)/package.xml) $(WEB)/node_modules/.package-lock.json \
          $(FW_SRC)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade "pip==26.3"
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --config-settings editable_mode=compat $(foreach p,$(PKGS),-e $(p))
	$(PY) tools/warm_caches.py
	touch $(STAMP)

# The panel's plotting library, from the npm registry as its lockfile pins it (hexa_panel's setup.py copies it in)
$(WEB)/node_modules/.package-lock.json: $(WEB)/package-lock.json
	npm ci --prefix $(WEB) --no-audit --no-fund

# The graph tests and the other wall-clock tests (marker wallclock: every graph test not on lockstep time, and the
# QEMU boot; pytest.ini) run in a pytest process of their own, one test at a time, because the CLI tests leave
# background work in theirs (measured: helix RMS 0.5 mm alone, 2 mm after the bag tests in one process), and first:
# the CI VM is burstable, and after a stretch at full speed its hypervisor takes most of the CPU (docs/testing.md).
# The lockstep graph tests need no host speed, but beside the parallel pass they ran 2-3x slower and that pass took
# 647 s instead of 182 (measured, docs/testing.md): they stay here. The others run on both cores (pytest-xdist;
# each worker on a ROS domain of its own: tests/conftest.py), a module to a worker (--dist loadscope: a module's
# fixtures are built once; the 40-trial ILC fixture's tests could land on both workers). Both passes run, and the
# target fails if either did.
# At the end, both passes' host speed, the graph tests' CPU and every failure's reason, one line each (a CI log's
# tail is often all that is read).
test: setup
	rm -f .ros_log/summary.txt; mkdir -p .ros_log
	HEXA_TEST_SUMMARY=.ros_log/summary.txt $(PY) -m pytest -m "graph or wallclock" --durations=15; graph=$$?; \
	HEXA_TEST_SUMMARY=.ros_log/summary.txt $(PY) -m pytest -m "not graph and not wallclock" -n 2 --dist loadscope \
	  --durations=10; \
	rest=$$?; cat .ros_log/summary.txt; test $$graph -eq 0 -a $$rest -eq 0

test-fast: setup
	$(PY) -m pytest -m "not slow and not wallclock" -n 2 && $(PY) -m pytest -m "wallclock and not slow"

demo: setup
	$(PY) -m hexa_control.experiments.demo

bench: setup
	$(PY) bench/bench_kinematics.py
	$(PY) bench/bench_plant.py
	$(PY) bench/bench_position.py
	$(PY) bench/bench_calibration.py
	$(PY) bench/bench_contact.py
	$(PY) bench/bench_graph.py
	$(PY) bench/bench_graph.py --busy
	$(PY) bench/bench_nodes.py
	$(PY) bench/bench_panel.py
	$(PY) bench/bench_lockstep.py
	$(PY) bench/bench_bridge.py
	$(PY) bench/bench_sweep.py
	$(PY) bench/bench_firmware.py

# The firmware's ARM images (the HT32F175x's and QEMU's) and their flash and RAM (hexa_firmware/Makefile)
firmware: setup
	$(MAKE) -C hexa_firmware PYTHON=$(CURDIR)/$(PY)

# docs/interfaces.md from the nodes' own declarations (tests/test_interface_reference.py checks it)
docs: setup
	$(PY) -m hexa_cli.reference docs/interfaces.md
	$(PY) tests/claims.py docs/testing.md

train-fk: setup
	$(PY) -m hexa_kinematics.train_fk

clean:
	rm -rf $(VENV) .ros_log .pytest_cache .hypothesis
