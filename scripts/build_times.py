#!/usr/bin/env python3
"""The compile time of every translation unit of a build, from ninja's log (docs/build_times.md).

    python3 scripts/build_times.py build/ci                    a Markdown table, slowest first
    python3 scripts/build_times.py build/ci --before OLD_LOG   beside another build's .ninja_log

Each unit's time is its wall time as ninja ran it (under `-j N`, N units share the cores). The last
entry of a unit counts, so a log of several builds gives the latest; the sum over all units is the
build's compile work in unit-seconds.
"""
import argparse
import pathlib


def unit_times(log):
    times = {}
    for line in pathlib.Path(log).read_text().splitlines():
        if line.startswith("#"):
            continue
        start, end, _, output, _ = line.split("\t")
        if output.endswith(".o"):
            times[output] = (int(end) - int(start)) / 1000
    return times


def short(output):
    """tests/CMakeFiles/test_arm.dir/test_arm.cpp.o -> test_arm; a unit not named for its target (or one
    of several) as target: file (tests/CMakeFiles/test_batch_native.dir/test_batch.cpp.o ->
    test_batch_native: test_batch.cpp)."""
    parts = output[:-2].split("/")
    if "CMakeFiles" not in parts:
        return "/".join(parts)
    i = parts.index("CMakeFiles")
    target = parts[i + 1].removesuffix(".dir")
    source = "/".join(p for p in parts[i + 2:] if p != "__")
    return target if source == target + ".cpp" else f"{target}: {source}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build", help="a build folder (its .ninja_log) or a .ninja_log")
    parser.add_argument("--before", help="another build's .ninja_log, in a column beside")
    parser.add_argument("--top", type=int, default=0, help="only the N slowest units (0: all)")
    args = parser.parse_args()
    log = pathlib.Path(args.build)
    now = unit_times(log / ".ninja_log" if log.is_dir() else log)
    old = unit_times(args.before) if args.before else None
    rows = sorted(now.items(), key=lambda r: -r[1])
    if args.top:
        rows = rows[: args.top]
    if old is None:
        print("| unit | s |\n|---|---:|")
        for out, t in rows:
            print(f"| {short(out)} | {t:.1f} |")
        print(f"| **all {len(now)} units** | **{sum(now.values()):.0f}** |")
        return
    old_by_name = {short(k): v for k, v in old.items()}
    print("| unit | before, s | after, s |\n|---|---:|---:|")
    for out, t in rows:
        b = old_by_name.get(short(out))
        print(f"| {short(out)} | {'' if b is None else f'{b:.1f}'} | {t:.1f} |")
    gone = sorted(set(old_by_name) - {short(k) for k in now}, key=lambda n: -old_by_name[n])
    for name in gone:
        print(f"| {name} | {old_by_name[name]:.1f} | (gone) |")
    print(f"| **all units** ({len(old)} before, {len(now)} after) | **{sum(old.values()):.0f}** | **{sum(now.values()):.0f}** |")


if __name__ == "__main__":
    main()
