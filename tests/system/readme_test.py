#!/usr/bin/python3
"""Every output block the README prints is the code's own: each block after a marker

    <!-- output of: attain sweep specs/cylindrical_robot.toml -o robot.h5 --threads 2 -->

(on the line right before the block) is compared with what those commands print now (the marker's commands, separated by
" && ", run in a scratch folder with `attain` the binary under test and `specs/` the
repository's; the block is the standard output of the last one, or of every one when the
marker says "outputs of:").

A README line matches the output line that equals it, or else the next output line with
the same words and layout (its numbers masked), whose numbers must then agree but for times (a number before " s") and the trace
table's thread-time column. Lines of "…" or "..." stand for output left out.

    /usr/bin/python3 tests/system/readme_test.py --attain build/attain [--write]

--write puts the new numbers into README.md instead of failing (a line whose words no
longer appear in the output still fails: that block needs a hand).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MARKER = re.compile(r"^<!-- outputs? of: (.*) -->$")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:e[-+]?\d+)?")
TIME = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?=(?: s\b| s,|s\b))")
ELIDED = {"…", "...", "  …", "  ..."}


def shape(line):
    """The line with its numbers masked: what must appear in the output."""
    return NUMBER.sub("#", line)


def comparable(line):
    """The line with its times (and a trace row's thread-time column) masked."""
    line = TIME.sub("T", line)
    fields = line.split()
    if len(fields) >= 7 and all(NUMBER.fullmatch(f) for f in fields[:6]) and re.match(r"^\s+\d", line):
        fields[5] = "T"  # iter cost grad step evals [thread s] ...: by position, not by value
        line = " ".join(fields)
    return line


def run_marker(attain, commands, every, work):
    out = []
    for k, command in enumerate(commands):
        words = command.split()
        if words[0] != "attain":
            raise SystemExit("readme_test: a marker's command must start with attain: %r" % command)
        words = [attain] + [os.path.join(ROOT, w) if w.startswith(("specs/", "examples/")) else w for w in words[1:]]
        p = subprocess.run(words, cwd=work, capture_output=True, text=True, timeout=600)
        if p.returncode != 0:
            raise SystemExit("readme_test: %r exited %d: %s" % (command, p.returncode, p.stderr[-500:]))
        if every or k == len(commands) - 1:
            out += p.stdout.rstrip("\n").split("\n") + ([""] if every and k + 1 < len(commands) else [])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--readme", default=os.path.join(ROOT, "README.md"))
    ap.add_argument("--write", action="store_true")
    a = ap.parse_args()
    attain = os.path.abspath(a.attain)
    lines = open(a.readme, encoding="utf-8").read().split("\n")
    work = tempfile.mkdtemp(prefix="attain_readme_")
    failures, blocks, changed = [], 0, 0
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if not m:
            i += 1
            continue
        every = lines[i].startswith("<!-- outputs of:")
        commands = [c.strip() for c in m.group(1).split(" && ")]
        j = i + 1  # the output block follows its marker at once
        if j >= len(lines) or lines[j] != "```":
            raise SystemExit("readme_test: README line %d: a marker must stand right before its output block" % (i + 1))
        k = j + 1
        while k < len(lines) and lines[k] != "```":
            k += 1
        blocks += 1
        output = run_marker(attain, commands, every, work)
        at = 0
        for r in range(j + 1, k):
            want = lines[r]
            if want.strip() in ELIDED or want.strip().startswith("(lines cut"):
                continue
            # The same line further on if it is there (a table's rows share a shape), else
            # the next of its shape, whose numbers then differ.
            found = next((o for o in range(at, len(output)) if comparable(output[o]) == comparable(want)), None)
            if found is None:
                found = next((o for o in range(at, len(output)) if shape(output[o]) == shape(want)), None)
            if found is None:
                failures.append("README line %d (%s): no such line in the output of %s:\n    %s"
                                % (r + 1, commands[-1], " && ".join(commands), want))
                continue
            at = found + 1
            if comparable(output[found]) != comparable(want):
                if a.write:
                    lines[r] = output[found]
                    changed += 1
                else:
                    failures.append("README line %d has drifted from the code:\n    README: %s\n    now:    %s"
                                    % (r + 1, want, output[found]))
        i = k + 1
    if a.write and changed:
        open(a.readme, "w", encoding="utf-8").write("\n".join(lines))
    for f in failures:
        print("  FAIL  " + f)
    print("%d output blocks checked, %d lines rewritten, %d failed" % (blocks, changed, len(failures)))
    return 1 if failures or blocks == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
