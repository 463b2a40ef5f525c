"""Code rules of the drumpost package that ruff does not check (``make lint`` runs ruff)."""

from __future__ import annotations

import ast
from pathlib import Path

import drumpost

PACKAGE = Path(drumpost.__file__).parent
MAX_LINES = 80  # the developer guide: functions of at most ~80 lines


def test_no_function_is_longer_than_80_lines():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_LINES:
                    long.append(f"{path.relative_to(PACKAGE)}:{node.lineno} {node.name} ({n})")
    assert not long, "functions over 80 lines: " + ", ".join(long)


def test_every_command_module_has_add_args_and_run():
    from drumpost._cli import COMMANDS

    for cmd in COMMANDS:
        assert callable(cmd.add_args) and callable(cmd.run), cmd.__name__
        assert cmd.NAME and cmd.HELP and cmd.DESCRIPTION, cmd.__name__
