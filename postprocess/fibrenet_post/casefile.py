"""Case files as fibrenet reads them: the resolved case (`fibrenet resolve`: bases merged,
defaults filled in, every stage named) and a case that extends another with a few keys set (a
sweep's run). Keys are dotted paths as a case file's overrides address them (docs/case_files.md,
"Bases"): tables by key, arrays of tables by index or by name, `materials.pulp.
transverse_modulus`, `stages.zd.strain_rate`, `fibres.0.radius`; fibrenet checks them.
"""
from __future__ import annotations

import datetime
import json
import math
import os
import re
import subprocess
import tomllib
from pathlib import Path
from typing import Any, Sequence

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def parse_value(text: str) -> Any:
    """A command-line value: a TOML literal (1e9, 3, true, "10 GPa", [1, 2]) or else the text
    itself as a string (10 GPa)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text.strip()


def resolve(case: Path, fibrenet: Sequence[str]) -> dict[str, Any]:
    """The resolved case of `case` (`FIBRENET resolve CASE`, as DIR/resolved.toml holds it);
    ValueError with fibrenet's message when the case is refused."""
    try:
        done = subprocess.run([*fibrenet, "resolve", str(case)], capture_output=True, text=True)
    except OSError as error:
        raise ValueError(f"cannot run {' '.join(fibrenet)}: {error}") from error
    if done.returncode != 0:
        raise ValueError(done.stderr.strip() or f"{' '.join(fibrenet)} resolve {case}: exit {done.returncode}")
    return tomllib.loads(done.stdout)


def stage_names(resolved: dict[str, Any]) -> list[str]:
    """The stages' names in chain order, as fibrenet gave them (a resolved case names every one)."""
    return [stage["name"] for stage in resolved["stages"]]


def _key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k, ensure_ascii=False)


def value_text(v: Any) -> str:
    """v as TOML inline text (tables inline, {k = v})."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (datetime.date, datetime.time)):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(value_text(e) for e in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {value_text(e)}" for k, e in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def extending(base: Path, values: dict[str, Any], at: Path) -> str:
    """The text of a case file in directory `at` that extends `base` (by its path relative to
    `at`) with each dotted key of `values` set."""
    lines = [f"base = {value_text(os.path.relpath(base.resolve(), at.resolve()))}"]
    for key, value in values.items():
        lines.append(f"{'.'.join(_key(part) for part in key.split('.'))} = {value_text(value)}")
    return "\n".join(lines) + "\n"
