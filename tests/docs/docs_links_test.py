#!/usr/bin/python3
"""The repository explains itself: its links and paths stay inside the clone.

Usage: /usr/bin/python3 tests/docs/docs_links_test.py SOURCE_DIR     check a checkout
       /usr/bin/python3 tests/docs/docs_links_test.py --self-test    check the checker

Checks, over the files git tracks in SOURCE_DIR (every file on disk when it is not a git
checkout):
  1. every relative link and image in every Markdown file and in the notebooks' Markdown cells
     resolves to a tracked file (or a folder holding tracked files), and every #anchor to a
     heading (GitHub's slugs) or an explicit anchor of the target Markdown file;
  2. every mention of docs/<file>.md[#anchor] in any tracked text file (code comments,
     docstrings, job files) resolves the same way, and every bare mention of MODEL.md names
     docs/MODEL.md (the only MODEL.md in the clone);
  3. no tracked text file refers to a path outside the repository: the team's shared folder,
     the team machines' /work tree, or a home directory. System paths (/usr/bin/python3, /tmp,
     /dev/null, /proc, /etc) are fine.
Prints one line per problem (file:line: what) and exits 1 if there is any, else 0.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

# Patterns of paths outside the repository.
_SHARED = r"\.\./" + "shared" + r"\b"
OUTSIDE = [
    (re.compile(_SHARED), "the team's shared folder (outside the clone)"),
    (re.compile(r"(?<![\w.~-])/" + "work" + r"/"), "an absolute path on the team's machines"),
    (re.compile(r"(?<![\w.~-])/(?:home|Users)/[A-Za-z_][\w.-]*"), "a home directory"),
    (re.compile(r"(?<![\w.~-])/root/"), "root's home directory"),
]

# Inline links and images [text](target "title"), reference definitions [id]: target, and HTML
# href/src attributes.
INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFDEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
HTML = re.compile(r"""<(?:a|img)\b[^>]*?\b(?:href|src)\s*=\s*["']([^"']+)["']""", re.I)
# docs/<name>.md with an optional anchor, anywhere in any text file.
# In code a path may be joined to the source directory: "/docs/MODEL.md" right after a quote.
DOCS_MENTION = re.compile(r"(?:(?<=[\"'])/|(?<![\w/.-]))((?:\.\./)*docs/[\w.-]+\.md)(#[\w-]+)?")
MODEL_MENTION = re.compile(r"(?<![\w-])([\w./-]*)MODEL\.md")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def tracked_files(root):
    """Paths (relative, '/'-separated) of the tracked files; every file when not a git checkout."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
        files = [p for p in out.decode().split("\0") if p]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith(".") and not os.path.exists(os.path.join(d, x, "CMakeCache.txt"))]
        files += [os.path.relpath(os.path.join(d, n), root).replace(os.sep, "/") for n in names]
    return files


def read_text(path):
    """The file's text, or None for a binary file."""
    with open(path, "rb") as f:
        data = f.read()
    if b"\0" in data:
        return None
    return data.decode("utf-8", errors="replace")


def slug(heading):
    """GitHub's anchor for a heading's text."""
    t = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    t = re.sub(r"<[^>]+>", "", t).replace("`", "").strip().lower()
    t = re.sub(r"[^\w\- ]", "", t)
    return t.replace(" ", "-")


def prose_lines(text, blank_code=True):
    """(line number, line) of Markdown text outside code blocks, code spans blanked if asked."""
    fence = None
    for n, line in enumerate(text.splitlines(), 1):
        m = re.match(r"^\s{0,3}(`{3,}|~{3,})", line)
        if m:
            if fence is None:
                fence = m.group(1)[0] * 3
            elif m.group(1).startswith(fence):
                fence = None
            continue
        if fence is not None or re.match(r"^(?: {4}|\t)", line):  # fenced or indented code
            continue
        yield n, re.sub(r"`+[^`]*`+", lambda m: " " * len(m.group(0)), line) if blank_code else line


