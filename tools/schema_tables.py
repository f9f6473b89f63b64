#!/usr/bin/env python3
"""Print Markdown tables of the parameters of the given factory ids, from choreo.plugins().

    PYTHONPATH=build/release/python /usr/bin/python3 tools/schema_tables.py \
        choreo.spring_mesh.snake choreo.spring_mesh.worm choreo.spring_mesh.muscle_wave \
        choreo.obstacles.field

One table per factory: name, type, unit, default, range or choices, LIVE (settable while the
world runs), doc. Without arguments it lists the factory ids known to this build.
"""

import math
import sys

import choreo

BIG = 1e300  # the schema's "any real" bound is +-DBL_MAX


def fmt_number(x, kind):
    if kind == "int" or (isinstance(x, float) and x.is_integer() and abs(x) < 1e15 and kind != "real"):
        return str(int(x))
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:g}"


def fmt_value(v, kind):
    if v is None:
        return "(required)" if kind == "object" else "—"
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, (int, float)):
        return fmt_number(float(v) if kind != "int" else v, kind)
    if isinstance(v, dict):
        # records and tagged values, as a scene writes them
        return "{" + ", ".join(f"'{k}': {fmt_value(x, 'real')}" for k, x in v.items()) + "}"
    if isinstance(v, (tuple, list)):
        # the JSON schema writes vectors as arrays: show them as the tuples a scene writes
        vector = kind in ("vec2", "vec3") or isinstance(v, tuple)
        inner_kind = "vec3" if kind in ("vec3_list",) else "real"
        inner = ", ".join(fmt_value(x, inner_kind) for x in v)
        return f"({inner})" if vector else f"[{inner}]"
    return str(v)


def fmt_range(p):
    kind = p["type"]
    if "choices" in p:
        return " \\| ".join(f"`{c}`" for c in p["choices"])
    if kind == "object":
        return f"a {p.get('object_kind', 'object')}"
    if "fields" in p:
        return "fields " + ", ".join(f"`{f['name']}`" for f in p["fields"])
    if "alternatives" in p:
        return "one of " + ", ".join(f"`{a['name']}`" for a in p["alternatives"])
    if "min" not in p or "max" not in p:
        return "—"
    lo, hi = p["min"], p["max"]
    if abs(lo) > BIG and abs(hi) > BIG:
        return "any"
    return f"[{fmt_number(lo, kind)}, {fmt_number(hi, kind)}]"


def escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def table(entry):
    lines = [f"#### `{entry['id']}` ({entry['kind']})", ""]
    if entry.get("summary"):
        lines += [escape(entry["summary"]) + ".", ""]
    if entry.get("example"):
        lines += [f"Example parameters: `{entry['example']}`.", ""]
    if entry.get("example_objects"):
        lines += [f"Example context: `{entry['example_objects']}`.", ""]
    lines += ["| name | type | unit | default | range / choices | LIVE | doc |",
              "|---|---|---|---|---|---|---|"]
    for p in entry["params"]:
        default = "(required)" if p.get("required") else fmt_value(p.get("default"), p["type"])
        lines.append("| `{}` | {} | {} | {} | {} | {} | {} |".format(
            p["name"], p["type"], p.get("unit") or "—", escape(default), fmt_range(p),
            "yes" if p.get("live") else "", escape(p.get("doc", ""))))
    return "\n".join(lines)


def main(argv):
    entries = {e["id"]: e for e in choreo.plugins()}
    if not argv:
        print("factory ids: " + ", ".join(sorted(entries)))
        return 0
    missing = [a for a in argv if a not in entries]
    if missing:
        print("unknown factory id(s): " + ", ".join(missing) + "; known: " +
              ", ".join(sorted(entries)), file=sys.stderr)
        return 1
    print("\n\n".join(table(entries[a]) for a in argv))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
