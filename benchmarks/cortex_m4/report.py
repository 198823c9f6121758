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

With --budget, fails (exit 1) when a figure exceeds its budget by more than 2 % (a worst
step, known to one SysTick tick, by more than a tick), or when a figure and a budget do not
pair; --update writes the figures as the new budget. Anything it cannot account for (an
indirect call or an unknown write to sp on the step's path, a reachable function without a
size) is an error (exit 2), never a smaller figure.
"""
import argparse
import re
import shutil
import subprocess
import sys

FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
TARGET = re.compile(r"[0-9a-f]+ <([^>+]+)>")
REGS = re.compile(r"\{([^}]*)\}")
LIBRARIES = ("libm", "libc", "libg", "libgcc", "libnosys", "libstdc++", "libsupc++")


def die(message):
    print(f"report: {message}", file=sys.stderr)
    sys.exit(2)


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
    funcs, cur, cur_name = {}, None, None
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            cur_name = m.group(2)
            cur = funcs.setdefault(cur_name, {"frame": 0, "calls": set(), "indirect": False, "unknown_sp": []})
            continue
        m = INSN.match(line)
        if not m or cur is None:
            continue
        op, args = m.group(2), m.group(3).split("@", 1)[0].strip()
        base = op.split(".")[0]
        pre_decrement = re.search(r"\[sp, #-(\d+)\]!", args)
        if base in ("push", "vpush") or (base in ("stmdb", "vstmdb") and args.startswith("sp!")):
            cur["frame"] += reg_count(args)
        elif base in ("sub", "subw") and re.match(r"^sp, (sp, )?#\d+$", args):
            cur["frame"] += int(args.rsplit("#", 1)[1])
        elif base.startswith("str") and pre_decrement:  # str, strd, ... [sp, #-N]!
            cur["frame"] += int(pre_decrement.group(1))
        elif re.match(r"^sp(,|!)", args) and not (base in ("add", "addw", "mov", "cmp", "cmn", "tst", "teq")
                                                   or re.match(r"^v?(ldm|pop|str)", base)):
            cur["unknown_sp"].append(f"{op} {args}")  # a write to sp this parser does not size (sub sp, sp, rN ...)
        if re.match(r"^(b|bl|blx|bx|cbz|cbnz)(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?$", base):
            if base.startswith(("bx", "blx")) and "<" not in args:
                if not args.startswith("lr"):
                    cur["indirect"] = True
                continue
            t = TARGET.search(args.split(", ")[-1])
            # a branch to another function's first instruction is a call (bl) or a tail call
            if t and "+" not in args.split("<", 1)[1] and t.group(1) != cur_name:
                cur["calls"].add(t.group(1))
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
            die(f"recursion through {f}: no stack bound")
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
    """(section, address, size, file) of every input section placed in the image, from the link
    map's memory map (the memory configuration before it is not read)."""
    spans, pending, started = [], None, False
    row = re.compile(r"^ (\.\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    with open(map_path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if not started:
                started = line.startswith("Linker script and memory map")
                continue
            m = row.match(line)
            if m and (m.group(1) or pending):
                size = int(m.group(3), 16)
                if size:
                    spans.append((m.group(1) or pending, int(m.group(2), 16), size, m.group(4).strip()))
                pending = None
            elif re.match(r"^ \.\S+$", line):
                pending = line.strip()
            else:
                pending = None
    if not started or not spans:
        die(f"{map_path} has no memory map")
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
        die(f"the image failed under qemu (exit {proc.returncode})")
    figures = {}
    for line in lines:
        m = re.match(r"^m4 instructions_per_tick=([0-9.]+)$", line)
        if m:
            figures["per_tick"] = float(m.group(1))
        m = re.match(r"^m4 (\S+) steps=\d+ (.*)$", line)
        if m:
            for kv in m.group(2).split():
                k, v = kv.split("=")
                figures[f"instructions/{m.group(1)}/{k}"] = float(v)
    if "per_tick" not in figures or len(figures) < 2:
        die("the image under qemu printed no counts")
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
        die(f"{a.entry} is not in {a.elf}")
    tree = reachable(funcs, a.entry)
    name = readable(sorted(tree))
    for f in sorted(tree):
        if funcs[f]["indirect"]:
            die(f"{name[f]} makes an indirect call: its callee's frame and size cannot be counted")
        if funcs[f]["unknown_sp"]:
            die(f"{name[f]} writes sp in a way this report does not size: {funcs[f]['unknown_sp'][0]}")
    syms, spans = symbols(a.nm, a.elf), origins(a.map)

    def origin(addr):
        for _, s, n, path in spans:
            if s <= addr < s + n:
                return path
        return "?"

    own = lib = 0
    per_lib, own_funcs, lib_objects = {}, [], set()
    for f in sorted(tree):
        if f not in syms or syms[f][1] == 0:
            die(f"{name[f]} is on the step's path but has no size in the image's symbols")
        addr, size, _ = syms[f]
        path = origin(addr & ~1)
        where = library_of(path)
        if where:
            lib += size
            per_lib[where] = per_lib.get(where, 0) + size
            lib_objects.add(path)
        else:
            own += size
            own_funcs.append((size, f))
    entry_object = origin(syms[a.entry][0] & ~1)
    own_rodata = sum(n for sec, _, n, path in spans if sec.startswith(".rodata") and path == entry_object)
    lib_rodata = sum(n for sec, _, n, path in spans if sec.startswith(".rodata") and path in lib_objects)
    own_data = sum(n for sec, _, n, path in spans if sec.startswith(".data") and path == entry_object)
    image_data = sum(n for sec, _, n, path in spans if sec.startswith(".data"))
    depth, path = deepest(funcs, a.entry)
    obj = syms.get(a.object)
    if obj is None:
        die(f"no symbol {a.object} in {a.elf}")
    data_kind = {"b": "bss", "B": "bss", "d": "data", "D": "data"}.get(obj[2], obj[2])

    print(f"step {a.entry}: {len(tree)} functions reachable")
    print(f"  .text of spool's own code   {own:6d} bytes, and {own_rodata} bytes of .rodata in its object")
    for size, f in sorted(own_funcs, reverse=True):
        print(f"      {size:6d}  {name[f]}")
    print(f"  .text of the C library       {lib:6d} bytes ({', '.join(f'{k} {v}' for k, v in sorted(per_lib.items()))}), "
          f"and {lib_rodata} bytes of .rodata in those objects")
    print(f"  controller object {a.object}: {obj[1]} bytes of .{data_kind}; .data of spool's object {own_data} bytes "
          f"(the whole image's .data, newlib's errno block and the like: {image_data} bytes)")
    print(f"  deepest stack                {depth:6d} bytes: " + " > ".join(f"{name[f]} ({funcs[f]['frame']})" for f in path))
    figures = {"text/controller": own, "rodata/controller": own_rodata, "text/libraries": lib,
               "rodata/libraries": lib_rodata, f"{data_kind}/controller": obj[1], "data/controller": own_data,
               "stack/step": depth}
    per_tick = 0.0
    if not a.no_qemu:
        q = run_qemu(a.elf)
        if q is None:
            print("  qemu-system-arm not found: no instruction counts")
        else:
            per_tick = q.pop("per_tick")
            figures.update(q)

    if a.update and a.budget:
        with open(a.budget, "w", encoding="utf-8") as f:
            f.write("# Cortex-M4F budget (arm-none-eabi-g++ 12, -Os): bytes, and instructions per step under qemu.\n")
            f.write("# Written by `benchmarks/cortex_m4/report.py --update`; the check allows 2 % above each figure, and a\n")
            f.write("# SysTick tick (40 instructions) more for a worst step.\n")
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
            elif figures[k] > budget[k] * 1.02 + (per_tick if k.endswith("/worst_step") else 0.0):
                allowed = "2 % and a tick" if k.endswith("/worst_step") else "2 %"
                failures.append(f"{k}: {figures[k]:g} exceeds its budget {budget[k]:g} by more than {allowed}")
        for f in failures:
            print(f"cortex-m4 gate: {f}", file=sys.stderr)
        return 1 if failures else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
