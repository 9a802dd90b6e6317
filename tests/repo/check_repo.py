"""The repository stands on its own (ctest: repo.standalone).

    /usr/bin/python3 tests/repo/check_repo.py [ROOT]      (ROOT: the repository, default: ../..)

Fails (exit 1, one line per problem) on
  * a relative markdown link [x](path) or [x](path#anchor) in README.md or docs/*.md whose file
    does not exist, or whose #anchor names no heading of the markdown file it points to;
  * a tracked file that mentions the design brief kept outside the repository or a path outside
    it: readers of a checkout have neither, so docs and comments must cite the thesis or a doc of
    the repository instead.
"""
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))

# Spelled in pieces so that this file does not match itself.
FORBIDDEN = ["DESIGN" + ".md", "../" + "shared", "/work" + "/"]

LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^\s*(```|~~~)")
CODE_SPAN = re.compile(r"`[^`]*`")


def tracked_files():
    """Tracked files (git), else every file outside .git and build directories."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True, capture_output=True).stdout
        return [f for f in out.decode().split("\0") if f and os.path.isfile(os.path.join(ROOT, f))]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(ROOT):
            dirs[:] = [x for x in dirs if x != ".git" and not x.startswith("build")]
            files += [os.path.relpath(os.path.join(d, n), ROOT) for n in names]
        return files


def prose_lines(path):
    """(line number, text) of a markdown file outside fenced code blocks."""
    fenced = False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if FENCE.match(line):
                fenced = not fenced
                continue
            if not fenced:
                yield n, line


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = CODE_SPAN.sub(lambda m: m.group(0)[1:-1], heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path):
    seen, result = {}, set()
    for _, line in prose_lines(path):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        s = slug(m.group(1))
        k = seen.get(s, 0)
        seen[s] = k + 1
        result.add(s if k == 0 else f"{s}-{k}")
    return result


def check_links(problems):
    docs = os.path.join(ROOT, "docs")
    files = [os.path.join(ROOT, "README.md")] + sorted(
        os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    for md in files:
        if not os.path.isfile(md):
            continue
        rel = os.path.relpath(md, ROOT)
        for n, line in prose_lines(md):
            # Inline code is an example to type, not a link.
            for target in LINK.findall(CODE_SPAN.sub("", line)):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
                    continue
                path, _, anchor = target.partition("#")
                dest = md if not path else os.path.normpath(os.path.join(os.path.dirname(md), path))
                if not os.path.exists(dest):
                    problems.append(f"{rel}:{n}: broken link '{target}': no file {os.path.relpath(dest, ROOT)}")
                elif anchor and dest.endswith(".md") and anchor.lower() not in anchors(dest):
                    problems.append(f"{rel}:{n}: broken link '{target}': no heading #{anchor} in {os.path.relpath(dest, ROOT)}")


def check_mentions(problems):
    for rel in tracked_files():
        try:
            with open(os.path.join(ROOT, rel), "rb") as f:
                data = f.read()
        except OSError:
            continue
        if b"\0" in data:  # binary (figures)
            continue
        for n, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            for word in FORBIDDEN:
                if word in line:
                    problems.append(f"{rel}:{n}: mentions '{word}', which is not part of the repository")


def main():
    problems = []
    check_links(problems)
    check_mentions(problems)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s)")
        return 1
    print("links and mentions: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
