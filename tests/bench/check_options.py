#!/usr/bin/python3
"""The benches' command-line check (bench/study_tools.py check_options) and their reader of values
(option_value). Expected behaviour, from their contract: -h/--help prints the bench's docstring and
exits 0 before anything runs; an unknown argument, an option without its value, or a value that
does not parse exits non-zero with a message naming the argument; valid command lines pass, and
option_value gives each value as the check read it, or the default when the option is absent. Run in a child interpreter per case, as a
bench would be."""
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "bench"
CHILD = f"""
import sys
sys.path.insert(0, {str(BENCH)!r})
from study_tools import check_options, numbers, option_value
sys.argv = ["bench/example.py"] + sys.argv[1:]
check_options("Example bench. usage: bench/example.py [--reuse] [--grids 8,12] [--end 0.7] [--points nodes]",
              flags=("--reuse",), values={{"--grids": numbers(int), "--end": float, "--points": ("nodes", "quadrature")}})
print("passed", option_value("--grids", numbers(int), [16]), option_value("--end", float, 0.5),
      option_value("--points", ("nodes", "quadrature"), "nodes"))
"""

CASES = [  # arguments, expected exit status, text the output must hold
    ([], 0, "passed [16] 0.5 nodes"),
    (["--reuse", "--grids", "8,12", "--end", "0.7", "--points", "quadrature"], 0, "passed [8, 12] 0.7 quadrature"),
    (["--help"], 0, "Example bench. usage"),
    (["-h", "--bogus"], 0, "Example bench. usage"),
    (["--grid", "8"], 1, "unknown argument '--grid'"),
    (["stray"], 1, "unknown argument 'stray'"),
    (["--end"], 1, "--end needs a value"),
    (["--end", "--reuse"], 1, "--end needs a value"),
    (["--end", "0.7s"], 1, "--end 0.7s: expected a number"),
    (["--grids", "8,x"], 1, "--grids 8,x: expected a comma-separated list of integers"),
    (["--points", "cells"], 1, "--points cells: expected one of nodes, quadrature"),
]
# With positional=True (bench/compare_beats.py's folders), words without -- are the bench's own;
# options are still checked.
POSITIONAL_CASES = [
    (["folder-a", "--end", "0.7", "folder-b"], 0, "passed [16] 0.7 nodes"),
    (["folder-a", "--bogus"], 1, "unknown argument '--bogus'"),
]
CASES += [(a, s, t, True) for a, s, t in POSITIONAL_CASES]
CASES = [case if len(case) == 4 else (*case, False) for case in CASES]

failures = 0
for arguments, status, text, positional in CASES:
    code = CHILD.replace('"quadrature")})', '"quadrature")}, positional=True)') if positional else CHILD
    child = subprocess.run([sys.executable, "-c", code] + arguments, capture_output=True, text=True)
    output = child.stdout + child.stderr
    ok = child.returncode == status and text in output and ("passed" in output) == text.startswith("passed")
    print(f"{'ok' if ok else 'FAILED'}: {' '.join(arguments) or '(none)'} -> status {child.returncode}")
    failures += not ok
    if not ok:
        print(f"  expected status {status} and '{text}'; got: {output.strip()}")
sys.exit(1 if failures else 0)
