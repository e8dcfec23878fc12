#!/usr/bin/env python3
"""Writes the bad-input sweep's tables into docs/reliability.md (between its "sweep tables"
markers) from BUILD/sweep/*.json, which blender_tests/test_bad_input_sweep.py writes.

    scripts/sweep_table.py --build build
"""
import argparse
import glob
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "reliability.md")
BEGIN, END = "<!-- sweep tables: scripts/sweep_table.py -->", "<!-- end of sweep tables -->"


def short(message, limit=110):
    if not message:
        return ""
    text = re.sub(r"^(Error: )?(LiveCanvas: )?", "", message.strip().splitlines()[0])
    text = text.replace("|", "/")
    return text if len(text) <= limit else text[:limit - 1] + "…"


def value_outcome(entry):
    drawn = {"ok": "drawn", "refused": f"refused: “{short(entry.get('message'), 70)}”"}.get(entry["render"], entry["render"])
    return f"{entry['value']} → {entry['set']}, {drawn}"


def property_rows(rows):
    out = ["| property | type | values: what Blender did with it, then F12 | ok |", "|---|---|---|---|"]
    for row in rows:
        values = "; ".join(value_outcome(v) for v in row["values"]) or (row.get("note") or "")
        out.append(f"| `{row['case']}` | {row.get('type', '')} | {values} | {'yes' if row['ok'] else '**no**'} |")
    return out


def operator_rows(rows):
    out = ["| operator | condition | expected | outcome | ok |", "|---|---|---|---|---|"]
    for row in rows:
        result = row.get("result") or {}
        outcome = result.get("outcome", "no result")
        if outcome == "refused":
            outcome = f"refused: “{short(result.get('message'))}”" + ("" if result.get("unchanged") else " (scene changed!)")
        elif outcome == "finished":
            outcome = "finished; the frame after it " + ("renders" if result.get("render") == "ok" else
                                                        f"refuses: “{short(result.get('render_message'), 80)}”")
        out.append(f"| `{row['operator']}` | {row['condition']} | {expected(row['expect'])} | {outcome} | "
                   f"{'yes' if row['ok'] else '**no**'} |")
    return out


def expected(words):
    return words.rstrip(": ") if words.endswith(": ") else words


def outcome_text(outcome):
    # Results written before the render's progress lines were told apart from its warnings.
    return re.sub(r"; warns: Fra:.*$", "", outcome)


def render_rows(rows):
    out = ["| condition | expected | `blender -b` outcome | ok |", "|---|---|---|---|"]
    for row in rows:
        out.append(f"| {row['condition']} | {expected(row['expect'])} | {short(outcome_text(row['outcome']), 150)} | "
                   f"{'yes' if row['ok'] else '**no**'} |")
    return out


def undo_rows(rows):
    out = ["| operator | call | frame changed | undo: frame and data as before | redo: as after | ok |",
           "|---|---|---|---|---|---|"]
    for row in rows:
        undo = row.get("undo_matches_before") and row.get("undo_restores_data")
        redo = row.get("redo_matches_after") and row.get("redo_restores_data")
        out.append(f"| `{row['operator']}` | {row['condition']} | {'yes' if row.get('changed') else 'no'} | "
                   f"{'yes' if undo else 'no'} | {'yes' if redo else 'no'} | {'yes' if row.get('ok') else '**no**'} |")
    return out


def tables(found):
    lines = []
    for label, data in found:
        lines += [f"### {label}", ""]
        for key, title, rows_of in (("renders", "Scene conditions, each rendered by its own `blender -b … -f 1`", render_rows),
                                    ("operators", "Operators with bad arguments and in bad conditions", operator_rows),
                                    ("undo", "Undo and redo after good calls (Blender's window, under Xvfb)", undo_rows),
                                    ("properties", "Every property with the bad values of its type "
                                                   "(set on every region of the base shot, then F12 and the viewport)",
                                     property_rows)):
            if key not in data:
                continue
            rows = data[key]
            passed = sum(1 for r in rows if r.get("ok"))
            lines += [f"#### {title}: {passed} of {len(rows)} as expected", ""]
            body = rows_of(rows)
            if key == "properties":
                lines += ["<details><summary>the table</summary>", ""] + body + ["", "</details>"]
            else:
                lines += body
            lines.append("")
    return lines


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    args = parser.parse_args()
    found = []
    for path in sorted(glob.glob(os.path.join(args.build, "sweep", "*.json"))):
        with open(path) as f:
            data = json.load(f)
        found.append((data.get("blender", os.path.basename(path)), data))
    if not found:
        sys.exit(f"no sweep results in {args.build}/sweep: run the sweep (make test-blender) first")
    with open(DOC) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        sys.exit(f"{DOC} has no sweep table markers")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(DOC, "w") as f:
        f.write(head + BEGIN + "\n\n" + "\n".join(tables(found)) + "\n" + END + tail)
    print(f"{DOC}: sweep tables of {', '.join(label for label, _ in found)}")


if __name__ == "__main__":
    main()
