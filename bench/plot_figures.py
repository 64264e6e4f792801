#!/usr/bin/env python3
"""The seed's figures on this machine (scripts/bench-figures.sh runs this).

Sweeps, each point the median over all timed frames of interleaved repeats (the configurations
of a sweep take turns, round after round, in a rotating order):

  threads     the demo at 1920x1080, 1 .. 2x the hardware threads (seed Fig. 5.2), with llvmpipe
  batch       --batch 256 .. 65536 and 0 = automatic (seed Fig. 4.1)
  tile        --tile-size 16, 32, 64, 128
  simd        one build per SIMD level (scalar, sse4, avx2, avx512), 1 thread
  stages      vertex / binning / rasterization / fragment shares of stage_ms_median, 2 threads
  triangles   frame time and peak RSS against triangle count (tessera-bench-scene triangles),
              with llvmpipe
  resolution  the demo at 1280x720 .. 3840x2160, with llvmpipe

Writes a markdown table per sweep to OUT_DIR/<sweep>.md (and prints it), every run's stats to
OUT_DIR/figures.json, and PNG plots made with gnuplot to IMAGES_DIR/perf_<sweep>.png.
Standard library only.
"""

import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import side_by_side as sbs  # noqa: E402

DEMO_SIZE = "1920x1080"
SWEEPS = ["threads", "stages", "batch", "tile", "simd", "triangles", "resolution"]


class Bench:
    def __init__(self, args):
        self.args = args
        self.render = args.render
        self.gl = args.gl if args.gl and os.access(args.gl, os.X_OK) else ""
        self.hw = os.cpu_count() or 1
        self.results = {}
        self.tables = {}
        self.loads = {}  # sweep -> 1-minute load average at its start and end

    def tessera(self, scene, size, frames, threads, extra=(), binary=None):
        return lambda r: sbs.run_renderer(binary or self.render, scene, size, frames, threads,
                                          extra)

    def llvmpipe(self, scene, size, frames, threads):
        return lambda r: sbs.run_renderer(self.gl, scene, size, frames, threads)

    def sweep(self, name, configs, rounds):
        """configs: [(key, fn)]; returns {key: {"ms", "rss_mib", "runs"}}."""
        sbs.log("== %s: %d configurations x %d rounds ==" % (name, len(configs), rounds))
        load_start = sbs.load_average()
        runs = sbs.interleaved(configs, rounds, name)
        self.loads[name] = (load_start, sbs.load_average())
        out = {}
        for key, stats in runs.items():
            out[key] = {"ms": sbs.median_frame_ms(stats),
                        "rss_mib": sbs.median_of(s.get("peak_rss_kib") for s in stats) / 1024.0,
                        "runs": stats}
        self.results[name] = {
            json.dumps(k) if not isinstance(k, str) else k:
                {"ms": v["ms"], "rss_mib": v["rss_mib"],
                 "runs": [{kk: vv for kk, vv in s.items() if kk != "stderr"}
                          for s in v["runs"]]}
            for k, v in out.items()}
        return out

    def table(self, name, header, rows, note=""):
        lines = ["| " + " | ".join(header) + " |",
                 "| " + " | ".join("---" if i == 0 else "---:" for i in range(len(header))) + " |"]
        lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
        text = "\n".join(lines) + "\n"
        sweeps = ["threads"] if name == "stages" else [
            k for k in self.loads if k == name or k.startswith(name + "-")]
        loads = [v for k in sweeps for v in self.loads[k] if v is not None]
        if loads:
            note = (note + " " if note else "") + (
                "Load average (1 min) from %.1f to %.1f during the sweep." %
                (min(loads), max(loads)))
        if note:
            text += "\n" + note + "\n"
        self.tables[name] = text
        with open(os.path.join(self.args.out_dir, name + ".md"), "w") as f:
            f.write(text)
        print("\n### %s\n\n%s" % (name, text), flush=True)


def gnuplot(script, png):
    if not shutil.which("gnuplot"):
        sbs.log("gnuplot not found (Debian package gnuplot-nox): no plot " + png)
        return
    full = ("set terminal pngcairo noenhanced size 900,560 font 'DejaVu Sans,11'\n"
            "set output '%s'\nset grid\nset key top left\n" % png) + script
    proc = subprocess.run(["gnuplot"], input=full, text=True, capture_output=True)
    if proc.returncode != 0:
        sbs.log("gnuplot failed for %s:\n%s" % (png, proc.stderr))
    else:
        sbs.log("wrote " + png)


