# Two commands on a fresh Debian 12 machine: `make demo` (the main job) and `make test` (every test).
# Both install what is missing (apt, venv, pinned pip requirements) and build the workspace first.
SHELL := /bin/bash
ROOT := $(abspath .)
ENV := source $(ROOT)/tools/env.sh
OUT ?= $(ROOT)/out
DEMO_EPISODES ?= 60

.PHONY: setup build demo test test-core test-ros lint bench clean

setup:
	@bash tools/setup.sh

build: setup
	@bash tools/build.sh > build.log 2>&1 || { tail -40 build.log; exit 1; }
	@echo "build: ok (log in build.log)"

demo: build
	@mkdir -p $(OUT)
	@$(ENV) && roslaunch tb_stage_sim demo.launch out:=$(OUT)/demo_maze.png 2>&1 | grep -v '^\s*$$' | tail -20 || true
	@test -s $(OUT)/demo_maze.png && echo "demo: wrote $(OUT)/demo_maze.png"
	@$(ENV) && python -m tb_dql_agent.train --method dynamic --episodes $(DEMO_EPISODES) --out $(OUT)/demo_train --quiet
	@$(ENV) && python -m tb_dql_agent.results $(OUT)/demo_train -o $(OUT)/demo_train.png --smooth 5

test: build lint test-ros test-core

lint:
	@$(ENV) && ruff check src tests && ruff format --check src tests
	@find src -name '*.cpp' -o -name '*.hpp' | xargs clang-format --dry-run -Werror

test-ros:
	@rm -rf build/test_results && bash tools/build.sh run_tests -j1 > test-ros.log 2>&1 || { tail -60 test-ros.log; exit 1; }
	@$(ENV) && catkin_test_results build/test_results --verbose || { grep -E 'FAIL|ERROR|Traceback' -A5 test-ros.log | head -80; exit 1; }

test-core:
	@$(ENV) && python -m pytest -q src/*/test tests

bench: build
	@$(ENV) && for b in src/*/bench/*.py; do echo "== $$b"; python $$b; done
	@echo "== bench_dwa" && $(ROOT)/devel/lib/tb_dwa_assist/bench_dwa

clean:
	rm -rf build devel install build.log test-ros.log
