#!/usr/bin/env python3
"""The column pass's interior register as the compiler emits it, fed to llvm-mca.

    python3 benches/loop_model.py                # every variant, one line each
    python3 benches/loop_model.py 16_010 -v      # one variant, with llvm-mca's report

Builds the library with the feature `loop-model` (assembly comments around
the step of one interior register, `column_pass::loop_model_marker`; no
instruction), emits its assembly, follows each marked region along the path
a register takes when no bond breaks and the column has a next one, and
hands that straight-line code to `llvm-mca` (Debian package `llvm`) as the
body of a loop. Variants are named `<lanes>_<mixed><fuse><sample>`: 16
lanes are f32, 8 are f64 (`mixed`: 1); `fuse`: the breaking check in the
pass; `sample`: the v^2 of the step summed. The bench's rows are `_010`.

llvm-mca is a model (LLVM's Ice Lake server model, which it also uses for
Sapphire Rapids): it counts no cache miss and knows no neighbour, so it
gives the same answer on every run; its cycles, times the registers of a
lattice, are to be set beside the ms/step that `fracnet bench` measures.
"""

import glob
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CPU = os.environ.get("LOOP_MODEL_CPU", "sapphirerapids")
ITERATIONS = 300


def emit_assembly():
    """The library's assembly files with the markers, freshly built."""
    out = os.path.join(ROOT, "target", "loop-model")
    subprocess.run(
        ["cargo", "rustc", "--quiet", "--release", "--lib", "--features", "loop-model",
         "--target-dir", out, "--", "--emit=asm"],
        cwd=ROOT, check=True)
    files = glob.glob(os.path.join(out, "release", "deps", "fracnet-*.s"))
    newest = max(os.path.getmtime(f) for f in files)
    # Only this build's files (older builds leave theirs beside them).
    return [f for f in files if os.path.getmtime(f) > newest - 600]


def parse(lines):
    """Instructions and labels of an assembly listing: (kind, text) per line."""
    items = []
    for line in lines:
        t = line.strip()
        if not t or t.startswith(".loc") or t.startswith(".cfi") or t.startswith(".p2align"):
            continue
        if t.startswith("# LLVM-MCA-"):
            items.append(("marker", t[2:]))
        elif t.startswith("#"):
            continue
        elif t.endswith(":"):
            items.append(("label", t[:-1]))
        elif t.startswith("."):
            continue
        else:
            items.append(("ins", t.split("#")[0].strip()))
    return items


def gpr(reg):
    """A general register's 64-bit name (`r12d` -> `r12`, `eax` -> `rax`); others as they are."""
    m = re.fullmatch(r"(r\d+)[dwb]?", reg)
    if m:
        return m.group(1)
    legacy = {"a": "rax", "b": "rbx", "c": "rcx", "d": "rdx", "si": "rsi", "di": "rdi", "bp": "rbp"}
    m = re.fullmatch(r"[er]?(a|b|c|d|si|di|bp)[xlh]?", reg)
    return legacy[m.group(1)] if m else reg


def region(items, name):
    """The instructions of one pass through region `name`: from its BEGIN,
    jumps followed, a conditional jump after a mask test (the breaking
    check) taken where it means "no lane over", any other not taken (the
    column has a next one), to its END."""
    labels = {text: i for i, (kind, text) in enumerate(items) if kind == "label"}
    begin = [i for i, (k, t) in enumerate(items) if k == "marker" and t == f"LLVM-MCA-BEGIN {name}"]
    if len(begin) != 1:
        raise SystemExit(f"region {name}: {len(begin)} BEGIN markers, not one")
    i, body, mask_test = begin[0] + 1, [], False
    # General registers that hold a mask register's value (`kmov %k0, %r12d`).
    from_mask = set()
    while len(body) < 2000:
        kind, text = items[i]
        if kind == "marker" and text == f"LLVM-MCA-END {name}":
            return body
        if kind == "ins":
            op, regs = text.split()[0], [gpr(r) for r in re.findall(r"%(\w+)", text)]
            if op == "jmp":
                i = labels[text.split()[1]]
                continue
            if op.startswith("j"):
                if mask_test and op == "je":
                    i = labels[text.split()[1]]
                    continue
            elif op == "call":
                raise SystemExit(f"region {name}: a call on the path followed ({text})")
            else:
                body.append(text)
                # The test of a breaking check: kortest, or test of a mask moved out.
                mask_test = op.startswith("kortest") or (
                    op.startswith("test") and len(regs) == 2 and regs[0] == regs[1] and regs[0] in from_mask)
                if op.startswith("kmov") and len(regs) == 2 and regs[0].startswith("k"):
                    from_mask.add(regs[1])
                elif regs:
                    from_mask.discard(regs[-1])
        i += 1
    raise SystemExit(f"region {name}: no END within 2000 instructions")


def mca(body, verbose):
    """llvm-mca's report on `body` as a loop body."""
    res = subprocess.run(
        ["llvm-mca", f"-mcpu={CPU}", f"-iterations={ITERATIONS}", "-dispatch-stats",
         "-bottleneck-analysis"] + ([] if verbose else ["-instruction-info=0"]),
        input="\n".join(body) + "\n", capture_output=True, text=True, check=True)
    return res.stdout


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    verbose = "-v" in sys.argv[1:]
    # Per file: local labels are unique only within one.
    listings = {}
    for f in emit_assembly():
        with open(f) as fh:
            items = parse(fh)
        for k, t in items:
            if k == "marker" and t.startswith("LLVM-MCA-BEGIN"):
                listings[t.split()[1]] = items
    names = sorted(listings)
    if not names:
        raise SystemExit("no marked region in the assembly")
    wanted = [n for n in names if not args or any(n.endswith(a) for a in args)]
    print(f"llvm-mca -mcpu={CPU}: one interior register's step, {ITERATIONS} iterations")
    print(f"{'variant':<14}{'instructions':>13}{'cycles/reg':>12}{'port floor':>12}{'sched. full':>13}")
    for name in wanted:
        body = region(listings[name], name)
        rep = mca(body, verbose)
        cycles = int(re.search(r"Total Cycles:\s+(\d+)", rep).group(1)) / ITERATIONS
        floor = float(re.search(r"Block RThroughput:\s+([\d.]+)", rep).group(1))
        full = re.search(r"SCHEDQ\s+-\s+Scheduler full:\s+\d+\s+\(([\d.]+)%\)", rep)
        print(f"{name:<14}{len(body):>13}{cycles:>12.1f}{floor:>12.1f}{(full.group(1) + '%') if full else '-':>13}")
        if verbose:
            print(rep)


if __name__ == "__main__":
    main()
