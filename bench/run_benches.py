"""Run every bench/bench_*.py (``make bench``): each prints its table, then one summary.

Run: python bench/run_benches.py [name-substring ...]   e.g. ``python bench/run_benches.py core``

Each benchmark runs as its own process; its output is shown as it comes, except its last line
``BENCH_SUMMARY {json}``, which goes into the compact summary printed at the end. Node
benchmarks measure for ``BENCH_SECONDS`` (default 60 s each);
``BENCH_SECONDS=10 make bench`` is a quick pass. A failing benchmark is reported and the others
still run; the exit code is then 1. Figures depend on the machine and its load.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from _bench_common import SUMMARY_TAG, machine_note  # noqa: E402


def run(path: Path) -> tuple[dict | None, float, int]:
    print(f"== {path.relative_to(HERE.parent)}", flush=True)
    began = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, str(path)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    summary = None
    assert proc.stdout is not None
    for line in proc.stdout:
        if line.startswith(SUMMARY_TAG):
            summary = json.loads(line[len(SUMMARY_TAG):])
        else:
            print(line, end="", flush=True)
    code = proc.wait()
    return summary, time.monotonic() - began, code


def main() -> int:
    wanted = sys.argv[1:]
    benches = [
        p for p in sorted(HERE.glob("bench_*.py"))
        if not wanted or any(w in p.stem for w in wanted)
    ]
    rows: list[tuple[str, dict[str, str], float, int]] = []
    for path in benches:
        summary, seconds, code = run(path)
        name = summary["bench"] if summary else path.stem
        rows.append((name, summary["items"] if summary else {}, seconds, code))
        print(flush=True)
    print("== summary (" + machine_note() + ")")
    width = max((len(name) for name, *_ in rows), default=10)
    for name, items, seconds, code in rows:
        figures = "; ".join(f"{k} {v}" for k, v in items.items())
        status = "" if code == 0 else f"  FAILED (exit {code})"
        print(f"  {name:<{width}}  {figures}  [{seconds:.0f} s]{status}")
    return 0 if all(code == 0 for *_, code in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
