# The checks CI runs, before each commit (pip install pre-commit; pre-commit install). They run
# with the project's own environment (language: system), so the versions are the ones
# `sh scripts/install.sh --test` installed: no second copy of the tools to keep in step.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check (the rules of pyproject.toml)
        entry: .venv/bin/python -m ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format (the code as the formatter writes it)
        entry: .venv/bin/python -m ruff format --check --force-exclude
        language: system
        types: [python]
      - id: import-layers
        name: lint-imports (the rooms of docs/architecture.md)
        entry: .venv/bin/lint-imports
        language: system
        pass_filenames: false
        types: [python]
      - id: mypy
        name: mypy (the core rooms of [tool.mypy] in pyproject.toml)
        entry: .venv/bin/python -m mypy
        language: system
        pass_filenames: false
        types: [python]
      - id: self-contained
        name: nothing refers outside the repository
        entry: .venv/bin/python -m pytest -q -p no:xvfb tests/test_self_contained.py
        language: system
        pass_filenames: false
