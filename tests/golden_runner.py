#!/usr/bin/env python3
"""Runs one golden test: a .pg file whose comments say how to run pgolog on it
and what it must print.

  % RUN: project %s --exact        arguments after 'pgolog' (%s = this file,
                                   %d = its folder); starts a new block
  % STDIN: text                    a line fed to standard input (in order)
  % EXIT: 1                        expected exit code (default 0)
  % CHECK:STDOUT: text             the exact lines of stdout, in order
  % CHECK:STDERR: text             the exact lines of stderr, in order
  % CHECK:JSON: path == value      stdout is JSON (or JSON Lines: path starts
                                   with the line number); compare one value;
                                   numbers (also in lists) within 1e-9; path parts are keys,
                                   list indices, or [key=value] selectors
  % CHECK:CONTAINS: text           stdout contains this text (for output
                                   that varies, e.g. timings)

In a block without CHECK:STDOUT lines stdout must be empty unless it has
CHECK:JSON or CHECK:CONTAINS lines; likewise stderr must be empty unless it
has CHECK:STDERR lines. Expected numbers must come from the paper or a hand
computation stated in the test, never from pgolog's own output.
"""
import json
import os
import subprocess
import sys


def parse_blocks(path):
    blocks = []
    with open(path, encoding="utf-8") as f:
        for raw in f:
            line = raw.rstrip("\n")
            s = line.lstrip()
            if not s.startswith("%"):
                continue
            body = s[1:]
            if body.startswith(" "):
                body = body[1:]
            for key in ("RUN:", "STDIN:", "EXIT:", "CHECK:STDOUT:", "CHECK:STDERR:", "CHECK:JSON:", "CHECK:CONTAINS:"):
                if body.startswith(key):
                    val = body[len(key):]
                    if val.startswith(" "):
                        val = val[1:]
                    if key == "RUN:":
                        blocks.append({"run": val, "stdin": [], "exit": 0, "out": [], "err": [], "json": [], "contains": []})
                    elif not blocks:
                        raise SystemExit(f"{path}: {key} before any RUN:")
                    elif key == "STDIN:":
                        blocks[-1]["stdin"].append(val)
                    elif key == "EXIT:":
                        blocks[-1]["exit"] = int(val)
                    elif key == "CHECK:STDOUT:":
                        blocks[-1]["out"].append(val)
                    elif key == "CHECK:STDERR:":
                        blocks[-1]["err"].append(val)
                    elif key == "CHECK:JSON:":
                        blocks[-1]["json"].append(val)
                    else:
                        blocks[-1]["contains"].append(val)
                    break
    return blocks


def lookup(doc, path):
    cur = doc
    for part in path.split("."):
        if part.startswith("[") and part.endswith("]"):
            k, v = part[1:-1].split("=", 1)
            found = [x for x in cur if str(x.get(k)) == v]
            if not found:
                raise KeyError(part)
            cur = found[0]
        elif isinstance(cur, list):
            cur = cur[int(part)]
        else:
            cur = cur[part]
    return cur


def same(actual, expected):
    if isinstance(expected, bool) or expected is None or isinstance(expected, str):
        return actual == expected
    if isinstance(expected, (int, float)) and isinstance(actual, (int, float)) and not isinstance(actual, bool):
        return abs(actual - expected) <= 1e-9 * max(1.0, abs(expected))
    if isinstance(expected, list) and isinstance(actual, list):
        return len(actual) == len(expected) and all(same(a, e) for a, e in zip(actual, expected))
    return actual == expected


def main():
    exe, path = sys.argv[1], sys.argv[2]
    blocks = parse_blocks(path)
    if not blocks:
        print(f"{path}: no RUN: line")
        return 1
    failures = 0
    env = dict(os.environ, NO_COLOR="1", PGOLOG_HISTORY="")
    for i, b in enumerate(blocks, 1):
        args = b["run"].replace("%s", path).replace("%d", os.path.dirname(path)).split()
        stdin = "".join(l + "\n" for l in b["stdin"])
        p = subprocess.run([exe] + args, input=stdin, capture_output=True, text=True, env=env, timeout=300)
        problems = []
        if p.returncode != b["exit"]:
            problems.append(f"exit code {p.returncode}, expected {b['exit']}")
        out_lines = p.stdout.splitlines()
        err_lines = p.stderr.splitlines()
        if b["out"] or not (b["json"] or b["contains"]):
            if out_lines != b["out"]:
                problems.append("stdout differs:\n--- expected\n" + "\n".join(b["out"]) + "\n--- actual\n" + p.stdout)
        if b["err"] or True:
            if err_lines != b["err"]:
                problems.append("stderr differs:\n--- expected\n" + "\n".join(b["err"]) + "\n--- actual\n" + p.stderr)
        for c in b["contains"]:
            if c not in p.stdout:
                problems.append(f"stdout does not contain: {c}")
        if b["json"]:
            docs = []
            try:
                docs = [json.loads(l) for l in out_lines if l.strip()]
            except json.JSONDecodeError as e:
                problems.append(f"stdout is not JSON: {e}\n{p.stdout}")
            for c in b["json"]:
                lhs, rhs = c.split("==", 1)
                lhs, rhs = lhs.strip(), rhs.strip()
                try:
                    expected = json.loads(rhs)
                except json.JSONDecodeError:
                    problems.append(f"bad expected value in CHECK:JSON: {c}")
                    continue
                try:
                    doc = docs[0] if len(docs) == 1 and not lhs.split(".")[0].isdigit() else docs
                    actual = lookup(doc, lhs)
                except (KeyError, IndexError, ValueError, TypeError, AttributeError):
                    problems.append(f"no value at '{lhs}' in:\n{p.stdout}")
                    continue
                if not same(actual, expected):
                    problems.append(f"{lhs}: {json.dumps(actual)}, expected {rhs}")
        if problems:
            failures += 1
            print(f"{path}: block {i} (pgolog {b['run']}) failed:")
            for pr in problems:
                print("  " + pr.replace("\n", "\n  "))
    if failures == 0:
        print(f"{path}: {len(blocks)} block(s) passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
