#!/usr/bin/env python3
"""Checks that fastshade's source layers depend one way.

The layers are the folders under src/ and the public headers under include/fastshade/:

    util <- geometry <- raster <- shade <- render        io: beside them, on geometry and util
    fastshade (include/fastshade/, the public API): on nothing private

A file may include headers of its own layer and of the layers below it:

    src/util/**       util
    src/geometry/**   util, geometry
    src/raster/**     util, geometry, raster
    src/shade/**      util, geometry, raster, shade          (src/shade/reference/ included)
    src/render/**     util, geometry, raster, shade, render
    src/io/**         util, geometry, io
    include/fastshade/**   fastshade only

and, from anywhere, the public headers "fastshade/*.h", system and library headers (<...>,
and quoted ones that are not project paths, such as "hwy/highway.h" or "CLI/CLI.hpp").
tools/, tests/, bench/ and examples/ may include anything and are not scanned.

A quoted include is a project include when its first path component (after normalizing
"a/../b") is a layer, relative to src/, or fastshade, relative to include/. A quoted
include that starts with ./ or ../, or names a file next to the including file, is resolved
from that file (as the compiler does) and checked by the layer of the file it reaches. An
<...> include is checked too when it names a file of the project (<render/frame.h>).

Only real #include directives count: text in // and /* */ comments and in string
literals is skipped, and `#define HWY_TARGET_INCLUDE "render/tile_worker.cc"` (Highway's
-inl.h idiom) is a #define, not an include. Includes inside #if blocks (#if HWY_ONCE)
still count. A computed include (#include MACRO) is not checked.

Reported, one line each, after which the check fails (exit 1):
  FILE:LINE: LAYER must not include HEADER (LAYER2)  a backward or forbidden include
  FILE:LINE: stale include HEADER (no such file PATH)  a project include of a missing file
  PATH: not a known layer ...                           a folder (or a source file) under
                                                        src/ or include/ that no rule covers;
                                                        a new folder is added to LAYERS below
                                                        on purpose
The last line is a summary: "layer check passed: ..." (exit 0) or "layer check failed: ..."
(exit 1; only then). Usage errors exit 2.

Run: python3 tests/check_layers.py [ROOT]     (ROOT: default, the repository holding this
script). CTest runs it as LayerCheck.* (tests/CMakeLists.txt, docs/TESTING.md).
"""

import argparse
import os
import posixpath
import re
import sys

# Layer -> the layers its files may include. "fastshade" is include/fastshade/ (public):
# every layer may include it, and it may include only itself.
LAYERS = {
    "util": {"util"},
    "geometry": {"util", "geometry"},
    "raster": {"util", "geometry", "raster"},
    "shade": {"util", "geometry", "raster", "shade"},
    "render": {"util", "geometry", "raster", "shade", "render"},
    "io": {"util", "geometry", "io"},
}
PUBLIC = "fastshade"
ALLOWED = {name: deps | {PUBLIC} for name, deps in LAYERS.items()}
ALLOWED[PUBLIC] = {PUBLIC}

SOURCE_SUFFIXES = (".h", ".hh", ".hpp", ".hxx", ".inl", ".inc", ".ipp",
                   ".c", ".cc", ".cpp", ".cxx")

INCLUDE_RE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*(?:"([^"\n]+)"|<([^>\n]+)>)')
RAW_OPEN_RE = re.compile(r'"([^ ()\\\t\n]{0,16})\(')


def is_raw_prefix(text, i):
    """Whether the quote at text[i] opens a raw string: R" u8R" uR" UR" LR"."""
    if i == 0 or text[i - 1] != "R":
        return False
    before = text[max(0, i - 3):i - 1]
    for prefix in ("u8", "u", "U", "L", ""):
        if before.endswith(prefix):
            k = i - 1 - len(prefix)
            if k == 0 or not (text[k - 1].isalnum() or text[k - 1] == "_"):
                return True
    return False


