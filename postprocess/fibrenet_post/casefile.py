"""Case files: values addressed by dotted TOML paths, and a TOML writer.

A path walks tables by key and arrays of tables by index or by name: `materials.pulp.
transverse_modulus`, `stages.zd.strain_rate`, `fibres.0.radius`. An entry's name is its `name`
key or, for entries with a `type` and no name, the name fibrenet gives it: the type, then
type_2, type_3, … for repeats.
"""
from __future__ import annotations

import copy
import datetime
import json
import math
import re
import tomllib
from typing import Any

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def parse_value(text: str) -> Any:
    """A command-line value: a TOML literal (1e9, 3, true, "10 GPa", [1, 2]) or else the text
    itself as a string (10 GPa)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text.strip()


def _names(entries: list[Any]) -> list[str | None]:
    seen: dict[str, int] = {}
    names = []
    for e in entries:
        if not isinstance(e, dict):
            names.append(None)
        elif "name" in e:
            names.append(str(e["name"]))
        elif "type" in e:
            seen[e["type"]] = seen.get(e["type"], 0) + 1
            names.append(e["type"] if seen[e["type"]] == 1 else f"{e['type']}_{seen[e['type']]}")
        else:
            names.append(None)
    return names


def stage_names(doc: dict[str, Any]) -> list[str | None]:
    """The names fibrenet gives the case's [[stages]], in order."""
    return _names(doc.get("stages", []))


def _child(node: Any, part: str, where: str) -> tuple[Any, str | int]:
    """The element `part` of a table or array, and the key or index it has there."""
    if isinstance(node, dict):
        if part not in node:
            raise KeyError(f"{where or 'the case'} has no key '{part}'; its keys: {', '.join(node)}")
        return node[part], part
    if isinstance(node, list):
        if re.fullmatch(r"\d+", part):
            if int(part) >= len(node):
                raise KeyError(f"{where} has {len(node)} entries, no index {part}")
            return node[int(part)], int(part)
        names = _names(node)
        if part not in names:
            valid = ", ".join(n for n in names if n) or "none"
            raise KeyError(f"{where} has no entry named '{part}'; its names: {valid}")
        return node[names.index(part)], names.index(part)
    raise KeyError(f"{where} is a value, not a table or array")


def get_value(doc: dict[str, Any], key: str) -> Any:
    node, where = doc, ""
    for part in key.split("."):
        node, _ = _child(node, part, where)
        where = f"{where}.{part}" if where else part
    return node


def set_value(doc: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """A copy of doc with `key` set to value; the key's parent must exist, the key itself may be
    new (a parameter left at its default)."""
    out = copy.deepcopy(doc)
    *parents, last = key.split(".")
    parent = get_value(out, ".".join(parents)) if parents else out
    if isinstance(parent, dict):
        parent[last] = value
    else:
        _, index = _child(parent, last, ".".join(parents))
        parent[index] = value
    return out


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


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(e, dict) for e in v)


def dumps(doc: dict[str, Any]) -> str:
    """TOML text of doc: tables as [a.b] sections, lists of tables as [[a.b]] entries."""
    lines: list[str] = []

    def table(t: dict[str, Any], path: list[str]) -> None:
        for k, v in t.items():
            if not isinstance(v, dict) and not _is_table_array(v):
                lines.append(f"{_key(k)} = {value_text(v)}")
        for k, v in t.items():
            name = ".".join(_key(p) for p in path + [k])
            if isinstance(v, dict):
                lines.extend(["", f"[{name}]"])
                table(v, path + [k])
            elif _is_table_array(v):
                for entry in v:
                    lines.extend(["", f"[[{name}]]"])
                    table(entry, path + [k])

    table(doc, [])
    return "\n".join(lines).lstrip("\n") + "\n"
