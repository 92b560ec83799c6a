"""Many models to PNGs: on a Dask cluster when there is one, else on threads here.

    from dask.distributed import Client
    import fastshade.batch
    report = fastshade.batch.render_all(["models/"], "thumbs/", size=(256, 256),
                                        client=Client("tcp://scheduler:8786"))

Each task loads and renders one file on a worker and the worker writes the PNG, so only
the file names and the report travel. A failing file is reported, never stops the run; a
rerun skips the files whose PNG is newer than the file (skip_existing=False renders them
all). The same from a shell, with a progress line (folders are walked recursively):

    python3 -m fastshade.batch models/ -o thumbs/ --size 256x256 [--scheduler tcp://HOST:8786]
        [--report FILE] [--force]

The output names are those of `fastshade batch`: OUTDIR/<path below the inputs' common
folder>.png, the model's extension kept.
"""
import argparse
import concurrent.futures
import json
import os
import sys
import time

import fastshade

# The extensions a folder's files are taken by: those the library reads (`fastshade
# formats`), asked once per process.
_EXTENSIONS = None


def _model_extensions():
    global _EXTENSIONS
    if _EXTENSIONS is None:
        from ._fastshade import _model_extensions as exts
        _EXTENSIONS = tuple(exts())
    return _EXTENSIONS


def collect(inputs, recursive=True):
    """The model files of `inputs` (files as they are, folders' model files), absolute,
    sorted, each once."""
    exts = _model_extensions()
    files = set()
    for item in inputs:
        path = os.path.abspath(os.fspath(item))
        if os.path.isdir(path):
            walk = os.walk(path) if recursive else [(path, [], os.listdir(path))]
            for folder, _, names in walk:
                for name in names:
                    full = os.path.join(folder, name)
                    if name.lower().endswith(exts) and os.path.isfile(full):
                        files.add(os.path.normpath(full))
        elif os.path.exists(path):
            files.add(os.path.normpath(path))
        else:
            raise FileNotFoundError(f"{item}: no such file or folder")
    return sorted(files)


def output_names(files, out_dir):
    """OUTDIR/<path below the files' common folder>.png for each file."""
    if not files:
        return []
    root = os.path.commonpath([os.path.dirname(f) for f in files])
    out_dir = os.path.abspath(os.fspath(out_dir))
    return [os.path.join(out_dir, os.path.relpath(f, root) + ".png") for f in files]


def render_one(path, output, settings, skip_existing=True):
    """Renders one file to `output` (on a worker): a report entry, never an exception."""
    start = time.perf_counter()
    entry = {"file": path, "output": output, "status": "ok", "error": None}
    try:
        if skip_existing and os.path.exists(output) and os.path.getmtime(output) >= os.path.getmtime(path):
            entry["status"] = "skipped"
        else:
            os.makedirs(os.path.dirname(output), exist_ok=True)
            fastshade.save(fastshade.render(path, **settings), output)
    except (fastshade.Error, ValueError, TypeError, OSError) as e:
        entry["status"] = "failed"
        entry["error"] = str(e)
    entry["ms"] = round((time.perf_counter() - start) * 1000, 2)
    return entry


def render_all(inputs, out_dir, *, size=(256, 256), client=None, report=None, recursive=True, skip_existing=True,
               progress=None, threads_per_file=1, **settings):
    """Renders every model file of `inputs` (a file or folder, or a list of them) to a PNG
    under `out_dir`.

    client: a dask.distributed.Client: each file is a task on its workers. None: threads
        here (one per core).
    skip_existing: skip a file whose PNG is newer than it (a rerun does only what is left).
    report: a path: the report is also written there as JSON lines.
    progress: called with (done, total, entry) as each file finishes.
    The other keyword arguments are fastshade.render()'s.
    Returns the report: one dict per file with file, output, status ("ok", "skipped",
    "failed"), error and ms, in the order of the sorted file list.
    """
    if isinstance(inputs, (str, os.PathLike)):
        inputs = [inputs]
    settings = dict(settings, size=size, threads=threads_per_file)
    fastshade.check_settings(**settings)  # a bad setting fails once, before any file
    files = collect(inputs, recursive=recursive)
    if not files:
        raise fastshade.Error("no model files in the inputs (`fastshade formats` lists the extensions)")
    outputs = output_names(files, out_dir)
    entries = [None] * len(files)
    done = 0

    def finished(i, entry):
        nonlocal done
        entries[i] = entry
        done += 1
        if progress:
            progress(done, len(files), entry)

    if client is not None:
        from dask.distributed import as_completed
        futures = {client.submit(render_one, f, o, settings, skip_existing, pure=False): i
                   for i, (f, o) in enumerate(zip(files, outputs))}
        for future in as_completed(futures):
            i = futures[future]
            try:
                entry = future.result()
            except Exception as e:  # the worker died: the file is reported, the run goes on
                entry = {"file": files[i], "output": outputs[i], "status": "failed",
                         "error": f"{files[i]}: the worker failed: {e}", "ms": None}
            finished(i, entry)
    else:
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            futures = {pool.submit(render_one, f, o, settings, skip_existing): i
                       for i, (f, o) in enumerate(zip(files, outputs))}
            for future in concurrent.futures.as_completed(futures):
                finished(futures[future], future.result())
    if report is not None:
        with open(report, "w") as f:
            for entry in entries:
                f.write(json.dumps(entry) + "\n")
    return entries


def _main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m fastshade.batch", description=__doc__.splitlines()[0])
    ap.add_argument("inputs", nargs="+", help="model files and folders (walked recursively)")
    ap.add_argument("-o", "--output-dir", required=True)
    ap.add_argument("--size", default="256x256", help="WIDTHxHEIGHT")
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:PORT; none: threads here")
    ap.add_argument("--report", help="write the report as JSON lines")
    ap.add_argument("--force", action="store_true", help="render every file, also those whose PNG is up to date")
    args = ap.parse_args(argv)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        ap.error(f"--size: expected WIDTHxHEIGHT, got '{args.size}'")
    client = None
    if args.scheduler:
        from dask.distributed import Client
        client = Client(args.scheduler)
    terminal = sys.stderr.isatty()
    start = time.perf_counter()

    def progress(done, total, entry):
        rate = done / max(time.perf_counter() - start, 1e-9)
        if terminal:
            sys.stderr.write(f"\r\033[K{done}/{total} files, {rate:.1f} files/s")
            if entry["status"] == "failed":
                sys.stderr.write(f"\r\033[Kfastshade: error: {entry['error']}\n")
        else:
            sys.stderr.write(f"[{done}/{total}] {entry['file']}: {entry['status']}"
                             + (f": {entry['error']}" if entry["error"] else "") + "\n")
        sys.stderr.flush()

    try:
        entries = render_all(args.inputs, args.output_dir, size=(w, h), client=client, report=args.report,
                             progress=progress, skip_existing=not args.force)
    except (ValueError, TypeError) as e:  # a bad setting: a usage error, as the command's
        sys.stderr.write(f"fastshade: {e}\n")
        return 2
    except (FileNotFoundError, fastshade.Error) as e:  # a missing input: as the command's
        sys.stderr.write(f"fastshade: error: {e}\n")
        return 1
    if terminal:
        sys.stderr.write("\r\033[K")
    failed = sum(e["status"] == "failed" for e in entries)
    sys.stderr.write(f"{len(entries)} files: {sum(e['status'] == 'ok' for e in entries)} rendered, "
                     f"{sum(e['status'] == 'skipped' for e in entries)} skipped, {failed} failed "
                     f"in {time.perf_counter() - start:.1f} s\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(_main())
