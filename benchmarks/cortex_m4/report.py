#!/usr/bin/env python3
"""The Cortex-M4F build's figures: code size, static data and stack of the controller's step,
and, under qemu-system-arm, instructions per step.

  report.py --elf spool_m4.elf --map spool_m4.map --entry spool_controller_step
            --object spool_controller [--budget budget.tsv] [--update] [--no-qemu]

Code size: every function the entry reaches in the image's call graph (its disassembly),
split into spool's own code and the C library's (libm, libc, libgcc) by the object each
came from (the link map). Stack: the deepest path of that call graph, each function's frame
read from its prologue (push, vpush, sub sp), the C library's functions included. The graph
has no indirect calls; one would be reported, since its callee's frame could not be counted.
Instructions: spool_m4.elf under qemu-system-arm -M mps2-an386 -icount shift=0, where the
image converts SysTick ticks to instructions (main.cpp).

With --budget, fails (exit 1) when a figure exceeds its budget by more than 2 %, or when a
figure and a budget do not pair; --update writes the figures as the new budget.
"""
import argparse
import re
import shutil
import subprocess
import sys

FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
TARGET = re.compile(r"^[0-9a-f]+ <([^>+]+)>")
REGS = re.compile(r"\{([^}]*)\}")
LIBRARIES = ("libm", "libc", "libg", "libgcc", "libnosys", "libstdc++", "libsupc++")


def reg_count(text):
    """Registers in a list like {r4, r5, r6, r7, lr} or {d8-d9}, and the bytes they take."""
    m = REGS.search(text)
    if not m:
        return 0
    total = 0
    for part in m.group(1).split(","):
        part = part.strip()
        width = 8 if part.startswith("d") else 4
        if "-" in part:
            a, b = part.split("-")
            total += width * (int(b.strip()[1:]) - int(a.strip()[1:]) + 1)
        elif part:
            total += width
    return total


def disassemble(objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], capture_output=True, text=True, check=True).stdout
    funcs, cur = {}, None
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            cur = funcs.setdefault(m.group(2), {"frame": 0, "calls": set(), "indirect": False})
            continue
        m = INSN.match(line)
        if not m or cur is None:
            continue
        op, args = m.group(2), m.group(3)
        base = op.split(".")[0]
        if base in ("push", "vpush") or (base == "stmdb" and args.startswith("sp!")) or (base == "vstmdb" and args.startswith("sp!")):
            cur["frame"] += reg_count(args)
        elif base in ("sub", "subw") and re.match(r"sp, (sp, )?#\d+", args):
            cur["frame"] += int(args.rsplit("#", 1)[1].split()[0])
        elif base == "str" and re.search(r"\[sp, #-(\d+)\]!", args):
            cur["frame"] += int(re.search(r"\[sp, #-(\d+)\]!", args).group(1))
        elif base in ("bl", "b", "blx"):
            if base == "blx" and re.match(r"^(r\d+|ip|lr)$", args.strip()):
                cur["indirect"] = True
                continue
            t = TARGET.match(args)
            if t and (base != "b" or "+" not in args.split("<", 1)[1]):
                cur["calls"].add(t.group(1))
        elif base == "bx" and not args.strip().startswith("lr"):
            cur["indirect"] = True
    return funcs


def reachable(funcs, entry):
    seen, todo = set(), [entry]
    while todo:
        f = todo.pop()
        if f in seen or f not in funcs:
            continue
        seen.add(f)
        todo.extend(funcs[f]["calls"])
    return seen


def deepest(funcs, entry):
    """(bytes, path) of the deepest stack from entry; tail calls counted as calls (an upper bound)."""
    memo = {}

    def go(f, stack):
        if f in stack:
            sys.exit(f"report: recursion through {f}: no stack bound")
        if f in memo:
            return memo[f]
        best = (0, [])
        for c in funcs[f]["calls"]:
            if c in funcs:
                best = max(best, go(c, stack | {f}), key=lambda x: x[0])
        memo[f] = (funcs[f]["frame"] + best[0], [f] + best[1])
        return memo[f]

    return go(entry, frozenset())


