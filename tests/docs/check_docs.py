#!/usr/bin/env python3
"""Checks the repository's Markdown documents (ctest: docs_links, label docs).

For every tracked .md file:
  * every relative link and image ([text](path), [text](path#anchor), [text](#anchor)) resolves:
    the file or folder exists, and an #anchor names a heading of the target document
    (GitHub's anchors: lower case, punctuation dropped, spaces to hyphens, -1, -2 for repeats);
  * every repository path quoted in backticks outside code blocks (`core/session/session.hpp`,
    `tests/bench/`) exists: a word that starts with a top-level folder of the repository.
    A path without its extension (`core/common/atomic_file`) may name its .hpp/.cpp; paths with
    placeholders (`<target>`, `*`, `…`, `NAME`) are skipped;
  * every fenced code block right after a line `<!-- quoted from PATH -->` stands in that
    repository file verbatim (docs/add-a-robot-link.md quotes a link that a test builds).

Usage: tests/docs/check_docs.py [REPO_ROOT]   (default: the repository holding this script)
Exit status 0 when everything resolves, 1 with one line per problem otherwise.
"""
import os
import re
import subprocess
import sys
import unicodedata

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                       os.path.join(os.path.dirname(__file__), "..", ".."))
TOP_LEVEL = ("core", "bridge", "widgets", "app", "resources", "tests", "packaging", "translations", "docs",
             "cmake", ".ci")
PLACEHOLDER = re.compile(r"[<>*…{}$|]|\.\.\.|\bNAME\b|\bFILE\b|\bDIR\b|\bVERSION\b")


def tracked_markdown():
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard", "*.md"],
                             check=True, capture_output=True, text=True).stdout
        files = [f for f in out.split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for base, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if d not in (".git", "build", "node_modules")]
            files += [os.path.relpath(os.path.join(base, n), ROOT) for n in names
                      if n.endswith(".md")]
    return sorted(f for f in files if "node_modules/" not in f and not f.startswith("build/")
                  and os.path.isfile(os.path.join(ROOT, f)))


def strip_code_blocks(text):
    """The lines outside fenced code blocks (others blanked, so line numbers stay)."""
    lines, fence = [], None
    for line in text.split("\n"):
        m = re.match(r"^\s*(`{3,}|~{3,})", line)
        if fence:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            lines.append("")
        elif m:
            fence = m.group(1)
            lines.append("")
        else:
            lines.append(line)
    return lines


def heading_text(raw):
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)  # links → their text
    text = re.sub(r"<[^>]+>", "", text)                     # inline HTML
    return text.replace("`", "").replace("*", "").strip()


def slug(text):
    out = []
    for ch in text.lower():
        cat = unicodedata.category(ch)
        if ch in " -_" or cat[0] in "LN" or cat == "Mn":
            out.append("-" if ch == " " else ch)
    return "".join(out)


_anchor_cache = {}


def anchors(path):
    if path not in _anchor_cache:
        found, seen = set(), {}
        with open(path, encoding="utf-8") as f:
            lines = strip_code_blocks(f.read())
        for line in lines:
            m = re.match(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$", line)
            if m:
                base = slug(heading_text(m.group(2)))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f"{base}-{n}")
            for a in re.findall(r'<a\s+(?:name|id)="([^"]+)"', line):
                found.add(a)
        _anchor_cache[path] = found
    return _anchor_cache[path]


LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")


def path_exists(rel):
    p = os.path.normpath(os.path.join(ROOT, rel))
    if os.path.exists(p):
        return True
    folder, stem = os.path.split(p)
    return os.path.isdir(folder) and any(
        n.startswith(stem + ".") for n in os.listdir(folder))


def check_file(md):
    problems = []
    full = os.path.join(ROOT, md)
    with open(full, encoding="utf-8") as f:
        lines = strip_code_blocks(f.read())
    here = os.path.dirname(md)
    for number, line in enumerate(lines, 1):
        spans = [m.group(2) for m in CODE_SPAN.finditer(line)]
        prose = CODE_SPAN.sub("", line)
        for target in LINK.findall(prose):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
                continue
            path, _, anchor = target.partition("#")
            if path:
                rel = os.path.normpath(os.path.join(here, path))
                if rel.startswith(".."):
                    problems.append(f"{md}:{number}: link {target} leaves the repository")
                    continue
                if not os.path.exists(os.path.join(ROOT, rel)):
                    problems.append(f"{md}:{number}: link {target}: {rel} does not exist")
                    continue
            else:
                rel = md
            if anchor:
                if not rel.endswith(".md") or os.path.isdir(os.path.join(ROOT, rel)):
                    continue
                if anchor not in anchors(os.path.join(ROOT, rel)):
                    problems.append(f"{md}:{number}: link {target}: no heading #{anchor} in {rel}")
        for span in spans:
            for word in span.split():
                word = word.strip(",;:.()'\"")
                word = re.sub(r":\d+$", "", word)
                if "/" not in word or not word.split("/")[0] in TOP_LEVEL:
                    continue
                if PLACEHOLDER.search(word) or "=" in word:
                    continue
                if not path_exists(word):
                    problems.append(f"{md}:{number}: `{word}` does not exist in the repository")
    return problems


QUOTE = re.compile(r"^<!-- quoted from (\S+) -->\s*$")


def check_quotes(md):
    """Fenced blocks announced by `<!-- quoted from PATH -->` must appear verbatim in PATH."""
    problems = []
    with open(os.path.join(ROOT, md), encoding="utf-8") as f:
        lines = f.read().split("\n")
    for i, line in enumerate(lines):
        m = QUOTE.match(line)
        if not m:
            continue
        source = os.path.join(ROOT, m.group(1))
        fence = re.match(r"^(`{3,}|~{3,})", lines[i + 1]) if i + 1 < len(lines) else None
        if not fence:
            problems.append(f"{md}:{i + 1}: no code block follows the quote of {m.group(1)}")
            continue
        end = next((k for k in range(i + 2, len(lines)) if lines[k].startswith(fence.group(1))),
                   None)
        if end is None or not os.path.isfile(source):
            problems.append(f"{md}:{i + 1}: {m.group(1)} or the end of its code block is missing")
            continue
        with open(source, encoding="utf-8") as f:
            text = f.read()
        block = "\n".join(lines[i + 2:end]) + "\n"
        if block not in text:
            problems.append(f"{md}:{i + 2}: the code block is no longer in {m.group(1)} verbatim")
    return problems


def main():
    files = tracked_markdown()
    problems = [p for md in files for p in check_file(md) + check_quotes(md)]
    for p in problems:
        print(p)
    print(f"check_docs: {len(files)} documents, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
