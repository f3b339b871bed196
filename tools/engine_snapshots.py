#!/usr/bin/python3
"""Each engine's end state of the trials on which the engines disagree most.

Usage: tools/engine_snapshots.py DB REPORT_DIR [--gripsim PATH] [--size WxH] [-- REPORT_OPTION...]

`gripsim report DB --out REPORT_DIR` of a database whose trials both engines ran lists those
trials in REPORT_DIR/engines_disagreements.csv, with the file each engine's snapshot goes to
(snapshot_<engine> columns). The report never runs physics; this script does: for every listed
trial and engine it runs `gripsim snapshot SHAPE --config ID --engine E --moments end --camera side`
(from the side: a dropped object shows below the hand) with the
trial's conditions and seed, the campaign's selection parameters (so the configuration ids are
the campaign's) and every physics setting of the campaign (`--physics KEY=VALUE`, read from
the database's stored definition), moves the image to its file, writes the object's height above
the table at the end beside it (IMAGE.txt, added to the caption), checks that the rendered trial
ended as the stored one did, and then runs `gripsim report DB --out REPORT_DIR` again (with the
REPORT_OPTIONs after `--`), whose page then shows the images.

Shapes given as files are looked for relative to the current directory (the database keeps the
path as the campaign file wrote it). Exit 0 when every snapshot was rendered and every rendered
trial ended as stored; 1 otherwise (each problem on its own line); 2 on bad arguments.
"""
import argparse
import csv
import os
import re
import shutil
import sqlite3
import subprocess
import sys
import tempfile

MESH_UNITS = {1.0: "mm", 10.0: "cm", 1000.0: "m", 25.4: "in"}  # mm per unit: --mesh-unit


def fail(message):
    print(f"engine_snapshots.py: {message}", file=sys.stderr)
    sys.exit(2)


def store_meta(db):
    """The meta table of a campaign database, read-only."""
    if not os.path.isfile(db):
        fail(f"{db}: no such database")
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as c:
            return dict(c.execute("SELECT key, value FROM meta"))
    except sqlite3.Error as e:
        fail(f"{db}: not a gripsim campaign database ({e})")


def key_values(text):
    """'k=v k=v' as (key, value) pairs, in order."""
    return [item.split("=", 1) for item in text.split() if "=" in item]


def campaign_flags(meta):
    """The gripsim snapshot flags every trial of the campaign shares, and those of each shape."""
    flags = []
    for key, value in key_values(meta.get("selection", "")):
        flags += ["--select-" + key.replace("_", "-"), value]
    shapes = {}
    for line in meta.get("definition", "").splitlines():
        if line.startswith("physics "):
            for key, value in key_values(line[len("physics "):]):
                if value:  # an empty hand_urdf: the default hand
                    flags += ["--physics", f"{key}={value}"]
        m = re.match(r"shape (.*) mm_per_px=(\S+) size_mm=(\S+)(?: mm_per_mesh_unit=(\S+))?(?: up=(\S))?"
                     r"(?: height_mm=(\S+))?(?: mass_kg=(\S+))?(?: density_kg_m3=(\S+))? configurations=", line)
        if m:
            name, mm_per_px, size_mm, mesh_unit, up, height_mm, mass_kg, density = m.groups()
            own = []
            if float(mm_per_px) > 0:
                own += ["--mm-per-px", mm_per_px]
            if float(size_mm) > 0:
                own += ["--size-mm", size_mm]
            if mesh_unit:
                own += ["--mesh-unit", MESH_UNITS.get(float(mesh_unit), "mm")]
            if up:
                own += ["--up", up]
            # The shape's own prism, as the campaign ran it.
            for flag, value in (("--object-height-mm", height_mm), ("--mass-kg", mass_kg), ("--density-kg-m3", density)):
                if value:
                    own += [flag, value]
            shapes[name] = own
    return flags, shapes


def write_height_note(stdout, image):
    """IMAGE.txt beside the image: the object's height snapshot printed ("object's lowest point N
    mm above the table"), which the report adds to the picture's caption; none when it printed none."""
    m = re.search(r"object's lowest point (-?\d+) mm above the table", stdout)
    note = os.path.splitext(image)[0] + ".txt"
    if m:
        with open(note, "w") as f:
            f.write(f"at the end the object's lowest point is {m.group(1)} mm above the table\n")
    elif os.path.exists(note):
        os.remove(note)


def main():
    parser = argparse.ArgumentParser(description="Render each engine's end state of the report's listed disagreements.")
    parser.add_argument("db")
    parser.add_argument("report_dir")
    parser.add_argument("--gripsim", default=os.path.join(os.path.dirname(__file__), "..", "build", "gripsim"))
    parser.add_argument("--size", default="480x360", help="image size WIDTHxHEIGHT")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)  # after --: the options of the report run again
    args = parser.parse_args(argv[:split])
    args.report_options = argv[split + 1:]
    listed = os.path.join(args.report_dir, "engines_disagreements.csv")
    if not os.path.isfile(listed):
        fail(f"{listed}: missing (gripsim report {args.db} --out {args.report_dir} writes it for a database "
             "whose trials both engines ran)")
    with open(listed, newline="") as f:
        rows = list(csv.DictReader(f))
    engines = [c[len("snapshot_"):] for c in (rows[0] if rows else {}) if c.startswith("snapshot_")]
    common, shape_flags = campaign_flags(store_meta(args.db))

    problems = 0
    rendered = 0
    with tempfile.TemporaryDirectory() as tmp:
        for row in rows:
            for engine in engines:
                out = os.path.join(tmp, engine)
                shutil.rmtree(out, ignore_errors=True)
                cmd = [args.gripsim, "snapshot", row["shape"], "--config", row["config_id"], "--engine", engine,
                       "--mu", row["mu"], "--weight", row["weight"], "--pos-error-mm", row["pos_error_mm"],
                       "--yaw-error-deg", row["yaw_error_deg"], "--seed", row["seed"], "--moments", "end",
                       "--camera", "side", "--size", args.size, "--out", out] + common + shape_flags.get(row["shape"], [])
                done = subprocess.run(cmd, capture_output=True, text=True)
                trial = f"{row['shape']} config {row['config_id']} condition {row['condition_index']} " \
                        f"repeat {row['repeat_index']} on {engine}"
                images = [p for p in os.listdir(out) if p.endswith("_end.png")] if os.path.isdir(out) else []
                if done.returncode != 0 or len(images) != 1:
                    last = (done.stderr.strip().splitlines() or ["no image written"])[-1]
                    print(f"engine_snapshots.py: {trial}: not rendered: {last}", file=sys.stderr)
                    problems += 1
                    continue
                target = os.path.join(args.report_dir, row[f"snapshot_{engine}"])
                os.makedirs(os.path.dirname(target), exist_ok=True)
                shutil.move(os.path.join(out, images[0]), target)
                write_height_note(done.stdout, target)
                rendered += 1
                # "STEM config ID (rank R): OUTCOME[: reason]": the same trial must end the same way.
                m = re.search(r"\): (\w+)", done.stdout)
                stored = row[f"outcome_{engine}"]
                if not m or m.group(1) != stored:
                    print(f"engine_snapshots.py: {trial}: the rendered trial ended {m.group(1) if m else '?'}, "
                          f"the store says {stored}", file=sys.stderr)
                    problems += 1
    print(f"engine_snapshots.py: {rendered} snapshots of {len(rows)} trials into {args.report_dir}")
    report = subprocess.run([args.gripsim, "report", args.db, "--out", args.report_dir, "-q"] + args.report_options)
    if report.returncode != 0:
        sys.exit(report.returncode)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