def symbols(nm, elf):
    out = subprocess.run([nm, "-S", "--defined-only", elf], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4:
            table[parts[3]] = (int(parts[0], 16), int(parts[1], 16), parts[2])
    return table


def origins(map_path):
    """(address, size, file) of every input section placed in the image, from the link map."""
    spans, pending = [], None
    row = re.compile(r"^\s*(\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    with open(map_path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("LOAD ") or line.startswith("OUTPUT("):
                continue
            m = row.match(line.rstrip("\n"))
            if m and (m.group(1) or pending):
                addr, size = int(m.group(2), 16), int(m.group(3), 16)
                if size and addr:
                    spans.append((addr, size, m.group(4).strip()))
                pending = None
            elif re.match(r"^ \.\S+$", line.rstrip("\n")):
                pending = line.strip()
    return spans


def readable(names):
    """Demangled names with template arguments and parameters dropped: spool::WastegateServo<>::step."""
    filt = shutil.which("arm-none-eabi-c++filt") or shutil.which("c++filt")
    if not filt:
        return {n: n for n in names}
    out = subprocess.run([filt], input="\n".join(names), capture_output=True, text=True, check=True).stdout.splitlines()
    short = {}
    for n, d in zip(names, out):
        prev = None
        while prev != d:
            prev, d = d, re.sub(r"<[^<>]*>", "\x00", d)
        prev = None
        while prev != d:
            prev, d = d, re.sub(r"\([^()]*\)", "", d)
        short[n] = d.replace("\x00", "<>").replace(" const", "")
    return short


def library_of(path):
    name = path.rsplit("/", 1)[-1]
    for lib in LIBRARIES:
        if name.startswith(lib + ".a(") or name.startswith(lib + "_nano.a("):
            return lib
    return None


def run_qemu(elf):
    qemu = shutil.which("qemu-system-arm")
    if not qemu:
        return None
    cmd = [qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
           "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel", elf]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    lines = (proc.stdout + proc.stderr).splitlines()  # semihosting writes to qemu's stderr
    sys.stdout.write("".join(l + "\n" for l in lines if l.startswith("m4")))
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout + proc.stderr)
        sys.exit(f"report: the image failed under qemu (exit {proc.returncode})")
    figures = {}
    for line in lines:
        m = re.match(r"^m4 (\S+) steps=\d+ (.*)$", line)
        if m:
            for kv in m.group(2).split():
                k, v = kv.split("=")
                figures[f"instructions/{m.group(1)}/{k}"] = float(v)
    return figures


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--elf", required=True)
    p.add_argument("--map", required=True)
    p.add_argument("--objdump", default="arm-none-eabi-objdump")
    p.add_argument("--nm", default="arm-none-eabi-nm")
    p.add_argument("--entry", required=True)
    p.add_argument("--object", required=True)
    p.add_argument("--budget")
    p.add_argument("--update", action="store_true")
    p.add_argument("--no-qemu", action="store_true")
    a = p.parse_args()

    funcs = disassemble(a.objdump, a.elf)
    if a.entry not in funcs:
        sys.exit(f"report: {a.entry} is not in {a.elf}")
    tree = reachable(funcs, a.entry)
    indirect = sorted(f for f in tree if funcs[f]["indirect"])
    syms, spans = symbols(a.nm, a.elf), origins(a.map)

    def origin(addr):
        for s, n, path in spans:
            if s <= addr < s + n:
                return path
        return "?"

    own = lib = 0
    per_lib, own_funcs = {}, []
    for f in sorted(tree):
        if f not in syms:
            continue
        addr, size, _ = syms[f]
        where = library_of(origin(addr & ~1))
        if where:
            lib += size
            per_lib[where] = per_lib.get(where, 0) + size
        else:
            own += size
            own_funcs.append((size, f))
    depth, path = deepest(funcs, a.entry)
    obj = syms.get(a.object)
    if obj is None:
        sys.exit(f"report: no symbol {a.object} in {a.elf}")
    data_kind = {"b": "bss", "B": "bss", "d": "data", "D": "data"}.get(obj[2], obj[2])

    name = readable(sorted(tree))
    print(f"step {a.entry}: {len(tree)} functions reachable")
    print(f"  .text of spool's own code   {own:6d} bytes")
    for size, f in sorted(own_funcs, reverse=True):
        print(f"      {size:6d}  {name[f]}")
    print(f"  .text of the C library       {lib:6d} bytes ({', '.join(f'{k} {v}' for k, v in sorted(per_lib.items()))})")
    print(f"  controller object {a.object}: {obj[1]} bytes of .{data_kind}; no other static data on the step's path")
    print(f"  deepest stack                {depth:6d} bytes: " + " > ".join(f"{name[f]} ({funcs[f]['frame']})" for f in path))
    if indirect:
        print(f"  indirect calls (their callees' frames are not counted): {', '.join(name[f] for f in indirect)}")
    figures = {"text/controller": own, "text/libraries": lib, f"{data_kind}/controller": obj[1], "stack/step": depth}
    if not a.no_qemu:
        q = run_qemu(a.elf)
        if q is None:
            print("  qemu-system-arm not found: no instruction counts")
        else:
            figures.update(q)

    if a.update and a.budget:
        with open(a.budget, "w", encoding="utf-8") as f:
            f.write("# Cortex-M4F budget (arm-none-eabi-g++ 12, -Os): bytes, and instructions per step under qemu.\n")
            f.write("# Written by `benchmarks/cortex_m4/report.py --update`; the check allows 2 % above each figure.\n")
            for k in sorted(figures):
                f.write(f"{k}\t{figures[k]:g}\n")
        return 0
    if a.budget:
        budget = {}
        with open(a.budget, encoding="utf-8") as f:
            for line in f:
                line = line.split("#", 1)[0].strip()
                if line:
                    k, v = line.split("\t")
                    budget[k] = float(v)
        failures = []
        for k in sorted(set(budget) | set(figures)):
            if k.startswith("instructions/") and a.no_qemu:
                continue
            if k not in budget:
                failures.append(f"{k}: measured but has no budget")
            elif k not in figures:
                failures.append(f"{k}: has a budget but was not measured")
            elif figures[k] > budget[k] * 1.02:
                failures.append(f"{k}: {figures[k]:g} exceeds its budget {budget[k]:g} by more than 2 %")
        for f in failures:
            print(f"cortex-m4 gate: {f}", file=sys.stderr)
        return 1 if failures else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
