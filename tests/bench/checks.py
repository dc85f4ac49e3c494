"""The benches' checks' one way to compare and report: each check prints ok or FAILED with the
value and what was expected, and exit_status() is non-zero when any failed (ctest reads it)."""
import sys

failures = 0


def check(name, value, expected, tolerance):
    """Whether |value - expected| <= tolerance, printed."""
    return verdict(f"{name}: {value:.12g} (expected {expected:.12g} within {tolerance:.2g})", abs(value - expected) <= tolerance)


def verdict(what, ok):
    """Prints what with ok or FAILED and counts a failure."""
    global failures
    failures += not ok
    print(f"{'ok' if ok else 'FAILED'}: {what}")
    return ok


def exit_status():
    sys.exit(1 if failures else 0)
