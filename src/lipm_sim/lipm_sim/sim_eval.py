"""``make sim-eval``: the simulated experiments, printed as tables.

    python -m lipm_sim.sim_eval [--quick]

1. The paper's experiment with the stabilizer's feedback on and off (and, for the record, with
   body-inclination control alone: what the ZMP feedback adds).
2. A lateral push at mid-walk (8 steps of 0.15 m): the largest impulse survived on and off.
3. A 5 degree ramp, 10 steps of 0.15 m up, on and off.
"""

from __future__ import annotations

import argparse
import math

from .evaluation import MARGIN, WalkMetrics
from .experiments import (
    PUSH_DURATION,
    largest_push_survived,
    paper_walk,
    simulate,
    straight_walk,
)

PUSHES = [10.0, 20.0, 30.0, 35.0, 40.0, 45.0, 50.0, 60.0, 80.0, 100.0]  # [N s]


def _mm(x: float) -> str:
    return "-" if not math.isfinite(x) else f"{1e3 * x:.1f} mm"


def _deg(x: float) -> str:
    return f"{math.degrees(x):.2f} deg"


ROWS = (
    ("steps taken", lambda m: str(m.steps)),
    ("fell", lambda m: f"yes, at {m.duration:.2f} s" if m.fell else "no"),
    ("foothold error vs plan (max)", lambda m: _mm(m.foothold_error)),
    ("loaded sole slip per stance (max)", lambda m: _mm(m.slip)),
    ("loaded sole tilt (max)", lambda m: _deg(m.sole_tilt)),
    (
        f"SS time with ZMP >= {MARGIN * 1e3:.0f} mm inside",
        lambda m: f"{100 * m.zmp_margin_share:.1f} %",
    ),
    ("ZMP margin in SS (min)", lambda m: _mm(m.zmp_margin_min)),
    ("ZMP error RMS (contact vs reference)", lambda m: _mm(m.zmp_rms)),
    ("body inclination RMS", lambda m: _deg(m.tilt_rms)),
    ("CoM tracking error RMS", lambda m: _mm(m.com_rms)),
    ("sensor ZMP vs contact ZMP RMS", lambda m: _mm(m.sensor_zmp_rms)),
    ("real-time factor", lambda m: f"{m.real_time_factor:.1f}x"),
)


def table(title: str, columns: dict[str, WalkMetrics]) -> str:
    names = list(columns)
    width = max(len(r[0]) for r in ROWS) + 2
    lines = [f"## {title}", "", "| | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for label, cell in ROWS:
        lines.append(f"| {label:<{width}}| " + " | ".join(cell(columns[n]) for n in names) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="only the paper walk, on and off")
    args = parser.parse_args(argv)

    paper = paper_walk()
    columns = {
        "feedback on": simulate(paper, True)[1],
        "feedback off": simulate(paper, False)[1],
    }
    if not args.quick:
        columns["on, ZMP feedback off"] = simulate(
            paper, True, stabilizer={"zmp_feedback_frequency": 0.0}
        )[1]
    print(table("The paper's experiment (19 steps of 0.8 s)", columns), "\n", flush=True)
    if args.quick:
        return 0

    push_walk = straight_walk(8, 0.15)
    print(f"## Lateral push at mid-walk (+y, on the base, {PUSH_DURATION} s; 8 steps of 0.15 m)\n")
    print("| | largest impulse survived | smallest that fells it |\n|---|---|---|")
    for label, feedback in (("feedback on", True), ("feedback off", False)):
        survived, fell = largest_push_survived(push_walk, feedback, PUSHES)
        fells = "-" if fell is None else f"{fell:.0f} N s"
        print(f"| {label} | {survived:.0f} N s | {fells} |", flush=True)
    print()

    ramp = straight_walk(10, 0.15, math.tan(math.radians(5.0)))
    columns = {"feedback on": simulate(ramp, True)[1], "feedback off": simulate(ramp, False)[1]}
    print(table("5 degree ramp, 10 steps of 0.15 m up", columns))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
