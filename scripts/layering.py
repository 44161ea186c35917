#!/usr/bin/env python3
"""Check the layering of dropsheet: no include cycle, no call cycle.

  python3 scripts/layering.py [BUILD]      (BUILD default: build)

Include graph: every #include "..." of include/, kernels/, src/ (a header
may not reach itself).  Call graph: per object file of BUILD/src and
BUILD/kernels, the symbols it defines and the ones it uses (nm); file A
calls file B if A uses a symbol B defines.  Strongly connected components
of more than one file are cycles.  Prints the call graph as "file: callees"
and exits 1 if there is a cycle of either kind.
"""
import glob
import os
import re
import subprocess
import sys


def sccs(graph):
    """Tarjan's strongly connected components of {node: set(nodes)}."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def include_graph():
    files = glob.glob("include/*.h") + glob.glob("kernels/*.h") + glob.glob("src/*.c") + \
        glob.glob("kernels/*.c")
    byname = {os.path.basename(f): f for f in files if f.endswith(".h")}
    g = {}
    for f in files:
        deps = set()
        for line in open(f, encoding="utf-8", errors="replace"):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if m and m.group(1) in byname:
                deps.add(byname[m.group(1)])
        g[f] = deps
    return g


def call_graph(build):
    objs = sorted(glob.glob(os.path.join(build, "src", "*.o")) +
                  glob.glob(os.path.join(build, "kernels", "*.o")))
    defined, used = {}, {}
    for o in objs:
        name = os.path.relpath(o, build)[:-2] + ".c"
        out = subprocess.run(["nm", o], capture_output=True, text=True, check=True).stdout
        d, u = set(), set()
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 2 and parts[0] == "U":
                u.add(parts[1])
            elif len(parts) == 3 and parts[1] in "TDBR":
                d.add(parts[2])
        defined[name], used[name] = d, u
    owner = {s: f for f, ds in defined.items() for s in ds}
    g = {f: {owner[s] for s in used[f] if s in owner and owner[s] != f} for f in defined}
    return g


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    bad = 0
    inc = include_graph()
    for comp in sccs(inc):
        if len(comp) > 1:
            print("INCLUDE CYCLE:", " ".join(comp))
            bad = 1
    calls = call_graph(build)
    if not calls:
        print("no object files under %s (build first)" % build)
        return 1
    for f in sorted(calls):
        print("%s: %s" % (f, " ".join(sorted(calls[f]))))
    for comp in sccs(calls):
        if len(comp) > 1:
            print("CALL CYCLE:", " ".join(comp))
            bad = 1
    print("%d headers and sources, %d object files: %s" %
          (len(inc), len(calls), "cycles found" if bad else "no include cycle, no call cycle"))
    return bad


if __name__ == "__main__":
    sys.exit(main())
