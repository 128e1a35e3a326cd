# Two-command quick start: `make demo` and `make test` (see README).
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test install clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

# The most complete study available on the TBW-I: validate, design structure matrix + N2 page, VLM
# analysis with plots, stability derivatives (.stab), and the SBW / TBW-I / TBW-II comparison report.
demo: $(STAMP)
	$(BIN)/mdao check configs/tbw
	$(BIN)/mdao dsm configs/tbw --out results/tbw/n2.html
	$(BIN)/mdao analyze configs/tbw --alpha 2.5 --plot results/tbw
	$(BIN)/mdao stability configs/tbw --alpha 2.5 --mach 0.7 --out results/tbw
	$(BIN)/mdao compare configs/sbw configs/tbw configs/tbw2 --alpha 2 2.5 3 --mach 0.7 0.8 --out results/compare

test: $(STAMP)
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) results .pytest_cache