def datablock(name, rows):
    return "$%s << EOD\n%s\nEOD\n" % (name, "\n".join(" ".join(str(c) for c in r) for r in rows))


def ms(v):
    return sbs.fmt_ms(v)


def ratio(num, den):
    return "n/a" if num != num or den != den or not den else "%.2fx" % (num / den)


def mib(v):
    return "n/a" if v != v else "%.0f" % v


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--render", required=True, help="tessera-render (the machine's best SIMD)")
    p.add_argument("--gl", default="", help="tessera-gl-render ('' when not built)")
    p.add_argument("--simd", action="append", default=[],
                   help="LEVEL=tessera-render built with -DTESSERA_SIMD=LEVEL")
    p.add_argument("--scene-tool", required=True, help="tessera-bench-scene")
    p.add_argument("--demo", required=True, help="the demo saved as .glb")
    p.add_argument("--scenes-dir", required=True)
    p.add_argument("--out-dir", required=True)
    p.add_argument("--images-dir", required=True)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--frames", type=int, default=10)
    p.add_argument("--max-triangles", type=int, default=10_000_000)
    p.add_argument("--only", default="", help="comma-separated sweeps to run (default: all)")
    p.add_argument("--machine", default="")
    args = p.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    os.makedirs(args.images_dir, exist_ok=True)
    b = Bench(args)
    only = set(filter(None, args.only.split(",")))
    want = lambda name: not only or name in only  # noqa: E731
    R, F, hw, demo = args.rounds, args.frames, b.hw, args.demo
    img = lambda name: os.path.join(args.images_dir, "perf_%s.png" % name)  # noqa: E731
    if not b.gl:
        sbs.log("tessera-gl-render is not built: the plots show Tessera only")
    gl_title = "llvmpipe (LP_NUM_THREADS)" if b.gl else "llvmpipe (not built)"

    # --- threads (and the stage shares at 2 threads) ------------------------------------
    if want("threads") or want("stages"):
        counts = list(range(1, 2 * hw + 1)) if want("threads") else [2]
        configs = [(("tessera", t), b.tessera(demo, DEMO_SIZE, F, t)) for t in counts]
        if b.gl and want("threads"):
            configs += [(("llvmpipe", t), b.llvmpipe(demo, DEMO_SIZE, F, t)) for t in counts]
        res = b.sweep("threads", configs, R)
        if want("threads"):
            t1 = res[("tessera", 1)]["ms"]
            g1 = res[("llvmpipe", 1)]["ms"] if b.gl else float("nan")
            rows, data = [], []
            for t in counts:
                tm = res[("tessera", t)]["ms"]
                gm = res[("llvmpipe", t)]["ms"] if b.gl else float("nan")
                rows.append([t, ms(tm), "%.2fx" % (t1 / tm),
                             ms(gm) if b.gl else "n/a", "%.2fx" % (g1 / gm) if b.gl else "n/a",
                             "%.2fx" % (gm / tm) if b.gl else "n/a"])
                data.append([t, tm, gm if b.gl else "NaN"])
            b.table("threads", ["Threads", "Tessera ms", "Speed-up", "llvmpipe ms", "Speed-up",
                                "llvmpipe / Tessera"], rows,
                    "Demo scene, %s, lit with a 1024 shadow map; %d hardware threads." %
                    (DEMO_SIZE, hw))
            gnuplot(datablock("d", data) +
                    "set title 'Demo frame (%s) vs threads; %d hardware threads'\n"
                    "set xlabel 'threads'\nset ylabel 'frame time, ms (median)'\n"
                    "set xtics 1\nset yrange [0:*]\nset arrow from %d, graph 0 to %d, graph 1 "
                    "nohead dt 2\n"
                    "plot $d using 1:2 with linespoints lw 2 pt 7 title 'Tessera', "
                    "$d using 1:3 with linespoints lw 2 pt 5 title '%s'\n" %
                    (DEMO_SIZE, hw, hw, hw, gl_title), img("threads"))
        if want("stages"):
            runs = res[("tessera", 2)]["runs"]
            names = ["vertex", "binning", "rasterization", "fragment"]
            med = {n: sbs.median_of(s["stage_ms_median"][n] for s in runs
                                    if "stage_ms_median" in s) for n in names}
            total = sum(med.values())
            share = {n: 100.0 * med[n] / total if total else float("nan") for n in names}
            rows = [[n, ms(med[n]), "%.0f%%" % share[n]] for n in names]
            front = share["vertex"] + share["binning"]
            rows.append(["front end (vertex + binning)", ms(med["vertex"] + med["binning"]),
                         "%.0f%%" % front])
            rows.append(["back end (rasterization + fragment)",
                         ms(med["rasterization"] + med["fragment"]), "%.0f%%" % (100 - front)])
            frame = res[("tessera", 2)]["ms"]
            b.table("stages", ["Stage", "ms per frame (median)", "Share"], rows,
                    "Demo scene, %s, 2 threads; frame %s ms; stage times are summed over the "
                    "shadow and main passes (clears are outside them). The seed measured vertex 25%%, rasterization + "
                    "fragment 75%%." % (DEMO_SIZE, ms(frame)))
            gnuplot(datablock("d", [[i, '"%s"' % n, share[n]] for i, n in enumerate(names)]) +
                    "set title 'Stage shares, demo %s, 2 threads (seed: vertex 25%%, "
                    "raster + fragment 75%%)'\nset ylabel 'share of stage "
                    "time, %%'\nset yrange [0:100]\nset style fill solid 0.6\nset boxwidth 0.6\n"
                    "unset key\nset xrange [-0.6:3.6]\n"
                    "plot $d using 1:3:xtic(2) with boxes, "
                    "$d using 1:($3+3):(sprintf('%%.0f%%%%', $3)) with labels\n" % DEMO_SIZE,
                    img("stages"))

    # --- batch size ----------------------------------------------------------------------
    if want("batch"):
        sizes = [256, 1024, 4096, 16384, 65536, 0]
        res = b.sweep("batch", [(n, b.tessera(demo, DEMO_SIZE, F, 0, ["--batch", str(n)]))
                                for n in sizes], R)
        auto = res[0]["runs"][0].get("batch_triangles")
        auto = "automatic (%s)" % auto if auto else "automatic"
        rows = [[auto if n == 0 else n, ms(res[n]["ms"])] for n in sizes]
        b.table("batch", ["Triangles per batch", "Tessera ms"], rows,
                "Demo scene, %s, %d threads." % (DEMO_SIZE, hw))
        data = [[n, res[n]["ms"]] for n in sizes if n]
        gnuplot(datablock("d", data) +
                "set title 'Demo frame vs batch size (%d threads)'\nset logscale x 2\n"
                "set xlabel 'triangles per batch'\nset ylabel 'frame time, ms (median)'\n"
                "set yrange [0:*]\n"
                "plot $d using 1:2 with linespoints lw 2 pt 7 title 'Tessera', "
                "%f with lines dt 2 lw 2 title '%s'\n" % (hw, res[0]["ms"], auto),
                img("batch"))

    # --- tile size -----------------------------------------------------------------------
    if want("tile"):
        tiles = [16, 32, 64, 128]
        res = b.sweep("tile", [(n, b.tessera(demo, DEMO_SIZE, F, 0, ["--tile-size", str(n)]))
                               for n in tiles], R)
        b.table("tile", ["Tile size (px)", "Tessera ms"],
                [[n, ms(res[n]["ms"])] for n in tiles],
                "Demo scene, %s, %d threads." % (DEMO_SIZE, hw))
        gnuplot(datablock("d", [[n, res[n]["ms"]] for n in tiles]) +
                "set title 'Demo frame vs tile size (%d threads)'\nset logscale x 2\n"
                "set xtics (16, 32, 64, 128)\nset xlabel 'tile size, pixels'\n"
                "set ylabel 'frame time, ms (median)'\nset yrange [0:*]\n"
                "plot $d using 1:2 with linespoints lw 2 pt 7 title 'Tessera'\n" % hw,
                img("tile"))

    # --- SIMD width ----------------------------------------------------------------------
    if want("simd") and args.simd:
        levels = [s.split("=", 1) for s in args.simd]
        res = b.sweep("simd", [(lv, b.tessera(demo, DEMO_SIZE, F, 1, binary=path))
                               for lv, path in levels], R)
        scalar = res.get("scalar", {}).get("ms", float("nan"))
        rows, data = [], []
        for i, (lv, _) in enumerate(levels):
            width = res[lv]["runs"][0].get("simd_width", "?")
            rows.append([lv, width, ms(res[lv]["ms"]), "%.2fx" % (scalar / res[lv]["ms"])])
            data.append([i, '"%s (%s)"' % (lv, width), res[lv]["ms"]])
        b.table("simd", ["Build", "Lanes", "Tessera ms (1 thread)", "Speed-up over scalar"],
                rows, "Demo scene, %s, 1 thread, one build per -DTESSERA_SIMD level." % DEMO_SIZE)
        gnuplot(datablock("d", data) +
                "set title 'Demo frame vs SIMD width (1 thread)'\nset ylabel 'frame time, ms "
                "(median)'\nset yrange [0:*]\nset offsets 0, 0, graph 0.12, 0\n"
                "set style fill solid 0.6\nset boxwidth 0.6\n"
                "unset key\nset xrange [-0.6:%f]\n"
                "plot $d using 1:3:xtic(2) with boxes, "
                "$d using 1:($3*1.04):(sprintf('%%.0f ms', $3)) with labels offset 0,0.6\n" %
                (len(levels) - 0.4), img("simd"))

    # --- triangle count --------------------------------------------------------------------
    if want("triangles"):
        counts = [n for n in [10_000, 100_000, 1_000_000, 10_000_000]
                  if n <= args.max_triangles]
        files = {}
        for n in counts:
            path = os.path.join(args.scenes_dir, "triangles-%d.glb" % n)
            if not os.path.exists(path):
                subprocess.run([args.scene_tool, "triangles", "--triangles", str(n), path],
                               check=True, stdout=subprocess.DEVNULL)
            files[n] = path
        # Long frames get fewer of them: about the same time per point.
        frames = {n: max(2, F // 4) if n >= 10_000_000 else max(3, F // 2) if n >= 1_000_000
                  else F for n in counts}
        # All hardware threads, and one thread: on a shared machine the one-thread curve is
        # the steadier (see docs/performance.md).
        configs = []
        for n in counts:
            configs.append((("tessera", n), b.tessera(files[n], DEMO_SIZE, frames[n], 0)))
            configs.append((("tessera-1", n), b.tessera(files[n], DEMO_SIZE, frames[n], 1)))
            if b.gl:
                configs.append((("llvmpipe", n), b.llvmpipe(files[n], DEMO_SIZE, frames[n], 0)))
                configs.append((("llvmpipe-1", n),
                                b.llvmpipe(files[n], DEMO_SIZE, frames[n], 1)))
        rounds = {n: (min(R, 2) if n >= 10_000_000 else R) for n in counts}
        # Interleave per count, so the 10M point can have fewer rounds.
        res = {}
        for n in counts:
            part = [c for c in configs if c[0][1] == n]
            res.update(b.sweep("triangles-%d" % n, part, rounds[n]))
        rows, data = [], []
        nan = {"ms": float("nan"), "rss_mib": float("nan")}
        for n in counts:
            t, g = res[("tessera", n)], res.get(("llvmpipe", n), nan)
            t1, g1 = res[("tessera-1", n)], res.get(("llvmpipe-1", n), nan)
            tri = t["runs"][0]["triangles_in"]
            rows.append(["{:,}".format(tri), ms(t["ms"]), ms(g["ms"]), ratio(g["ms"], t["ms"]),
                         ms(t1["ms"]), ms(g1["ms"]), ratio(g1["ms"], t1["ms"]),
                         mib(t["rss_mib"]), mib(g["rss_mib"])])
            data.append([tri, t["ms"], t["rss_mib"], g["ms"], g["rss_mib"], t1["ms"], g1["ms"]])
        data = [[("NaN" if v != v else v) for v in row] for row in data]
        b.table("triangles", ["Triangles", "Tessera ms (%d thr.)" % hw,
                              "llvmpipe ms (%d thr.)" % hw, "ratio", "Tessera ms (1 thr.)",
                              "llvmpipe ms (1 thr.)", "ratio", "Tessera peak RSS MiB",
                              "llvmpipe peak RSS MiB"], rows,
                "A UV sphere (tessera-bench-scene triangles) filling the same part of a %s "
                "view at every count, lit, 1024 shadow map; ratio = llvmpipe / Tessera. Peak "
                "RSS (%d threads) is the whole process: the scene as loaded, its copy for "
                "drawing, framebuffers." % (DEMO_SIZE, hw))
        gnuplot(datablock("d", data) +
                "set title 'Frame time vs triangle count (sphere, %s)'\n"
                "set logscale xy\nset xrange [%g:%g]\nset xlabel 'triangles'\n"
                "set ylabel 'frame time, ms (median)'\n"
                "plot $d using 1:2 with linespoints lw 2 pt 7 title 'Tessera, %d threads', "
                "$d using 1:4 with linespoints lw 2 pt 5 title 'llvmpipe, %d threads', "
                "$d using 1:6 with linespoints lw 2 pt 6 dt 2 title 'Tessera, 1 thread', "
                "$d using 1:7 with linespoints lw 2 pt 4 dt 2 title 'llvmpipe, 1 thread'\n" %
                (DEMO_SIZE, data[0][0] / 1.5, data[-1][0] * 1.5, hw, hw), img("triangles"))
        gnuplot(datablock("d", data) +
                "set title 'Peak resident memory vs triangle count'\nset logscale xy\n"
                "set xrange [%g:%g]\n" % (data[0][0] / 1.5, data[-1][0] * 1.5) +
                "set xlabel 'triangles'\nset ylabel 'peak RSS of the process, MiB'\n"
                "plot $d using 1:3 with linespoints lw 2 pt 7 title 'Tessera', "
                "$d using 1:5 with linespoints lw 2 pt 5 title 'llvmpipe'\n",
                img("triangles_rss"))

    # --- resolution ------------------------------------------------------------------------
    if want("resolution"):
        sizes = ["1280x720", "1920x1080", "2560x1440", "3840x2160"]
        configs = [(("tessera", s), b.tessera(demo, s, F, 0)) for s in sizes]
        if b.gl:
            configs += [(("llvmpipe", s), b.llvmpipe(demo, s, F, 0)) for s in sizes]
        res = b.sweep("resolution", configs, R)
        rows, data = [], []
        for s in sizes:
            w, h = map(int, s.split("x"))
            mp = w * h / 1e6
            t, g = res[("tessera", s)], res.get(("llvmpipe", s))
            rows.append([s, "%.2f" % mp, ms(t["ms"]), ms(g["ms"]) if g else "n/a",
                         "%.2fx" % (g["ms"] / t["ms"]) if g else "n/a"])
            data.append([mp, t["ms"], g["ms"] if g else "NaN"])
        b.table("resolution", ["Size", "Megapixels", "Tessera ms", "llvmpipe ms",
                               "llvmpipe / Tessera"], rows,
                "Demo scene, lit, 1024 shadow map, %d threads." % hw)
        gnuplot(datablock("d", data) +
                "set title 'Demo frame vs resolution (%d threads)'\nset xlabel 'megapixels'\n"
                "set ylabel 'frame time, ms (median)'\nset yrange [0:*]\nset xrange [0:*]\n"
                "plot $d using 1:2 with linespoints lw 2 pt 7 title 'Tessera', "
                "$d using 1:3 with linespoints lw 2 pt 5 title 'llvmpipe'\n" % hw,
                img("resolution"))

    # figures.json and figures.md keep the sweeps of earlier runs that this one (--only)
    # did not repeat.
    json_path = os.path.join(args.out_dir, "figures.json")
    previous = {}
    if only and os.path.exists(json_path):
        with open(json_path) as f:
            previous = json.load(f).get("sweeps", {})
    today = datetime.date.today().isoformat()
    for name in b.results:
        previous[name] = {"date": today, "machine": args.machine, "rounds": R, "frames": F,
                          "load_average": b.loads.get(name), "results": b.results[name]}
    with open(json_path, "w") as f:
        json.dump({"sweeps": previous}, f, indent=1)
    with open(os.path.join(args.out_dir, "figures.md"), "w") as f:
        f.write("Measured on %s; each point the median over all timed frames of interleaved "
                "rounds (this run: %d rounds of %d frames, %s).\n\n" %
                (args.machine or "this machine", R, F, today))
        for name in SWEEPS:
            path = os.path.join(args.out_dir, name + ".md")
            if os.path.exists(path) and (name in b.tables or only):
                with open(path) as t:
                    f.write("### %s\n\n%s\n" % (name, t.read()))
    sbs.log("wrote %s/*.md and figures.json" % args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
