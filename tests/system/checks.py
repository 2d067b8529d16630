"""The ok/FAIL lines of the system tests that report check by check (install_test.py,
policy_polish_test.py): check() prints each and keeps the failures; finish() says how many
and gives the exit code."""

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)
    return condition


def finish():
    print("%d failure(s)" % len(failures))
    return 1 if failures else 0
