#!/usr/bin/env python3
"""Every command answers --help with its options and exit 0, and the README agrees.

    check_help.py PHOTONFARM PHOTONFARM_SERVER README.md

- `photonfarm --help`, `photonfarm CMD --help` (render, info, worker, serve, submit)
  and `photonfarm-server --help` exit 0 and print a usage on stdout;
- the options each command's --help names are exactly those of its line in the
  README's "Every command's options" list (both ways);
- every option `photonfarm --help` names under a command is one that command's --help
  names (the overview cannot drift from the commands);
- the parser accepts every option a --help names (it is never "unknown option").
"""
import re
import subprocess
import sys

FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
COMMANDS = ["render", "info", "worker", "serve", "submit"]


def run(argv):
    return subprocess.run(argv, capture_output=True, text=True, timeout=30)


def flags(text):
    return set(FLAG.findall(text)) - {"--help"}


def main():
    photonfarm, server, readme = sys.argv[1:4]
    problems = []

    def help_of(argv):
        r = run(argv + ["--help"])
        if r.returncode != 0 or "usage" not in r.stdout:
            problems.append(f"{' '.join(argv)} --help: exit {r.returncode}, stdout {r.stdout[:80]!r}, stderr {r.stderr[:200]!r}")
        return r.stdout

    helps = {cmd: help_of([photonfarm, cmd]) for cmd in COMMANDS}
    helps["photonfarm-server"] = help_of([server])
    overview = help_of([photonfarm])

    # The README's list: lines "- `photonfarm CMD`: `--a` `--b` ..." under its heading.
    text = open(readme, encoding="utf-8").read()
    section = re.search(r"^#+ Every command's options\n(.*?)(?=^#)", text, re.M | re.S)
    if not section:
        problems.append("README.md has no \"Every command's options\" section")
        listed = {}
    else:
        listed = {}
        for m in re.finditer(r"^- `(photonfarm(?:-server| \w+))`:(.*)$", section.group(1), re.M):
            name = m.group(1).replace("photonfarm ", "")
            listed[name] = flags(m.group(2))
    for name, help_text in helps.items():
        if name not in listed:
            problems.append(f"README lists no options for {name}")
            continue
        if flags(help_text) - listed[name]:
            problems.append(f"{name}: --help names {sorted(flags(help_text) - listed[name])}, the README does not")
        if listed[name] - flags(help_text):
            problems.append(f"{name}: the README names {sorted(listed[name] - flags(help_text))}, --help does not")

    # The overview's lines per command.
    current = None
    for line in overview.splitlines():
        m = re.match(r"^  (\w+) ", line)
        if m and m.group(1) in COMMANDS:
            current = m.group(1)
        elif not line.startswith("   "):
            current = None if not line.startswith("  ") else current
        if current:
            extra = flags(line) - flags(helps[current])
            if extra:
                problems.append(f"photonfarm --help names {sorted(extra)} under {current}, `photonfarm {current} --help` does not")

    # The parser knows every option a help names: all of a command's options are given
    # at once, valued ones as --name=1 and flags bare (a flag given a value is refused
    # as "takes no value" and retried bare), and the parser must not call any of them
    # "unknown option". The values then fail the command's own checks (a value of 1
    # for --log-format, no SCENE or --server), so nothing starts.
    for name, help_text in helps.items():
        argv = [server] if name in ("serve", "photonfarm-server") else [photonfarm, name]
        if name == "serve":
            argv = [photonfarm, "serve"]
        remaining, bare = set(flags(help_text)), set()
        for _ in range(len(remaining) + 2):
            given = [f if f in bare else f + "=1" for f in sorted(remaining)]
            if name in ("serve", "photonfarm-server", "worker"):
                given = [g for g in given if not g.startswith("--log-format")] + ["--log-format=1"]
            r = run(argv + given)
            unknown = re.search(r"unknown option (--[a-z0-9-]+)", r.stderr)
            if unknown:
                problems.append(f"{name}: --help names {unknown.group(1)}, the parser does not know it")
                remaining.discard(unknown.group(1))
                continue
            valueless = re.search(r"option (--[a-z0-9-]+) takes no value", r.stderr)
            if valueless and valueless.group(1) not in bare:
                bare.add(valueless.group(1))
                continue
            if r.returncode == 0:
                problems.append(f"{name}: every option at once was accepted and ran ({r.stdout[:80]!r})")
            break

    for p in problems:
        print(p)
    print(f"{len(helps) + 1} commands' --help checked: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
