"""Markdown tables of ``ParamSpec`` rows: the README's parameter tables are made with this, and
a test checks that the README still carries exactly these rows."""

from __future__ import annotations

from collections.abc import Iterable

from lipm_common.param_spec import ParamSpec


def _range(spec: ParamSpec) -> str:
    if spec.choices is not None:
        return " / ".join(spec.choices)
    if spec.low is None and spec.high is None:
        return ""
    low = "" if spec.low is None else f"{'(' if spec.low_open else '['}{spec.low:g}"
    high = "" if spec.high is None else f"{spec.high:g}{')' if spec.high_open else ']'}"
    if spec.low is None:
        return f"≤ {high[:-1]}" if not spec.high_open else f"< {high[:-1]}"
    if spec.high is None:
        return f"> {low[1:]}" if spec.low_open else f"≥ {low[1:]}"
    return f"{low}, {high}"


def _default(spec: ParamSpec) -> str:
    value = spec.default
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"`{value}`" if value else '`""`'
    return f"{value:g}" if isinstance(value, float) else str(value)


def row(spec: ParamSpec) -> str:
    """One table row: name, default, range, description (read-only ones say so)."""
    note = " (read-only: set at start-up)" if spec.read_only else ""
    desc = spec.description.replace("|", "\\|")
    return f"| `{spec.name}` | {_default(spec)} | {_range(spec)} | {desc}{note} |"


def table(specs: Iterable[ParamSpec]) -> str:
    lines = ["| parameter | default | range | meaning |", "|---|---|---|---|"]
    return "\n".join(lines + [row(s) for s in specs])
