# Two-command quick start: `make demo` and `make test` (see README).
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test install kernels clean mpi mpi-ci browser browser-ci fuzz

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

# The numba kernels compiled into numba's cache once, so that no analysis waits for them (about 45 s
# the first time on 2 cores, 1 s to load them afterwards; a changed kernel source is compiled again)
kernels: $(STAMP)
	$(BIN)/mdao compile

# The Georgia Tech TBW's own OpenVSP model (reference data beside the checkout), imported and compared too
GT_TBW := ../shared/reference/aircraft/data/sarojini2022_gt_asdl/TBW/OpenVSP/tbw.vsp3

# The most complete study available on the TBW-I: validate (with a three-view), design structure matrix
# + N2 page, VLM analysis with plots, stability derivatives (.stab), the trimmed drag breakdown, the SBW /
# TBW-I / TBW-II comparison report with each one's 6-DOF modes (with the Georgia Tech TBW imported from its .vsp3 when ../shared is
# there), and a design of experiments over span and strut station.
demo: $(STAMP) kernels
	$(BIN)/mdao check configs/tbw --plot results/tbw
	$(BIN)/mdao dsm configs/tbw --out results/tbw/n2.html
	$(BIN)/mdao analyze configs/tbw --alpha 2.5 --plot results/tbw
	$(BIN)/mdao stability configs/tbw --alpha 2.5 --mach 0.7 --out results/tbw
	$(BIN)/mdao performance configs/tbw --speeds 700 900 5 --csv results/tbw --plot results/tbw/performance.png
	@if [ -f $(GT_TBW) ]; then $(BIN)/mdao import $(GT_TBW) --name gt_tbw_vsp3 --out results/gt_tbw --overwrite; fi
	$(BIN)/mdao compare configs/sbw configs/tbw configs/tbw2 $$([ -d results/gt_tbw ] && echo results/gt_tbw) --alpha 2 2.5 3 --mach 0.7 0.8 --modes --out results/compare
	$(BIN)/mdao run configs/tbw/doe.yaml --out results/tbw/doe --overwrite

test: $(STAMP) kernels mpi-ci browser-ci
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

# MPI for the parallel DOE test: Debian's Open MPI and the mpi4py wheel (about 25 s). `make mpi` on
# request; in CI (CI=true, root, apt-get present) `make test` does it, and the test skips without it.
mpi: $(STAMP)
	command -v mpirun >/dev/null || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openmpi-bin)
	$(BIN)/python -m pip install --quiet mpi4py

mpi-ci: $(STAMP)
	@if [ "$$CI" = "true" ] && [ "$$(id -u)" = "0" ] && command -v apt-get >/dev/null; then \
		$(MAKE) --no-print-directory mpi || echo "MPI could not be installed: the MPI test will skip"; fi

# Debian's Chromium and ChromeDriver for the report page test (tests/mdao/report/test_page.py), the same
# way: `make browser` on request, in CI by `make test`; without them the test skips and says why.
browser: $(STAMP)
	(command -v chromium && command -v chromedriver) >/dev/null || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver)

browser-ci: $(STAMP)
	@if [ "$$CI" = "true" ] && [ "$$(id -u)" = "0" ] && command -v apt-get >/dev/null; then \
		$(MAKE) --no-print-directory browser || echo "Chromium could not be installed: the report page test will skip"; fi

# A longer fuzzing run than the test suite's (benchmarks/fuzz.py: 3 seeds x 1300 cases, about 10 minutes).
fuzz: $(STAMP)
	$(BIN)/python benchmarks/fuzz.py

clean:
	rm -rf $(VENV) results .pytest_cache
