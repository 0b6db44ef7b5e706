#!/usr/bin/env python3
"""Static worst-case stack depth from GCC's -fcallgraph-info=su output.

Sums frame sizes along the deepest call path from each root. What it
cannot see is listed, not guessed: library functions (newlib/libgcc are not
built with -fstack-usage) count as 0 bytes, and indirect calls are reported
as unresolved unless --indirect names the possible targets. Recursion makes the bound infinite and is reported as such.
The painted high-water mark from the firmware is the measured counterpart.

usage: stack_graph.py [--root NAME] [--isr NAME] [--indirect NAME] CI_FILE...
"""
import argparse
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)")


def short(title):
    # Static functions are titled "file.c:name"; callers elsewhere use "name".
    return title.rsplit(":", 1)[-1]


def load(paths):
    frames, dynamic, edges = {}, set(), {}
    for path in paths:
        with open(path) as f:
            text = f.read()
        for title, label in NODE.findall(text):
            m = FRAME.search(label)
            if m:
                frames[short(title)] = int(m.group(1))
                if m.group(2) != "static":
                    dynamic.add(short(title))
        for src, dst in EDGE.findall(text):
            edges.setdefault(short(src), set()).add(short(dst))
    return frames, dynamic, edges


def worst(fn, frames, edges, stack, unknown, indirect):
    """(bytes, path) of the deepest chain below fn; None if recursive."""
    if fn in stack:
        return None
    if fn == "__indirect_call" and "__indirect_call" in edges:
        pass  # resolved by --indirect: the worst of the declared targets
    elif fn not in frames:
        (indirect if fn == "__indirect_call" else unknown).add(fn)
        return 0, [fn]
    best = (0, [])
    for callee in sorted(edges.get(fn, ())):
        sub = worst(callee, frames, edges, stack | {fn}, unknown, indirect)
        if sub is None:
            return None
        if sub[0] > best[0]:
            best = sub
    return frames.get(fn, 0) + best[0], [fn] + best[1]


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", action="append", default=[])
    ap.add_argument("--isr", action="append", default=[])
    ap.add_argument("--indirect", action="append", default=[],
                    help="a function that may be called through a pointer")
    ap.add_argument("ci", nargs="+")
    args = ap.parse_args(argv)
    frames, dynamic, edges = load(args.ci)
    if args.indirect:
        edges["__indirect_call"] = set(args.indirect)
    unknown, indirect = set(), set()
    total = 0
    for group, names in (("root", args.root), ("isr", args.isr)):
        deepest = (0, [])
        for name in names:
            r = worst(name, frames, edges, frozenset(), unknown, indirect)
            if r is None:
                print(f"stack_static_{group}=unbounded (recursion below {name})")
                return 1
            deepest = max(deepest, r)
        # One exception level preempts the thread: thread + worst handler,
        # plus the 104-byte FP exception frame the hardware stacks for it.
        extra = 104 if group == "isr" and names else 0
        total += deepest[0] + extra
        print(f"stack_static_{group}_bytes={deepest[0] + extra} path={' > '.join(deepest[1])}")
    print(f"stack_static_worst_bytes={total}")
    if dynamic & set(frames):
        print("stack_static_dynamic_frames=" + ",".join(sorted(dynamic)))
    if unknown:
        print("stack_static_unknown(counted 0)=" + ",".join(sorted(unknown)))
    if indirect:
        print("stack_static_indirect_calls=unresolved (see painted high-water)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
