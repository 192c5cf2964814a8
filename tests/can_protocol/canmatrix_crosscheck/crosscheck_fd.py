#!/usr/bin/env python3
"""Decodes the CAN FD containers produced by hilbench's C++ packer with
canmatrix (Debian's python3-canmatrix, an independent DBC implementation
that reads CAN FD messages and multiplexed signals) against
hilbench_fd.dbc, and compares every signal with the value the encoder was
given, within half an LSB. The page multiplexor of CTRL_FD_ANSWER must
select exactly the page's signals: a decode that shows another page's
signals, or misses one, fails.

    crosscheck_fd.py HILBENCH_FD_DBC VECTORS_FD.jsonl
"""
import json
import sys

import canmatrix
import canmatrix.formats


def main(dbc_path, vectors_path):
    db = canmatrix.formats.loadp_flat(dbc_path)
    frames = signals = 0
    pages = set()
    failures = []
    for line in open(vectors_path):
        if not line.strip():
            continue
        v = json.loads(line)
        f = db.frame_by_id(canmatrix.ArbitrationId(v["id"]))
        if f is None:
            failures.append(f"id {v['id']}: not in the DBC as canmatrix read it")
            continue
        if not f.is_fd or f.size != len(v["data"]):
            failures.append(f"{f.name}: canmatrix reads fd={f.is_fd} size={f.size}, the frame has {len(v['data'])} bytes")
            continue
        decoded = f.decode(bytearray(v["data"]))
        want = v["values"]
        extra = sorted(set(decoded) - set(want))
        missing = sorted(set(want) - set(decoded))
        if extra or missing:
            failures.append(f"{f.name}: canmatrix decodes {extra} that the encoder did not write, misses {missing}")
        for name in set(want) & set(decoded):
            sig = f.signal_by_name(name)
            half_lsb = 0.5 * float(sig.factor) * (1 + 1e-9) + 1e-12
            got = float(decoded[name].phys_value)
            if not abs(got - want[name]) <= half_lsb:
                failures.append(f"{f.name}.{name}: canmatrix {got}, encoder input {want[name]}, > half an LSB {half_lsb}")
            signals += 1
        pages.add((f.name, want.get(f"FD_{f.name}_Page", 0)))
        frames += 1
    if failures:
        print("\n".join(failures[:20]), file=sys.stderr)
        print(f"{len(failures)} mismatches in {frames} frames", file=sys.stderr)
        return 1
    if frames == 0:
        print("no vectors read", file=sys.stderr)
        return 1
    print(f"canmatrix decoded {frames} CAN FD containers ({len(pages)} container pages: "
          f"{', '.join(f'{n} page {p}' for n, p in sorted(pages))}), {signals} signals, all within half an LSB")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
