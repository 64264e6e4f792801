#!/usr/bin/env python3
"""Tessera and Mesa's llvmpipe side by side (scripts/bench-vs-llvmpipe.sh runs this).

For every scene, both renderers run in one go with interleaved repeats: R rounds of
[tessera-render --frames F, tessera-gl-render --frames F] (the order alternates from round to
round), same size, same --threads. Each renderer's figure is the median over all its timed
frames (nothing skipped); llvmpipe's first frame of a process, which carries its shader
compilation, is also reported on its own when it is much slower than the others. The images of
the first round are compared with tessera-compare-images.

Writes the markdown table to stdout and OUT_DIR/side_by_side.md, and every run's stats JSON to
OUT_DIR/side_by_side.json. Standard library only; the helpers here are shared with
bench/plot_figures.py.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def log(message):
    print(message, file=sys.stderr, flush=True)


def run_renderer(binary, scene, size, frames, threads, extra=(), out_png=None, env=None):
    """Runs tessera-render or tessera-gl-render once; returns its --stats JSON as a dict."""
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        stats_path = f.name
    try:
        cmd = [binary]
        if scene:
            cmd.append(scene)
        cmd += ["--size", size, "--frames", str(frames), "--stats", stats_path]
        if threads:
            cmd += ["--threads", str(threads)]
        cmd += list(extra)
        if out_png:
            cmd += ["--out", out_png]
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True, env=env)
        if proc.returncode != 0:
            raise RuntimeError("%s failed (exit %d):\n%s" %
                               (" ".join(cmd), proc.returncode, proc.stderr.strip()))
        with open(stats_path) as f:
            stats = json.load(f)
        stats["command"] = " ".join(cmd)
        stats["stderr"] = proc.stderr
        return stats
    finally:
        try:
            os.unlink(stats_path)
        except OSError:
            pass


class BusyCore:
    """A process that keeps one core busy (the last one) while a renderer runs: what another
    tenant of the machine does. Pure computation, nothing written anywhere."""

    def __enter__(self):
        cpu = max(os.sched_getaffinity(0))
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "while True: pass"],
            preexec_fn=lambda: os.sched_setaffinity(0, {cpu}))
        time.sleep(0.2)  # running before the renderer starts
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait()
        return False


def contended(fn):
    """fn run with one core kept busy by another process."""
    def run(r):
        with BusyCore():
            return fn(r)
    return run


def interleaved(configs, rounds, label=""):
    """configs: list of (key, callable returning stats). Runs rounds of every config, rotating
    the order each round. Returns {key: [stats, ...]}."""
    runs = {key: [] for key, _ in configs}
    n = len(configs)
    for r in range(rounds):
        order = configs[r % n:] + configs[:r % n] if n else []
        if r % 2 == 1:
            order = list(reversed(order))
        for key, fn in order:
            runs[key].append(fn(r))
        if label:
            log("  %s: round %d/%d done" % (label, r + 1, rounds))
    return runs


def all_frames(stats_list):
    frames = []
    for s in stats_list:
        frames += list(s.get("frame_ms", []))
    return frames


def median_frame_ms(stats_list):
    frames = all_frames(stats_list)
    return statistics.median(frames) if frames else float("nan")


def first_frame_cost(stats_list):
    """(median of each process's first frame, median of the other frames)."""
    firsts = [s["frame_ms"][0] for s in stats_list if s.get("frame_ms")]
    rest = []
    for s in stats_list:
        rest += list(s.get("frame_ms", [])[1:])
    return (statistics.median(firsts) if firsts else float("nan"),
            statistics.median(rest) if rest else float("nan"))


def median_of(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def compare_images(binary, a, b):
    if not binary or not os.path.exists(a) or not os.path.exists(b):
        return None
    proc = subprocess.run([binary, a, b, "--json"], capture_output=True, text=True)
    if proc.returncode != 0:
        log("tessera-compare-images failed: " + proc.stderr.strip())
        return None
    return json.loads(proc.stdout.strip().splitlines()[-1])


def gl_renderer_string(stats_list):
    """The GL_RENDERER / GL_VERSION line tessera-gl-render prints, if it prints one."""
    for s in stats_list:
        for line in s.get("stderr", "").splitlines():
            if "GL_RENDERER" in line or "GL_VERSION" in line or "Mesa" in line:
                return line.strip()
    return None


def load_average():
    """The 1-minute load average (other tenants' work shows here), or None."""
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def fmt_ms(v):
    if v != v:  # NaN
        return "n/a"
    return "%.1f" % v if v >= 10 else "%.2f" % v


def parse_scene(spec):
    """label=PATH,WxH[,FRAMES[,OPTIONS]]; PATH 'demo' is the built-in scene; OPTIONS (such as
    '--msaa 4') go to both renderers."""
    label, rest = spec.split("=", 1)
    parts = rest.split(",")
    path, size = parts[0], parts[1]
    frames = int(parts[2]) if len(parts) > 2 and parts[2] else None
    extra = parts[3].split() if len(parts) > 3 else []
    return {"label": label, "path": "" if path == "demo" else path, "size": size,
            "frames": frames, "extra": extra}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tessera", required=True, help="tessera-render binary")
    p.add_argument("--gl", default="", help="tessera-gl-render binary ('' if absent)")
    p.add_argument("--compare", default="", help="tessera-compare-images binary ('' if absent)")
    p.add_argument("--scene", action="append", required=True,
                   help="label=PATH,WxH[,FRAMES[,OPTIONS]] (PATH 'demo' is the built-in demo; "
                        "OPTIONS are given to both renderers)")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--frames", type=int, default=10, help="frames per run unless the scene says")
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out-dir", required=True)
    p.add_argument("--machine", default="", help="a line describing the machine, for the table")
    p.add_argument("--contended", action="store_true",
                   help="also run each renderer with one core kept busy by another process, "
                        "interleaved with its quiet runs, and print how much each slows down")
    args = p.parse_args()

    os.makedirs(args.out_dir, exist_ok=True)
    have_gl = bool(args.gl) and os.access(args.gl, os.X_OK)
    have_cmp = bool(args.compare) and os.access(args.compare, os.X_OK)
    if not have_gl:
        log("tessera-gl-render is not built: only Tessera's half of the table is measured")

    rows, raw = [], []
    gl_string = None
    load_start = load_average()
    for spec in args.scene:
        sc = parse_scene(spec)
        frames = sc["frames"] or args.frames
        log("%s (%s, %d frames x %d rounds per renderer)" %
            (sc["label"], sc["size"], frames, args.rounds))
        t_png = os.path.join(args.out_dir, sc["label"] + "_tessera.png")
        g_png = os.path.join(args.out_dir, sc["label"] + "_llvmpipe.png")

        def tessera(r, sc=sc, frames=frames, t_png=t_png):
            return run_renderer(args.tessera, sc["path"], sc["size"], frames, args.threads,
                                extra=sc["extra"], out_png=t_png if r == 0 else None)

        def gl(r, sc=sc, frames=frames, g_png=g_png):
            return run_renderer(args.gl, sc["path"], sc["size"], frames, args.threads,
                                extra=sc["extra"], out_png=g_png if r == 0 else None)

        configs = [("tessera", tessera)] + ([("llvmpipe", gl)] if have_gl else [])
        if args.contended:
            configs += [(key + "_busy", contended(fn)) for key, fn in list(configs)]
        runs = interleaved(configs, args.rounds, sc["label"])
        t_ms = median_frame_ms(runs["tessera"])
        row = {"scene": sc["label"], "path": sc["path"] or "(built-in demo)", "size": sc["size"],
               "frames_per_run": frames, "rounds": args.rounds, "threads": args.threads,
               "triangles": runs["tessera"][0]["triangles_in"], "tessera_ms": t_ms,
               "tessera_peak_rss_kib": median_of(s.get("peak_rss_kib") for s in runs["tessera"])}
        if have_gl:
            g_ms = median_frame_ms(runs["llvmpipe"])
            first, rest = first_frame_cost(runs["llvmpipe"])
            row.update({"llvmpipe_ms": g_ms, "ratio": g_ms / t_ms if t_ms > 0 else float("nan"),
                        "llvmpipe_first_frame_ms": first, "llvmpipe_later_frames_ms": rest,
                        "llvmpipe_peak_rss_kib":
                            median_of(s.get("peak_rss_kib") for s in runs["llvmpipe"])})
            gl_string = gl_string or gl_renderer_string(runs["llvmpipe"])
            if args.contended:
                row["llvmpipe_busy_ms"] = median_frame_ms(runs["llvmpipe_busy"])
            if have_cmp:
                row["image"] = compare_images(args.compare, t_png, g_png)
        if args.contended:
            row["tessera_busy_ms"] = median_frame_ms(runs["tessera_busy"])
        rows.append(row)
        raw.append({"scene": sc, "row": row,
                    "runs": {k: [{kk: vv for kk, vv in s.items() if kk != "stderr"} for s in v]
                             for k, v in runs.items()}})
        log("  tessera %s ms%s" % (fmt_ms(t_ms), ", llvmpipe %s ms" % fmt_ms(row["llvmpipe_ms"])
                                   if have_gl else ""))

    lines = []
    lines.append("| Scene | Triangles | Size | Tessera median ms | llvmpipe median ms | "
                 "llvmpipe / Tessera | Identical pixels | PSNR (lit, dB) |")
    lines.append("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |")
    notes = []
    for r in rows:
        if have_gl:
            img = r.get("image")
            ident = "%.2f%%" % (100.0 * img["identical_share"]) if img else "n/a"
            psnr = ("inf" if img and img["psnr_rgb"] is None else
                    "%.1f" % img["psnr_rgb"] if img else "n/a")
            lines.append("| %s | %s | %s | %s | %s | %.2fx | %s | %s |" % (
                r["scene"], "{:,}".format(r["triangles"]), r["size"], fmt_ms(r["tessera_ms"]),
                fmt_ms(r["llvmpipe_ms"]), r["ratio"], ident, psnr))
            first, rest = r["llvmpipe_first_frame_ms"], r["llvmpipe_later_frames_ms"]
            if first == first and rest == rest and first > 1.5 * rest and first - rest > 5:
                notes.append("%s: llvmpipe's first frame of a process takes %s ms (shader "
                             "compilation, first use of the buffers), its later frames %s ms "
                             "(median)." %
                             (r["scene"], fmt_ms(first), fmt_ms(rest)))
        else:
            lines.append("| %s | %s | %s | %s | not built | n/a | n/a | n/a |" % (
                r["scene"], "{:,}".format(r["triangles"]), r["size"], fmt_ms(r["tessera_ms"])))
    if args.contended:
        lines += ["", "**With one core busy** (another process spinning on the last CPU during "
                  "the run; slowdown = busy / quiet median, each renderer against itself):", "",
                  "| Scene | Tessera quiet ms | Tessera busy ms | Tessera slowdown | "
                  "llvmpipe quiet ms | llvmpipe busy ms | llvmpipe slowdown | "
                  "slowdown ratio (Tessera / llvmpipe) | llvmpipe / Tessera, busy |",
                  "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
        for r in rows:
            t_slow = r["tessera_busy_ms"] / r["tessera_ms"]
            if have_gl:
                g_slow = r["llvmpipe_busy_ms"] / r["llvmpipe_ms"]
                lines.append("| %s | %s | %s | %.2fx | %s | %s | %.2fx | %.2f | %.2fx |" % (
                    r["scene"], fmt_ms(r["tessera_ms"]), fmt_ms(r["tessera_busy_ms"]), t_slow,
                    fmt_ms(r["llvmpipe_ms"]), fmt_ms(r["llvmpipe_busy_ms"]), g_slow,
                    t_slow / g_slow, r["llvmpipe_busy_ms"] / r["tessera_busy_ms"]))
            else:
                lines.append("| %s | %s | %s | %.2fx | n/a | n/a | n/a | n/a | n/a |" % (
                    r["scene"], fmt_ms(r["tessera_ms"]), fmt_ms(r["tessera_busy_ms"]), t_slow))
    footer = ["", "Medians over all timed frames of %d interleaved rounds per renderer, "
              "%d threads each (tessera-render --threads, llvmpipe LP_NUM_THREADS); ratio > 1: "
              "Tessera is faster. Measured %s%s." %
              (args.rounds, args.threads, datetime.date.today().isoformat(),
               (" on " + args.machine) if args.machine else "")]
    load_end = load_average()
    if load_start is not None and load_end is not None:
        footer.append("Load average (1 min) %.1f at the start, %.1f at the end." %
                      (load_start, load_end))
    if gl_string:
        footer.append("GL peer: " + gl_string)
    if not have_gl:
        footer.append("tessera-gl-render is not available (OpenGL/EGL missing, or it did not "
                      "build), so llvmpipe's columns are empty.")
    table = "\n".join(lines + [""] + ["- " + n for n in notes] + footer) + "\n"
    print(table)
    with open(os.path.join(args.out_dir, "side_by_side.md"), "w") as f:
        f.write(table)
    with open(os.path.join(args.out_dir, "side_by_side.json"), "w") as f:
        json.dump({"date": datetime.date.today().isoformat(), "machine": args.machine,
                   "threads": args.threads, "rounds": args.rounds, "gl_renderer": gl_string,
                   "scenes": raw}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
