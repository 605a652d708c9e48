#!/usr/bin/env python3
"""Runs clang-tidy-14 over the project's translation units, skipping those already found clean.

A translation unit (TU) is skipped only when every input clang-tidy reads for it is byte-identical to
a run that found it clean: the clang-tidy version, every .clang-tidy, the compile command, and the
contents of every file the compiler read for it (the depfile the build wrote, system headers
included). Those inputs hash to the TU's key; .ci/tidy_clean.txt lists the keys of clean TUs (one
"key path" per line). A TU whose depfile is missing or older than one of its inputs is always
analysed. `--all` ignores the list. After a run without findings the list is rewritten with the keys
of the current TUs only, so it never grows stale; with findings, the TUs found clean are still kept.

Writes build/tidy.log (every clang-tidy output) and build/tidy_findings.txt (one line per distinct
finding). Exit status: 0 clean, 1 findings or a TU clang-tidy could not analyse, 2 bad set-up.
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import subprocess
import sys
import time

FOLDERS = ("algorithms", "devices", "sim", "campaign", "evaluation", "experiments", "reporting",
           "apps", "bench", "examples", "fuzz", "tests")
FINDING = re.compile(r"^(\S+):\d+:\d+: (warning|error): .*\[([^\],]+)(,-warnings-as-errors)?\]$")


def fail(message, code=2):
    print(f"tidy: FAILED: {message}", file=sys.stderr)
    sys.exit(code)


class Hasher:
    """Content hashes of files, each read once."""

    def __init__(self):
        self.cache = {}

    def file(self, path):
        if path not in self.cache:
            with open(path, "rb") as f:
                self.cache[path] = hashlib.sha256(f.read()).hexdigest()
        return self.cache[path]


def depfile_inputs(directory, command):
    """The files the compiler read for this TU, from the depfile next to its object file.

    Returns [absolute input paths], or None without a usable depfile.
    """
    args = shlex.split(command)
    if "-o" not in args:
        return None
    obj = os.path.normpath(os.path.join(directory, args[args.index("-o") + 1]))
    dep = obj + ".d"
    if not os.path.isfile(dep) or not os.path.isfile(obj):
        return None
    with open(dep, encoding="utf-8", errors="replace") as f:
        text = f.read().replace("\\\n", " ")
    _, _, rest = text.partition(":")
    inputs = [os.path.normpath(os.path.join(directory, p)) for p in rest.split()]
    obj_mtime = os.path.getmtime(obj)
    for p in inputs:
        if not os.path.isfile(p) or os.path.getmtime(p) > obj_mtime:
            return None  # stale or moved: the depfile does not describe what tidy would read
    return inputs


def tu_key(root, entry, common, hasher):
    """The TU's key, or None when its inputs are not known exactly."""
    inputs = depfile_inputs(entry["directory"], entry["command"])
    if inputs is None:
        return None

    def rel(path):
        return "@" + path[len(root):] if path.startswith(root + os.sep) else path

    h = hashlib.sha256(common.encode())
    h.update(rel(entry["directory"]).encode() + b"\0")
    h.update(entry["command"].replace(root, "@").encode() + b"\0")
    h.update(rel(entry["file"]).encode() + b"\0")
    # Sorted by the checkout-relative name: sorting absolute paths would order the project's files
    # before or after /usr depending on where the checkout lies, and change the key with it.
    for name, p in sorted((rel(p), p) for p in set(inputs)):
        h.update(name.encode() + b"\0" + hasher.file(p).encode() + b"\0")
    return h.hexdigest()


