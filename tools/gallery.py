#!/usr/bin/python3
"""The pictures of the report's gallery: each listed grip drawn, one of its trials rendered.

Usage: tools/gallery.py DB REPORT_DIR [--gripsim PATH] [--size WxH] [--shapes-dir DIR] [-- REPORT_OPTION...]

`gripsim report DB --out REPORT_DIR` lists, per shape, its rank-1 tried grip and its most
successful tried grip in REPORT_DIR/gallery.csv, with one trial of each and the files their
pictures go to (drawing, snapshot columns). The report runs neither drawing nor physics; this
script does: `gripsim draw SHAPE --config ID` with the campaign's selection parameters for the
drawing, and `gripsim snapshot SHAPE --config ID --moments end --camera side` with the trial's
conditions, seed, engine and the campaign's physics settings for the snapshot (as
tools/engine_snapshots.py does), writes the object's height above the table at the end beside
the snapshot (IMAGE.txt, added to the picture's caption), checks that the rendered trial ended
as the stored one did,
and runs `gripsim report DB --out REPORT_DIR` again (REPORT_OPTIONs after `--`), whose page then
shows the pictures. Exit 0 when everything was drawn and rendered and every rendered trial
ended as stored; 1 otherwise (each problem on its own line); 2 on bad arguments.
"""
import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from engine_snapshots import campaign_flags, key_values, store_meta, write_height_note  # noqa: E402  the same flags


def fail(message):
    print(f"gallery.py: {message}", file=sys.stderr)
    sys.exit(2)


def main():
    parser = argparse.ArgumentParser(description="Draw and render the grips of the report's gallery.")
    parser.add_argument("db")
    parser.add_argument("report_dir")
    parser.add_argument("--gripsim", default=os.path.join(os.path.dirname(__file__), "..", "build", "gripsim"))
    parser.add_argument("--size", default="480x360", help="snapshot size WIDTHxHEIGHT")
    parser.add_argument("--shapes-dir", default=".",
                        help="the folder shape files are named relative to (the campaign file's: the store keeps the "
                             "path as the campaign file wrote it)")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = parser.parse_args(argv[:split])
    listed = os.path.join(args.report_dir, "gallery.csv")
    if not os.path.isfile(listed):
        fail(f"{listed}: missing (gripsim report {args.db} --out {args.report_dir} writes it)")
    with open(listed, newline="") as f:
        rows = list(csv.DictReader(f))
    meta = store_meta(args.db)
    common, shape_flags = campaign_flags(meta)
    # gripsim draw takes the selection parameters without snapshot's --select- prefix.
    draw_flags = [f for key, value in key_values(meta.get("selection", "")) for f in ("--" + key.replace("_", "-"), value)]

    problems = drawn = rendered = 0
    with tempfile.TemporaryDirectory() as tmp:
        for row in rows:
            grip = f"{row['shape']} config {row['config_id']}"
            own = shape_flags.get(row["shape"], [])
            in_dir = os.path.join(args.shapes_dir, row["shape"])
            shape = in_dir if os.path.exists(in_dir) else row["shape"]  # else a built-in name
            out = os.path.join(tmp, "draw")
            shutil.rmtree(out, ignore_errors=True)
            done = subprocess.run([args.gripsim, "draw", shape, "--config", row["config_id"], "--size-px", "480",
                                   "--out", out] + draw_flags + own, capture_output=True, text=True)
            image = os.path.join(out, f"config{row['config_id']}.png")
            if done.returncode != 0 or not os.path.isfile(image):
                print(f"gallery.py: {grip}: not drawn: {(done.stderr.strip().splitlines() or ['no image'])[-1]}",
                      file=sys.stderr)
                problems += 1
            else:
                target = os.path.join(args.report_dir, row["drawing"])
                os.makedirs(os.path.dirname(target), exist_ok=True)
                shutil.move(image, target)
                drawn += 1
            out = os.path.join(tmp, "snapshot")
            shutil.rmtree(out, ignore_errors=True)
            done = subprocess.run([args.gripsim, "snapshot", shape, "--config", row["config_id"], "--engine",
                                   row["engine"], "--mu", row["mu"], "--weight", row["weight"], "--pos-error-mm",
                                   row["pos_error_mm"], "--yaw-error-deg", row["yaw_error_deg"], "--seed", row["seed"],
                                   "--moments", "end", "--camera", "side", "--size", args.size, "--out", out]
                                  + common + own, capture_output=True, text=True)
            images = [p for p in os.listdir(out) if p.endswith("_end.png")] if os.path.isdir(out) else []
            if done.returncode != 0 or len(images) != 1:
                print(f"gallery.py: {grip}: not rendered: {(done.stderr.strip().splitlines() or ['no image'])[-1]}",
                      file=sys.stderr)
                problems += 1
                continue
            target = os.path.join(args.report_dir, row["snapshot"])
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.move(os.path.join(out, images[0]), target)
            write_height_note(done.stdout, target)
            rendered += 1
            m = re.search(r"\): (\w+)", done.stdout)  # "STEM config ID (rank R): OUTCOME[: reason]"
            if not m or m.group(1) != row["outcome"]:
                print(f"gallery.py: {grip}: the rendered trial ended {m.group(1) if m else '?'}, the store says "
                      f"{row['outcome']}", file=sys.stderr)
                problems += 1
    print(f"gallery.py: {drawn} drawings and {rendered} snapshots of {len(rows)} grips into {args.report_dir}")
    report = subprocess.run([args.gripsim, "report", args.db, "--out", args.report_dir, "-q"] + argv[split + 1:])
    if report.returncode != 0:
        sys.exit(report.returncode)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