def anchors_of(text):
    """Anchors a Markdown text defines: heading slugs (with GitHub's -1, -2 for repeats), ids."""
    seen, out = {}, set()
    for _, line in prose_lines(text, blank_code=False):
        m = re.match(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            s = slug(m.group(2))
            k = seen.get(s, 0)
            seen[s] = k + 1
            out.add(s if k == 0 else f"{s}-{k}")
        for a in re.findall(r"""<a\b[^>]*\b(?:name|id)\s*=\s*["']([^"']+)["']""", line, re.I):
            out.add(a)
    return out


class Checker:
    def __init__(self, root):
        self.root = os.path.abspath(root)
        self.files = set(tracked_files(self.root))
        self.dirs = {"."}
        for f in self.files:
            parts = f.split("/")
            for i in range(1, len(parts)):
                self.dirs.add("/".join(parts[:i]))
        self._anchors = {}
        self.problems = []

    def problem(self, where, line, what):
        self.problems.append(f"{where}:{line}: {what}")

    def anchors(self, rel):
        if rel not in self._anchors:
            text = read_text(os.path.join(self.root, rel)) or ""
            if rel.endswith(".ipynb"):
                text = "\n".join(notebook_markdown(text))
            self._anchors[rel] = anchors_of(text)
        return self._anchors[rel]

    def resolve(self, where, line, base_dir, target, what):
        """Checks a relative target (path[#anchor]) against the tracked files."""
        path, _, anchor = target.partition("#")
        path = path.split("?")[0]
        if path.startswith("/"):
            self.problem(where, line, f"{what} {target!r} is an absolute path")
            return
        rel = os.path.normpath(os.path.join(base_dir, path)).replace(os.sep, "/") if path else where
        if rel == ".." or rel.startswith("../"):
            self.problem(where, line, f"{what} {target!r} leaves the repository")
            return
        if rel not in self.files:
            if rel in self.dirs and not anchor:
                return
            self.problem(where, line, f"{what} {target!r}: {rel} is not a tracked file")
            return
        if anchor and (rel.endswith(".md") or rel.endswith(".ipynb")) and anchor not in self.anchors(rel):
            self.problem(where, line, f"{what} {target!r}: no heading or anchor #{anchor} in {rel}")

    def check_markdown(self, where, text, base_dir, line_of=lambda n: n):
        for n, line in prose_lines(text):
            targets = INLINE.findall(line) + HTML.findall(line)
            m = REFDEF.match(line)
            if m:
                targets.append(m.group(1))
            for t in targets:
                if SCHEME.match(t) or t.startswith("//"):
                    continue  # external (http, https, mailto): not checked offline
                self.resolve(where, line_of(n), base_dir, t, "link")

    def check_text(self, where, text):
        base_dir = os.path.dirname(where)
        markdown = where.endswith(".md") or where.endswith(".ipynb")
        for n, line in enumerate(text.splitlines(), 1):
            for rx, what in OUTSIDE:
                m = rx.search(line)
                if m:
                    self.problem(where, n, f"{m.group(0)!r} refers to {what}")
            if markdown:  # link targets are checked as links, relative to the file
                line = re.sub(r"\]\([^)]*\)", "]()", line)
            for m in DOCS_MENTION.finditer(line):
                path, anchor = m.group(1), m.group(2) or ""
                # Root-relative in code and comments; relative to the file in Markdown links.
                base = base_dir if path.startswith("../") else "."
                self.resolve(where, n, base, path + anchor, "mention")
            for m in MODEL_MENTION.finditer(line):
                prefix = m.group(1)
                if prefix.startswith("/docs/") and m.start() > 0 and line[m.start() - 1] in "\"'":
                    prefix = prefix[1:]  # joined to the source directory
                full = os.path.normpath(os.path.join(base_dir if prefix.startswith(".") else ".", prefix + "MODEL.md"))
                same_dir = where.startswith("docs/") and prefix == ""
                if full.replace(os.sep, "/") != "docs/MODEL.md" and not same_dir:
                    self.problem(where, n, f"{m.group(0)!r}: the model's documentation is docs/MODEL.md")

    def run(self):
        for f in sorted(self.files):
            path = os.path.join(self.root, f)
            if not os.path.isfile(path):
                continue
            text = read_text(path)
            if text is None:
                continue
            if not os.path.samefile(path, __file__):  # this file holds the patterns as test data
                self.check_text(f, text)
            if f.endswith(".md"):
                self.check_markdown(f, text, os.path.dirname(f))
            elif f.endswith(".ipynb"):
                try:
                    cells = json.loads(text)["cells"]
                except (ValueError, KeyError) as e:
                    self.problem(f, 1, f"not a notebook: {e}")
                    continue
                for k, cell in enumerate(cells):
                    if cell.get("cell_type") == "markdown":
                        src = cell.get("source", "")
                        src = "".join(src) if isinstance(src, list) else src
                        self.check_markdown(f, src, os.path.dirname(f), lambda n, k=k: f"cell {k} line {n}")
        return self.problems


def notebook_markdown(text):
    try:
        cells = json.loads(text)["cells"]
    except (ValueError, KeyError):
        return []
    out = []
    for c in cells:
        if c.get("cell_type") == "markdown":
            s = c.get("source", "")
            out.append("".join(s) if isinstance(s, list) else s)
    return out


def self_test():
    """The checker finds each kind of problem in a small repository, and nothing in a clean one."""
    home = "/" + "home" + "/alice/notes.md"
    shared = ".." + "/" + "shared" + "/paper/MODEL.md"
    work = "/" + "work" + "/main/x"
    files = {
        "README.md": "# Top\n\nSee [the model](docs/MODEL.md#the-model), [a folder](scripts/),\n"
                     "[code](core/a.cpp) and ![img](pic.png) and [web](https://example.org).\n"
                     "```\n[not a link](nowhere.md)\n```\n"
                     "Broken: [gone](docs/GONE.md), [anchor](docs/MODEL.md#no-such-heading),\n"
                     f"[escape](../outside.md), [shared]({shared}).\n",
        "docs/MODEL.md": "# The model\n\n## Two `words`: here\n\n[back](../README.md#top) [self](#two-words-here)\n"
                         "[bad self](#nothing)\nMODEL.md is this file.\n",
        "core/a.cpp": "// docs/MODEL.md#the-model is fine; docs/MODEL.md#missing is not.\n"
                      "// dir + \"/docs/MODEL.md\" is fine, dir + \"/docs/MODEL2.md\" is not.\n"
                      "// MODEL.md section 6 is ambiguous.\n"
                      f"// {work} and {home} are outside; /usr/bin/python3 and /tmp/x are fine.\n",
        "scripts/s.py": "print('ok')\n",
        "pic.png": "\0binary",
        "nb.ipynb": json.dumps({"cells": [{"cell_type": "markdown", "source": ["[ok](docs/MODEL.md)\n", "[bad](docs/X.md)\n"]},
                                          {"cell_type": "code", "source": ["open('docs/MODEL.md')\n", "open('docs/Y.md')\n"]}]}),
    }
    expected = [
        "README.md:8: link 'docs/GONE.md': docs/GONE.md is not a tracked file",
        "README.md:8: link 'docs/MODEL.md#no-such-heading': no heading or anchor #no-such-heading in docs/MODEL.md",
        "README.md:9: link '../outside.md' leaves the repository",
        "README.md:9: link '" + shared + "' leaves the repository",
        "README.md:9: '" + shared[:9] + "' refers to the team's shared folder (outside the clone)",
        "docs/MODEL.md:6: link '#nothing': no heading or anchor #nothing in docs/MODEL.md",
        "core/a.cpp:1: mention 'docs/MODEL.md#missing': no heading or anchor #missing in docs/MODEL.md",
        "core/a.cpp:2: mention 'docs/MODEL2.md': docs/MODEL2.md is not a tracked file",
        "core/a.cpp:3: 'MODEL.md': the model's documentation is docs/MODEL.md",
        "core/a.cpp:4: '" + work[:6] + "' refers to an absolute path on the team's machines",
        "core/a.cpp:4: '" + home[:11] + "' refers to a home directory",
        "nb.ipynb:1: mention 'docs/Y.md': docs/Y.md is not a tracked file",
        "nb.ipynb:cell 0 line 2: link 'docs/X.md': docs/X.md is not a tracked file",
    ]
    with tempfile.TemporaryDirectory() as d:
        for rel, text in files.items():
            os.makedirs(os.path.join(d, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(d, rel), "w") as f:
                f.write(text)
        subprocess.run(["git", "init", "-q", d], check=True)
        subprocess.run(["git", "-C", d, "add", "-A"], check=True)
        got = Checker(d).run()
        ok = sorted(got) == sorted(expected)
        if not ok:
            print("self-test: the checker's findings differ from the expected ones")
            for g in sorted(set(got) - set(expected)):
                print("  unexpected:", g)
            for e in sorted(set(expected) - set(got)):
                print("  missed:    ", e)
        # The same repository with the problems removed is clean.
        with open(os.path.join(d, "README.md"), "w") as f:
            f.write("# Top\n\n[the model](docs/MODEL.md#two-words-here) [web](http://x.org)\n")
        with open(os.path.join(d, "docs/MODEL.md"), "w") as f:
            f.write("# The model\n\n## Two `words`: here\n\n## Two `words`: here\n\n[dup](#two-words-here-1)\n")
        with open(os.path.join(d, "core/a.cpp"), "w") as f:
            f.write("// docs/MODEL.md#two-words-here; /usr/bin/python3\n")
        with open(os.path.join(d, "nb.ipynb"), "w") as f:
            f.write(json.dumps({"cells": [{"cell_type": "markdown", "source": "[ok](docs/MODEL.md)"}]}))
        clean = Checker(d).run()
        if clean:
            ok = False
            print("self-test: problems reported in a clean repository:", *clean, sep="\n  ")
    print("self-test", "passed" if ok else "FAILED")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    problems = Checker(sys.argv[1]).run()
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s) in links and paths" if problems else "links and paths: all inside the repository")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
