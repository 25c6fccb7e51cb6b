"""Compares two MCAP run logs message by message (and optionally two CSV log
folders column by column): the check that a change of shape kept every result.

    python tools/compare_logs.py BEFORE.mcap AFTER.mcap [--csv BEFORE_DIR AFTER_DIR]

For every topic it compares the messages in file order: their count, sequence
numbers, log and publish times, and bodies, first as bytes and, where the bytes
differ, as parsed JSON (the same keys with the same values, in any order;
keys the after file adds are listed, every earlier key must keep its value). It
also compares the channels' metadata, and reports which keys of the file's
metadata records changed (descriptive text, not judged). It prints
one line per topic and exits 1 if any message differs in value. Schema records
are reported (same or changed text) but not judged: a schema may change wording
while every message stays equal.

CSV folders: every file present in both is compared by column name, cell by
cell as text; columns present in one only are listed.

Needs the official `mcap` reader (`pip install mcap`).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

from mcap.reader import make_reader


def _read(path: Path) -> tuple[dict, dict, dict, list]:
    """Messages per topic, schema text per topic, channel metadata per topic, metadata records."""
    messages: dict[str, list] = defaultdict(list)
    schemas: dict[str, bytes] = {}
    channels: dict[str, dict] = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            messages[channel.topic].append((message.sequence, message.log_time, message.publish_time, message.data))
            schemas[channel.topic] = schema.data if schema else b""
            channels[channel.topic] = dict(channel.metadata)
        f.seek(0)
        metadata = [(m.name, dict(m.metadata)) for m in make_reader(f).iter_metadata()]
    return messages, schemas, channels, metadata


def compare_mcap(before: Path, after: Path) -> bool:
    mb, sb, cb, metab = _read(before)
    ma, sa, ca, metaa = _read(after)
    ok = True
    for topic in sorted(set(mb) | set(ma)):
        b, a = mb.get(topic, []), ma.get(topic, [])
        if len(b) != len(a):
            print(f"  {topic}: {len(b)} messages before, {len(a)} after: DIFFER")
            ok = False
            continue
        same_bytes = sum(x == y for x, y in zip(b, a))
        equal_values = 0
        added: set[str] = set()
        for x, y in zip(b, a):
            if x == y:
                equal_values += 1
                continue
            jx, jy = json.loads(x[3]), json.loads(y[3])
            # A field added after: every earlier key keeps its value (reported, not judged).
            if x[:3] == y[:3] and all(k in jy and jy[k] == v for k, v in jx.items()):
                equal_values += 1
                added |= set(jy) - set(jx)
        schema = "schema same" if sb.get(topic) == sa.get(topic) else "schema text changed"
        meta = "" if cb.get(topic) == ca.get(topic) else "; channel metadata DIFFERS"
        verdict = "bytes identical" if same_bytes == len(b) else (
            "equal field by field" if equal_values == len(b) else f"{len(b) - equal_values} messages DIFFER")
        if added:
            verdict += f", new keys {sorted(added)}"
        if equal_values != len(b) or meta:
            ok = False
        print(f"  {topic}: {len(b)} messages, {verdict} ({schema}){meta}")
    if metab != metaa:
        # Descriptive text, not results: reported, not judged.
        changed = sorted({k for (_, b), (_, a) in zip(metab, metaa) for k in set(b) | set(a) if b.get(k) != a.get(k)})
        print(f"  metadata record text changed: {changed}")
    return ok


def compare_csv(before: Path, after: Path) -> bool:
    ok = True
    for fb in sorted(before.glob("*.csv")):
        fa = after / fb.name
        if not fa.exists():
            print(f"  {fb.name}: missing after")
            ok = False
            continue
        with open(fb) as f:
            rb = list(csv.DictReader(f))
        with open(fa) as f:
            ra = list(csv.DictReader(f))
        cols_b = set(rb[0]) if rb else set()
        cols_a = set(ra[0]) if ra else set()
        common = cols_b & cols_a
        diff = sum(1 for x, y in zip(rb, ra) for c in common if x[c] != y[c])
        extra = sorted(cols_a - cols_b)
        gone = sorted(cols_b - cols_a)
        same = len(rb) == len(ra) and diff == 0 and not gone
        ok = ok and same
        order = "same column order" if fb.read_text().splitlines()[:1] == fa.read_text().splitlines()[:1] else "columns reordered"
        print(f"  {fb.name}: {len(rb)} rows, {'every cell equal' if same else f'{diff} cells DIFFER'}, {order}"
              + (f", new columns {extra}" if extra else "") + (f", MISSING {gone}" if gone else ""))
    for fa in sorted(after.glob("*.csv")):
        if not (before / fa.name).exists():
            print(f"  {fa.name}: new file")
    return ok


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("before", type=Path)
    p.add_argument("after", type=Path)
    p.add_argument("--csv", nargs=2, type=Path, metavar=("BEFORE_DIR", "AFTER_DIR"))
    args = p.parse_args()
    ok = compare_mcap(args.before, args.after)
    if args.csv:
        ok = compare_csv(*args.csv) and ok
    print("EQUAL" if ok else "DIFFERENT")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