def run_tidy(tidy, build, path):
    proc = subprocess.run([tidy, "-p", build, "--quiet", path], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, check=False)
    return proc.returncode, proc.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("jobs", nargs="?", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--all", action="store_true", help="analyse every TU, ignoring the clean list")
    parser.add_argument("--clean-list", default=".ci/tidy_clean.txt")
    opts = parser.parse_args()

    root = os.path.realpath(os.path.join(os.path.dirname(__file__), ".."))
    os.chdir(root)
    tidy = "clang-tidy-14"
    build = os.path.join(root, "build")
    db_path = os.path.join(build, "compile_commands.json")
    if not os.path.isfile(db_path):
        fail("build/compile_commands.json missing: run scripts/build.sh first")
    try:
        version = subprocess.run([tidy, "--version"], stdout=subprocess.PIPE, text=True,
                                 check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        fail(f"{tidy} not found (apt-get install clang-tidy-14)")
    with open(db_path, encoding="utf-8") as f:
        db = json.load(f)
    prefixes = tuple(os.path.join(root, d) + os.sep for d in FOLDERS)
    entries = [e for e in db if os.path.realpath(e["file"]).startswith(prefixes)]
    if not entries:
        fail("no project file in build/compile_commands.json")

    configs = sorted(os.path.join(d, ".clang-tidy") for d, _, names in os.walk(root)
                     if ".clang-tidy" in names and not os.path.relpath(d, root).startswith("build"))
    hasher = Hasher()
    common = version + "".join(os.path.relpath(c, root) + hasher.file(c) for c in configs)

    clean_list = os.path.join(root, opts.clean_list)
    known = {}
    if not opts.all and os.path.isfile(clean_list):
        with open(clean_list, encoding="utf-8") as f:
            for line in f:
                if line.strip() and not line.startswith("#"):
                    key, _, path = line.strip().partition(" ")
                    known[key] = path

    start = time.monotonic()
    keys = {e["file"]: tu_key(root, e, common, hasher) for e in entries}
    todo = [e["file"] for e in entries if keys[e["file"]] is None or keys[e["file"]] not in known]
    unknown = sum(1 for e in entries if keys[e["file"]] is None)
    print(f"tidy: {len(entries)} files; {len(entries) - len(todo)} unchanged since a clean run "
          f"({os.path.relpath(clean_list, root)}), {len(todo)} to analyse "
          f"({unknown} without an up-to-date depfile), -j{opts.jobs}", flush=True)

    findings, failed, clean = set(), [], set()
    with open(os.path.join(build, "tidy.log"), "w", encoding="utf-8") as log, \
            concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as pool:
        results = pool.map(lambda p: (p, *run_tidy(tidy, build, p)), todo)
        for path, rc, out in results:
            log.write(f"== {tidy} {path} (exit {rc})\n{out}")
            found = {line for line in out.splitlines() if FINDING.match(line)}
            findings |= found
            if rc != 0 and not found:
                failed.append(path)
            elif rc == 0 and not found:
                clean.add(path)

    with open(os.path.join(build, "tidy_findings.txt"), "w", encoding="utf-8") as f:
        f.writelines(line + "\n" for line in sorted(findings))
    # The list keeps the current TUs whose key is known and clean (now or before).
    rows = sorted((keys[e["file"]], os.path.relpath(e["file"], root)) for e in entries
                  if keys[e["file"]] is not None and (keys[e["file"]] in known or e["file"] in clean))
    os.makedirs(os.path.dirname(clean_list), exist_ok=True)
    tmp = clean_list + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("# scripts/tidy.py: keys of translation units clang-tidy found clean "
                "(docs/hardening.md, \"clang-tidy\")\n")
        f.writelines(f"{k} {p}\n" for k, p in rows)
    os.replace(tmp, clean_list)

    counts = {}
    for line in findings:
        check = FINDING.match(line).group(3)
        counts[check] = counts.get(check, 0) + 1
    print(f"tidy: analysed {len(todo)} files in {time.monotonic() - start:.0f} s, "
          f"{len(findings)} distinct findings (build/tidy_findings.txt)")
    for check, n in sorted(counts.items(), key=lambda kv: -kv[1]):
        print(f"{n:7d} {check}")
    if failed:
        fail(f"clang-tidy could not analyse {len(failed)} files, e.g. {failed[0]} (build/tidy.log)", 1)
    if findings:
        fail(f"{len(findings)} findings (build/tidy_findings.txt; a false positive takes a "
             "NOLINT(check): reason)", 1)
    print("tidy: ok")


if __name__ == "__main__":
    main()
