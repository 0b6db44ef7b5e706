# The two commands a new user needs (README): `make demo` and `make test`.
PYTHON := .venv/bin/python
OUT := out

.PHONY: setup demo test bench generate check-generated clean

setup:
	@bash scripts/setup.sh

# Generate (and prove generated/ is current), check the stability claims,
# simulate the paper's scenarios, print Table 1 and write the figures to out/.
demo: setup
	$(PYTHON) -m codegen --check
	$(PYTHON) -m wmr_asmc check
	$(PYTHON) -m wmr_asmc table1 --out $(OUT)

test: setup
	$(PYTHON) -m pytest -q

bench: setup
	@for script in bench/*.py; do echo "== $$script"; $(PYTHON) $$script || exit 1; done

# Everything written from the model: generated/ and docs/configuration.md.
generate: setup
	$(PYTHON) -m codegen
	$(PYTHON) -m wmr_asmc.docs

clean:
	rm -rf $(OUT) build
