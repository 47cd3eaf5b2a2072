"""The checks the tools' tests make (tests/render/*_test.py): each check
prints "ok: WHAT" or "FAILED: WHAT"; finish() ends the test, failing it
after any failed check."""
import sys

failures = []


def check(cond, what):
    print(("ok: " if cond else "FAILED: ") + what)
    if not cond:
        failures.append(what)


def finish():
    print(f"{len(failures)} check(s) failed" if failures else "all checks passed")
    sys.exit(1 if failures else 0)
