# pre-commit install: the checks CI runs, before each commit
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --fix
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format
        language: system
        types: [python]
      - id: mypy
        name: mypy (strict on yardopt, solvers, cli.py)
        entry: mypy
        language: system
        types: [python]
        pass_filenames: false
