"""Run hostile command lines in one process under a 2 GiB address-space limit (tests/test_hostile.py).

    python tests/hostile_worker.py CASES.json RESULTS.json

CASES.json: a list of {"id", "argv", "out"}; for each, ``golf_env.cli.main(argv)`` runs with stdout
and stderr captured. RESULTS.json: per id the exit status, stderr, seconds, and the state of the
output folder afterwards (absent, or the names of the files in it) and of any temporary siblings.
"""

import contextlib
import io
import json
import resource
import sys
import time
from pathlib import Path

LIMIT = 2 << 30  # bytes of address space


def folder_state(out):
    if out is None:
        return None, []
    p = Path(out)
    siblings = sorted(q.name for q in p.parent.glob(f".{p.name}.*")) if p.parent.exists() else []
    return (sorted(q.name for q in p.iterdir()) if p.is_dir() else (None if not p.exists() else "file")), siblings


def main(cases_path, results_path):
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT, LIMIT))
    from golf_env.cli import main as cli

    with contextlib.redirect_stdout(io.StringIO()):  # warm up: numba caches, the catalogue
        cli(["frequency"])
    results = {}
    for case in json.loads(Path(cases_path).read_text()):
        err, out = io.StringIO(), io.StringIO()
        t0 = time.perf_counter()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                rc = cli(case["argv"])
            except SystemExit as exc:  # --help and the like
                rc = exc.code
        seconds = time.perf_counter() - t0
        state, siblings = folder_state(case.get("out"))
        results[case["id"]] = {"rc": rc, "stderr": err.getvalue(), "seconds": seconds, "out": state,
                               "siblings": siblings}
    Path(results_path).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main(*sys.argv[1:3])
