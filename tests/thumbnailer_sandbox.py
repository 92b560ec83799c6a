#!/usr/bin/env python3
"""The installed thumbnailer, run as a desktop runs it.

Installs the build into a scratch prefix, reads the Exec line of its
share/thumbnailers/fastshade.thumbnailer, and runs that line the way GNOME's
gnome-desktop-thumbnail-script does: inside bubblewrap with every namespace unshared (no
network, no display, no other processes), a read-only /usr and prefix, the input alone
bound read-only under /tmp and only the output directory writable. Checks that an STL, an
OBJ and a GLB give a SIZExSIZE RGBA PNG with a transparent border, anti-aliased edges and
the same pixels as `fastshade render` with the documented thumbnail options outside the
sandbox; that a broken file exits non-zero, prints one line and leaves the output
directory empty; and that every MIME type the entry lists is known once the installed MIME
package is added.

usage: thumbnailer_sandbox.py BUILD_DIR SOURCE_DIR
"""
import os
import shlex
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SIZE = 96


def read_png(path):
    """(width, height, channels, rows of bytes) of an 8-bit PNG without interlace."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = ihdr
    assert depth == 8 and interlace == 0, f"{path}: depth {depth}, interlace {interlace}"
    channels = {2: 3, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, channels, rows


def sandbox_command(prefix, input_path, out_dir, exec_words):
    """bwrap around `exec_words` as gnome-desktop-thumbnail-script sets it up."""
    cmd = ["bwrap", "--ro-bind", "/usr", "/usr"]
    for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            cmd += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            cmd += ["--ro-bind", top, top]
    for f in ("/etc/ld.so.cache", "/etc/ld.so.conf"):
        if os.path.exists(f):
            cmd += ["--ro-bind", f, f]
    cmd += ["--proc", "/proc", "--dev", "/dev", "--tmpfs", "/tmp", "--ro-bind", prefix, prefix,
            "--ro-bind", input_path, "/tmp/" + "input" + os.path.splitext(input_path)[1].lower(),
            "--bind", out_dir, "/tmp/out", "--unshare-all", "--die-with-parent", "--clearenv",
            "--setenv", "PATH", "/usr/bin:/bin", "--chdir", "/"]
    return cmd + exec_words


def main():
    build, source = sys.argv[1], sys.argv[2]
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL:", what)

    if shutil.which("bwrap") is None:
        print("FAIL: bwrap is not installed (Debian's bubblewrap; scripts/setup.sh --deps installs it)")
        return 1
    work = tempfile.mkdtemp(prefix="fastshade-thumb-")
    try:
        prefix = os.path.join(work, "prefix")
        subprocess.run(["cmake", "--install", build, "--prefix", prefix], check=True, stdout=subprocess.DEVNULL)
        entry = open(os.path.join(prefix, "share/thumbnailers/fastshade.thumbnailer")).read().splitlines()
        fields = dict(line.split("=", 1) for line in entry if "=" in line)
        exec_line, mime_types = fields["Exec"], [m for m in fields["MimeType"].split(";") if m]
        check(entry[0] == "[Thumbnailer Entry]", "the entry's first line is [Thumbnailer Entry]")
        check(os.access(fields["TryExec"], os.X_OK), f"TryExec {fields['TryExec']} is the installed command")
        for needed in ("model/stl", "model/obj", "model/3mf", "model/gltf-binary", "model/gltf+json", "model/x-ply"):
            check(needed in mime_types, f"MimeType lists {needed}")

        # Every listed type is known to the system's MIME database or to the installed package.
        mime_dir = os.path.join(prefix, "share/mime")
        subprocess.run(["update-mime-database", mime_dir], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        known = set()
        for types in ("/usr/share/mime/types", os.path.join(mime_dir, "types")):
            if os.path.exists(types):
                known.update(open(types).read().split())
        for aliases in ("/usr/share/mime/aliases", os.path.join(mime_dir, "aliases")):
            if os.path.exists(aliases):
                known.update(line.split()[0] for line in open(aliases) if line.strip())
        for m in mime_types:
            check(m in known, f"MIME type {m} is known once share/mime/packages/fastshade.xml is added")
        globs = open(os.path.join(mime_dir, "globs2")).read()
        check(":model/x-ply:*.ply" in globs, "*.ply maps to model/x-ply")

        models = os.path.join(source, "tests/data/models")
        cases = [("cube_binary.stl", "+Z"), ("cube.obj", "+Y"), ("scene.glb", "+Y")]
        for name, up in cases:
            src = os.path.join(models, name)
            for variant, placeholder in (("%i", "/tmp/input" + os.path.splitext(name)[1]),
                                         ("%u", "file:///tmp/input" + os.path.splitext(name)[1])):
                out_dir = os.path.join(work, f"out-{name}-{variant[1]}")
                os.mkdir(out_dir)
                # The entry names %i; a desktop entry with %u passes the URI in the same place.
                words = [{"%s": str(SIZE), "%i": placeholder, "%u": placeholder, "%o": "/tmp/out/thumb.png"}.get(w, w)
                         for w in shlex.split(exec_line)]
                r = subprocess.run(sandbox_command(prefix, src, out_dir, words), capture_output=True, text=True,
                                   timeout=60)
                label = f"{name} ({variant})"
                check(r.returncode == 0, f"{label}: exit 0 in the sandbox (got {r.returncode}: {r.stderr.strip()})")
                thumb = os.path.join(out_dir, "thumb.png")
                check(os.listdir(out_dir) == ["thumb.png"], f"{label}: exactly the thumbnail written")
                if not os.path.exists(thumb):
                    continue
                w, h, ch, rows = read_png(thumb)
                check((w, h, ch) == (SIZE, SIZE, 4), f"{label}: {SIZE}x{SIZE} RGBA (got {w}x{h}, {ch} channels)")
                if ch != 4:
                    continue
                alpha = [row[x * 4 + 3] for row in rows for x in range(w)]
                border = [rows[y][x * 4 + 3] for y in (0, h - 1) for x in range(w)] + \
                         [rows[y][x * 4 + 3] for y in range(h) for x in (0, w - 1)]
                check(max(border) == 0, f"{label}: the border is transparent")
                covered = sum(a == 255 for a in alpha) / len(alpha)
                check(0.05 < covered < 0.9, f"{label}: the model covers a part of the picture ({covered:.2f})")
                check(any(0 < a < 255 for a in alpha), f"{label}: anti-aliased edges (partial alpha)")
                if variant == "%i":
                    # The same pixels as render with the options the thumbnail documents.
                    ref = os.path.join(work, f"ref-{name}.png")
                    subprocess.run([os.path.join(prefix, "bin/fastshade"), "render", src, "-o", ref, "--size",
                                    f"{SIZE}x{SIZE}", "--background", "transparent", "--samples", "4", "--view",
                                    "iso", "--up", up, "--crease-angle", "60"], check=True)
                    check(read_png(ref)[3] == rows, f"{label}: the pixels of render --view iso --up {up} "
                                                    "--background transparent --samples 4 --crease-angle 60")

        # A broken file: non-zero exit, one line naming the problem, nothing written.
        broken = os.path.join(work, "broken.stl")
        with open(broken, "w") as f:
            f.write("solid broken\n  facet normal 0 0 1\n")
        out_dir = os.path.join(work, "out-broken")
        os.mkdir(out_dir)
        words = [{"%s": str(SIZE), "%i": "/tmp/input.stl", "%o": "/tmp/out/thumb.png"}.get(w, w)
                 for w in shlex.split(exec_line)]
        r = subprocess.run(sandbox_command(prefix, broken, out_dir, words), capture_output=True, text=True, timeout=60)
        check(r.returncode == 1, f"broken file: exit 1 (got {r.returncode})")
        check(r.stderr.count("\n") == 1 and "/tmp/input.stl" in r.stderr,
              f"broken file: one error line naming the file (got {r.stderr!r})")
        check(os.listdir(out_dir) == [], f"broken file: nothing written (got {os.listdir(out_dir)})")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("the installed thumbnailer works in a bubblewrap sandbox")
    return 0


if __name__ == "__main__":
    sys.exit(main())
