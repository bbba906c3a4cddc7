#!/usr/bin/env python3
"""Fail when the tree holds development history instead of a description of the present.

Usage: check_no_history.py [REPO_ROOT]

Docs, comments and tests say what the code is, not how it came to be; history belongs in the
git log. This scans README.md and the files under docs/, include/, src/, tests/, python/,
scripts/, web/ and benchmarks/ for:

  - a numbered work period: the word "session" followed by a number, or "work period";
  - an issue or pull-request number: "issue", "issues", "PR" or "pull request" followed by a
    number, or a number written after a hash sign;
  - a date of work: an ISO date next to "measured", "on", "run", "since", "until", "as of" or
    a time of day;
  - a commit of this repository: any token of 7 to 40 lowercase hex digits, with at least one
    digit and one letter, that `git cat-file --batch-check` resolves to a commit.

Each hit is printed as FILE:LINE: WHAT: TEXT; the exit status is 1 when there is one, else 0.
Without git (a source tarball) the commit check is skipped with a note on stderr.
"""
import os
import re
import subprocess
import sys

ROOTS = ("docs", "include", "src", "tests", "python", "scripts", "web", "benchmarks")
FILES = ("README.md",)
# Generated or vendored text that is not prose: lock files (integrity hashes) and test vectors.
SKIP = ("web/replay/package-lock.json", "tests/kat_vectors", "scripts/check_no_history.py")
TEXT_EXT = (".md", ".hpp", ".cpp", ".h", ".c", ".py", ".sh", ".txt", ".cmake", ".js", ".mjs",
            ".html", ".json", ".sbatch", ".in", ".toml", ".cfg", ".yml", ".yaml", "")

PATTERNS = [
    ("numbered work period", re.compile(r"\b[Ss]essions?[ -]\d+\b|\bwork periods?\b", re.I)),
    ("issue number", re.compile(r"\b(?:issues?|PR|pull request)\s*#?\d+\b|(?<![\w&#])#\d{1,4}\b(?![\w-])",
                                re.I)),
    ("date of work", re.compile(
        r"\b(?:measured|on|run|since|until|as of|from)\b[^.\n]{0,40}?\b20\d\d-\d\d-\d\d\b"
        r"|\b20\d\d-\d\d-\d\d\b[^.\n]{0,12}?\d\d:\d\d", re.I)),
]
HEX = re.compile(r"(?<![0-9A-Za-z_])(?!0x)[0-9a-f]{7,40}(?![0-9A-Za-z_])")
CSS_COLOR = re.compile(r"#[0-9a-fA-F]{3,8}\b")


def files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard",
                              "--", *FILES, *ROOTS], check=True, capture_output=True, text=True).stdout
        names = out.splitlines()
    except (OSError, subprocess.CalledProcessError):
        names = [f for f in FILES if os.path.exists(os.path.join(root, f))]
        for r in ROOTS:
            for d, _, fs in os.walk(os.path.join(root, r)):
                names += [os.path.relpath(os.path.join(d, f), root) for f in fs]
    for n in sorted(set(names)):
        if n.startswith(SKIP) or os.path.splitext(n)[1] not in TEXT_EXT:
            continue
        if os.path.isfile(os.path.join(root, n)):
            yield n


def commits(root, tokens):
    """The subset of tokens that name a commit of the repository at root (None without git)."""
    if not tokens:
        return set()
    try:
        p = subprocess.run(["git", "-C", root, "cat-file", "--batch-check"], input="\n".join(tokens) + "\n",
                           check=True, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    found = set()
    for tok, line in zip(tokens, p.stdout.splitlines()):
        parts = line.split()
        if len(parts) >= 2 and parts[1] == "commit":
            found.add(tok)
    return found


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    hits, candidates = [], {}
    for name in files(root):
        try:
            with open(os.path.join(root, name), encoding="utf-8") as f:
                lines = f.read().splitlines()
        except (UnicodeDecodeError, OSError):
            continue
        for i, line in enumerate(lines, 1):
            for what, rx in PATTERNS:
                text = CSS_COLOR.sub("", line) if what == "issue number" else line
                if rx.search(text):
                    hits.append((name, i, what, line.strip()))
            for tok in HEX.findall(line):
                if re.search(r"\d", tok) and re.search(r"[a-f]", tok):
                    candidates.setdefault(tok, []).append((name, i, line.strip()))
    found = commits(root, sorted(candidates))
    if found is None:
        print("check_no_history: git not available, commit hashes not checked", file=sys.stderr)
    else:
        for tok in found:
            hits += [(n, i, "commit " + tok, t) for n, i, t in candidates[tok]]
    for name, i, what, text in sorted(hits):
        print(f"{name}:{i}: {what}: {text[:160]}")
    if hits:
        print(f"check_no_history: {len(hits)} line(s) hold development history; state the present instead "
              "(history goes in commit messages)", file=sys.stderr)
    return 1 if hits else 0


if __name__ == "__main__":
    sys.exit(main())