def strip_comments(text):
    """Returns text with comments and raw strings blanked (newlines kept, so line numbers
    stay); other string and character literals (one line each) are kept as they are."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = i
            while j < n and text[j] != "\n":
                # A backslash-newline continues a // comment onto the next line.
                j += 2 if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "/" and nxt == "*":
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"' and is_raw_prefix(text, i) and RAW_OPEN_RE.match(text, i):
            # R"delim( ... )delim", possibly over several lines: no directive inside.
            delim = RAW_OPEN_RE.match(text, i).group(1)
            end = text.find(")" + delim + '"', i)
            j = n if end < 0 else end + len(delim) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):  # not a digit separator 1'000
            j = i + 1
            while j < n and text[j] not in c + "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def layer_of(rel):
    """The layer of a path relative to the root ("src/shade/x.h" -> "shade"), or None."""
    parts = rel.split("/")
    if len(parts) >= 3 and parts[0] == "src" and parts[1] in LAYERS:
        return parts[1]
    if len(parts) >= 3 and parts[0] == "include" and parts[1] == PUBLIC:
        return PUBLIC
    return None


def resolve(root, rel_file, header, quoted):
    """Where an include reaches: (path relative to root, whether it exists), or (None, False)
    for a system or library header."""
    if quoted:
        # The compiler looks next to the including file first.
        local = posixpath.normpath(posixpath.join(posixpath.dirname(rel_file), header))
        if header.startswith(("./", "../")) or os.path.isfile(os.path.join(root, local)):
            if local.startswith("../"):
                return None, False  # outside the tree
            return local, os.path.isfile(os.path.join(root, local))
    norm = posixpath.normpath(header)
    first = norm.split("/")[0]
    if first in LAYERS:
        path = "src/" + norm
    elif first == PUBLIC:
        path = "include/" + norm
    else:
        return None, False
    exists = os.path.isfile(os.path.join(root, path))
    if not quoted and not exists:
        return None, False  # <util/...> that is not ours: some library's header
    return path, exists


def source_files(root):
    """(layer files as paths relative to root, problems with unknown folders)."""
    files, problems = [], []
    for top in ("src", "include"):
        base = os.path.join(root, top)
        if not os.path.isdir(base):
            continue
        known = set(LAYERS) if top == "src" else {PUBLIC}
        for entry in sorted(os.listdir(base)):
            full = os.path.join(base, entry)
            if os.path.isdir(full):
                if entry not in known:
                    problems.append(f"{top}/{entry}/: not a known layer (add it to LAYERS in "
                                    f"tests/check_layers.py, with the layers it may include)")
                    continue
                for dirpath, dirnames, filenames in os.walk(full):
                    dirnames.sort()
                    for name in sorted(filenames):
                        if name.endswith(SOURCE_SUFFIXES):
                            rel = os.path.relpath(os.path.join(dirpath, name), root)
                            files.append(rel.replace(os.sep, "/"))
            elif entry.endswith(SOURCE_SUFFIXES):
                problems.append(f"{top}/{entry}: not in a known layer (source files live in "
                                f"{top}/<layer>/)")
    return files, problems


def check(root):
    """Returns (problem lines, number of files, number of project includes checked)."""
    files, problems = source_files(root)
    checked = 0
    for rel in files:
        layer = layer_of(rel)
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            text = strip_comments(f.read())
        for lineno, line in enumerate(text.split("\n"), start=1):
            m = INCLUDE_RE.match(line)
            if not m:
                continue
            quoted = m.group(1) is not None
            header = m.group(1) if quoted else m.group(2)
            shown = header if quoted else f"<{header}>"
            path, exists = resolve(root, rel, header, quoted)
            if path is None:
                continue
            checked += 1
            if not exists:
                problems.append(f"{rel}:{lineno}: stale include {shown} (no such file {path})")
                continue
            target = layer_of(path)
            if target is None or target not in ALLOWED[layer]:
                problems.append(f"{rel}:{lineno}: {layer} must not include {shown} "
                                f"({target or 'outside every layer'})")
    return problems, len(files), checked


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", nargs="?", default=os.path.dirname(here),
                        help="the source tree to check (default: the repository holding this "
                             "script, %(default)s)")
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    if not os.path.isdir(os.path.join(root, "src")):
        parser.error(f"no src/ folder under {root}")
    problems, nfiles, checked = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"layer check failed: {len(problems)} problem(s) in {root} "
              f"({nfiles} files, {checked} project includes)")
        return 1
    print(f"layer check passed: {nfiles} files, {checked} project includes, "
          f"no backward, forbidden or stale include in {root}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
