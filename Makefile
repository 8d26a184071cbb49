# Two commands on a fresh Debian 12 machine: `make demo` (the main job) and `make test` (every test).
# Both install what is missing (apt, venv, pinned pip requirements) and build the workspace first.
SHELL := /bin/bash
ROOT := $(abspath .)
ENV := source $(ROOT)/tools/env.sh
OUT ?= $(ROOT)/out
DEMO_EPISODES ?= 150
EVAL_EPISODES ?= 10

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
	@$(ENV) && python -m tb_bringup.train --method dynamic --episodes $(DEMO_EPISODES) --out $(OUT)/demo_train --quiet
	@$(ENV) && roslaunch tb_bringup train.launch evaluate:=$(OUT)/demo_train/checkpoint.pt episodes:=$(EVAL_EPISODES) \
		out:=$(OUT)/demo_eval record:=true 2>&1 | grep -E 'episode [0-9]+:|done' || true
	@test -s $(OUT)/demo_eval/eval.csv || { echo "demo: the evaluation through the ROS graph wrote no eval.csv"; exit 1; }
	@$(ENV) && python -m tb_bringup.analyze $(OUT)/demo_train -o $(OUT)/demo_train > $(OUT)/demo_train.log
	@$(ENV) && python -m tb_bringup.analyze $(OUT)/demo_eval/run.bag -o $(OUT)/demo_eval > $(OUT)/demo_eval.log
	@{ echo "# Demo: dynamic-ε DQL in arena_4x4"; echo; \
	   echo "Training, $(DEMO_EPISODES) episodes in-process ($(OUT)/demo_train/fig4.png):"; echo; \
	   grep '^|' $(OUT)/demo_train.log; echo; \
	   echo "Greedy evaluation of its checkpoint through the ROS graph, $(EVAL_EPISODES) episodes, from the recorded bag:"; \
	   echo; grep '^|' $(OUT)/demo_eval.log; } > $(OUT)/demo_summary.md
	@cat $(OUT)/demo_summary.md

test: build lint test-ros test-core

lint:
	@$(ENV) && ruff check src tests conftest.py && ruff format --check src tests conftest.py
	@find src -name '*.cpp' -o -name '*.hpp' | xargs clang-format --dry-run -Werror
	@$(ENV) && mypy

test-ros:
	@rm -rf build/test_results && bash tools/build.sh run_tests -j1 > test-ros.log 2>&1 || { tail -60 test-ros.log; exit 1; }
	@$(ENV) && catkin_test_results build/test_results --verbose > test-results.log 2>&1 || { \
	  grep -E 'FAIL|ERROR|Traceback' -A5 test-ros.log | head -60; echo "== failing tests (whole report: test-results.log)"; \
	  grep -vE '^\s*$$' test-results.log | tail -40; exit 1; }
	@tail -1 test-results.log

test-core:
	@$(ENV) && python -m pytest -q

bench: build
	@$(ENV) && for b in $(filter-out %/soak.py,$(wildcard src/*/bench/*.py)); do echo "== $$b"; python $$b; done
	@echo "== bench_dwa" && $(ROOT)/devel/lib/tb_dwa_assist/bench_dwa

clean:
	rm -rf build devel install build.log test-ros.log test-results.log
